#include "vtkTriangleToQuadFilter.h"

#include "tqConvert.h"       // the method
#include "tqMemory.h"        // LargeBlockScope
#include "tqQualityArrays.h" // ComputeQuality
#include "tqVTKInput.h"      // the input as plain arrays
#include "tqVTKOutput.h"     // the result as vtkPolyData
#include "tqVTKSeams.h"      // the distributed conversion

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"

#include <memory>
#include <new>
#include <numeric>
#include <vector>

vtkStandardNewMacro(vtkTriangleToQuadFilter);

// The properties' values are the core's enumerations' (tqOptions.h).
static_assert(vtkTriangleToQuadFilter::ADVANCING_FRONT ==
      static_cast<int>(tritoquad::PairingStrategy::AdvancingFront) &&
    vtkTriangleToQuadFilter::GREEDY == static_cast<int>(tritoquad::PairingStrategy::Greedy) &&
    vtkTriangleToQuadFilter::OPTIMAL == static_cast<int>(tritoquad::PairingStrategy::Optimal),
  "PairingStrategy values");
static_assert(vtkTriangleToQuadFilter::KEEP_TRIANGLES ==
      static_cast<int>(tritoquad::AllQuadMode::KeepTriangles) &&
    vtkTriangleToQuadFilter::CONFORMING == static_cast<int>(tritoquad::AllQuadMode::Conforming) &&
    vtkTriangleToQuadFilter::HANGING_NODES ==
      static_cast<int>(tritoquad::AllQuadMode::HangingNodes) &&
    vtkTriangleToQuadFilter::SUBDIVIDE_ALL ==
      static_cast<int>(tritoquad::AllQuadMode::SubdivideAll) &&
    vtkTriangleToQuadFilter::FLIP_WALKS == static_cast<int>(tritoquad::AllQuadMode::FlipWalks),
  "AllQuadMode values");
static_assert(
  vtkTriangleToQuadFilter::INCENTER == static_cast<int>(tritoquad::InteriorPoint::Incenter) &&
    vtkTriangleToQuadFilter::CENTROID == static_cast<int>(tritoquad::InteriorPoint::Centroid),
  "InteriorPoint values");
static_assert(
  vtkTriangleToQuadFilter::SMOOTHING_OFF == static_cast<int>(tritoquad::Smoothing::Off) &&
    vtkTriangleToQuadFilter::NEW_POINTS == static_cast<int>(tritoquad::Smoothing::NewPoints) &&
    vtkTriangleToQuadFilter::ALL_POINTS == static_cast<int>(tritoquad::Smoothing::AllPoints),
  "Smoothing values");

namespace
{
// The method's progress as a range of the filter's, and the filter's abort flag back.
class FilterProgress : public tritoquad::Monitor
{
public:
  FilterProgress(vtkAlgorithm* algorithm, double begin, double end)
    : Algorithm(algorithm)
    , Begin(begin)
    , End(end)
  {
  }
  bool Continue(double fraction) override
  {
    if (this->Algorithm->GetAbortExecute())
    {
      return false;
    }
    this->Algorithm->UpdateProgress(this->Begin + fraction * (this->End - this->Begin));
    return true;
  }

private:
  vtkAlgorithm* Algorithm;
  double Begin, End;
};
} // namespace

//------------------------------------------------------------------------------
vtkTriangleToQuadFilter::vtkTriangleToQuadFilter()
{
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

//------------------------------------------------------------------------------
vtkTriangleToQuadFilter::~vtkTriangleToQuadFilter()
{
  this->SetController(nullptr);
}

//------------------------------------------------------------------------------
vtkCxxSetObjectMacro(vtkTriangleToQuadFilter, Controller, vtkMultiProcessController);

//------------------------------------------------------------------------------
bool vtkTriangleToQuadFilter::ReachedStage(double progress)
{
  const double now = vtkTimerLog::GetUniversalTime();
  this->StageSeconds.push_back(now - this->StageStart);
  this->StageStart = now;
  if (this->GetAbortExecute())
  {
    return false;
  }
  this->UpdateProgress(progress);
  return true;
}

//------------------------------------------------------------------------------
int vtkTriangleToQuadFilter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Remove(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE());
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  return 1;
}

