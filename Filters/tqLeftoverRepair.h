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

#include <cstddef> // for std::size_t
#include <memory>  // for HoleMover's state
#include <vector>  // for the qualities and mates

namespace tritoquad
{

/**
 * Per triangle, bit i set when joining it across its half-edge 3t+i is admissible (quality >= 0:
 * see tqCandidatePairs.h). One byte a triangle, against the 12 of the qualities: the repair needs
 * no more, and the driver releases the qualities before it.
 */
TRITOQUADFILTERS_EXPORT void AdmissibleSides(const MeshTopology& topology,
  const LargeVector<float>& quality, LargeVector<unsigned char>& sides);

/**
 * What the repair did, for the benchmark that studies it (tritoquad_repair): the bounded searches
 * first, then one entry per phase of the forest. A path's length is the number of pairs it
 * swapped.
 */
struct RepairReport
{
  struct Step
  {
    /// Triangles it started from (bounded searches: one search each).
    std::size_t Roots = 0;
    /// Whether the trees grew into those of the paths found (phases only).
    bool Regrow = false;
    /// A step that only gathered the holes of triangles proven unpairable (see below).
    bool Gathering = false;
    vtkIdType Paths = 0;
    /// Triangles taken from the queue (all the searches together).
    std::size_t QueueEntries = 0;
    vtkIdType LongestPath = 0;
    vtkIdType PairsSwapped = 0;
    double Seconds = 0.0;
  };
  Step Bounded;
  /// Triangles whose bounded search grew its whole tree without a path: proven unpairable.
  std::size_t Unpairable = 0;
  /// Whether the phases were guided towards odd cycles (see RepairLeftovers).
  bool Guided = false;
  std::vector<Step> Phases;
};

/**
 * The geometry that guides the repair's bounded searches (optional): the mesh's points (x, y, z)
 * and triangles (three point ids each), as the steps before the repair took them.
 */
struct RepairGeometry
{
  const double* Points = nullptr;
  const vtkIdType* Triangles = nullptr;
  /// The number of points (0: one more than the highest id in Triangles).
  vtkIdType NumberOfPoints = 0;
  /// Whether the phases may be guided towards odd cycles (see RepairLeftovers); off, they are
  /// breadth-first (for comparison).
  bool GuidePhases = true;
  /// A piece of a distributed surface: the points on its seams with other pieces (ids, any
  /// order). Their triangles go on in the other piece, so how many of them this piece has tells
  /// nothing of an odd cycle: the guidance does not count them.
  const vtkIdType* SeamPoints = nullptr;
  vtkIdType NumberOfSeamPoints = 0;
};

/**
 * Leftover repair. First, for every unpaired triangle in turn, Edmonds' search (over alternating
 * paths, admissible non-pair edge then pair edge, contracting blossoms) looks for another unpaired
 * triangle within searchLimit triangles; when found, the pairs along the path are swapped,
 * pairing both ends. Most paths are short, and these searches find them cheaply. Without
 * geometry a search is breadth-first. With it, each search first takes the triangles nearest to
 * the unpaired triangle nearest its root, the shallower first among those about as near (a
 * best-first search: Edmonds' search may take its outer triangles in any order), within 1,024
 * triangles, and only if that finds nothing the breadth-first search follows. A breadth-first
 * search covers a disc around its root before it reaches the end of a path; a guided one goes
 * mostly straight to it. Measured with tritoquad_repair (queue entries per triangle of the
 * mesh, all the repair's steps; repair time), breadth-first against guided: on the speed
 * benchmark's million-triangle grids 1.18 and 0.12 (planar; 0.053 and 0.027 s), 1.10 and 0.25
 * (curved; 0.055 and 0.040 s); on Gmsh's torus of a million triangles 1.05 and 0.02 (0.047 and
 * 0.006 s: the bounded searches pair all the 254 triangles the front left, 127 paths, none
 * left to the forest), of 4 million 2.29 and 1.39 (0.51 and 0.32 s); on Gmsh's frontal
 * squares, whose isolated triangles are far apart, most searches fail either way, and the
 * guided attempts cost 0.004 to 0.015 s more. The pairs change, not their number: the repair
 * still ends with a maximum matching. With longPaths, once 32 searches have run and more than
 * three in four of them ran out of their bound (neither a path nor a whole tree), the rest are
 * left to the forest, which finds the same paths: a search that runs out changes nothing (on
 * the frontal squares the repair took 0.046 -> 0.040 s at a million triangles, 0.208 -> 0.184 s
 * at 4 million). Where the bounded searches leave at most 16 triangles that can still be paired
 * (the speed benchmark's grids: 2 to 4 of the front's 5,600 at a million triangles), each is
 * searched from towards the nearest other one of them, guided, within 65,536 triangles (the end
 * game): the last paths there are too long for the bounded searches (450 pairs on the curved
 * grid), and the forest, breadth-first from every root, took 0.15 passes of the mesh for it
 * (the conversion's repair 0.047 -> 0.034-0.038 s with the searches' two speed-ups of a71888e).
 *
 * Then, with longPaths, the same search grown from all the triangles still unpaired at once, in
 * one breadth-first queue (a forest of alternating trees, one per root): where two trees meet the
 * path between their roots is swapped and both trees are dissolved. In a first phase their
 * triangles are free again for the other trees, and the outer triangles of other trees that had
 * met them as inner are searched from again, until no tree can grow or 1.5 passes of the mesh
 * are spent; the phases after it leave the dissolved trees alone (as Hopcroft and Karp's
 * phases, each costs at most one pass) until one finds no path, except that once 8 trees or fewer
 * are left a phase regrows again and runs to its end (one path per pass would otherwise be all
 * such a phase finds). A phase also ends as soon as at most one tree is left: a path needs two
 * unpaired ends. Any of these ends proves the pairing a maximum matching of the admissible pairs
 * (Berge's theorem): the number of pairs the Optimal strategy finds. Measured on Gmsh's
 * frontal-Delaunay squares after the front's forced moves (tritoquad_repair, breadth-first
 * phases): at a million triangles the first phase ends (0.87 queue entries per triangle in all,
 * 0.031 s); at 4 million, 3 phases (1.96 entries per triangle, 0.29-0.34 s; 0.38-0.40 s before
 * the search's state of a triangle held its admissible neighbours: tqLeftoverRepair.cxx).
 *
 * With the geometry and more than 8 trees, the phases are guided towards odd cycles. Where
 * every vertex has an even number of triangles (a frontal mesher's rows of near-equilateral
 * triangles: every inner vertex has 6), the triangles fall into two classes that alternate
 * across every edge; the front leaves its isolated triangles in one class where fronts from two
 * sides met, and an alternating path joins two of one class only through an odd cycle. The
 * cycle of triangles around a vertex is odd where the vertex's degree is, and on Gmsh's frontal
 * squares such vertices are only near the boundary: the paths run from the isolated triangles
 * to it and back (450 pairs in the mean at 4 million triangles), and a breadth-first tree grows
 * as a disc around its root until it gets there. So one breadth-first pass measures each
 * triangle's distance (steps across admissible edges) to the nearest triangle with a corner of
 * odd degree, and the phases take their outer triangles by depth plus 4 times that distance:
 * the trees head for the nearest (Edmonds' search may take its outer triangles in any order;
 * the matching is as large). Measured with tritoquad_repair (the phases' queue entries per
 * triangle; repair time), breadth-first against guided: a million triangles 0.63 and 0.51
 * (0.031 and 0.045 s: the pass costs 0.015 s), 4 million 1.76 in 3 phases and 0.62 in one
 * (0.290 and 0.209 s), the shuffled 4 million 1.58 and 0.69 (0.269 and 0.219 s). The paths
 * are longer (at a million triangles 237 pairs in the mean against 217). Where more than one
 * triangle in 16 has a corner of odd degree (Delaunay meshes of scattered points; Gmsh's torus,
 * 10%), the distances tell nothing and the pass is skipped. Points on the seams of a
 * distributed piece are not counted (RepairGeometry::SeamPoints): the seam cuts through the rows,
 * and the triangles a seam point has in its own piece are any number. Counted, they led the trees
 * to the seams, where there is no odd cycle: on the halves of the million-triangle square (2
 * ranks) the repair step took 0.030 and 0.051 s, and 0.024 and 0.041 s without them.
 *
 * A bounded search that grows its whole tree within its bound without finding a path proves its
 * triangle unpairable for the rest of the repair (no path swapped elsewhere opens one from it:
 * Edmonds). Such triangles are no roots of the forest: an augmenting path needs two ends that
 * can be paired, so the forest ends as soon as one tree that could be paired is left, instead of
 * growing it over the surface. On Gmsh's 4-million-triangle torus one of the two triangles a
 * maximum matching leaves is in an odd part of 3 triangles joined by admissible pairs; the forest
 * took 1.34 queue entries per triangle, 3.7 million of its 5.4 million after its last path, and
 * the repair 0.32 s; now 0.42 and 0.11 s (Keep Triangles: the same pairs).
 *
 * With gatherHoles, once a phase has grown every tree as far as it can, the triangles still
 * unpaired on closed parts of the surface (connected across manifold edges, with no boundary or
 * non-manifold edge) are moved two by two next to each other, the matching as large (see
 * GatherHoles in tqLeftoverRepair.cxx): for Conforming mode, whose T-join paths then join them
 * across a quad or two instead of across the mesh. The holes of the triangles proven unpairable
 * are gathered after the phases: on a closed surface with two holes left, by a search from the
 * other hole towards the unpairable one's small tree, up to the first triangle that borders it
 * (0.004 s on that torus, where growing the whole forest for GatherHoles took 0.2 s); otherwise
 * by one more phase that grows every hole's tree, if two holes or more are on closed parts.
 *
 * Returns the number of paths; report (optional) gets the figures of each step.
 */
TRITOQUADFILTERS_EXPORT vtkIdType RepairLeftovers(const MeshTopology& topology,
  const LargeVector<unsigned char>& admissible, LargeVector<vtkIdType>& mate,
  vtkIdType searchLimit = 4096, bool longPaths = true, Monitor* monitor = nullptr,
  RepairReport* report = nullptr, bool gatherHoles = false,
  const RepairGeometry& geometry = RepairGeometry());

/// The same, from the qualities of the candidate pairs.
TRITOQUADFILTERS_EXPORT vtkIdType RepairLeftovers(const MeshTopology& topology,
  const LargeVector<float>& quality, LargeVector<vtkIdType>& mate, vtkIdType searchLimit = 4096,
  bool longPaths = true, Monitor* monitor = nullptr, RepairReport* report = nullptr,
  bool gatherHoles = false, const RepairGeometry& geometry = RepairGeometry());

/**
 * An unpaired triangle (a hole) moved onto another triangle along an even alternating path: the
 * pairs along it are swapped, as many as before and each still admissible, and the hole is then
 * on that triangle (what the repair does to bring two holes together, here for a distributed
 * piece: BringHolesToSeams, tqSeams.h). Grow grows the hole's alternating tree (Edmonds' search,
 * as the repair's) towards target (geometry needed) until `wanted` of candidates (triangle ids,
 * sorted) are outer in it, the triangles the hole can be given to, or until the tree is
 * exhausted or has touched limit triangles, and returns those (in the order the search reached
 * them: nearest first). GiveHoleTo then moves the hole to one of them (false, and nothing
 * changes, for another triangle). A Grow ends the tree of the one before. The state is the
 * repair's: 32 bytes a triangle.
 */
class TRITOQUADFILTERS_EXPORT HoleMover
{
public:
  HoleMover(const MeshTopology& topology, const LargeVector<unsigned char>& admissible,
    LargeVector<vtkIdType>& mate, const RepairGeometry& geometry);
  ~HoleMover();
  std::vector<vtkIdType> Grow(vtkIdType hole, const std::vector<vtkIdType>& candidates,
    const double target[3], std::size_t wanted, vtkIdType limit);
  /// Whether the last Grow's tree was grown to its end.
  bool Exhausted() const;
  bool GiveHoleTo(vtkIdType v);

private:
  struct Internals;
  std::unique_ptr<Internals> State;
  vtkIdType Hole = -1;
  std::vector<vtkIdType> Outer;
};

} // namespace tritoquad

#endif
