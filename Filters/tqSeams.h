/**
 * @file tqSeams.h
 * @brief Distributed conversion: what the pieces of one surface must agree on along the seams
 * between them.
 *
 * Under MPI every rank converts its own piece. The pieces touch along seams: edges that are on
 * the boundary of two pieces (found by the exact coordinates of their two ends, so that neither
 * global ids nor ghost cells are needed). A piece converted alone would treat its seams as
 * boundary, and stage 2 could then put a midpoint on a seam edge on one side only: a hanging
 * node in the union. So the pieces agree on three things, each with a few collective calls on
 * data whose size is that of the seams, not of the pieces:
 *  - which seam edges are split: an edge one side splits (a divided triangle's, or every edge in
 *    SubdivideAll mode) is split on the other side too;
 *  - in Conforming mode, the parity: a T-join path never ends on a seam (the other side would get
 *    a hanging node), so a group of quads that has an odd number of odd quads and no boundary of
 *    its own is joined to one across the seam by splitting one seam edge between them; which
 *    ones is a T-join on the small graph of quad groups and seam edges, solved identically on
 *    every rank from the same gathered data; before that, two bands of a closed surface
 *    (pieces bounded by seams only) left with one isolated triangle each bring those onto the
 *    two sides of one seam edge (BringHolesToSeams), where the two divided triangles share the
 *    midpoint and no path or parity split is needed;
 *  - which seam midpoints are hanging nodes: those that the other side outputs no point on.
 * A seam point has the same coordinates on both sides (a seam midpoint is the mean of the edge's
 * two ends, which does not depend on their order), and the smoothing does not move seam points.
 * When stage 1 leaves isolated triangles beyond parity (CountIsolated), the ears of the jagged
 * cuts (triangles with two or three seam edges, all with one other piece) are handed to the
 * piece across (SeamEarDestinations), where they can pair, and the pieces converted again; apart
 * from those, pairs do not cross a seam.
 *
 * The collective calls go through Communicator, implemented over vtkMultiProcessController by
 * the VTK face (tqVTKSeams.h) and over threads by the tests; every rank makes the same calls in
 * the same order, whatever its piece holds (an empty piece included).
 */
#ifndef tqSeams_h
#define tqSeams_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqMemory.h"               // for LargeVector
#include "tqMeshTopology.h"         // for MeshTopology

#include <array>   // for the keys
#include <cstdint> // for the keys
#include <vector>  // for the gathered data

namespace tritoquad
{
class QuadFaces;
struct RepairGeometry;

/// The collective operations the seams need. Every rank must make the same calls in the same
/// order.
class TRITOQUADFILTERS_EXPORT Communicator
{
public:
  virtual ~Communicator() = default;
  virtual int GetRank() const = 0;
  virtual int GetSize() const = 0;
  /// Every rank's values, concatenated in rank order; counts[r]: how many rank r gave.
  virtual void AllGather(const std::vector<std::int64_t>& mine, std::vector<std::int64_t>& all,
    std::vector<std::int64_t>& counts) = 0;
  /// Element-wise sum over the ranks, in place (the same size on every rank).
  virtual void AllSum(std::vector<std::int64_t>& values) = 0;

  /// Whether flag is true on any rank.
  bool AnyRank(bool flag);
};

/**
 * The seam edges of one piece. Identify is collective: every rank gives the boundary edges of
 * its piece (half-edges without a twin), and the edges given by two ranks or more are seams,
 * numbered the same way everywhere (in the order of their ends' coordinates).
 */
class TRITOQUADFILTERS_EXPORT PieceSeams
{
public:
  explicit PieceSeams(Communicator& comm)
    : Comm(comm)
  {
  }
  Communicator& GetCommunicator() const { return this->Comm; }

  /// Collective: find the seams among the boundary half-edges of topology (twins needed).
  void Identify(const double* points, const vtkIdType* tris, const MeshTopology& topology);

