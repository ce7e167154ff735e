#include "tqMeshTopology.h"

#include "tqMemory.h" // AssignLarge, ReserveLarge

#include "vtkSMPTools.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <limits>

namespace tritoquad
{

//------------------------------------------------------------------------------
void BuildMeshTopology(
  const vtkIdType* tris, vtkIdType numberOfTriangles, MeshTopology& topology, bool withEdgeIds)
{
  const vtkIdType numberOfHalfEdges = 3 * numberOfTriangles;
  topology = MeshTopology();
  topology.NumberOfTriangles = numberOfTriangles;
  if (numberOfTriangles == 0)
  {
    return;
  }

  // Group the half-edges by the lower point id of their edge with a counting sort (linear time;
  // a bucket holds the half-edges of the few edges whose lower point is that point).
  vtkIdType numberOfPoints = 0;
  for (vtkIdType i = 0; i < numberOfHalfEdges; ++i)
  {
    numberOfPoints = std::max(numberOfPoints, tris[i] + 1);
  }
  auto high = [tris](vtkIdType h)
  { return std::max(HalfEdgeStart(tris, h), HalfEdgeEnd(tris, h)); };
  // (Triangle by triangle: a half-edge's place in its triangle is then a constant.)
  auto forEachHalfEdgeLow = [tris, numberOfTriangles](auto&& visit)
  {
    for (vtkIdType t = 0; t < numberOfTriangles; ++t)
    {
      const vtkIdType a = tris[3 * t], b = tris[3 * t + 1], c = tris[3 * t + 2];
      visit(3 * t, std::min(a, b));
      visit(3 * t + 1, std::min(b, c));
      visit(3 * t + 2, std::min(c, a));
    }
  };
  LargeVector<std::int32_t> bucketStart;
  AssignLarge<std::int32_t>(bucketStart, numberOfPoints + 1, 0);
  forEachHalfEdgeLow([&](vtkIdType, vtkIdType low) { ++bucketStart[low + 1]; });
  for (vtkIdType p = 0; p < numberOfPoints; ++p)
  {
    bucketStart[p + 1] += bucketStart[p];
  }
  LargeVector<std::int32_t> uses; // half-edges, bucket by bucket
  AssignLarge<std::int32_t>(uses, numberOfHalfEdges, 0);
  LargeVector<std::int32_t> perBucket;
  ReserveLarge(perBucket, numberOfPoints);
  perBucket.assign(bucketStart.begin(), bucketStart.end() - 1);
  forEachHalfEdgeLow( // ascending h within each bucket
    [&](vtkIdType h, vtkIdType low) { uses[perBucket[low]++] = static_cast<std::int32_t>(h); });

  // Within each bucket, order by the higher point (stable: ties stay in ascending half-edge
  // order), so that the uses of one edge are consecutive. Record for each half-edge its twin, and
  // for each bucket its number of edges; with edge ids, mark in the bucket the first use of each
  // edge (the sign bit: half-edge ids fit 31 bits), which the edge ids' pass below counts, so that
  // EdgeOf is written once, in that pass (written here with each edge's rank, then offset there,
  // the speed benchmark's million-triangle grid took 0.050-0.055 s of conforming topology, now
  // 0.046-0.048 s, against about 0.040 s without edge ids).
  constexpr std::int32_t FirstUse = std::numeric_limits<std::int32_t>::min();
  AssignLarge<std::int32_t>(topology.Twin, numberOfHalfEdges, -1);
  std::atomic<vtkIdType> inconsistent(0), boundary(0), nonManifold(0);
  vtkSMPTools::For(0, numberOfPoints,
    [&](vtkIdType begin, vtkIdType end)
    {
      constexpr int Small = 32;
      vtkIdType keys[Small];
      vtkIdType localInconsistent = 0, localBoundary = 0, localNonManifold = 0;
      for (vtkIdType p = begin; p < end; ++p)
      {
        std::int32_t* bucket = uses.data() + bucketStart[p];
        const vtkIdType size = bucketStart[p + 1] - bucketStart[p];
        if (size <= Small)
        {
          // Insertion sort on cached keys: most buckets hold about 6 half-edges.
          for (vtkIdType i = 0; i < size; ++i)
          {
            const std::int32_t h = bucket[i];
            const vtkIdType key = high(h);
            vtkIdType j = i;
            for (; j > 0 && keys[j - 1] > key; --j)
            {
              keys[j] = keys[j - 1];
              bucket[j] = bucket[j - 1];
            }
            keys[j] = key;
            bucket[j] = h;
          }
        }
        else
        {
          // A point of high valence (the centre of a large fan).
          std::stable_sort(bucket, bucket + size,
            [&](std::int32_t a, std::int32_t b) { return high(a) < high(b); });
        }
        auto key = [&](vtkIdType i) { return size <= Small ? keys[i] : high(bucket[i]); };
        vtkIdType rank = -1;
        for (vtkIdType i = 0; i < size;)
        {
          const vtkIdType first = i;
          const vtkIdType b = key(i);
          ++rank;
          while (i < size && key(i) == b)
          {
            ++i;
          }
          localBoundary += i - first == 1;
          localNonManifold += i - first > 2;
          if (i - first == 2)
          {
            const std::int32_t h0 = bucket[first], h1 = bucket[first + 1];
            topology.Twin[h0] = h1;
            topology.Twin[h1] = h0;
            // Neighbours of consistent orientation run their common edge in opposite directions.
            localInconsistent += HalfEdgeStart(tris, h0) == HalfEdgeStart(tris, h1);
          }
          if (withEdgeIds)
          {
            bucket[first] |= FirstUse;
          }
        }
        perBucket[p] = static_cast<std::int32_t>(rank + 1);
      }
      inconsistent += localInconsistent;
      boundary += localBoundary;
      nonManifold += localNonManifold;
    });
  topology.NumberOfInconsistentEdges = inconsistent;
  topology.NumberOfBoundaryEdges = boundary;
  topology.NumberOfNonManifoldEdges = nonManifold;

  // Edge ids: the bucket's first edge id plus the rank; then the number of uses of each edge.
  vtkIdType numberOfEdges = 0;
  for (vtkIdType p = 0; p < numberOfPoints; ++p)
  {
    const vtkIdType count = perBucket[p];
    perBucket[p] = static_cast<std::int32_t>(numberOfEdges);
    numberOfEdges += count;
  }
  topology.NumberOfEdges = numberOfEdges;
  if (!withEdgeIds)
  {
    return;
  }
  ReserveLarge(topology.EdgeOf, numberOfHalfEdges);
  topology.EdgeOf.resize(numberOfHalfEdges);
  AssignLarge<unsigned char>(topology.UseCount, numberOfEdges, 0);
  vtkSMPTools::For(0, numberOfPoints,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType p = begin; p < end; ++p)
      {
        std::int32_t e = perBucket[p] - 1;
        for (vtkIdType i = bucketStart[p]; i < bucketStart[p + 1]; ++i)
        {
          const std::int32_t use = uses[i];
          e += use < 0 ? 1 : 0;
          topology.EdgeOf[use & ~FirstUse] = e;
          unsigned char& count = topology.UseCount[e];
          count = count == 255 ? count : count + 1;
        }
      }
    });
}

} // namespace tritoquad
