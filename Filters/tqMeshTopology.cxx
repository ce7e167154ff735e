#include "tqMeshTopology.h"

#include "vtkSMPTools.h"

#include <algorithm>

namespace tritoquad
{

void BuildMeshTopology(const vtkIdType* tris, vtkIdType numberOfTriangles, MeshTopology& topology)
{
  const vtkIdType numberOfHalfEdges = 3 * numberOfTriangles;
  topology = MeshTopology();
  topology.NumberOfTriangles = numberOfTriangles;
  if (numberOfTriangles == 0)
  {
    return;
  }

  // Group the half-edges by the lower point id of their edge with a counting sort (linear time;
  // a bucket holds the few half-edges around one point), then order each bucket by the other
  // point and by half-edge id: the uses of one edge are then consecutive, in ascending order.
  vtkIdType numberOfPoints = 0;
  for (vtkIdType i = 0; i < numberOfHalfEdges; ++i)
  {
    numberOfPoints = std::max(numberOfPoints, tris[i] + 1);
  }
  auto low = [tris](vtkIdType h) { return std::min(HalfEdgeStart(tris, h), HalfEdgeEnd(tris, h)); };
  auto high = [tris](vtkIdType h)
  { return std::max(HalfEdgeStart(tris, h), HalfEdgeEnd(tris, h)); };
  std::vector<vtkIdType> bucketStart(numberOfPoints + 1, 0);
  for (vtkIdType h = 0; h < numberOfHalfEdges; ++h)
  {
    ++bucketStart[low(h) + 1];
  }
  for (vtkIdType p = 0; p < numberOfPoints; ++p)
  {
    bucketStart[p + 1] += bucketStart[p];
  }
  std::vector<vtkIdType>& uses = topology.EdgeUses;
  uses.resize(numberOfHalfEdges);
  {
    std::vector<vtkIdType> fill(bucketStart.begin(), bucketStart.end() - 1);
    for (vtkIdType h = 0; h < numberOfHalfEdges; ++h)
    {
      uses[fill[low(h)]++] = h;
    }
  }
  vtkSMPTools::For(0, numberOfPoints,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType p = begin; p < end; ++p)
      {
        // Insertion sort: buckets are small (about 3 half-edges per point on a surface).
        for (vtkIdType i = bucketStart[p] + 1; i < bucketStart[p + 1]; ++i)
        {
          const vtkIdType h = uses[i];
          const vtkIdType key = high(h);
          vtkIdType j = i;
          while (j > bucketStart[p] &&
            (high(uses[j - 1]) > key || (high(uses[j - 1]) == key && uses[j - 1] > h)))
          {
            uses[j] = uses[j - 1];
            --j;
          }
          uses[j] = h;
        }
      }
    });

  // Unique edges: runs of equal (low, high) in the sorted half-edges.
  topology.EdgeOf.resize(numberOfHalfEdges);
  topology.Twin.assign(numberOfHalfEdges, -1);
  topology.EdgeOffsets.reserve(numberOfHalfEdges / 2 + numberOfPoints + 1);
  for (vtkIdType i = 0; i < numberOfHalfEdges;)
  {
    const vtkIdType first = i;
    const vtkIdType a = low(uses[i]), b = high(uses[i]);
    while (i < numberOfHalfEdges && high(uses[i]) == b && low(uses[i]) == a)
    {
      ++i;
    }
    const vtkIdType e = static_cast<vtkIdType>(topology.EdgeOffsets.size());
    topology.EdgeOffsets.push_back(first);
    for (vtkIdType k = first; k < i; ++k)
    {
      topology.EdgeOf[uses[k]] = e;
    }
    const vtkIdType count = i - first;
    if (count == 1)
    {
      ++topology.NumberOfBoundaryEdges;
    }
    else if (count == 2)
    {
      const vtkIdType h0 = uses[first], h1 = uses[first + 1];
      topology.Twin[h0] = h1;
      topology.Twin[h1] = h0;
      // Neighbours of consistent orientation run their common edge in opposite directions.
      topology.NumberOfInconsistentEdges += HalfEdgeStart(tris, h0) == HalfEdgeStart(tris, h1);
    }
    else
    {
      ++topology.NumberOfNonManifoldEdges;
    }
  }
  topology.EdgeOffsets.push_back(numberOfHalfEdges);
  topology.EdgeOffsets.shrink_to_fit();
}

} // namespace tritoquad