//------------------------------------------------------------------------------
tritoquad::Options vtkTriangleToQuadFilter::GetConversionOptions(vtkPolyData* input) const
{
  tritoquad::Options options;
  // The output's point precision (vtkAlgorithm::DesiredOutputPrecision), which the quality
  // stage scores faces in.
  options.SinglePrecisionOutput = this->OutputPointsPrecision == SINGLE_PRECISION ||
    (this->OutputPointsPrecision == DEFAULT_PRECISION && input->GetPoints() &&
      input->GetPoints()->GetDataType() == VTK_FLOAT);
  options.Strategy = static_cast<tritoquad::PairingStrategy>(this->PairingStrategy);
  options.FeatureAngle = this->FeatureAngle;
  options.MinimumQuality = this->MinimumQuality;
  options.RepairLeftovers = this->RepairLeftovers;
  options.Mode = static_cast<tritoquad::AllQuadMode>(this->AllQuadMode);
  options.Interior = static_cast<tritoquad::InteriorPoint>(this->InteriorPoint);
  options.SmoothingMode = static_cast<tritoquad::Smoothing>(this->Smoothing);
  options.SmoothingIterations = this->SmoothingIterations;
  return options;
}

//------------------------------------------------------------------------------
vtkDataArray* vtkTriangleToQuadFilter::GetRegionArray(vtkPolyData* input)
{
  // "None" is what ParaView's array chooser passes for no array.
  if (this->RegionArrayName.empty() || this->RegionArrayName == "None")
  {
    return nullptr;
  }
  vtkDataArray* regions = input->GetCellData()->GetArray(this->RegionArrayName.c_str());
  if (!regions)
  {
    vtkWarningMacro("Region array '" << this->RegionArrayName
                                     << "' is not a cell data array of the input: ignored.");
  }
  return regions;
}

//------------------------------------------------------------------------------
void vtkTriangleToQuadFilter::ReportInputProblems(vtkPolyData* input,
  const tritoquad::InputTriangles& triangles, const tritoquad::QuadMesh& mesh,
  vtkIdType unusedPoints)
{
  if (triangles.NumberOfDropped > 0)
  {
    vtkWarningMacro(<< triangles.NumberOfDropped
                    << " triangles with a repeated point id have no area and were dropped.");
  }
  if (triangles.Size() == 0)
  {
    vtkWarningMacro("The input has no triangles: its cells are passed through unchanged.");
  }
  if (mesh.NumberOfUnusableTriangles > 0)
  {
    vtkWarningMacro(<< mesh.NumberOfUnusableTriangles
                    << " triangles have zero area or non-finite coordinates: they are kept as "
                       "triangles and never joined nor divided.");
  }
  if (mesh.NumberOfNonManifoldEdges > 0)
  {
    vtkWarningMacro(
      << mesh.NumberOfNonManifoldEdges
      << " non-manifold edges (used by 3 or more triangles): they are never removed.");
  }
  if (mesh.NumberOfInconsistentEdges > 0)
  {
    vtkWarningMacro(<< mesh.NumberOfInconsistentEdges
                    << " edges join neighbours of opposite orientation: they are never removed. "
                       "vtkPolyDataNormals (Consistency on) can reorient an orientable input; a "
                       "non-orientable surface (a Moebius strip) always keeps some.");
  }
  // An unmerged soup (a raw STL) has almost only boundary edges, through coincident points.
  if (!this->MergePoints && 4 * mesh.NumberOfBoundaryEdges > mesh.NumberOfEdges)
  {
    const std::vector<vtkIdType> exact = tritoquad::MergeMapOf(input, 0.0);
    vtkIdType coincident = 0;
    for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
    {
      coincident += exact[i] != i ? 1 : 0;
    }
    if (coincident > 0)
    {
      vtkWarningMacro(<< coincident << " points coincide with another point and "
                      << mesh.NumberOfBoundaryEdges << " of " << mesh.NumberOfEdges
                      << " edges are boundary edges: this looks like an unmerged triangle soup, "
                         "whose triangles cannot be joined. Turn MergePoints on.");
    }
  }
  if (unusedPoints > 0)
  {
    vtkWarningMacro(<< unusedPoints << " points are used by no cell: they are kept unchanged.");
  }
  if (mesh.OptimalTooLarge && !mesh.OptimalUnavailable)
  {
    vtkWarningMacro("The Optimal strategy is limited to "
      << tritoquad::MaximumTrianglesForOptimal
      << " triangles (its exact weighted matching grows much faster than the mesh): the advancing "
         "front with the repair is used, which pairs as many triangles, though not with the best "
         "summed quality.");
  }
  if (mesh.WalksUndone)
  {
    vtkWarningMacro("Flip Walks changed the surface's boundary or manifold edges (the input's "
                    "triangles repeat or fold over each other): the walks are undone, and the "
                    "isolated triangles are divided as in Conforming mode.");
  }
  if (mesh.OptimalUnavailable)
  {
    vtkWarningMacro("The Optimal strategy needs LEMON, which this build lacks: the advancing "
                    "front is used instead.");
  }
  if (mesh.NumberOfCoincidentBoundaryEdges > 0)
  {
    vtkWarningMacro(<< mesh.NumberOfCoincidentBoundaryEdges
                    << " boundary edges of this rank's piece coincide with others of the same "
                       "piece (several pieces read by one rank, their shared points duplicated): "
                       "they are converted as boundary, and the union may have hanging nodes "
                       "there. Turn MergePoints on, or give each rank one piece.");
  }
  if (mesh.NumberOfUnresolvedQuads > 0)
  {
    vtkWarningMacro(<< mesh.NumberOfUnresolvedQuads
                    << " quads could not be made conforming (no path to another split quad or "
                       "to the boundary): their hanging nodes are marked in HangingNode.");
  }
}

