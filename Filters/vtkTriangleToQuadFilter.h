/**
 * @class   vtkTriangleToQuadFilter
 * @brief   convert a triangle surface mesh into a quad-dominant or an all-quad mesh
 *
 * vtkTriangleToQuadFilter implements the two-stage method of "Automatic Generation of
 * Quadrilateral Mesh From Triangular Mesh":
 *
 * 1. Pairing. Neighbouring triangles are joined across their common edge into quads. The default
 *    strategy is the paper's advancing front: starting from the boundary edges, the triangles on
 *    the front are paired with their best neighbour, and the edges between the new quads and the
 *    unpaired triangles become the next front. A closed surface, or a region no front reaches, is
 *    seeded at its unpaired triangle of lowest id. A pair is admissible only when the two
 *    triangles are consistently oriented, their normals differ by at most FeatureAngle (creases
 *    are never crossed), their union is a strictly convex quad whose quality is at least
 *    MinimumQuality, and (optionally) their values of a region cell array are equal. Quad quality
 *    is Gmsh's eta = 1 - max|90deg - corner angle| / 90deg. With RepairLeftovers on, isolated
 *    triangles are then re-paired along alternating paths, to a maximum matching.
 * 2. Completion (AllQuadMode). Each isolated triangle is divided into 3 quads by joining its
 *    incentre (or centroid) to the midpoints of its edges. In CONFORMING mode (the default) the
 *    hanging nodes this makes are resolved by splitting the fewest quads along short paths to
 *    another split quad or to the boundary, so that the output is a conforming all-quad mesh;
 *    HANGING_NODES leaves them, as in the paper, and marks them; SUBDIVIDE_ALL splits every quad
 *    into 4; KEEP_TRIANGLES keeps the isolated triangles (quad-dominant output).
 *
 * Output: vertices and lines pass through; the polygons are the converted surface, face by face in
 * the order of each face's lowest input triangle, followed by the input's non-triangle polygons
 * (unchanged). Triangle strips are decomposed into triangles and converted. Input points are kept
 * with their ids; new points (edge midpoints, interior points) follow and get interpolated point
 * data. Every output cell copies the cell data of its parent triangle (the lower id of a pair) and
 * gets the arrays vtkOriginalCellIds (parent input cell), vtkPairedCellIds (the other cell of a
 * pair, or -1) and TriToQuadOrigin (see tritoquad::CellOrigin: 0 passed through, 1 kept triangle,
 * 2 joined pair, 3 piece of a divided triangle, 4 piece of a split quad, 5 quad made by a flip
 * walk). The point array HangingNode marks the points that lie inside an edge of some output
 * face. Field data holds a summary, one single-value array per figure (InputTriangles,
 * JoinedPairs, UndonePairs, FlipWalks, WalkedQuads, OutputQuads, KeptTriangles,
 * DividedTriangles, SplitQuads, AddedPoints, HangingNodes, BoundaryPointsAdded,
 * PassedThroughCells), and TriToQuadStageSeconds: one tuple with the wall time in seconds of each
 * step of the last run, one named component per step (input, topology, candidates, pairing,
 * repair, stage2, smoothing, locality, points, cells, summary).
 *
 * Distributed: when the filter runs on more than one piece under MPI (pvbatch, pvserver), each
 * rank converts its piece and the ranks agree along the seams between pieces (found by the
 * exact coordinates of the seam edges' ends), so that the union is conforming: a seam edge is
 * split on both sides or on neither, no T-join path ends on a seam, seam points have the same
 * coordinates on every rank and are not moved by the smoothing. Pairs do not cross a seam, but
 * when the pieces keep more isolated triangles than ranks, the ears of the cuts (triangles with
 * two seam edges) are handed to the rank across and the pieces converted again (output cell
 * arrays vtkOriginalProcessIds and vtkPairedProcessIds name the rank of the ids). Ghost
 * cells of the input are dropped (their owner converts them; the filter needs no ghost level);
 * the output then carries global point ids (the input's for its points, when it has them; array
 * GlobalPointIds otherwise) and vtkGhostType marks (DUPLICATEPOINT on the points a lower rank
 * holds too), and the summary SeamEdges and SeamSplits. Every rank must execute the filter.
 *
 * Input: vtkPolyData, or vtkUnstructuredGrid whose surface cells (vertices, lines, triangles,
 * quads, pixels, polygons, strips) are converted as above; its 3D and non-linear cells are
 * skipped with a warning. Composite data is processed block by block by the pipeline.
 *
 * @warning
 * Triangles with a repeated point id are dropped and zero-area or non-finite triangles are kept
 * as they are, each with a warning. Non-manifold edges are never removed nor split by a path.
 * Unused input points are kept. An unmerged triangle soup is reported (see MergePoints).
 *
 * @sa
 * vtkTriangleFilter vtkLinearSubdivisionFilter vtkMeshQuality vtkPolyDataNormals
 */
