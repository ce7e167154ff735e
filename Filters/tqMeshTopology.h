/**
 * @file tqMeshTopology.h
 * @brief Step 1 of the method (before stage 1): the edge topology of a triangle list.
 *
 * Edge k of triangle t runs from its corner k to corner (k+1)%3 and is addressed as the half-edge
 * h = 3*t + k. Half-edges that join the same two points form one (unique) edge. An edge with one
 * half-edge is a boundary edge, with two a manifold edge (a candidate for removal when the two
 * run in opposite directions), with three or more a non-manifold edge (never removed).
 *
 * Built in linear time: a counting sort groups the half-edges by the lower point id of their
 * edge (vtkStaticEdgeLocatorTemplate's MergeEdges gives the same grouping, but its comparison sort
 * of 24-byte tuples took 40% of the filter's time on a million triangles).
 */
#ifndef tqMeshTopology_h
#define tqMeshTopology_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqMemory.h"               // for LargeVector
#include "vtkType.h"                // for vtkIdType

#include <cstdint> // for the 32-bit ids
#include <vector>  // for the per-half-edge and per-edge arrays

namespace tritoquad
{

/// The topology stores half-edge and edge ids in 32 bits (on a million-triangle mesh, 24 MB less
/// than 64-bit ids, and fewer cache misses): a mesh may have at most this many triangles.
constexpr vtkIdType MaximumNumberOfTriangles = 715827882; // (2^31 - 1) / 3 half-edges

struct TRITOQUADFILTERS_EXPORT MeshTopology
{
  vtkIdType NumberOfTriangles = 0;
  vtkIdType NumberOfEdges = 0;
  /// Half-edge -> unique edge id. Edges are numbered in the order of (lower, higher) point id.
  /// Empty when built without edge ids.
  LargeVector<std::int32_t> EdgeOf;
  /// Half-edge -> the other half-edge of its edge when the edge is manifold, else -1.
  LargeVector<std::int32_t> Twin;
  /// Unique edge -> how many half-edges use it (saturated at 255: non-manifold is 3 or more).
  /// Only counts are kept, not the list of uses: a manifold edge's uses are h and Twin[h], and
  /// the rest of the method never walks a non-manifold edge's uses.
  LargeVector<unsigned char> UseCount;

  vtkIdType NumberOfBoundaryEdges = 0;
  vtkIdType NumberOfNonManifoldEdges = 0;
  /// Manifold edges whose two half-edges run the same way (neighbours with opposite orientation).
  vtkIdType NumberOfInconsistentEdges = 0;

  vtkIdType GetNumberOfEdges() const { return this->NumberOfEdges; }
  /// Needs the edge ids (UseCount is empty without them).
  int GetNumberOfUses(vtkIdType edge) const { return this->UseCount[edge]; }
};

/// Half-edge helpers.
inline vtkIdType TriangleOf(vtkIdType h)
{
  return h / 3;
}
inline vtkIdType NextHalfEdge(vtkIdType h)
{
  return h - h % 3 + (h + 1) % 3;
}
inline vtkIdType PrevHalfEdge(vtkIdType h)
{
  return h - h % 3 + (h + 2) % 3;
}
/// Start and end point of half-edge h in the flat triangle connectivity tris (3 ids a triangle).
inline vtkIdType HalfEdgeStart(const vtkIdType* tris, vtkIdType h)
{
  return tris[h];
}
inline vtkIdType HalfEdgeEnd(const vtkIdType* tris, vtkIdType h)
{
  return tris[NextHalfEdge(h)];
}

/**
 * The four corners of the quad made by joining triangle TriangleOf(h) with the triangle across
 * half-edge h (a manifold edge), in the orientation of the first triangle. For triangle (A,B,C)
 * with h = A->B and neighbour (B,A,W) the quad is (B,C,A,W): sides 0,1 are the first triangle's
 * edges after h, sides 2,3 the neighbour's edges after its half-edge, and corners 0-2 are the
 * removed diagonal.
 */
inline void QuadCorners(
  const vtkIdType* tris, const MeshTopology& topology, vtkIdType h, vtkIdType corners[4])
{
  const vtkIdType twin = topology.Twin[h];
  corners[0] = HalfEdgeEnd(tris, h);                    // B
  corners[1] = HalfEdgeStart(tris, PrevHalfEdge(h));    // C
  corners[2] = HalfEdgeStart(tris, h);                  // A
  corners[3] = HalfEdgeStart(tris, PrevHalfEdge(twin)); // W
}

/**
 * Build the topology of numberOfTriangles triangles given as 3 point ids each (precondition: no
 * triangle repeats a point id; the VTK face drops those). Without edge ids (withEdgeIds false) only
 * the twins and the counts are built: all that stage 1 needs (EdgeOf and UseCount stay empty).
 */
TRITOQUADFILTERS_EXPORT void BuildMeshTopology(const vtkIdType* tris, vtkIdType numberOfTriangles,
  MeshTopology& topology, bool withEdgeIds = true);

} // namespace tritoquad

#endif
