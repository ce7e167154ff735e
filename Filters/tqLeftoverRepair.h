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
 * search touches at most searchLimit triangles, so this pass costs at most searchLimit per
 * leftover triangle.
 *
 * With longPaths, phases follow for the paths longer than that: the same search grown from all
 * the triangles still unpaired at once, a forest of alternating trees; where two trees meet the
 * path between their roots is swapped. A phase takes at most 16 * searchLimit triangles per root
 * and 4 per triangle of the mesh from its queue; phases go on while one pairs at least a tenth
 * of its roots. A phase that finds no path proves the pairing a maximum matching of the
 * admissible pairs (Berge's theorem); otherwise a few more triangles than in a maximum matching
 * may be left (measured on Gmsh's frontal-Delaunay meshes: none at 100 thousand triangles, 290
 * of 994,846 at a million, where a maximum matching leaves none).
 * Returns the number of paths.
 */
TRITOQUADFILTERS_EXPORT vtkIdType RepairLeftovers(const MeshTopology& topology,
  const std::vector<float>& quality, std::vector<vtkIdType>& mate, vtkIdType searchLimit = 4096,
  bool longPaths = true, Monitor* monitor = nullptr);

} // namespace tritoquad

#endif
