/**
 * @file tqOptimalPairing.h
 * @brief Step 3 of the method (stage 1), optimal: a maximum matching of the admissible pairs with
 * the largest summed quality.
 *
 * As Gmsh's Blossom-Quad (Remacle et al., IJNME 2012), on the given triangulation: Edmonds'
 * maximum-weight matching (LEMON's MaxWeightedMatching) per connected component of the
 * admissible-pair graph. The only step that needs LEMON (Debian liblemon-dev); without it the
 * step reports itself unavailable.
 */
#ifndef tqOptimalPairing_h
#define tqOptimalPairing_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqMeshTopology.h"         // for MeshTopology
#include "tqMonitor.h"              // for Monitor

#include <vector> // for the qualities and mates

namespace tritoquad
{

/**
 * Optimal pairing: among the admissible pairs, a matching that pairs as many triangles as possible
 * and, among those, has the largest summed quality. Each connected component of the admissible
 * pair graph is solved exactly with LEMON's maximum-weight matching (Edmonds' blossom algorithm)
 * on integer weights C + round(1e6 * eta), C larger than any component's summed quality, so that
 * cardinality comes first. Returns false when LEMON was not available at build time (mate is then
 * untouched) or the monitor asked to stop.
 */
TRITOQUADFILTERS_EXPORT bool PairOptimal(const MeshTopology& topology,
  const LargeVector<float>& quality, LargeVector<vtkIdType>& mate, Monitor* monitor = nullptr);

/// Whether PairOptimal is available (the build found LEMON).
TRITOQUADFILTERS_EXPORT bool HaveOptimalPairing();

} // namespace tritoquad

#endif
