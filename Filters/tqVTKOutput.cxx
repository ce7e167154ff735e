#include "tqVTKOutput.h"

#include "tqGeometry.h" // EvaluatePoint, FaceScore
#include "tqMemory.h"   // AllocateLarge, FreeLarge

#include "vtkAlgorithm.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedCharArray.h"

namespace tritoquad
{
namespace
{
template <typename T>
void AddFieldValue(vtkFieldData* fd, const char* name, T value)
{
  vtkNew<vtkIdTypeArray> array;
  array->SetName(name);
  array->InsertNextValue(static_cast<vtkIdType>(value));
  fd->AddArray(array);
}

// Gives `array` the `values` values at `data`, AllocateLarge's memory, for VTK to free with
// FreeLarge.
void HandOverLarge(vtkDataArray* array, void* data, vtkIdType values)
{
  array->SetVoidArray(data, values, 0, vtkAbstractArray::VTK_DATA_ARRAY_USER_DEFINED);
  array->SetArrayFreeFunction(FreeLarge);
}
} // namespace

//------------------------------------------------------------------------------
void AllocateTuples(vtkDataArray* array, vtkIdType tuples)
{
  const vtkIdType values = tuples * array->GetNumberOfComponents();
  HandOverLarge(array, AllocateLarge(values * array->GetDataTypeSize()), values);
}

//------------------------------------------------------------------------------
void AddOutputPoints(vtkPolyData* input, const double* coords, const QuadMesh& mesh, int precision,
  vtkPolyData* output)
{
  // New points are weighted sums of input points, and so is their point data.
  const vtkIdType numberOfPoints = input->GetNumberOfPoints();
  const vtkIdType numberOfNewPoints = static_cast<vtkIdType>(mesh.NewPoints.size());
  const vtkIdType totalPoints = numberOfPoints + numberOfNewPoints;
  const int inputType = input->GetPoints()->GetDataType();
  const bool changed = numberOfNewPoints > 0 || !mesh.MovedInputPoints.empty();
  // The default precision is the input's, except that integer coordinates cannot hold the
  // midpoints and interior points: added or moved points make those outputs double.
  const bool real = inputType == VTK_FLOAT || inputType == VTK_DOUBLE;
  const int type = precision == vtkAlgorithm::DEFAULT_PRECISION
    ? (real || !changed ? inputType : VTK_DOUBLE)
    : precision == vtkAlgorithm::SINGLE_PRECISION ? VTK_FLOAT
                                                  : VTK_DOUBLE;
  // Without new or moved points, in the input's precision (a quad-dominant output), the output
  // points are the input's, shared as VTK's filters pass points on: copied, they took 0.010-0.012
  // s of a million-triangle conversion and 24 bytes per point.
  vtkSmartPointer<vtkPoints> points = input->GetPoints();
  if (changed || type != inputType)
  {
    points = vtkSmartPointer<vtkPoints>::New();
    points->SetDataType(type);
    AllocateTuples(points->GetData(), totalPoints); // (3 components)
    CopyPoints(coords, numberOfPoints, points->GetData());
  }
  vtkPointData* inPD = input->GetPointData();
  vtkPointData* outPD = output->GetPointData();
  outPD->InterpolateAllocate(inPD, totalPoints);
  // The input points' data in one call (a copy per array), not a call per point: with no array
  // to copy, the calls alone took the 0.010 s of the points step at a million triangles.
  if (numberOfPoints > 0)
  {
    outPD->CopyData(inPD, vtkIdType(0), numberOfPoints, vtkIdType(0));
  }
  vtkNew<vtkIdList> ids;
  auto place = [&](vtkIdType id, const NewPoint& np)
  {
    double x[3];
    EvaluatePoint(np, coords, x);
    ids->SetNumberOfIds(np.NumberOfIds);
    for (int j = 0; j < np.NumberOfIds; ++j)
    {
      ids->SetId(j, np.Ids[j]);
    }
    points->SetPoint(id, x);
    outPD->InterpolatePoint(inPD, id, ids, const_cast<double*>(np.Weights));
  };
  for (vtkIdType k = 0; k < numberOfNewPoints; ++k)
  {
    place(numberOfPoints + k, mesh.NewPoints[k]);
  }
  // Input points the quality stage moved: where they went, their point data interpolated there.
  for (const MovedPoint& moved : mesh.MovedInputPoints)
  {
    place(moved.Id, moved.Place);
  }
  output->SetPoints(points);
  vtkNew<vtkUnsignedCharArray> hanging;
  hanging->SetName("HangingNode");
  hanging->SetNumberOfValues(totalPoints);
  for (vtkIdType i = 0; i < totalPoints; ++i)
  {
    hanging->SetValue(i, i < numberOfPoints ? 0 : mesh.Hanging[i - numberOfPoints]);
  }
  outPD->AddArray(hanging);
}

//------------------------------------------------------------------------------
vtkIdType CountQuadsSpoiledByRounding(
  const QuadMesh& mesh, vtkIdType numberOfInputPoints, vtkPolyData* output)
{
  if (output->GetPoints()->GetDataType() != VTK_FLOAT)
  {
    return 0;
  }
  if (mesh.NewPoints.empty() && mesh.MovedInputPoints.empty())
  {
    return 0; // every corner where the input has it
  }
  std::vector<unsigned char> moved(numberOfInputPoints, 0);
  for (const MovedPoint& p : mesh.MovedInputPoints)
  {
    moved[p.Id] = 1;
  }
  // Only the quads with a new or moved corner are read (on most meshes a few percent of them),
  // through the float array itself rather than a virtual call per point.
  vtkFloatArray* coords = vtkFloatArray::SafeDownCast(output->GetPoints()->GetData());
  if (!coords)
  {
    return 0;
  }
  const float* xyz = coords->GetPointer(0);
  vtkIdType spoiled = 0;
  const double noReference[3] = { 0.0, 0.0, 0.0 };
  const bool anyMoved = !mesh.MovedInputPoints.empty();
  for (vtkIdType c = 0; c < mesh.GetNumberOfCells(); ++c)
  {
    // (A cell with only input corners is read only when input points moved.)
    const vtkIdType begin = mesh.Offsets[c];
    if (mesh.Offsets[c + 1] - begin != 4 ||
      (!anyMoved && HasInputCornersOnly(static_cast<CellOrigin>(mesh.Origin[c]))))
    {
      continue;
    }
    const vtkIdType ids[4] = { mesh.Connectivity[begin], mesh.Connectivity[begin + 1],
      mesh.Connectivity[begin + 2], mesh.Connectivity[begin + 3] };
    bool changed = false;
    for (int i = 0; i < 4; ++i)
    {
      changed = changed || ids[i] >= numberOfInputPoints || moved[ids[i]];
    }
    if (!changed)
    {
      continue;
    }
    double x[4][3];
    for (int i = 0; i < 4; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        x[i][k] = xyz[3 * ids[i] + k];
      }
    }
    const double* corners[4] = { x[0], x[1], x[2], x[3] };
    spoiled += FaceScore(4, corners, noReference, -1.0) < 0.0 ? 1 : 0;
  }
  return spoiled;
}