//------------------------------------------------------------------------------
int vtkTriangleToQuadFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The steps hold their arrays in containers that throw when memory runs out: the conversion
  // then stops with an error and an empty output, instead of taking the application down. (In a
  // distributed run the other ranks then wait for this one in their next collective step.)
  try
  {
    // The large arrays' mappings are reused from step to step, and all given back on return.
    tritoquad::LargeBlockScope reuse;
    return this->Convert(inputVector, outputVector);
  }
  catch (const std::bad_alloc&)
  {
    vtkDataSet* input = vtkDataSet::GetData(inputVector[0]);
    vtkErrorMacro("Not enough memory to convert the input ("
      << (input ? input->GetNumberOfCells() : 0)
      << " cells; a conversion takes up to about 130 bytes per triangle beyond the input, 300 with "
         "Smoothing All Points): the output is empty.");
    if (vtkPolyData* output = vtkPolyData::GetData(outputVector))
    {
      output->Initialize();
    }
    this->StageSeconds.clear();
    return 0;
  }
}

//------------------------------------------------------------------------------
int vtkTriangleToQuadFilter::Convert(
  vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The input as polydata: an unstructured grid gives its surface cells.
  vtkDataSet* inputData = vtkDataSet::GetData(inputVector[0]);
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  vtkSmartPointer<vtkPolyData> input = vtkPolyData::SafeDownCast(inputData);
  if (auto* grid = vtkUnstructuredGrid::SafeDownCast(inputData))
  {
    vtkIdType skipped = 0;
    input = tritoquad::SurfaceCells(grid, skipped);
    if (skipped > 0)
    {
      vtkWarningMacro(<< skipped
                      << " cells of the unstructured grid are not linear surface cells (3D or "
                         "higher-order cells): they were skipped.");
    }
  }
  // A piece of a distributed surface (more than one piece, more than one process): the ranks
  // convert together, and every rank must go through the same collective steps, whatever its
  // piece holds.
  const int pieces = outputVector->GetInformationObject(0)->Get(
    vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES());
  std::unique_ptr<tritoquad::VTKCommunicator> comm;
  if (this->Controller && this->Controller->GetNumberOfProcesses() > 1 && pieces > 1)
  {
    comm.reset(new tritoquad::VTKCommunicator(this->Controller));
  }
  if (!input || !output)
  {
    vtkErrorMacro("The input must be vtkPolyData or vtkUnstructuredGrid.");
    if (!comm)
    {
      return 0;
    }
    input = vtkSmartPointer<vtkPolyData>::New(); // an empty piece, to take part
  }
  this->StageSeconds.clear();
  this->StageStart = vtkTimerLog::GetUniversalTime();
  // Point ids outside the points (a writer's or a reader's error): every step reads through the
  // ids, so such an input is not converted. (The same pass counts the unused points.)
  tritoquad::PointIdReport pointIds = tritoquad::CheckPointIds(input);
  if (pointIds.CellsWithInvalidIds > 0)
  {
    vtkErrorMacro(<< pointIds.CellsWithInvalidIds << " cells of the input use point ids outside 0.."
                  << input->GetNumberOfPoints() - 1
                  << " (the input's points): the input is invalid, and the output is empty.");
    if (!comm)
    {
      return 0;
    }
    input = vtkSmartPointer<vtkPolyData>::New(); // an empty piece, to take part
  }
  // Point or cell data arrays shorter than the points or cells would come out empty, in an output
  // that VTK's filters then read beyond their ends: they are left out.
  std::string shortArrays;
  input = tritoquad::WithoutShortArrays(input, shortArrays);
  if (!shortArrays.empty())
  {
    vtkWarningMacro("The input has arrays with fewer tuples than it has points or cells, left out "
                    "of the output: "
      << shortArrays << ".");
  }
  // Ghost cells belong to another piece: whoever holds that piece converts them.
  tritoquad::LargeVector<vtkIdType> kept;
  const vtkPolyData* withGhosts = input;
  input = tritoquad::WithoutGhostCells(input, kept);
  if (input != withGhosts)
  {
    pointIds = tritoquad::CheckPointIds(input); // (the unused points of the piece left)
  }
  bool empty = input->GetNumberOfCells() == 0 || input->GetNumberOfPoints() == 0;
  if (empty && !comm) // (a rank of a distributed run may well have nothing)
  {
    vtkWarningMacro("Empty input (" << input->GetNumberOfPoints() << " points, "
                                    << input->GetNumberOfCells()
                                    << " cells): the output is empty.");
    return 1;
  }

  // The triangles (with coincident points merged on request), their coordinates as doubles, and
  // their region labels.
  tritoquad::VTKInput collected;
  const double mergeTolerance =
    this->MergePoints ? this->MergeTolerance * input->GetLength() : -1.0;
  if (!empty)
  {
    tritoquad::CollectInput(input, mergeTolerance, this->GetRegionArray(input), collected);
  }
  // A piece of a distributed surface: originId and originRank, per cell of the piece, the input
  // cell (and rank) it stands for (cells may be handed over between ranks, below).
  tritoquad::LargeVector<vtkIdType> originId;
  tritoquad::LargeVector<int> originRank;
  if (comm)
  {
    if (kept.empty())
    {
      originId.resize(input->GetNumberOfCells());
      std::iota(originId.begin(), originId.end(), vtkIdType(0));
    }
    else
    {
      originId = kept;
    }
    originRank.assign(originId.size(), comm->GetRank());
  }
  const double collectSeconds = vtkTimerLog::GetUniversalTime() - this->StageStart;

  // The method: stages 1 and 2 (80% of the progress), then the output.
  FilterProgress progress(this, 0.0, 0.8);
  tritoquad::Options options = this->GetConversionOptions(input);
  options.Distributed = comm.get();
  options.HandOverSeamEars = comm != nullptr;
  tritoquad::QuadMesh mesh =
    tritoquad::Convert(empty ? tritoquad::TriangleMesh() : collected.Mesh(), options, &progress);
  double handOverSeconds = 0.0;
  if (mesh.HandOverEars)
  {
    // The cuts left isolated triangles along the seams: the ears of the cuts are handed to the
    // ranks across, where they pair, and the pieces converted again (every rank takes part).
    const double start = vtkTimerLog::GetUniversalTime();
    input = tritoquad::MoveSeamEars(this->Controller, input, collected.Triangles,
      mesh.EarDestinations, mesh.PieceBoundaryPoints, originId, originRank);
    pointIds = tritoquad::CheckPointIds(input);
    empty = input->GetNumberOfCells() == 0 || input->GetNumberOfPoints() == 0;
    collected = tritoquad::VTKInput();
    if (!empty)
    {
      tritoquad::CollectInput(input, mergeTolerance, this->GetRegionArray(input), collected);
    }
    options = this->GetConversionOptions(input);
    options.Distributed = comm.get();
    handOverSeconds = vtkTimerLog::GetUniversalTime() - start;
    for (double step : mesh.StepSeconds)
    {
      handOverSeconds += step;
    }
    mesh =
      tritoquad::Convert(empty ? tritoquad::TriangleMesh() : collected.Mesh(), options, &progress);
  }
  if (mesh.TooLarge)
  {
    vtkErrorMacro("The input has " << collected.Triangles.Size()
                                   << " triangles: this filter converts at most "
                                   << tritoquad::MaximumNumberOfTriangles
                                   << " in one piece (split it, for instance with "
                                      "RedistributeDataSet under MPI). The output is empty.");
    return 0;
  }
  if (empty)
  {
    if (!mesh.Aborted)
    {
      tritoquad::AddGlobalPointIds(*comm, input, 0, mesh, output); // (nothing, collectively)
    }
    return 1;
  }
  this->ReportInputProblems(input, collected.Triangles, mesh, pointIds.UnusedPoints);
  if (mesh.Aborted)
  {
    return 1; // the output stays empty
  }
  this->StageSeconds = mesh.StepSeconds;
  this->StageSeconds[0] += collectSeconds + handOverSeconds;
  this->StageStart = vtkTimerLog::GetUniversalTime();

  tritoquad::AddOutputPoints(input, collected.Points, mesh, this->OutputPointsPrecision, output);
  const vtkIdType spoiled =
    tritoquad::CountQuadsSpoiledByRounding(mesh, input->GetNumberOfPoints(), output);
  if (spoiled > 0)
  {
    vtkWarningMacro(<< spoiled
                    << " output quads are flat or inverted once their points are stored in "
                       "single precision (input triangles smaller than the rounding of their "
                       "coordinates; in double precision they are valid): set "
                       "OutputPointsPrecision to double precision, or turn MergePoints on to "
                       "merge such points.");
  }
  if (comm)
  {
    tritoquad::AddGlobalPointIds(*comm, input, input->GetNumberOfPoints(), mesh, output);
  }
  this->ReachedStage(0.9);
  const tritoquad::OutputCellCounts counts =
    tritoquad::AddOutputCells(input, collected.Triangles, mesh, output);
  // The ids of the input's cells (not of the piece's: without ghosts, with the ears received),
  // and in a distributed run the rank whose input that is.
  if (comm)
  {
    tritoquad::RestoreInputCellIds(originId, &originRank, output);
  }
  else if (!kept.empty())
  {
    tritoquad::RestoreInputCellIds(kept, nullptr, output);
  }
  this->ReachedStage(0.95);
  tritoquad::AddSummary(input, collected.Triangles.Size(), mesh, counts, output);
  if (comm)
  {
    tritoquad::AddSeamSummary(mesh, output);
  }
  if (this->ComputeQuality)
  {
    tritoquad::AddQualityArrays(output);
  }
  this->ReachedStage(1.0);
  tritoquad::AddStageSeconds(this->StageSeconds, output);
  return 1;
}

//------------------------------------------------------------------------------
void vtkTriangleToQuadFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "PairingStrategy: " << this->PairingStrategy << "\n";
  os << indent << "FeatureAngle: " << this->FeatureAngle << "\n";
  os << indent << "MinimumQuality: " << this->MinimumQuality << "\n";
  os << indent << "RegionArrayName: " << this->RegionArrayName << "\n";
  os << indent << "RepairLeftovers: " << (this->RepairLeftovers ? "On" : "Off") << "\n";
  os << indent << "AllQuadMode: " << this->AllQuadMode << "\n";
  os << indent << "InteriorPoint: " << this->InteriorPoint << "\n";
  os << indent << "Smoothing: " << this->Smoothing << "\n";
  os << indent << "SmoothingIterations: " << this->SmoothingIterations << "\n";
  os << indent << "OutputPointsPrecision: " << this->OutputPointsPrecision << "\n";
  os << indent << "ComputeQuality: " << (this->ComputeQuality ? "On" : "Off") << "\n";
  os << indent << "MergePoints: " << (this->MergePoints ? "On" : "Off") << "\n";
  os << indent << "MergeTolerance: " << this->MergeTolerance << "\n";
}
