#include "tqConvert.h"

#include "tqAdvancingFront.h" // PairByAdvancingFront
#include "tqCandidatePairs.h" // ScoreCandidatePairs
#include "tqFlipWalks.h"      // WalkIsolatedTriangles
#include "tqGeometry.h"       // MarkUsableTriangles
#include "tqGreedyPairing.h"  // PairGreedy
#include "tqLeftoverRepair.h" // RepairLeftovers
#include "tqLocality.h"       // RenumberForLocality, RestoreInputNumbering
#include "tqMemory.h"         // ReleaseFreePages, LargeBlockScope
#include "tqMeshTopology.h"   // BuildMeshTopology
#include "tqOptimalPairing.h" // PairOptimal
#include "tqSeams.h"          // PieceSeams, Communicator

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <memory>

namespace tritoquad
{
namespace
{
// Stage 2 is built at most this many times (see step 5).
constexpr int MaximumStage2Rounds = 4;
// Where each step ends in the conversion's progress (roughly the steps' shares of the time; the
// locality step's two halves come first and last, outside the monitored range).
constexpr double StepEnd[] = { 0.11, 0.28, 0.45, 0.6, 0.72, 0.9, 1.0, 1.0 };
// After each step, the heap's free pages are given back when it holds at least this many bytes
// per triangle in no allocation (ReleaseFreePages, tqMemory.h, says why). (Measured on Gmsh's
// million-triangle square converted alone: about 17 bytes per triangle are free once, after the
// repair; converted after the 4-million-triangle square, all the arrays come from the heap and up
// to 45 are.) Never below MinimumFreeBytesToRelease: a small conversion in a large process (a
// ParaView session) would otherwise trim that process's heap after every step, for little.
constexpr std::size_t FreeBytesPerTriangleToRelease = 16;
constexpr std::size_t MinimumFreeBytesToRelease = std::size_t(8) << 20;

// The progress and the wall time of the steps, and whether to go on.
class Steps
{
public:
  Steps(Monitor* monitor, std::vector<double>& seconds, bool& aborted, std::size_t releaseAt)
    : Progress(monitor)
    , Seconds(seconds)
    , Aborted(aborted)
    , ReleaseAt(releaseAt)
    , Start(std::chrono::steady_clock::now())
  {
    this->Seconds.clear();
  }
  /// A monitor for the progress inside the next step.
  StepRange Inside() const
  {
    const size_t k = this->Seconds.size();
    return StepRange(this->Progress, k == 0 ? 0.0 : StepEnd[k - 1], StepEnd[k]);
  }
  /// The heap's free pages given back now, inside a step (as after each step).
  void ReleaseFreeMemory() const { ReleaseFreePages(this->ReleaseAt); }
  /// The next step is done: its time (the pages it freed given back included), its progress;
  /// false (and aborted set) when asked to stop.
  bool Done()
  {
    ReleaseFreePages(this->ReleaseAt);
    const auto now = std::chrono::steady_clock::now();
    this->Seconds.push_back(std::chrono::duration<double>(now - this->Start).count());
    this->Start = now;
    this->Aborted = this->Progress && !this->Progress->Continue(StepEnd[this->Seconds.size() - 1]);
    return !this->Aborted;
  }

private:
  Monitor* Progress;
  std::vector<double>& Seconds;
  bool& Aborted;
  const std::size_t ReleaseAt; // (bytes free in the heap)
  std::chrono::steady_clock::time_point Start;
};

// In a distributed conversion the ranks stop together: the steps' monitor notes a stop asked on
// this rank without acting on it, and the ranks agree at the points where they meet anyway (a
// rank leaving early would leave the others waiting for it).
class SharedStop : public Monitor
{
public:
  SharedStop(Monitor* monitor, Communicator& comm)
    : Inner(monitor)
    , Comm(comm)
  {
  }
  bool Continue(double fraction) override
  {
    this->Asked |= this->Inner && !this->Inner->Continue(fraction);
    return true;
  }
  /// Collective: whether a stop was asked on any rank.
  bool Agreed(bool alsoStop = false) { return this->Comm.AnyRank(this->Asked || alsoStop); }

private:
  Monitor* Inner;
  Communicator& Comm;
  bool Asked = false;
};

double SecondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Steps 0 to 6 on mesh, in its numbering (shared: a distributed conversion's stop).
QuadMesh ConvertSteps(
  const TriangleMesh& mesh, const Options& options, Monitor* monitor, SharedStop* shared)
{
  QuadMesh result;
  auto stopTogether = [shared, &result]()
  {
    result.Aborted = shared && shared->Agreed();
    return result.Aborted;
  };
  const vtkIdType n = mesh.NumberOfTriangles;
  Steps steps(monitor, result.StepSeconds, result.Aborted,
    std::max(
      MinimumFreeBytesToRelease, FreeBytesPerTriangleToRelease * static_cast<std::size_t>(n)));
  const double* points = mesh.Points;
  const vtkIdType* tris = mesh.Triangles; // re-divided where FlipWalks walked (step 5)

  // Step 0: which triangles may be joined or divided at all.
  LargeVector<unsigned char> usable;
  result.NumberOfUnusableTriangles = MarkUsableTriangles(points, tris, n, usable);
  if (!steps.Done())
  {
    return result;
  }

  // Step 1: edge topology. Edge ids are for stage 2's midpoints: a quad-dominant output needs
  // the twins only.
  MeshTopology topology;
  BuildMeshTopology(tris, n, topology, options.Mode != AllQuadMode::KeepTriangles);
  result.NumberOfEdges = topology.GetNumberOfEdges();
  result.NumberOfBoundaryEdges = topology.NumberOfBoundaryEdges;
  result.NumberOfNonManifoldEdges = topology.NumberOfNonManifoldEdges;
  result.NumberOfInconsistentEdges = topology.NumberOfInconsistentEdges;
  if (!steps.Done())
  {
    return result;
  }
  // A piece of a distributed surface: which of its boundary edges are seams with other pieces.
  std::unique_ptr<PieceSeams> seams;
  if (options.Distributed)
  {
    seams.reset(new PieceSeams(*options.Distributed));
    seams->Identify(points, tris, topology);
    result.NumberOfSeamEdges = seams->GetNumberOfLocalSeams();
    result.NumberOfCoincidentBoundaryEdges = seams->GetNumberOfCoincidentBoundaryEdges();
    result.PieceBoundaryPoints = seams->GetBoundaryPoints();
    if (stopTogether())
    {
      return result;
    }
  }

  // Step 2: the admissible pairs and their quality.
  PairingOptions candidates;
  candidates.FeatureAngle = options.FeatureAngle;
  candidates.MinimumQuality = options.MinimumQuality;
  candidates.RegionLabels = mesh.RegionLabels;
  candidates.Usable = usable.data();
  LargeVector<float> quality;
  ScoreCandidatePairs(points, tris, topology, candidates, quality);
  if (!steps.Done())
  {
    return result;
  }

  // Step 3: stage 1, the pairing. Optimal needs LEMON; without it, the paper's front.
  LargeVector<vtkIdType> mate;
  bool optimal = false;
  {
    StepRange progress = steps.Inside();
    if (options.Strategy == PairingStrategy::Optimal)
    {
      // Above its limit the exact weighted matching is impractical: the front and the repair
      // pair as many triangles (a maximum matching), though not with the best summed quality.
      result.OptimalTooLarge = n > MaximumTrianglesForOptimal;
      optimal = HaveOptimalPairing() && !result.OptimalTooLarge;
      result.OptimalUnavailable = !HaveOptimalPairing();
      if (optimal && !PairOptimal(topology, quality, mate, progress.Get()))
      {
        result.Aborted = true;
        return result;
      }
    }
    if (options.Strategy == PairingStrategy::Greedy)
    {
      PairGreedy(topology, quality, mate, progress.Get());
    }
    else if (!optimal)
    {
      PairByAdvancingFront(topology, quality, mate, progress.Get());
    }
  }
  if (!steps.Done())
  {
    return result;
  }

  // Step 4: stage 1, the repair of the isolated triangles (an optimal pairing has none to
  // repair). It needs only which pairs are admissible: the qualities are released first.
  // pairable: per triangle, whether it has an admissible neighbour (for the seams, below).
  LargeVector<unsigned char> pairable;
  if (options.RepairLeftovers && !optimal)
  {
    StepRange progress = steps.Inside();
    LargeVector<unsigned char> admissible;
    AdmissibleSides(topology, quality, admissible);
    LargeVector<float>().swap(quality);
    // The qualities and the front's own arrays are free in the heap now (those not in mappings
    // of their own, which the repair's state reuses, tqMemory.h); given back before the repair
    // maps its state, they would be at the conversion's peak of memory with it, and the end of
    // the step gives them back anyway.
    steps.ReleaseFreeMemory();
    // In Conforming mode the triangles a maximum matching leaves on a closed part of the surface
    // are brought together two by two, so that their T-join paths are short. The geometry guides
    // the bounded searches towards the nearest other unpaired triangle, except in FlipWalks mode:
    // there the walks must join what the repair leaves, which they can only where it leaves the
    // triangles of a strip they walk along (a rim, say) in even numbers, and the breadth-first
    // searches are kept, whose leftovers the walks were measured on. (On the bundled scattered
    // hemisphere with Greedy pairing the guided searches leave an odd number on the rim: one pair
    // the walks cannot join, 2 divided triangles against none.)
    RepairGeometry geometry;
    std::vector<vtkIdType> seamPoints;
    if (options.Mode != AllQuadMode::FlipWalks)
    {
      geometry.Points = points;
      geometry.Triangles = tris;
      geometry.NumberOfPoints = mesh.NumberOfPoints;
      if (seams)
      {
        seamPoints = seams->GetSeamPoints(points, tris, topology);
        geometry.SeamPoints = seamPoints.data();
        geometry.NumberOfSeamPoints = static_cast<vtkIdType>(seamPoints.size());
      }
    }
    RepairLeftovers(topology, admissible, mate, options.RepairSearchLimit, options.RepairLongPaths,
      progress.Get(), nullptr, options.Mode == AllQuadMode::Conforming, geometry);
    pairable.swap(admissible);
  }
  LargeVector<float>().swap(quality); // not needed any more: release before stage 2
  if (!steps.Done() || stopTogether())
  {
    return result;
  }
  // A distributed piece: if the pieces are left with more isolated triangles that had partners
  // than the one an odd piece must keep (the ears of a jagged cut compete for the few
  // neighbours they have), the ears are handed to the ranks across and the pieces converted
  // again (a half of Gmsh's million-triangle frontal square keeps 1, a quarter 123).
  if (seams && options.HandOverSeamEars &&
    CountIsolated(*options.Distributed, mate, pairable.empty() ? usable : pairable) >
      options.Distributed->GetSize())
  {
    result.EarDestinations = SeamEarDestinations(*seams, points, tris, topology);
    result.HandOverEars = true;
    return result;
  }
  // A distributed piece closed but for its seams, with one hole: it and such a piece across a
  // seam bring their holes onto the two sides of one seam edge, so that stage 2 joins the two
  // there (tqSeams.h).
  if (seams && options.Mode == AllQuadMode::Conforming)
  {
    RepairGeometry geometry;
    geometry.Points = points;
    geometry.Triangles = tris;
    geometry.NumberOfPoints = mesh.NumberOfPoints;
    result.HoleBroughtToSeam = BringHolesToSeams(
      *seams, points, tris, topology, pairable.empty() ? nullptr : &pairable, mate, geometry);
  }

  // Step 5: stage 2, the output cells and new points. In FlipWalks mode the isolated
  // triangles are first walked through the quads until two meet (re-dividing a copy of the
  // triangles, whose edge ids are then built again); stage 2 then divides those left, as in
  // Conforming mode, and stage 3 smooths on the input triangles (below).
  StepRange stage2 = steps.Inside(); // the walks (when there are any) in its first half
  std::vector<vtkIdType> walked;
  FlipWalkReport walks;
  if (options.Mode == AllQuadMode::FlipWalks)
  {
    FlipWalkOptions walk;
    walk.FeatureAngle = options.FeatureAngle;
    walk.MinimumQuality = options.MinimumQuality;
    walk.RegionLabels = mesh.RegionLabels;
    walk.Usable = usable.data();
    StepRange progress(stage2.Get(), 0.0, 0.5);
    // (The pairing and the surface's edge counts before the walks: see below.)
    LargeVector<vtkIdType> unwalked = mate;
    const vtkIdType* unwalkedTriangles = tris;
    const vtkIdType edgeCounts[3] = { topology.NumberOfBoundaryEdges,
      topology.NumberOfNonManifoldEdges, topology.NumberOfInconsistentEdges };
    if (!WalkIsolatedTriangles(
          points, tris, walked, topology, mate, walk, result.WalkSource, walks, progress.Get()))
    {
      result.Aborted = true;
      return result;
    }
    if (walks.Walks > 0)
    {
      BuildMeshTopology(walked.data(), n, topology, true);
      tris = walked.data();
      // A walk re-divides the triangles inside its region only, so the surface keeps its
      // boundary and manifold edges; where it does not (an input whose triangles repeat or fold
      // over each other, where a re-divided triangle can repeat an edge outside the region), the
      // walks are undone and stage 2 divides the isolated triangles as in Conforming mode.
      if (topology.NumberOfBoundaryEdges != edgeCounts[0] ||
        topology.NumberOfNonManifoldEdges != edgeCounts[1] ||
        topology.NumberOfInconsistentEdges != edgeCounts[2])
      {
        tris = unwalkedTriangles;
        BuildMeshTopology(tris, n, topology, true);
        mate.swap(unwalked);
        walks.Walks = 0;
        result.WalksUndone = true;
      }
    }
    result.NumberOfWalks = walks.Walks;
    if (walks.Walks == 0)
    {
      result.WalkSource.clear();
      std::vector<vtkIdType>().swap(walked);
    }
  }
  // The seams, on the topology stage 2 builds on (re-divided where the walks walked).
  LargeVector<std::int32_t> seamOf;
  const bool seamsInStage2 = seams && options.Mode != AllQuadMode::KeepTriangles;
  if (seamsInStage2)
  {
    seamOf = seams->MapEdges(points, tris, topology);
  }
  {
    AllQuadOptions allQuad;
    allQuad.Seams.Seams = seamsInStage2 ? seams.get() : nullptr;
    allQuad.Seams.SeamOf = &seamOf;
    allQuad.Mode = options.Mode == AllQuadMode::FlipWalks ? AllQuadMode::Conforming : options.Mode;
    // The walks leave few divided triangles, far apart: their T-join paths are worth a search
    // each rather than a walk along a quad strip to wherever it ends.
    allQuad.PathsAlongStrips = options.Mode != AllQuadMode::FlipWalks;
    allQuad.Interior = options.Interior;
    allQuad.FeatureAngle = options.FeatureAngle;
    allQuad.Usable = usable.data();
    StepRange progress(stage2.Get(), walks.IsolatedBefore >= 2 ? 0.5 : 0.0, 1.0);
    // A pair that no template cuts into valid pieces (a sliver pair folded or bent so that
    // every cut gives a piece that is not convex) is undone, and stage 2 built again: its two
    // triangles are then divided, whose quads are convex by construction. A new round can only
    // undo pairs next to the previous ones, so a few rounds suffice.
    vtkIdType undone = 0;
    for (int round = 0;; ++round)
    {
      BuildAllQuadMesh(
        points, mesh.NumberOfPoints, tris, topology, mate, allQuad, result, progress.Get());
      // (Every rank builds again when one does: the seams are agreed on again.)
      const bool invalid = seams ? seams->GetCommunicator().AnyRank(!result.InvalidPairs.empty())
                                 : !result.InvalidPairs.empty();
      if (!invalid || round == MaximumStage2Rounds - 1)
      {
        break;
      }
      for (vtkIdType t : result.InvalidPairs)
      {
        mate[mate[t]] = -1;
        mate[t] = -1;
        ++undone;
      }
    }
    result.NumberOfUndonePairs = undone;
  }
  // FlipWalks with the quality stage: the new points that stage 2 placed in re-divided triangles
  // go back onto the input triangles, on which stage 3 then moves the points (the walks'
  // triangles are not the input surface where it is curved). A point put back can fold or bend
  // its faces (on a strongly curved scattered mesh, a piece folded by 45 degrees): stage 3
  // untangles them. With the stage off they stay on the walks' triangles, where the faces are
  // valid.
  MeshTopology inputTopology;
  const bool walkedInput = !result.WalkSource.empty() && options.SmoothingMode != Smoothing::Off;
  if (walkedInput)
  {
    BuildMeshTopology(mesh.Triangles, n, inputTopology, false);
    PlaceOnInputTriangles(
      points, mesh.Triangles, inputTopology, tris, result.WalkSource, result.NewPoints);
  }
  // Joined pairs of input triangles, and (FlipWalks) the walks' quads that stage 2 kept.
  for (vtkIdType t = 0; t < n; ++t)
  {
    const bool walkedQuad = mate[t] > t && !result.WalkSource.empty() && result.WalkSource[t] >= 0;
    result.NumberOfPairs += mate[t] > t && !walkedQuad ? 1 : 0;
    result.NumberOfWalkedQuads += walkedQuad ? 1 : 0;
  }
  if (!steps.Done() || stopTogether())
  {
    return result;
  }

  // Step 6: stage 3, the quads' shape improved on the input surface.
  {
    SmoothingOptions smoothing;
    smoothing.Mode = options.SmoothingMode;
    smoothing.Iterations = options.SmoothingIterations;
    smoothing.FeatureAngle = options.FeatureAngle;
    smoothing.RegionLabels = mesh.RegionLabels;
    smoothing.Usable = usable.data();
    smoothing.PinnedPoints = mesh.PinnedPoints;
    // Seam points stay, so that both sides of a seam keep it where it is.
    LargeVector<unsigned char> seamPoints;
    if (seamsInStage2)
    {
      seamPoints.assign(mesh.NumberOfPoints, 0);
      for (vtkIdType h = 0; h < 3 * n; ++h)
      {
        if (seamOf[topology.EdgeOf[h]] >= 0)
        {
          seamPoints[HalfEdgeStart(tris, h)] = seamPoints[HalfEdgeEnd(tris, h)] = 1;
        }
      }
      smoothing.SeamPoints = seamPoints.data();
    }
    smoothing.SinglePrecision = options.SinglePrecisionOutput;
    StepRange progress = steps.Inside();
    if (!SmoothQuadMesh(points, mesh.NumberOfPoints, walkedInput ? mesh.Triangles : tris,
          walkedInput ? inputTopology : topology, smoothing, result, result.MovedInputPoints,
          result.Smoothing, progress.Get()))
    {
      result.Aborted = true;
      return result;
    }
  }
  steps.Done();
  stopTogether();
  return result;
}
} // namespace

//------------------------------------------------------------------------------
QuadMesh Convert(const TriangleMesh& mesh, const Options& options, Monitor* monitor)
{
  // Around the steps: on a mesh large enough for its numbering to matter, they convert a copy
  // renumbered for locality and the result is numbered back (tqLocality.h).
  const auto start = std::chrono::steady_clock::now();
  LargeBlockScope reuse; // the steps reuse each other's large mappings (tqMemory.h)
  std::unique_ptr<SharedStop> shared;
  if (options.Distributed)
  {
    shared.reset(new SharedStop(monitor, *options.Distributed));
  }
  const bool tooLarge = mesh.NumberOfTriangles > MaximumNumberOfTriangles;
  if (shared ? shared->Agreed(tooLarge) : tooLarge)
  {
    QuadMesh result;
    result.Aborted = true;
    result.TooLarge = tooLarge;
    return result;
  }
  const bool renumber = CanRenumber(mesh) &&
    (options.Renumber == Options::Renumbering::Always ||
      (options.Renumber == Options::Renumbering::Auto &&
        mesh.NumberOfTriangles >= GetRenumberingThreshold(options.Distributed != nullptr) &&
        !IsNumberedLocally(mesh)));
  LocalMesh local;
  if (renumber)
  {
    RenumberForLocality(mesh, local);
  }
  double seconds = SecondsSince(start);
  QuadMesh result = ConvertSteps(renumber ? local.Mesh : mesh, options,
    shared ? static_cast<Monitor*>(shared.get()) : monitor, shared.get());
  if (result.Aborted)
  {
    return result;
  }
  if (renumber)
  {
    // The piece's boundary points in the input's numbering (whichever way the steps ended).
    for (vtkIdType& p : result.PieceBoundaryPoints)
    {
      p = local.InputPoint[p];
    }
    std::sort(result.PieceBoundaryPoints.begin(), result.PieceBoundaryPoints.end());
  }
  if (result.HandOverEars)
  {
    // (In the input's numbering, for the caller to hand the ears over.)
    if (renumber)
    {
      std::vector<int> destination(mesh.NumberOfTriangles, -1);
      for (size_t t = 0; t < result.EarDestinations.size(); ++t)
      {
        destination[local.InputTriangle[t]] = result.EarDestinations[t];
      }
      result.EarDestinations.swap(destination);
    }
    result.StepSeconds.push_back(seconds); // (the renumbering)
    return result;
  }
  const auto back = std::chrono::steady_clock::now();
  if (renumber)
  {
    local.ReleaseMesh();
    RestoreInputNumbering(local, result);
  }
  NumberNewPointsByFirstUse(mesh.NumberOfPoints, result);
  if (!result.WalkSource.empty())
  {
    // A cell of a re-divided triangle slot comes from the input triangle under its quad, and a
    // walked quad says that it is no union of two input triangles.
    for (vtkIdType c = 0; c < result.GetNumberOfCells(); ++c)
    {
      const vtkIdType source = result.WalkSource[result.Parent[c]];
      if (source >= 0)
      {
        result.Parent[c] = source;
        result.Partner[c] = -1;
        result.Origin[c] = result.Origin[c] == JoinedPair ? WalkedQuad : result.Origin[c];
      }
    }
    std::vector<vtkIdType>().swap(result.WalkSource);
  }
  result.StepSeconds.push_back(seconds + SecondsSince(back));
  return result;
}

} // namespace tritoquad
