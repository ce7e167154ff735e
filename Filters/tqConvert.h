/**
 * @file tqConvert.h
 * @brief The method, step by step: a triangle mesh in, the quads and new points out.
 *
 * Implements "Automatic Generation of Quadrilateral Mesh From Triangular Mesh" on plain arrays
 * (the VTK face, vtkTriangleToQuadFilter, converts its input to a TriangleMesh and the result to
 * vtkPolyData). The steps, each in its own file:
 *   0. usable triangles (finite, with an area)             tqGeometry.h
 *   1. edge topology                                        tqMeshTopology.h
 *   2. admissible pairs and their quality                   tqCandidatePairs.h
 *   3. stage 1, pairing: the advancing front (the paper),   tqAdvancingFront.h
 *      greedy, or optimal                                   tqGreedyPairing.h, tqOptimalPairing.h
 *   4. stage 1, repair of the isolated triangles            tqLeftoverRepair.h
 *   5. stage 2, all quads: the isolated triangles divided,  tqAllQuad.h
 *      hanging nodes resolved, faces cut into quads         tqTJoinPaths.h, tqQuadTemplates.h,
 *                                                           tqPointPlacement.h
 *   6. stage 3, quality: points moved on the input surface  tqSmoothing.h
 * The pairing policy lives here: Optimal without LEMON falls back to the advancing front; an
 * optimal pairing has nothing to repair; a quad-dominant run builds no edge ids. The triangle
 * candidates' qualities are released before stage 2 and the topology before returning, so that
 * the caller can build its output in the memory they held.
 */
#ifndef tqConvert_h
#define tqConvert_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqAllQuad.h"              // for AllQuadMesh
#include "tqMonitor.h"              // for Monitor
#include "tqOptions.h"              // for Options
#include "tqSmoothing.h"            // for MovedPoint, SmoothingReport

#include <vector> // for the step timings

namespace tritoquad
{

/// The input: points (3 doubles each) and triangles (3 point ids each, none repeated within a
/// triangle), with optional per-triangle region labels (pairs only join equal labels).
struct TriangleMesh
{
  const double* Points = nullptr;
  vtkIdType NumberOfPoints = 0;
  const vtkIdType* Triangles = nullptr;
  vtkIdType NumberOfTriangles = 0;
  const double* RegionLabels = nullptr;
  /// Optional per-point flags: points that other cells use too (stage 3 does not move them).
  const unsigned char* PinnedPoints = nullptr;
};

/// The most triangles the Optimal strategy converts (above, the front and the repair, which pair
/// as many triangles): on Gmsh's frontal-Delaunay square LEMON's weighted matching took 5 s at
/// 100 thousand triangles, and at a million it ran for 12 minutes and then crashed.
constexpr vtkIdType MaximumTrianglesForOptimal = 200000;

/// The steps whose wall time QuadMesh::StepSeconds holds, in this order.
enum class Step
{
  Input = 0,  ///< 0: usable triangles
  Topology,   ///< 1
  Candidates, ///< 2
  Pairing,    ///< 3
  Repair,     ///< 4
  AllQuads,   ///< 5: stage 2
  Smoothing,  ///< 6: stage 3
  Locality,   ///< around the steps: renumbering for locality and back (tqLocality.h)
  NumberOfSteps
};

/// The output: the cells and new points (AllQuadMesh; cells refer to triangles by their index in
/// the TriangleMesh), and what the steps found on the way.
struct QuadMesh : AllQuadMesh
{
  /// The monitor asked to stop: the result is incomplete, to be discarded.
  bool Aborted = false;
  /// The mesh has more than MaximumNumberOfTriangles triangles: nothing was done (Aborted too).
  bool TooLarge = false;
  /// Optimal was asked for, but the build has no LEMON: the advancing front was used.
  bool OptimalUnavailable = false;
  /// Optimal was asked for on more than MaximumTrianglesForOptimal triangles: the advancing front
  /// and the repair were used.
  bool OptimalTooLarge = false;
  /// Triangles with zero area or non-finite corners: kept as they are, never joined nor divided.
  vtkIdType NumberOfUnusableTriangles = 0;
  /// Pairs of triangles joined by stage 1 (and its repair), after stage 2 undid those it could
  /// not cut into valid pieces (NumberOfUndonePairs).
  vtkIdType NumberOfPairs = 0;
  vtkIdType NumberOfUndonePairs = 0;
  /// FlipWalks mode: walks applied (pairs of isolated triangles joined) and the quads they made
  /// that stage 2 kept (not counted in NumberOfPairs).
  vtkIdType NumberOfWalks = 0;
  vtkIdType NumberOfWalkedQuads = 0;
  /// FlipWalks mode: the walks changed the surface's boundary or manifold edges (an input whose
  /// triangles repeat or fold over each other) and were undone.
  bool WalksUndone = false;
  /// FlipWalks mode, inside the conversion: per triangle slot, -1 while it holds its input
  /// triangle, else the input triangle under its walked quad (empty when nothing was walked).
  std::vector<vtkIdType> WalkSource;
  /// Distributed with HandOverSeamEars: the ranks stopped after stage 1, to hand the ears of the
  /// cuts over and convert the pieces again; EarDestinations: per input triangle, the rank to
  /// hand it to (-1: it stays). Nothing else is set then but PieceBoundaryPoints and the seconds.
  bool HandOverEars = false;
  std::vector<int> EarDestinations;
  /// Distributed, Conforming: whether this piece's one hole is on a seam edge where the hole of
  /// the piece across is too (BringHolesToSeams, tqSeams.h).
  bool HoleBroughtToSeam = false;
  /// The topology (step 1).
  vtkIdType NumberOfEdges = 0;
  vtkIdType NumberOfBoundaryEdges = 0;
  vtkIdType NumberOfNonManifoldEdges = 0;
  vtkIdType NumberOfInconsistentEdges = 0;
  /// Stage 3: input points it moved (AllPoints), and the quality before and after it.
  std::vector<MovedPoint> MovedInputPoints;
  SmoothingReport Smoothing;
  /// Distributed conversion (Options::Distributed): the seam edges of this piece, the seam
  /// edges split to even the parity across seams, and the ends of the piece's boundary edges
  /// (the points another piece may hold too; input point ids, ascending).
  vtkIdType NumberOfSeamEdges = 0;
  vtkIdType NumberOfCoincidentBoundaryEdges = 0; ///< see PieceSeams (tqSeams.h)
  std::vector<vtkIdType> PieceBoundaryPoints;
  /// Wall time of each step in seconds (indexed by Step).
  std::vector<double> StepSeconds;
};

/**
 * Convert mesh with options. monitor (optional) gets the progress of the whole conversion (0..1)
 * and may stop it (QuadMesh::Aborted). The result does not depend on the SMP backend or the
 * number of threads. With Options::Distributed the call is collective: every rank of the
 * communicator calls it with its own piece (possibly empty), and a stop asked on one rank stops
 * all of them at the next step they share.
 */
TRITOQUADFILTERS_EXPORT QuadMesh Convert(
  const TriangleMesh& mesh, const Options& options, Monitor* monitor = nullptr);

} // namespace tritoquad

#endif
