/**
 * @file tqAdvancingFront.h
 * @brief Step 3 of the method (stage 1): pairing by the paper's advancing front.
 *
 * "Automatic Generation of Quadrilateral Mesh From Triangular Mesh": the boundary edges form the
 * first front; the triangles on the front are paired with a neighbour by deleting the common
 * edge, and the edges between the new quads and the unpaired triangles become the next front,
 * until no pair is left. Input: the topology and the candidate qualities (tqCandidatePairs.h);
 * output: the pairing (tqPairGraph.h).
 */
#ifndef tqAdvancingFront_h
#define tqAdvancingFront_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqMeshTopology.h"         // for MeshTopology
#include "tqMonitor.h"              // for Monitor

#include <vector> // for the qualities and mates

namespace tritoquad
{

/**
 * The paper's advancing front. mate[t] is set to the triangle paired with t, or -1. The initial
 * front is the triangles on boundary (and non-manifold) edges; a component without such a front
 * (a closed surface), or a part fenced off by non-admissible edges, is seeded with its unpaired
 * triangle of lowest id that has an admissible neighbour. Each wave takes the front triangles with
 * the fewest unpaired admissible neighbours first (ties in front order) and pairs each with its
 * best neighbour (highest quality, ties by lowest id). A triangle that a pairing leaves with one
 * unpaired admissible neighbour is paired with it at once (a forced move), before the wave goes on.
 */
TRITOQUADFILTERS_EXPORT void PairByAdvancingFront(const MeshTopology& topology,
  const LargeVector<float>& quality, LargeVector<vtkIdType>& mate, Monitor* monitor = nullptr);

} // namespace tritoquad

#endif
