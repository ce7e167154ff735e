/**
 * @file tqOptions.h
 * @brief The options of the conversion, and what its output cells are.
 *
 * One place for the choices a user makes (the VTK face maps its properties onto these, with
 * static_asserts on the values): how triangles are paired, whether the leftovers are repaired and
 * how far, and what stage 2 does with the isolated triangles. tqConvert.h runs the steps with them.
 */
#ifndef tqOptions_h
#define tqOptions_h

#include "vtkType.h" // for vtkIdType

namespace tritoquad
{
class Communicator;

/// Stage 1: how triangles are paired.
enum class PairingStrategy
{
  AdvancingFront = 0, ///< the paper's front from the boundary (tqAdvancingFront.h)
  Greedy = 1,         ///< best quality first over the whole mesh (tqGreedyPairing.h)
  Optimal = 2         ///< maximum matching, then maximum summed quality (tqOptimalPairing.h)
};

/// Stage 2: what becomes of the isolated triangles.
enum class AllQuadMode
{
  KeepTriangles = 0, ///< stage 2 off: a quad-dominant output
  Conforming = 1,    ///< each divided into 3 quads, hanging nodes resolved (tqTJoinPaths.h)
  HangingNodes = 2,  ///< the paper's division exactly, neighbours untouched
  SubdivideAll = 3,  ///< every quad into 4, every isolated triangle into 3 (always conforming)
  FlipWalks = 4      ///< isolated triangles walked through the quads until two meet and are
                     ///< joined (tqFlipWalks.h), no point added; the rest as Conforming
};

/// Stage 2: the point a divided triangle's three quads meet at.
enum class InteriorPoint
{
  Incenter = 0, ///< the paper's choice
  Centroid = 1
};

/// Stage 3: which points the quality optimisation may move (tqSmoothing.h).
enum class Smoothing
{
  Off = 0,       ///< no stage 3
  NewPoints = 1, ///< only the points the conversion added: every input point stays as it is
  AllPoints = 2  ///< input points too (corners of walls excepted)
};

/// What an output cell is, stored in the filter's TriToQuadOrigin cell array.
enum CellOrigin : unsigned char
{
  PassedThrough = 0,   ///< a non-triangle input cell, unchanged
  KeptTriangle = 1,    ///< an input triangle output as it is
  JoinedPair = 2,      ///< two input triangles joined across their common edge
  DividedTriangle = 3, ///< one of the 3 quads of a divided isolated triangle
  SplitQuad = 4,       ///< a piece of a joined pair split to resolve hanging nodes (or subdivided)
  WalkedQuad = 5       ///< FlipWalks: a quad a walk made (not the union of two input triangles)
};

/// Whether a cell of that origin has only input points for corners (the conversion adds points
/// only to divided triangles and split quads).
inline bool HasInputCornersOnly(CellOrigin origin)
{
  return origin != DividedTriangle && origin != SplitQuad;
}

struct Options
{
  /// Convert a copy renumbered for locality (tqLocality.h): Auto from MinimumTrianglesToRenumber
  /// triangles on when the input is not numbered locally already, or always, or never (for tests
  /// and measurements).
  enum class Renumbering
  {
    Auto,
    Always,
    Never
  } Renumber = Renumbering::Auto;
  /// Stage 1.
  PairingStrategy Strategy = PairingStrategy::AdvancingFront;
  /// Largest angle in degrees between the normals of two triangles that may be joined (0..180).
  double FeatureAngle = 30.0;
  /// Smallest quality eta of a joined quad (0..1).
  double MinimumQuality = 0.0;
  /// Re-pair isolated triangles along alternating paths after a front or greedy pairing.
  bool RepairLeftovers = true;
  /// How many triangles one repair search from one triangle may touch before it gives up.
  vtkIdType RepairSearchLimit = 4096;
  /// After those searches, one search grown from all the triangles left at once until none can
  /// grow: the pairing is then a maximum matching of the admissible pairs.
  bool RepairLongPaths = true;
  /// Stage 2.
  AllQuadMode Mode = AllQuadMode::Conforming;
  InteriorPoint Interior = InteriorPoint::Incenter;
  /// Stage 3.
  Smoothing SmoothingMode = Smoothing::NewPoints;
  int SmoothingIterations = 5;
  /// The output points are single precision (stage 3 scores faces as they will be stored).
  bool SinglePrecisionOutput = false;
  /// The mesh is one piece of a distributed surface: the ranks of this communicator convert
  /// their pieces together, seamlessly (tqSeams.h). Null: the mesh is the whole surface.
  Communicator* Distributed = nullptr;
  /// Distributed only: when the pieces together are left by stage 1 with more isolated
  /// triangles that could pair than there are ranks (CountIsolated), stop after stage 1 and
  /// return the ears of the cuts to hand over (QuadMesh::EarDestinations), for the caller to
  /// convert the pieces again.
  bool HandOverSeamEars = false;
};

} // namespace tritoquad

#endif