//------------------------------------------------------------------------------
OutputCellCounts AddOutputCells(
  vtkPolyData* input, const InputTriangles& triangles, QuadMesh& mesh, vtkPolyData* output)
{
  output->SetVerts(input->GetVerts());
  output->SetLines(input->GetLines());
  const vtkIdType numberOfVertsAndLines = input->GetNumberOfVerts() + input->GetNumberOfLines();
  const vtkIdType numberOfConverted = mesh.GetNumberOfCells();
  const vtkIdType numberOfOther = static_cast<vtkIdType>(triangles.OtherPolys.size());
  const vtkIdType numberOfCells = numberOfVertsAndLines + numberOfConverted + numberOfOther;

  // The cells' arrays are handed over as they are (AllocateLarge's memory).
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  HandOverLarge(offsets, mesh.Offsets.release(), numberOfConverted + 1);
  const vtkIdType numberOfCorners = static_cast<vtkIdType>(mesh.Connectivity.size());
  if (numberOfCorners > 0)
  {
    HandOverLarge(connectivity, mesh.Connectivity.release(), numberOfCorners);
  }
  // Counted now: passing other polygons through below may reallocate the arrays.
  OutputCellCounts counts;
  counts.PassedThrough = numberOfVertsAndLines + numberOfOther;
  const vtkIdType* cellOffsets = offsets->GetPointer(0);
  for (vtkIdType i = 0; i < numberOfConverted; ++i)
  {
    const vtkIdType size = cellOffsets[i + 1] - cellOffsets[i];
    counts.Quads += size == 4 ? 1 : 0;
    counts.KeptTriangles += size == 3 ? 1 : 0;
  }
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, connectivity);
  vtkIdType npts;
  const vtkIdType* pts;
  for (vtkIdType cellId : triangles.OtherPolys)
  {
    input->GetCellPoints(cellId, npts, pts);
    polys->InsertNextCell(npts, pts);
  }
  output->SetPolys(polys);

  vtkCellData* inCD = input->GetCellData();
  vtkCellData* outCD = output->GetCellData();
  outCD->CopyAllocate(inCD, numberOfCells);
  // The three arrays of every output in huge pages (AllocateTuples): a million-cell output's id
  // arrays are just above 4 MiB, and from VTK's allocation, in 4 KiB pages that trap on their
  // first write here, they took 0.010-0.016 s of the "cells" step on the speed benchmark's grid.
  vtkNew<vtkIdTypeArray> originalIds, pairedIds;
  vtkNew<vtkUnsignedCharArray> origin;
  originalIds->SetName("vtkOriginalCellIds");
  pairedIds->SetName("vtkPairedCellIds");
  origin->SetName("TriToQuadOrigin");
  AllocateTuples(originalIds, numberOfCells);
  AllocateTuples(pairedIds, numberOfCells);
  AllocateTuples(origin, numberOfCells);
  // Each output cell's input cell (its parent), its partner and its origin.
  vtkIdType* parentOf = originalIds->GetPointer(0);
  vtkIdType* partnerOf = pairedIds->GetPointer(0);
  unsigned char* originOf = origin->GetPointer(0);
  auto setCell = [&](vtkIdType outId, vtkIdType parent, vtkIdType partner, unsigned char what)
  {
    parentOf[outId] = parent;
    partnerOf[outId] = partner;
    originOf[outId] = what;
  };
  for (vtkIdType i = 0; i < numberOfVertsAndLines; ++i)
  {
    setCell(i, i, -1, PassedThrough);
  }
  for (vtkIdType i = 0; i < numberOfConverted; ++i)
  {
    const vtkIdType partner = mesh.Partner[i];
    setCell(numberOfVertsAndLines + i, triangles.CellOf(mesh.Parent[i]),
      partner < 0 ? -1 : triangles.CellOf(partner), mesh.Origin[i]);
  }
  for (vtkIdType i = 0; i < numberOfOther; ++i)
  {
    setCell(
      numberOfVertsAndLines + numberOfConverted + i, triangles.OtherPolys[i], -1, PassedThrough);
  }
  // Each cell's data from its parent cell: one gather per array through the parents (VTK's
  // CopyData with an id list), not a CopyData call per cell (on Gmsh's million-triangle frontal
  // square with vtkPolyDataNormals' cell normals, the "cells" step took 0.043-0.048 s that way, and
  // 0.016-0.025 s now). Nothing to do when there is none.
  if (outCD->GetNumberOfArrays() > 0 && numberOfCells > 0)
  {
    vtkNew<vtkIdList> parents;
    parents->SetArray(parentOf, numberOfCells, /*save*/ true); // (still originalIds' memory)
    outCD->CopyData(inCD, parents.Get(), vtkIdType(0));
    parents->Release();
  }
  outCD->AddArray(originalIds);
  outCD->AddArray(pairedIds);
  outCD->AddArray(origin);
  return counts;
}

