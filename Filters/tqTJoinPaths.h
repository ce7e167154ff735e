/**
 * @file tqTJoinPaths.h
 * @brief Step 5 (stage 2), conforming mode: which quad sides get a midpoint so that no hanging node
 * is left.
 *
 * Dividing an isolated triangle puts midpoints on its three edges, and so on a side of each
 * neighbouring quad. A quad can be cut into quads without a hanging node exactly when an even
 * number of its sides are split (tqQuadTemplates.h). This step completes the set of split edges
 * so that every quad is even: the quads with an odd number are joined in pairs, or to the
 * boundary, by paths of quads, and every side a path crosses is split too, which fixes the parity
 * of its two ends and leaves the quads in between even (a T-join in the dual graph: J. Edmonds
 * and E. L. Johnson, "Matching, Euler tours and the Chinese postman", Math. Programming 5, 1973).
 *
 * A path costs the quads it adds: 1 per quad crossed straight (cut in 2), 2 per turn (3 pieces
 * about an interior point), the two ends by what their pieces become, and a boundary end 2 more
 * (a boundary midpoint changes the boundary's discretisation; it lies on the boundary edge
 * itself, so the boundary's geometry is kept). Paths are cheapest paths over states (quad, entry
 * side) with a bucket queue (Dial's Dijkstra): the pairs cheaper than 8 first, cheapest first;
 * then each odd quad left to the cheapest partner within a cost of 32; the far ones after that
 * along their quad strips (straight through opposite sides, a walk that costs only its length,
 * where a search would cover an area growing with the square of it; a walk gives up after twice
 * the square root of the number of triangles, beyond which a strip winds around the surface);
 * any still left at any cost. With few odd quads left, these last searches are guided (A*): a
 * breadth-first pass first gives every quad its distance in quads to the nearest target (an odd
 * quad, or a quad on the boundary), a lower bound of the cost still to pay, so that the search
 * settles only the states that can lie on a cheapest path (on Gmsh's torus of 4 million
 * triangles, 0.27 of 16 million states instead of 6 million, for the same path; on the speed
 * benchmark's curved grid of a million triangles, whose two divided triangles are joined to the
 * boundary, stage 2 took 0.11 s instead of 0.25).
 * Paths cross quads only; non-manifold edges are never split by a path. Reads no coordinate.
 */
#ifndef tqTJoinPaths_h
#define tqTJoinPaths_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqMonitor.h"              // for Monitor
#include "tqQuadFaces.h"            // for QuadFaces

#include <cstdint> // for the seam numbers
#include <vector>  // for the split flags

namespace tritoquad
{

struct TJoinResult
{
  vtkIdType NumberOfUnresolvedQuads = 0; ///< odd quads no path could reach (keep a hanging node)
  vtkIdType NumberOfStripPaths = 0;      ///< paths laid along quad strips
  vtkIdType NumberOfGuidedSearches = 0;  ///< last searches guided by distances (closed surfaces)
};

/**
 * Complete split (one flag per edge of the faces' topology, which must have edge ids) so that
 * every quad of faces has an even number of split sides, where a path can reach one. Returns
 * false when the monitor asked to stop (split is then partial). alongStrips false skips the
 * strip walks: every far quad gets its cheapest path, which is worth its search where odd quads
 * are few and far apart (the few triangles that Flip Walks leaves: on a scattered disk of 100
 * thousand triangles, 13 divided triangles split 5 thousand quads along strips, some 300 by
 * cheapest paths, in the same time). seamOf (distributed conversion, tqSeams.h), per edge: its
 * seam number, or -1; no path ends on a seam edge. farSearches false skips the last searches (at
 * any cost): the odd quads left for them are counted as unresolved. candidates (optional): the
 * faces (by representative, in any order, repeats allowed) among which every quad with an odd
 * number of split sides is; without, every quad is looked at.
 */
TRITOQUADFILTERS_EXPORT bool MakeSplitSidesEven(const QuadFaces& faces,
  std::vector<unsigned char>& split, TJoinResult& result, Monitor* monitor = nullptr,
  bool alongStrips = true, const std::int32_t* seamOf = nullptr, bool farSearches = true,
  const std::vector<vtkIdType>* candidates = nullptr);

} // namespace tritoquad

#endif
