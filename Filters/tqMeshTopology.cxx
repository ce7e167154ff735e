#include "tqMeshTopology.h"

#include "vtkSMPTools.h"
#include "vtkStaticEdgeLocatorTemplate.h"

#include <algorithm>

namespace tritoquad
{

void BuildMeshTopology(const vtkIdType* tris, vtkIdType numberOfTriangles, MeshTopology& topology)
{
  using EdgeTupleType = EdgeTuple<vtkIdType, vtkIdType>;
  const vtkIdType numberOfHalfEdges = 3 * numberOfTriangles;
  topology = MeshTopology();
  topology.NumberOfTriangles = numberOfTriangles;

  // Every half-edge as an (ordered point pair, half-edge id) tuple; sorting groups the uses of
  // each edge together.
  std::vector<EdgeTupleType> tuples(numberOfHalfEdges);
  vtkSMPTools::For(0, numberOfHalfEdges,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType h = begin; h < end; ++h)
      {
        tuples[h] = EdgeTupleType(HalfEdgeStart(tris, h), HalfEdgeEnd(tris, h), h);
      }
    });
  vtkStaticEdgeLocatorTemplate<vtkIdType, vtkIdType> locator;
  vtkIdType numberOfEdges = 0;
  const vtkIdType* offsets = locator.MergeEdges(numberOfHalfEdges, tuples.data(), numberOfEdges);
  if (numberOfEdges == 0)
  {
    return;
  }
  topology.EdgeOffsets.assign(offsets, offsets + numberOfEdges + 1);
  topology.EdgeUses.resize(numberOfHalfEdges);
  topology.EdgeOf.resize(numberOfHalfEdges);
  topology.Twin.assign(numberOfHalfEdges, -1);

  // Per edge: its uses in ascending order (the sort leaves duplicates in any order, and the
  // result must not depend on it), the half-edge -> edge map and the manifold twins.
  vtkSMPTools::For(0, numberOfEdges,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType e = begin; e < end; ++e)
      {
        const vtkIdType first = topology.EdgeOffsets[e];
        const vtkIdType last = topology.EdgeOffsets[e + 1];
        for (vtkIdType i = first; i < last; ++i)
        {
          topology.EdgeUses[i] = tuples[i].Data;
        }
        std::sort(topology.EdgeUses.begin() + first, topology.EdgeUses.begin() + last);
        for (vtkIdType i = first; i < last; ++i)
        {
          topology.EdgeOf[topology.EdgeUses[i]] = e;
        }
        if (last - first == 2)
        {
          topology.Twin[topology.EdgeUses[first]] = topology.EdgeUses[first + 1];
          topology.Twin[topology.EdgeUses[first + 1]] = topology.EdgeUses[first];
        }
      }
    });

  // Counts for the filter's messages.
  for (vtkIdType e = 0; e < numberOfEdges; ++e)
  {
    const vtkIdType uses = topology.GetNumberOfUses(e);
    if (uses == 1)
    {
      ++topology.NumberOfBoundaryEdges;
    }
    else if (uses > 2)
    {
      ++topology.NumberOfNonManifoldEdges;
    }
    else
    {
      const vtkIdType h = topology.EdgeUses[topology.EdgeOffsets[e]];
      if (HalfEdgeStart(tris, h) == HalfEdgeStart(tris, topology.Twin[h]))
      {
        ++topology.NumberOfInconsistentEdges;
      }
    }
  }
}

} // namespace tritoquad