//------------------------------------------------------------------------------
void AddSummary(vtkPolyData* input, vtkIdType numberOfTriangles, const QuadMesh& mesh,
  const OutputCellCounts& counts, vtkPolyData* output)
{
  vtkFieldData* fd = output->GetFieldData();
  fd->PassData(input->GetFieldData());
  AddFieldValue(fd, "InputTriangles", numberOfTriangles);
  AddFieldValue(fd, "JoinedPairs", mesh.NumberOfPairs);
  AddFieldValue(fd, "UndonePairs", mesh.NumberOfUndonePairs);
  AddFieldValue(fd, "FlipWalks", mesh.NumberOfWalks);
  AddFieldValue(fd, "WalkedQuads", mesh.NumberOfWalkedQuads);
  AddFieldValue(fd, "OutputQuads", counts.Quads);
  AddFieldValue(fd, "KeptTriangles", counts.KeptTriangles);
  AddFieldValue(fd, "DividedTriangles", mesh.NumberOfDividedTriangles);
  AddFieldValue(fd, "SplitQuads", mesh.NumberOfSplitQuads);
  AddFieldValue(fd, "AddedPoints", static_cast<vtkIdType>(mesh.NewPoints.size()));
  AddFieldValue(fd, "HangingNodes", mesh.NumberOfHangingNodes);
  AddFieldValue(fd, "BoundaryPointsAdded", mesh.NumberOfBoundaryPoints);
  AddFieldValue(fd, "PassedThroughCells", counts.PassedThrough);
  // Stage 3: the quads' eta before and after it (over all output quads), and what moved.
  const SmoothingReport& smoothing = mesh.Smoothing;
  if (smoothing.Iterations > 0)
  {
    vtkNew<vtkDoubleArray> quality;
    quality->SetName("SmoothingQuadQuality");
    quality->SetNumberOfComponents(4);
    quality->SetComponentName(0, "MeanBefore");
    quality->SetComponentName(1, "MinimumBefore");
    quality->SetComponentName(2, "MeanAfter");
    quality->SetComponentName(3, "MinimumAfter");
    const double values[4] = { smoothing.MeanBefore, smoothing.MinimumBefore, smoothing.MeanAfter,
      smoothing.MinimumAfter };
    quality->InsertNextTuple(values);
    fd->AddArray(quality);
    AddFieldValue(fd, "SmoothingMovedPoints", smoothing.MovedPoints);
    AddFieldValue(fd, "SmoothingPasses", smoothing.Iterations);
    AddFieldValue(fd, "SmoothingGroupSteps", smoothing.GroupSteps);
    AddFieldValue(fd, "InvalidQuadsBefore", smoothing.InvalidBefore);
    AddFieldValue(fd, "InvalidQuadsAfter", smoothing.InvalidAfter);
  }
}

//------------------------------------------------------------------------------
void AddStageSeconds(const std::vector<double>& seconds, vtkPolyData* output)
{
  const char* names[] = { "input", "topology", "candidates", "pairing", "repair", "stage2",
    "smoothing", "locality", "points", "cells", "summary" };
  vtkNew<vtkDoubleArray> array;
  array->SetName("TriToQuadStageSeconds");
  array->SetNumberOfComponents(static_cast<int>(seconds.size()));
  for (size_t k = 0; k < seconds.size() && k < sizeof(names) / sizeof(names[0]); ++k)
  {
    array->SetComponentName(static_cast<vtkIdType>(k), names[k]);
  }
  array->InsertNextTuple(seconds.data());
  output->GetFieldData()->AddArray(array);
}

} // namespace tritoquad
