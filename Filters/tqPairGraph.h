/**
 * @file tqPairGraph.h
 * @brief The pairing as the steps of stage 1 exchange and walk it.
 *
 * A pairing is a matching of the admissible-pair graph (triangles as nodes, admissible pairs as
 * edges; see tqCandidatePairs.h): mate[t] is the triangle paired with t, or -1. The steps exchange
 * mates as vtkIdType; inside, the front and the repair work on a compact form: 32-bit ids below
 * 2^31 triangles (the steps jump around the mesh, and half the bytes of the topology's 64-bit
 * twins is half the cache misses), with the neighbours per half-edge (CompactNeighbours).
 */
#ifndef tqPairGraph_h
#define tqPairGraph_h

#include "tqMemory.h"       // for ReserveLarge
#include "tqMeshTopology.h" // for MeshTopology, TriangleOf

#include "vtkSMPTools.h" // for the parallel CompactNeighbours

#include <vector> // for the mate and neighbour arrays

namespace tritoquad
{

/// The half-edge of triangle t that borders its mate, or -1 when t is unpaired.
inline vtkIdType PairHalfEdge(
  const MeshTopology& topology, const std::vector<vtkIdType>& mate, vtkIdType t)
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

/// Whether the mesh's triangle ids fit the compact 32-bit form.
inline bool FitsInt32(const MeshTopology& topology)
{
  return topology.NumberOfTriangles < VTK_INT_MAX - 2;
}

/**
 * The neighbours in the compact form: per half-edge the triangle across it when joining the two
 * is admissible (quality >= 0), -2 - that triangle when it is a manifold neighbour that may not be
 * joined, -1 on the boundary (or a non-manifold edge).
 */
template <typename Id>
void CompactNeighbours(
  const MeshTopology& topology, const std::vector<float>& quality, std::vector<Id>& across)
{
  const vtkIdType numberOfHalfEdges = 3 * topology.NumberOfTriangles;
  ReserveLarge(across, numberOfHalfEdges);
  across.resize(numberOfHalfEdges);
  vtkSMPTools::For(0, numberOfHalfEdges,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType h = begin; h < end; ++h)
      {
        const vtkIdType twin = topology.Twin[h];
        across[h] = static_cast<Id>(
          twin < 0 ? -1 : (quality[h] >= 0.0f ? TriangleOf(twin) : -2 - TriangleOf(twin)));
      }
    });
}

/// Mates between the 64-bit form the steps exchange and the compact one they work on.
template <typename To, typename From>
void CopyMates(const std::vector<From>& from, std::vector<To>& to)
{
  to.clear();
  ReserveLarge(to, from.size());
  to.assign(from.begin(), from.end());
}

} // namespace tritoquad

#endif