  /// Number of seam edges over all the pieces.
  vtkIdType GetNumberOfSeams() const { return static_cast<vtkIdType>(this->Sides.size()); }
  /// How many boundary half-edges of all the pieces a seam is (2 for a manifold seam).
  int GetNumberOfSides(vtkIdType seam) const { return this->Sides[seam]; }
  /// Whether seam joins exactly two pieces through one manifold edge each (those are the seams
  /// whose parity can be exchanged).
  bool IsManifold(vtkIdType seam) const { return this->Sides[seam] == 2 && this->TwoRanks[seam]; }
  /// The other piece's rank of a manifold seam, or -1 for another seam.
  int GetOtherRank(vtkIdType seam) const
  {
    return this->IsManifold(seam) ? this->OtherRank[seam] : -1;
  }
  /// The seam number of the edge from point a to point b (either way), or -1 if it is no seam.
  vtkIdType SeamOf(const double* points, vtkIdType a, vtkIdType b) const;

  /**
   * Per edge of topology (which must have edge ids, and may be rebuilt since Identify, for the
   * same points): its seam number, or -1 for an edge that is not a seam.
   */
  LargeVector<std::int32_t> MapEdges(
    const double* points, const vtkIdType* tris, const MeshTopology& topology) const;

  /// The ends of this piece's boundary half-edges (the points another piece may hold too), in
  /// ascending order.
  const std::vector<vtkIdType>& GetBoundaryPoints() const { return this->BoundaryEnds; }
  /// The ends of this piece's seam edges (ids into points, ascending), from its boundary
  /// half-edges in topology (twins needed).
  std::vector<vtkIdType> GetSeamPoints(
    const double* points, const vtkIdType* tris, const MeshTopology& topology) const;
  /// How many of this piece's boundary half-edges are seams.
  vtkIdType GetNumberOfLocalSeams() const { return this->LocalSeams; }
  /// Boundary edges of this piece that it has twice (between two pieces read by one rank, whose
  /// shared points are duplicated): boundary for the conversion, not seams.
  vtkIdType GetNumberOfCoincidentBoundaryEdges() const { return this->LocalCoincident; }

private:
  vtkIdType Find(const std::array<std::int64_t, 6>& key) const; // seam number or -1

