/**
 * @file tqFlipWalks.h
 * @brief Step 5 in FlipWalks mode (stage 2 with no new point): isolated triangles moved through
 * the quads, one re-divided pentagon at a time, until two meet and are joined.
 *
 * The paper sets this way aside for simplicity ("the isolated triangles can also be treated by
 * edge flips"); MeshLab's flip walks do it without checks. An isolated triangle L and the quad Q
 * across one of its sides form a pentagon. Cutting an ear off the pentagon re-divides it into a
 * quad Q' and a triangle L' (the ear): L has moved one step, and the quad it leaves behind is new.
 * When the moving triangle reaches another isolated triangle, the two are joined into a quad.
 * Every triangle of the walked region keeps its place in the triangle array (its slot) and takes
 * one of the region's new triangles, so stage 2 runs on the re-divided triangles unchanged, and
 * no point is added; the points stage 2 adds there, and stage 3's moves, are then put back on the
 * input triangles (PlaceOnInputTriangles), since the walks' triangles leave a curved surface.
 *
 * What a walk may do: it crosses only sides that a pair could be joined across, judged on the
 * input triangles (both usable, a manifold edge traversed both ways, the same region label,
 * normals at most FeatureAngle apart) and kept through the re-divisions (the walls), so it never
 * crosses a crease, a region border or the boundary, and the walked region's outline stays as it
 * was. Every quad it makes, and the quad that joins it to the other triangle, is
 * strictly convex (every corner turns by more than 1 degree: in the first pass about the quad's
 * own normal, the cross product of its diagonals, which keeps its scaled Jacobian clear of 0; in
 * the second about the mean normal of its two triangles, the rule of an admissible pair), not
 * folded beyond FeatureAngle along both diagonals (tqGeometry.h FaceScore), and, in the first
 * pass, no worse than the quads it replaced: its eta is at least that of the worst quad the walk
 * entered so far, or WalkMinimumQuality (0.2) where those are better; each ear's normal is within
 * FeatureAngle of the pentagon's.
 *
 * Which walks: from each isolated triangle, a best-first search over the moving triangle's
 * positions finds a cheap walk to another isolated triangle; a step costs 1 + 2 (1 - eta) of the
 * quad it makes and the join 2 (1 - eta), so short walks through good quads win. The search is
 * Dijkstra's led towards the nearest other isolated triangle (A*: half a cost unit per hop along
 * the mesh's edges, from one breadth-first pass per round). Searches are independent (run in
 * parallel with vtkSMPTools); their walks are applied cheapest first, skipping those whose region
 * a cheaper walk changed, which search again in the next round. Two passes: first walks whose
 * quads are no worse than those they replace (above), then, for the triangles still isolated,
 * any walk of valid quads, 4 times longer and with 16 times the positions. A search that finds
 * nothing within MaximumSteps quads and SearchLimit positions is not repeated: its triangle is
 * left to the conforming division (whose T-join paths are then searched one by one, not laid
 * along quad strips: they are few). The result does not depend on the backend or thread count.
 *
 * What it cannot do: a component (the triangles walls enclose) with an odd count keeps one
 * triangle; a sliver with a corner within about a degree of 180 is in no valid quad however it
 * is joined (that corner stays a corner of the quad, nearly flat or reflex), so it neither moves
 * nor is reached.
 */
#ifndef tqFlipWalks_h
#define tqFlipWalks_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqGeometry.h"             // for NewPoint
#include "tqMeshTopology.h"         // for MeshTopology
#include "tqMonitor.h"              // for Monitor

#include <vector> // for the triangles, mates and sources

namespace tritoquad
{

/// The quality eta a walk's quads need not exceed: each quad a walk makes has at least the eta of
/// the worst quad it replaced on the way up to there, or this, whichever is lower (and at least the
/// user's MinimumQuality, and above 1/90: every corner within 1 and 179 degrees).
constexpr double WalkMinimumQuality = 0.2;

struct FlipWalkOptions
{
  double FeatureAngle = 30.0;
  /// The user's MinimumQuality (tqCandidatePairs.h): no walk makes a quad below it.
  double MinimumQuality = 0.0;
  /// Optional per-triangle region labels: a walk stays within its start's label.
  const double* RegionLabels = nullptr;
  /// Optional per-triangle usable flags (tqGeometry.h): a walk never enters an unusable triangle.
  const unsigned char* Usable = nullptr;
  /// Most quads one walk passes through.
  int MaximumSteps = 48;
  /// Most positions of the moving triangle one search settles.
  int SearchLimit = 4096;
};

struct FlipWalkReport
{
  vtkIdType IsolatedBefore = 0; ///< usable unpaired triangles before the walks
  vtkIdType Walks = 0;          ///< walks applied: pairs of isolated triangles joined
};

/**
 * Walk the isolated triangles (usable, mate -1) of the pairing mate over points (3 doubles each)
 * and the input triangles (3 point ids each). tris gets a copy of the input, re-divided where
 * walks pass (it stays empty with fewer than two isolated triangles), topology's twins are kept
 * up to date (its edge ids are not: rebuild them before stage 2), and mate pairs the new
 * triangles. source gets one entry per triangle slot: -1 while the slot holds its input triangle,
 * else the input triangle under the centroid of the quad the slot is now part of (found among the
 * triangles the walk re-divided), or stays empty when there are fewer than two isolated
 * triangles (then nothing is read or allocated). Returns false when the monitor asked to stop
 * (the mesh is then valid, with the walks applied so far).
 */
TRITOQUADFILTERS_EXPORT bool WalkIsolatedTriangles(const double* points, const vtkIdType* input,
  std::vector<vtkIdType>& tris, MeshTopology& topology, LargeVector<vtkIdType>& mate,
  const FlipWalkOptions& options, std::vector<vtkIdType>& source, FlipWalkReport& report,
  Monitor* monitor = nullptr);

/**
 * After stage 2 on the re-divided triangles: put back on the input surface the new points that
 * stage 2 placed in a re-divided triangle (a divided triangle's incentre, a cut quad's interior
 * point, the midpoint of a side that is not an input edge), which lie on that triangle, off a
 * curved input surface (on the bundled scattered hemisphere by up to 1.6e-4 of its radius). Each
 * goes to the closest point of the input triangles that the walks re-divided around it (those at
 * the corners of its triangle and their neighbours: the re-divided triangles cover the same
 * region as the input triangles they replaced), and is stored on that input triangle, where its
 * point data are interpolated and stage 3 walks it. A midpoint of an input edge stays where it
 * is, stored on an input triangle of that edge (on a wall it slides along it). input: the input
 * triangles; inputTopology: their twins; walked and source: as WalkIsolatedTriangles gave them.
 */
TRITOQUADFILTERS_EXPORT void PlaceOnInputTriangles(const double* points, const vtkIdType* input,
  const MeshTopology& inputTopology, const vtkIdType* walked, const std::vector<vtkIdType>& source,
  std::vector<NewPoint>& newPoints);

} // namespace tritoquad

#endif
