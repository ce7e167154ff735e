/**
 * @file tqGreedyPairing.h
 * @brief Step 3 of the method (stage 1), the peers' way: greedy pairing by quality over the whole
 * mesh.
 *
 * As Gmsh's and MeshLab's recombination: the best admissible pair first (tqCandidatePairs.h),
 * each pair taken when both triangles are still free. Output: the pairing (tqPairGraph.h).
 */
#ifndef tqGreedyPairing_h
#define tqGreedyPairing_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqMeshTopology.h"         // for MeshTopology
#include "tqMonitor.h"              // for Monitor

#include <vector> // for the qualities and mates

namespace tritoquad
{

/// Greedy by quality over the whole mesh: best admissible pair first (ties by half-edge id).
TRITOQUADFILTERS_EXPORT void PairGreedy(const MeshTopology& topology,
  const LargeVector<float>& quality, LargeVector<vtkIdType>& mate, Monitor* monitor = nullptr);

} // namespace tritoquad

#endif
