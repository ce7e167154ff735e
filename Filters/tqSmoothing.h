/**
 * @file tqSmoothing.h
 * @brief Step 6 of the method (stage 3): the quads' shape improved without leaving the input
 * surface.
 *
 * The paper aims at "almost flat and square faces"; pairing alone cannot give them on scattered
 * or slivered input, whose triangles make poor quads whatever the pairing. This stage moves output
 * points, one at a time, towards a position where their faces are squarer, as Gmsh does after its
 * recombination, but with three guarantees Gmsh's Laplacian smoothing does not give:
 *  - on the surface: a point moves by a walk over the input triangles (straight in each, the rest
 *    of the move turned into the next triangle's plane), so it always lands on an input triangle
 *    and is stored as a weighted sum of that triangle's corners (its point data are interpolated
 *    there). Walls stop the walk: boundary, non-manifold and feature edges (normals more than
 *    FeatureAngle apart), region borders and the edges of unusable triangles. A point on a wall
 *    slides along it only, and an input point on a wall only where the wall runs straight on both
 *    sides of it (a turn below 1e-6 rad): the boundary and the feature curves stay exactly the
 *    same polylines; input points where walls turn, end or branch never move;
 *  - never worse: a move is kept only if no face around the point ends below the worst of them
 *    before the move, and no face ends below min(its quality before the stage, QualityFloor). So
 *    the output's worst face is never worse than the unsmoothed output's, and every face keeps its
 *    quality or stays at least QualityFloor;
 *  - valid: a face counts as invalid (a negative score, its violation) when a corner is not
 *    strictly convex about the face's normal, the face is turned against the input triangles it
 *    came from, or it is folded along a diagonal by more than FeatureAngle. While a face is
 *    invalid, the moves around it maximise the worst score: invalid faces are untangled first.
 *
 * The score of a valid face is Gmsh's eta (tqGeometry.h) for a quad, the same with 60-degree
 * ideal angles for a triangle: the measure the comparison with Gmsh's Blossom uses, and one that
 * sees every corner, so that the smallest angles and the largest improve together.
 *
 * The moves: each movable point tries the mean of its quads' parallelogram points (for quad
 * p a b c: a + c - b, the position that makes it a parallelogram), its neighbours' mean (Laplace),
 * and half of each, and keeps the best admissible. Points are coloured so that no two of one
 * colour share a face; each colour is moved in parallel (vtkSMPTools), so the result is the same
 * on every backend and thread count. Linear in the number of movable points per iteration.
 *
 * AllPoints mode, group steps: once a pass moves no point, the passes left move all the points
 * together, down the gradient of their faces' squared corner cosines, along the surface. A move
 * that breaks the rule above, raises its point's own shortfall or stretches a face by more than
 * a quarter is halved, then undone; the step is kept when the faces' summed shortfall fell. They
 * find what no one-point move can: on a torus of parameter cells, whole rings moved towards the
 * tube's equators.
 */
#ifndef tqSmoothing_h
#define tqSmoothing_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqAllQuad.h"              // for AllQuadMesh
#include "tqMeshTopology.h"         // for MeshTopology
#include "tqMonitor.h"              // for Monitor
#include "tqOptions.h"              // for Smoothing

#include <vector> // for the moved input points

namespace tritoquad
{

/// A face (or a whole move) keeps at least min(its quality before, QualityFloor).
constexpr double QualityFloor = 0.3;

struct SmoothingOptions
{
  Smoothing Mode = Smoothing::NewPoints;
  /// Passes over the movable points (the stage stops earlier when a pass moves nothing).
  int Iterations = 5;
  double FeatureAngle = 30.0;
  /// Optional per-triangle region labels: their borders are walls.
  const double* RegionLabels = nullptr;
  /// Optional per-triangle usable flags (tqGeometry.h): unusable triangles are walls, their
  /// corners do not move.
  const unsigned char* Usable = nullptr;
  /// Optional per-input-point flags: points that other cells use too, never moved.
  const unsigned char* PinnedPoints = nullptr;
  /// Optional per-input-point flags: points on a seam with another piece of a distributed
  /// surface (tqSeams.h). They never move, nor do the new points between two of them.
  const unsigned char* SeamPoints = nullptr;
  /// The output stores points in single precision: faces are scored with the points so rounded.
  bool SinglePrecision = false;
};

/// An input point moved by the stage (AllPoints): where it went, on the input surface.
struct MovedPoint
{
  vtkIdType Id;
  NewPoint Place;
};

/// Quality before and after the stage, over the quads it could change (those with a movable
/// point; eta, 0 for an invalid quad). All zero when no point could move.
struct SmoothingReport
{
  double MeanBefore = 0.0, MinimumBefore = 0.0;
  double MeanAfter = 0.0, MinimumAfter = 0.0;
  /// Quads with a negative score (see above) before and after.
  vtkIdType InvalidBefore = 0, InvalidAfter = 0;
  vtkIdType MovablePoints = 0, MovedPoints = 0;
  int Iterations = 0; ///< passes run
  int GroupSteps = 0; ///< AllPoints: steps of all the points together kept
};

/**
 * Smooth mesh (built by BuildAllQuadMesh on points, tris and topology, which must have its edge
 * ids unless every face is a kept input triangle). New points are updated in place (each a
 * weighted sum of one input triangle's corners, or of a wall edge's two ends); input points moved
 * in AllPoints mode are listed in moved. Hanging nodes (mesh.Hanging) and the ends of their edges
 * do not move. Returns false when the monitor asked to stop (mesh then holds the last pass's
 * state, valid but incomplete).
 */
TRITOQUADFILTERS_EXPORT bool SmoothQuadMesh(const double* points, vtkIdType numberOfPoints,
  const vtkIdType* tris, const MeshTopology& topology, const SmoothingOptions& options,
  AllQuadMesh& mesh, std::vector<MovedPoint>& moved, SmoothingReport& report,
  Monitor* monitor = nullptr);

} // namespace tritoquad

#endif