#ifndef vtkTriangleToQuadFilter_h
#define vtkTriangleToQuadFilter_h

#include "TriToQuadFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

#include <string> // for RegionArrayName
#include <vector> // for StageSeconds

class vtkDataArray;
class vtkMultiProcessController;
namespace tritoquad
{
struct InputTriangles;
struct Options;
struct QuadMesh;
}

class TRITOQUADFILTERS_EXPORT vtkTriangleToQuadFilter : public vtkPolyDataAlgorithm
{
public:
  static vtkTriangleToQuadFilter* New();
  vtkTypeMacro(vtkTriangleToQuadFilter, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum PairingStrategies
  {
    ADVANCING_FRONT = 0, ///< the paper's advancing front from the boundary
    GREEDY = 1,          ///< best quality first over the whole mesh
    OPTIMAL = 2          ///< maximum matching, then maximum summed quality (LEMON)
  };

  enum AllQuadModes
  {
    KEEP_TRIANGLES = 0, ///< stage 2 off: quad-dominant output
    CONFORMING = 1,     ///< all quads, no hanging nodes
    HANGING_NODES = 2,  ///< the paper's division, neighbours untouched
    SUBDIVIDE_ALL = 3,  ///< every quad into 4, every isolated triangle into 3
    FLIP_WALKS = 4      ///< isolated triangles walked by flips until two meet, no point added
  };

  enum InteriorPoints
  {
    INCENTER = 0,
    CENTROID = 1
  };

  enum SmoothingModes
  {
    SMOOTHING_OFF = 0, ///< no quality stage
    NEW_POINTS = 1,    ///< move only the points the conversion added
    ALL_POINTS = 2     ///< move input points too (wall corners excepted)
  };

  ///@{
  /**
   * How triangles are paired: ADVANCING_FRONT (the paper, default), GREEDY, or OPTIMAL: among
   * the admissible pairs, as many pairs as possible and then the largest summed quality, solved
   * exactly per connected component with LEMON's maximum-weight matching. Measured on a 2-core
   * machine (quad-dominant conversion, the advancing front's time in brackets): 0.23 s (0.03 s)
   * at 100 thousand triangles and 2.3 s (0.24 s) at a million on a jittered grid, 0.40 s (0.06 s)
   * at 100 thousand on a Delaunay triangulation of scattered points; on Gmsh's frontal-Delaunay
   * mesh of a square (well-shaped triangles) 20.6 s were reported at 96 thousand triangles, and no
   * result after 10 minutes at 964 thousand. Its worst case grows much faster than linearly, so
   * the advancing front stays the default.
   */
  vtkSetClampMacro(PairingStrategy, int, ADVANCING_FRONT, OPTIMAL);
  vtkGetMacro(PairingStrategy, int);
  void SetPairingStrategyToAdvancingFront() { this->SetPairingStrategy(ADVANCING_FRONT); }
  void SetPairingStrategyToGreedy() { this->SetPairingStrategy(GREEDY); }
  void SetPairingStrategyToOptimal() { this->SetPairingStrategy(OPTIMAL); }
  ///@}

  ///@{
  /**
   * Largest angle in degrees between the normals of two triangles that may be joined. Default 30
   * (as vtkPolyDataNormals), range 0..180; 180 ignores creases.
   */
  vtkSetClampMacro(FeatureAngle, double, 0.0, 180.0);
  vtkGetMacro(FeatureAngle, double);
  ///@}

  ///@{
  /**
   * Smallest quality eta of a joined quad, 0..1. Default 0: any strictly convex quad (every
   * corner between 1 and 179 degrees, so eta >= 0.011, about Gmsh's default of 0.01). Raise it
   * (0.3-0.5) for better-shaped quads at the cost of more isolated triangles.
   */
  vtkSetClampMacro(MinimumQuality, double, 0.0, 1.0);
  vtkGetMacro(MinimumQuality, double);
  ///@}

  ///@{
  /**
   * Name of a cell array (material or region ids, first component): triangles with different
   * values are never joined. Empty (default) or "None" (ParaView's choice for no array) to
   * ignore.
   */
  vtkSetStdStringFromCharMacro(RegionArrayName);
  vtkGetCharFromStdStringMacro(RegionArrayName);
  ///@}

  ///@{
  /**
   * Re-pair isolated triangles along alternating paths after the pairing (Edmonds' augmenting
   * paths: first a bounded search from each, then phases from all of them at once for the long
   * paths), so that as many pairs are made as in a maximum matching of the admissible pairs (the
   * count of the OPTIMAL strategy; see tqLeftoverRepair.h). In CONFORMING mode the triangles it
   * must leave on a closed part of the surface are moved next to each other (keeping as many
   * pairs), so that their T-join path is short. Default on; off reproduces the paper's stage 1
   * exactly.
   */
  vtkSetMacro(RepairLeftovers, bool);
  vtkGetMacro(RepairLeftovers, bool);
  vtkBooleanMacro(RepairLeftovers, bool);
  ///@}

  ///@{
  /**
   * What stage 2 does with the isolated triangles: KEEP_TRIANGLES, CONFORMING (default),
   * HANGING_NODES, SUBDIVIDE_ALL or FLIP_WALKS. FLIP_WALKS moves isolated triangles through the
   * quads (re-dividing the pentagon of a triangle and a quad into a quad and a triangle one step
   * further) until two meet and are joined, so that the output is all quads on the input's own
   * points where walks are found; triangles no walk reaches are divided as in CONFORMING. Its
   * walked quads are not unions of two input triangles: TriToQuadOrigin 5, vtkOriginalCellIds the
   * input triangle under the quad's centroid, vtkPairedCellIds -1 (see tqFlipWalks.h). On an
   * input whose triangles repeat or fold over each other, walks that would change the surface's
   * boundary or manifold edges are all undone, with a warning, and every isolated triangle is
   * divided as in CONFORMING.
   */
  vtkSetClampMacro(AllQuadMode, int, KEEP_TRIANGLES, FLIP_WALKS);
  vtkGetMacro(AllQuadMode, int);
  ///@}

  ///@{
  /**
   * The point a divided triangle's quads meet at: INCENTER (the paper, default) or CENTROID.
   */
  vtkSetClampMacro(InteriorPoint, int, INCENTER, CENTROID);
  vtkGetMacro(InteriorPoint, int);
  ///@}

  ///@{
  /**
   * Stage 3, quality optimisation (tqSmoothing.h): which points move, on the input surface, to
   * make the faces squarer. NEW_POINTS (default) moves only the points the conversion added, so
   * every input point keeps its id and position; ALL_POINTS moves input points too, except
   * where the boundary or a feature curve turns or branches; SMOOTHING_OFF leaves the points as
   * placed. Moved points stay on the input triangles (point data interpolated there), points on
   * the boundary or on a feature edge slide along it, and a move is kept only if the worst face
   * around the point gets no worse. In a quad-dominant output (KEEP_TRIANGLES) there is no new
   * point, so NEW_POINTS changes nothing there.
   */
  vtkSetClampMacro(Smoothing, int, SMOOTHING_OFF, ALL_POINTS);
  vtkGetMacro(Smoothing, int);
  ///@}

  ///@{
  /**
   * Passes of the quality stage over the movable points; it stops earlier when a pass moves no
   * point. With All Points, then at most as many steps that move all the points together (the
   * passes left unused, then while a step still pays). Default 5, range 0..1000.
   */
  vtkSetClampMacro(SmoothingIterations, int, 0, 1000);
  vtkGetMacro(SmoothingIterations, int);
  ///@}

  ///@{
  /**
   * Add per-cell quality arrays to the output, for colouring and thresholding: QuadQuality (Gmsh's
   * eta, the pairing's and the smoothing's measure, 0 for a quad that is not strictly convex about
   * its own normal; NaN on non-quads), and vtkMeshQuality's ScaledJacobian,
   * AspectRatio, MinimumAngle and MaximumAngle (quad measures on quads, triangle measures on
   * triangles, NaN on other cells). The field data then also holds QuadQualityMinimum,
   * QuadQualityMean, ScaledJacobianMinimum and AcceptableQuads (quads with a scaled Jacobian of
   * at least 0.3 and every angle within 45..135 degrees, Verdict's acceptable ranges).
   * Default off.
   */
  vtkSetMacro(ComputeQuality, bool);
  vtkGetMacro(ComputeQuality, bool);
  vtkBooleanMacro(ComputeQuality, bool);
  ///@}

  ///@{
  /**
   * Merge coincident points (within MergeTolerance) before pairing, as a raw STL needs: its
   * triangles share no point ids, so every edge looks like a boundary. Default off; when off, an
   * input that looks like such a soup is reported. Merged duplicates stay in the output as unused
   * points, so input point ids keep their meaning.
   */
  vtkSetMacro(MergePoints, bool);
  vtkGetMacro(MergePoints, bool);
  vtkBooleanMacro(MergePoints, bool);
  ///@}

  ///@{
  /**
   * Tolerance of MergePoints as a fraction of the input's bounding-box diagonal (as
   * vtkCleanPolyData's). Default 1e-6, range 0..1.
   */
  vtkSetClampMacro(MergeTolerance, double, 0.0, 1.0);
  vtkGetMacro(MergeTolerance, double);
  ///@}

  ///@{
  /**
   * Precision of the output points (vtkAlgorithm::DesiredOutputPrecision): DEFAULT_PRECISION
   * (same as the input, default; integer input coordinates give double points once points are
   * added or moved), SINGLE_PRECISION or DOUBLE_PRECISION.
   */
  vtkSetClampMacro(OutputPointsPrecision, int, SINGLE_PRECISION, DEFAULT_PRECISION);
  vtkGetMacro(OutputPointsPrecision, int);
  ///@}

  ///@{
  /**
   * The controller of a distributed conversion (see above); default: the global controller. With
   * none, or one process, or one piece, every piece is converted alone.
   */
  virtual void SetController(vtkMultiProcessController*);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

protected:
  vtkTriangleToQuadFilter();
  ~vtkTriangleToQuadFilter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  // Reports progress at the end of an output step and records the step's time; false when the
  // user asked to abort.
  bool ReachedStage(double progress);
  std::vector<double> StageSeconds; // wall time of each step of the last run
  double StageStart = 0.0;

  int PairingStrategy = ADVANCING_FRONT;
  double FeatureAngle = 30.0;
  double MinimumQuality = 0.0;
  std::string RegionArrayName;
  bool RepairLeftovers = true;
  int AllQuadMode = CONFORMING;
  int InteriorPoint = INCENTER;
  int Smoothing = NEW_POINTS;
  int SmoothingIterations = 5;
  int OutputPointsPrecision = DEFAULT_PRECISION;
  bool ComputeQuality = false;
  bool MergePoints = false;
  double MergeTolerance = 1e-6;
  vtkMultiProcessController* Controller = nullptr;

private:
  // The properties as the core's options (tqOptions.h).
  tritoquad::Options GetConversionOptions(vtkPolyData* input) const;
  // The region cell array of the input, or null (with a warning when it is named but missing).
  vtkDataArray* GetRegionArray(vtkPolyData* input);
  // RequestData's work, which RequestData runs and stops cleanly when memory runs out.
  int Convert(vtkInformationVector** inputVector, vtkInformationVector* outputVector);
  // Warnings about what the conversion found in the input (bad cells, non-manifold or
  // inconsistent edges, a triangle soup, unusedPoints points used by no cell, unresolved quads, a
  // missing LEMON).
  void ReportInputProblems(vtkPolyData* input, const tritoquad::InputTriangles& triangles,
    const tritoquad::QuadMesh& mesh, vtkIdType unusedPoints);

  vtkTriangleToQuadFilter(const vtkTriangleToQuadFilter&) = delete;
  void operator=(const vtkTriangleToQuadFilter&) = delete;
};

#endif