  Communicator& Comm;
  std::vector<std::int64_t> Keys; // 6 per seam: both ends' coordinates as bits, ordered
  std::vector<int> Sides;         // per seam
  std::vector<unsigned char> TwoRanks;
  std::vector<int> OtherRank;          // per seam: a rank holding it other than this one, or -1
  std::vector<vtkIdType> BoundaryEnds; // this piece's boundary points (ids)
  vtkIdType LocalSeams = 0;
  vtkIdType LocalCoincident = 0;
};

/// Stage 2's view of the seams of its piece (AllQuadOptions::Seams).
struct SeamEdges
{
  const PieceSeams* Seams = nullptr;
  /// Per edge of stage 2's topology: its seam number or -1 (PieceSeams::MapEdges).
  const LargeVector<std::int32_t>* SeamOf = nullptr;
};

/**
 * Collective: which triangles of this piece to hand to another rank, so that a jagged cut does
 * not leave isolated triangles (the driver asks after stage 1, when CountIsolated finds more than
 * parity explains, and the caller converts the pieces again). An ear is a triangle with two or
 * three seam edges, all with the same other piece: here it can pair only through its one inner
 * edge, and the ears of a cut compete for few partners (a quarter of Gmsh's million-triangle
 * frontal square, cut by a k-d tree of the centroids, has some 180 ears and kept 123 isolated
 * triangles); on the other side it fills a notch, between two neighbours. Where two ears face each
 * other across a seam, only the one of the higher rank moves. Returns per triangle the rank to hand
 * it to, or -1 where it stays. points, tris, numberOfTriangles: the piece (as TriangleMesh).
 */
TRITOQUADFILTERS_EXPORT std::vector<int> SeamEarDestinations(
  Communicator& comm, const double* points, const vtkIdType* tris, vtkIdType numberOfTriangles);

/// Collective, the same on a piece whose topology (twins) and seams are known.
TRITOQUADFILTERS_EXPORT std::vector<int> SeamEarDestinations(const PieceSeams& seams,
  const double* points, const vtkIdType* tris, const MeshTopology& topology);

/**
 * Collective: how many triangles of all the pieces are left unpaired (mate -1) though they could
 * pair (pairable non-zero: an admissible neighbour, or at least usable).
 */
TRITOQUADFILTERS_EXPORT vtkIdType CountIsolated(Communicator& comm,
  const LargeVector<vtkIdType>& mate, const LargeVector<unsigned char>& pairable);

/**
 * Collective, after stage 1 in Conforming mode: a piece whose boundary is all seams (a band of a
 * closed surface) and that stage 1 left with one isolated triangle (a hole: an odd number of
 * triangles, say) has nowhere of its own to end that triangle's last T-join path; stage 2 then
 * joins it to another such piece across a seam (EvenSeamParity), with a path from wherever the
 * hole is to the seam, and a search over the piece's quads for it. So two such pieces that share
 * a seam (taken in rank order) move their holes, along alternating paths that keep every pair
 * (HoleMover, tqLeftoverRepair.h), onto the two triangles of one seam edge: stage 2 divides both,
 * their midpoint on that edge is common, and each side's two other odd quads are next to each
 * other, so no path has to cross the seam. The edge is chosen among those that both sides' trees
 * reach first, grown towards the seam edge nearest both holes; only triangles with one seam edge
 * (an ear's second seam edge would be split too). Returns whether this piece's hole is then on the
 * edge the two agreed on (moved there, or there already).
 * admissible: the repair's admissible sides (nullptr where the repair did not run: then this
 * piece takes part in the collective calls only).
 */
TRITOQUADFILTERS_EXPORT bool BringHolesToSeams(const PieceSeams& seams, const double* points,
  const vtkIdType* tris, const MeshTopology& topology, const LargeVector<unsigned char>* admissible,
  LargeVector<vtkIdType>& mate, const RepairGeometry& geometry);

/**
 * Collective, stage 2 (b): split on this side every seam edge that some side splits.
 */
TRITOQUADFILTERS_EXPORT void ShareSeamSplits(
  const SeamEdges& seams, std::vector<unsigned char>& split);

/**
 * Collective, stage 2 (c), Conforming mode: split the seam edges that make the number of odd
 * quads even in every group of quads (quads joined through manifold edges) that has no boundary
 * edge of its own for a T-join path to end on. Returns the number of seam edges it split.
 * candidates: when given, the only quads that can be odd (as for MakeSplitSidesEven).
 */
TRITOQUADFILTERS_EXPORT vtkIdType EvenSeamParity(const SeamEdges& seams, const QuadFaces& faces,
  std::vector<unsigned char>& split, const std::vector<vtkIdType>* candidates = nullptr);

/**
 * Collective, stage 2 (e): for each seam edge, whether this side outputs a point on it
 * (has[edge]); returns per edge whether some other side outputs none, so that this side's point
 * there is a hanging node.
 */
TRITOQUADFILTERS_EXPORT LargeVector<unsigned char> SeamPointsMissingElsewhere(
  const SeamEdges& seams, const LargeVector<unsigned char>& has);

/**
 * Collective: global ids for the output points of every piece, and which of them this rank owns.
 * keys: 3 per candidate point (its output coordinates as bits), the points another piece may
 * share; candidate: per output point, its index among the candidates or -1; inputIds: per output
 * point, a global id it keeps (an input's global id), or -1 to have one assigned. Points with the
 * same key on several ranks get one id and are owned by the lowest of those ranks; the others get
 * ids above every kept one, unique over the ranks.
 */
TRITOQUADFILTERS_EXPORT void AssignGlobalPointIds(Communicator& comm,
  const std::vector<std::int64_t>& keys, const LargeVector<vtkIdType>& candidate,
  const LargeVector<vtkIdType>& inputIds, LargeVector<vtkIdType>& globalIds,
  LargeVector<unsigned char>& owned);

/// The key of a point for the seams: the bits of its three coordinates.
TRITOQUADFILTERS_EXPORT void PointKey(const double x[3], std::int64_t key[3]);

} // namespace tritoquad

#endif
