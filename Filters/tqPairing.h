/**
 * @file tqPairing.h
 * @brief Stage 1 of the method: join pairs of neighbouring triangles into quads.
 *
 * Implements the pairing of "Automatic Generation of Quadrilateral Mesh From Triangular Mesh":
 * an advancing front starts at the boundary edges; the triangles on the front are paired with a
 * neighbour by deleting the common edge, and the edges between the new quads and the unpaired
 * triangles become the next front. A greedy best-quality-first pairing is offered as the peers'
 * behaviour, and a leftover repair re-pairs along alternating paths so that few triangles remain
 * isolated.
 *
 * Admissible pair: two usable triangles sharing a manifold edge traversed in opposite directions,
 * whose normals differ by at most the feature angle, whose union is a strictly convex quad (every
 * corner turns the same way about the pair's mean normal and lies between 1 and 179 degrees), whose
 * quality is at least the minimum quality, and whose region labels (when given) are equal.
 *
 * Quad quality is Gmsh's eta (Remacle et al., "Blossom-Quad", IJNME 2012):
 *   eta = max(0, 1 - max_i |90deg - angle_i| / 90deg)
 * over the four corner angles; 1 for a rectangle, 0 when a corner reaches 0 or 180 degrees.
 */
#ifndef tqPairing_h
#define tqPairing_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqMeshTopology.h"         // for MeshTopology

#include <vector>

namespace tritoquad
{

/// Gmsh's eta quality of the quad p0 p1 p2 p3 (each 3 doubles), or -1 when the quad is not
/// strictly convex with respect to the direction normal.
TRITOQUADFILTERS_EXPORT double QuadQuality(
  const double* p0, const double* p1, const double* p2, const double* p3, const double* normal);

/// Unit normal of triangle a b c; returns twice its area.
TRITOQUADFILTERS_EXPORT double TriangleNormal(
  const double* a, const double* b, const double* c, double normal[3]);

/**
 * The four corners of the quad made by joining triangle TriangleOf(h) with the triangle across
 * half-edge h, in the orientation of the first triangle. For triangle (A,B,C) with h = A->B and
 * neighbour (B,A,W) the quad is (B,C,A,W): sides 0,1 are the first triangle's edges after h,
 * sides 2,3 the neighbour's edges after its half-edge, and corners 0-2 are the removed diagonal.
 */
TRITOQUADFILTERS_EXPORT void QuadCorners(
  const vtkIdType* tris, const MeshTopology& topology, vtkIdType h, vtkIdType corners[4]);

struct PairingOptions
{
  /// Largest angle between the two triangles' normals, in degrees (0..180).
  double FeatureAngle = 30.0;
  /// Smallest admissible quad quality eta (0..1).
  double MinimumQuality = 0.0;
  /// Optional per-triangle labels (region, material): pairs only join equal labels.
  const double* RegionLabels = nullptr;
  /// Optional per-triangle flags: only triangles with a non-zero flag are paired.
  const unsigned char* Usable = nullptr;
};

/**
 * Score every candidate pair: quality[h] is the pair's eta when joining the triangles across
 * half-edge h is admissible, else -1 (both half-edges of an edge carry the same value).
 * Runs in parallel with vtkSMPTools; the result does not depend on the thread count.
 */
TRITOQUADFILTERS_EXPORT void ScoreCandidatePairs(const double* points, const vtkIdType* tris,
  const MeshTopology& topology, const PairingOptions& options, std::vector<float>& quality);

/**
 * The paper's advancing front. mate[t] is set to the triangle paired with t, or -1. The initial
 * front is the triangles on boundary (and non-manifold) edges; a component without such a front
 * (a closed surface), or a part fenced off by non-admissible edges, is seeded with its unpaired
 * triangle of lowest id that has an admissible neighbour. Each wave takes the front triangles with
 * the fewest unpaired admissible neighbours first (ties in front order) and pairs each with its
 * best neighbour (highest quality, ties by lowest id).
 */
TRITOQUADFILTERS_EXPORT void PairByAdvancingFront(const MeshTopology& topology,
  const std::vector<float>& quality, std::vector<vtkIdType>& mate, Monitor* monitor = nullptr);

/// Greedy by quality over the whole mesh: best admissible pair first (ties by half-edge id).
TRITOQUADFILTERS_EXPORT void PairGreedy(const MeshTopology& topology,
  const std::vector<float>& quality, std::vector<vtkIdType>& mate, Monitor* monitor = nullptr);

/**
 * Leftover repair: for every unpaired triangle, Edmonds' search (breadth-first over alternating
 * paths, admissible non-pair edge then pair edge, contracting blossoms) looks for another
 * unpaired triangle; when found, the pairs along the path are swapped, pairing both ends. Each
 * search touches at most searchLimit triangles, so the cost stays linear in the number of
 * leftovers; within that reach the result is a maximum matching (Berge's theorem).
 * Returns the number of paths.
 */
TRITOQUADFILTERS_EXPORT vtkIdType RepairLeftovers(const MeshTopology& topology,
  const std::vector<float>& quality, std::vector<vtkIdType>& mate, vtkIdType searchLimit = 4096,
  Monitor* monitor = nullptr);

/**
 * Optimal pairing: among the admissible pairs, a matching that pairs as many triangles as possible
 * and, among those, has the largest summed quality. Each connected component of the admissible
 * pair graph is solved exactly with LEMON's maximum-weight matching (Edmonds' blossom algorithm)
 * on integer weights C + round(1e6 * eta), C larger than any component's summed quality, so that
 * cardinality comes first. Returns false when LEMON was not available at build time (mate is then
 * untouched) or the monitor asked to stop.
 */
TRITOQUADFILTERS_EXPORT bool PairOptimal(const MeshTopology& topology,
  const std::vector<float>& quality, std::vector<vtkIdType>& mate, Monitor* monitor = nullptr);

/// Whether PairOptimal is available (the build found LEMON).
TRITOQUADFILTERS_EXPORT bool HaveOptimalPairing();

/// The half-edge of triangle t that borders its mate, or -1 when t is unpaired.
TRITOQUADFILTERS_EXPORT vtkIdType PairHalfEdge(
  const MeshTopology& topology, const std::vector<vtkIdType>& mate, vtkIdType t);

} // namespace tritoquad

#endif
