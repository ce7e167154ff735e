/**
 * @file tqLeftoverRepair.h
 * @brief Step 4 of the method (stage 1), repair: fewer isolated triangles by re-pairing along
 * alternating paths.
 *
 * An isolated triangle and another one connected to it by a path that alternates between
 * admissible non-pairs and pairs (an augmenting path) can both be paired by swapping the pairs
 * along the path (Berge's theorem). The search is Edmonds' (J. Edmonds, "Paths, trees, and
 * flowers", 1965), with blossoms contracted through a union-find over their bases.
 */
#ifndef tqLeftoverRepair_h
#define tqLeftoverRepair_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqMeshTopology.h"         // for MeshTopology
#include "tqMonitor.h"              // for Monitor

#include <vector> // for the qualities and mates

namespace tritoquad
{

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

} // namespace tritoquad

#endif
