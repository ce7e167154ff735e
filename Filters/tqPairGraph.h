/**
 * @file tqPairGraph.h
 * @brief The pairing as the steps of stage 1 exchange and walk it.
 *
 * A pairing is a matching of the admissible-pair graph (triangles as nodes, admissible pairs as
 * edges; see tqCandidatePairs.h): mate[t] is the triangle paired with t, or -1. The steps exchange
 * mates as vtkIdType; inside, the front and the repair work on 32-bit mates, like the topology's
 * 32-bit twins (the steps jump around the mesh, and half the bytes is half the cache misses).
 */
#ifndef tqPairGraph_h
#define tqPairGraph_h

#include "tqMemory.h"       // for ReserveLarge
#include "tqMeshTopology.h" // for MeshTopology, TriangleOf

#include <vector> // for the mate arrays

namespace tritoquad
{

/// The half-edge of triangle t that borders its mate, or -1 when t is unpaired.
inline vtkIdType PairHalfEdge(
  const MeshTopology& topology, const LargeVector<vtkIdType>& mate, vtkIdType t)
{
  const vtkIdType m = mate[t];
  if (m < 0)
  {
    return -1;
  }
  for (vtkIdType h = 3 * t; h < 3 * t + 3; ++h)
  {
    const vtkIdType twin = topology.Twin[h];
    if (twin >= 0 && TriangleOf(twin) == m)
    {
      return h;
    }
  }
  return -1;
}

/// Mates between the 64-bit form the steps exchange and the compact one they work on.
template <typename To, typename ToAllocator, typename From, typename FromAllocator>
void CopyMates(const std::vector<From, FromAllocator>& from, std::vector<To, ToAllocator>& to)
{
  to.clear();
  ReserveLarge(to, from.size());
  to.assign(from.begin(), from.end());
}

} // namespace tritoquad

#endif
