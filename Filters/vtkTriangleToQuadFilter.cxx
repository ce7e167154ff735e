#include "vtkTriangleToQuadFilter.h"

#include "tqAllQuad.h"
#include "tqMeshTopology.h"
#include "tqPairing.h"

#include "vtkArrayDispatch.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDataArrayRange.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkMeshQuality.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPThreadLocalObject.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkStaticPointLocator.h"
#include "vtkTimerLog.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <cmath>
#include <vector>

vtkStandardNewMacro(vtkTriangleToQuadFilter);

namespace
{
// The triangles of the input, with the input cell each came from. A mesh of triangles only, with
// 64-bit connectivity and nothing to merge or drop, is used in place (no copy).
struct InputTriangles
{
  std::vector<vtkIdType> Own; // 3 point ids per triangle, when not in place
  const vtkIdType* InPlace = nullptr;
  vtkIdType InPlaceCount = 0;
  vtkIdType CellBase = 0;            // in place: triangle t is input cell CellBase + t
  std::vector<vtkIdType> CellMap;    // otherwise: input cell id per triangle
  std::vector<vtkIdType> OtherPolys; // input cell ids of non-triangle polygons, passed through
  vtkIdType NumberOfDropped = 0;     // triangles with a repeated point id
  vtkIdType NumberOfStrips = 0;
  const vtkIdType* MergeMap = nullptr; // point -> the point it is merged with, or null

  const vtkIdType* Tris() const { return this->InPlace ? this->InPlace : this->Own.data(); }
  vtkIdType Size() const
  {
    return this->InPlace ? this->InPlaceCount : static_cast<vtkIdType>(this->CellMap.size());
  }
  vtkIdType CellOf(vtkIdType t) const
  {
    return this->InPlace ? this->CellBase + t : this->CellMap[t];
  }
  void Add(vtkIdType a, vtkIdType b, vtkIdType c, vtkIdType cellId)
  {
    if (this->MergeMap)
    {
      a = this->MergeMap[a];
      b = this->MergeMap[b];
      c = this->MergeMap[c];
    }
    if (a == b || b == c || c == a)
    {
      ++this->NumberOfDropped;
      return;
    }
    this->Own.insert(this->Own.end(), { a, b, c });
    this->CellMap.push_back(cellId);
  }
};

// Step 0a: collect the triangles (polygons of 3 points, and the triangles of strips).
void CollectTriangles(vtkPolyData* input, InputTriangles& triangles)
{
  const vtkIdType polyBase = input->GetNumberOfVerts() + input->GetNumberOfLines();
  vtkCellArray* polyArray = input->GetPolys();
  static_assert(sizeof(vtkTypeInt64) == sizeof(vtkIdType), "64-bit ids");
  if (!triangles.MergeMap && input->GetNumberOfStrips() == 0 && polyArray->GetNumberOfCells() > 0 &&
    polyArray->IsHomogeneous() == 3 && polyArray->IsStorage64Bit())
  {
    const vtkIdType count = polyArray->GetNumberOfCells();
    const vtkIdType* conn =
      reinterpret_cast<const vtkIdType*>(polyArray->GetConnectivityArray64()->GetPointer(0));
    bool repeated = false;
    for (vtkIdType t = 0; t < count && !repeated; ++t)
    {
      const vtkIdType* c = conn + 3 * t;
      repeated = c[0] == c[1] || c[1] == c[2] || c[2] == c[0];
    }
    if (!repeated)
    {
      triangles.InPlace = conn;
      triangles.InPlaceCount = count;
      triangles.CellBase = polyBase;
      return;
    }
  }
  vtkIdType npts;
  const vtkIdType* pts;
  auto polys = vtk::TakeSmartPointer(polyArray->NewIterator());
  for (polys->GoToFirstCell(); !polys->IsDoneWithTraversal(); polys->GoToNextCell())
  {
    polys->GetCurrentCell(npts, pts);
    const vtkIdType cellId = polyBase + polys->GetCurrentCellId();
    if (npts == 3)
    {
      triangles.Add(pts[0], pts[1], pts[2], cellId);
    }
    else
    {
      triangles.OtherPolys.push_back(cellId);
    }
  }
  // A strip's triangle i is (i, i+1, i+2), every other one reversed to keep the orientation.
  const vtkIdType stripBase = polyBase + input->GetNumberOfPolys();
  auto strips = vtk::TakeSmartPointer(input->GetStrips()->NewIterator());
  for (strips->GoToFirstCell(); !strips->IsDoneWithTraversal(); strips->GoToNextCell())
  {
    strips->GetCurrentCell(npts, pts);
    const vtkIdType cellId = stripBase + strips->GetCurrentCellId();
    ++triangles.NumberOfStrips;
    for (vtkIdType i = 0; i + 2 < npts; ++i)
    {
      if (i % 2 == 0)
      {
        triangles.Add(pts[i], pts[i + 1], pts[i + 2], cellId);
      }
      else
      {
        triangles.Add(pts[i + 1], pts[i], pts[i + 2], cellId);
      }
    }
  }
}

// Point coordinates between a VTK array (of any real type) and a flat array of doubles, through
// the typed values (no virtual call per point).
struct PointCopier
{
  template <typename ArrayT>
  void operator()(ArrayT* array, double* out) const
  {
    const auto values = vtk::DataArrayValueRange<3>(array);
    vtkSMPTools::For(0, static_cast<vtkIdType>(values.size()),
      [&](vtkIdType begin, vtkIdType end)
      {
        for (vtkIdType i = begin; i < end; ++i)
        {
          out[i] = static_cast<double>(values[i]);
        }
      });
  }
  template <typename ArrayT>
  void operator()(ArrayT* array, const double* in, vtkIdType count) const
  {
    auto values = vtk::DataArrayValueRange<3>(array);
    using ValueT = vtk::GetAPIType<ArrayT>;
    vtkSMPTools::For(0, 3 * count,
      [&](vtkIdType begin, vtkIdType end)
      {
        for (vtkIdType i = begin; i < end; ++i)
        {
          values[i] = static_cast<ValueT>(in[i]);
        }
      });
  }
};

void CopyPoints(vtkDataArray* from, double* to)
{
  using Dispatcher = vtkArrayDispatch::DispatchByValueType<vtkArrayDispatch::Reals>;
  if (!Dispatcher::Execute(from, PointCopier(), to))
  {
    PointCopier()(from, to); // other value types, through the generic API
  }
}

void CopyPoints(const double* from, vtkIdType count, vtkDataArray* to)
{
  using Dispatcher = vtkArrayDispatch::DispatchByValueType<vtkArrayDispatch::Reals>;
  if (!Dispatcher::Execute(to, PointCopier(), from, count))
  {
    PointCopier()(to, from, count);
  }
}

// Step 0b: a triangle is usable when its corners are finite and it has an area.
vtkIdType MarkUsableTriangles(
  const double* coords, const vtkIdType* tris, vtkIdType n, std::vector<unsigned char>& usable)
{
  usable.assign(n, 1);
  vtkSMPTools::For(0, n,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType t = begin; t < end; ++t)
      {
        const double* p[3] = { &coords[3 * tris[3 * t]], &coords[3 * tris[3 * t + 1]],
          &coords[3 * tris[3 * t + 2]] };
        double longest2 = 0.0;
        bool finite = true;
        for (int i = 0; i < 3; ++i)
        {
          finite =
            finite && std::isfinite(p[i][0]) && std::isfinite(p[i][1]) && std::isfinite(p[i][2]);
          longest2 = std::max(longest2, vtkMath::Distance2BetweenPoints(p[i], p[(i + 1) % 3]));
        }
        double normal[3];
        const double twiceArea = finite ? tritoquad::TriangleNormal(p[0], p[1], p[2], normal) : 0.0;
        usable[t] = finite && twiceArea > 1e-12 * longest2 ? 1 : 0;
      }
    });
  vtkIdType unusable = 0;
  for (unsigned char u : usable)
  {
    unusable += u ? 0 : 1;
  }
  return unusable;
}

// Step 0 for an unstructured grid: its surface cells as polydata (with their cell data, in
// polydata's cell order: vertices, lines, polygons, strips); other cells are counted, skipped.
vtkSmartPointer<vtkPolyData> SurfaceCells(vtkUnstructuredGrid* grid, vtkIdType& skipped)
{
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(grid->GetPoints());
  poly->GetPointData()->ShallowCopy(grid->GetPointData());
  poly->GetFieldData()->ShallowCopy(grid->GetFieldData());
  vtkNew<vtkCellArray> cells[4]; // verts, lines, polys, strips
  std::vector<vtkIdType> sources[4];
  vtkNew<vtkIdList> ids;
  skipped = 0;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    int kind = -1;
    switch (grid->GetCellType(c))
    {
      case VTK_VERTEX:
      case VTK_POLY_VERTEX:
        kind = 0;
        break;
      case VTK_LINE:
      case VTK_POLY_LINE:
        kind = 1;
        break;
      case VTK_TRIANGLE:
      case VTK_QUAD:
      case VTK_POLYGON:
      case VTK_PIXEL:
        kind = 2;
        break;
      case VTK_TRIANGLE_STRIP:
        kind = 3;
        break;
      default:
        ++skipped;
        continue;
    }
    grid->GetCellPoints(c, ids);
    if (grid->GetCellType(c) == VTK_PIXEL)
    {
      // A pixel's points run 0 1 3 2 around it.
      const vtkIdType p2 = ids->GetId(2);
      ids->SetId(2, ids->GetId(3));
      ids->SetId(3, p2);
    }
    cells[kind]->InsertNextCell(ids);
    sources[kind].push_back(c);
  }
  poly->SetVerts(cells[0]);
  poly->SetLines(cells[1]);
  poly->SetPolys(cells[2]);
  poly->SetStrips(cells[3]);
  vtkCellData* outCD = poly->GetCellData();
  outCD->CopyAllocate(grid->GetCellData(), poly->GetNumberOfCells());
  vtkIdType next = 0;
  for (const auto& kind : sources)
  {
    for (vtkIdType source : kind)
    {
      outCD->CopyData(grid->GetCellData(), source, next++);
    }
  }
  return poly;
}

// Points used by no cell (they are kept, unchanged).
vtkIdType CountUnusedPoints(vtkPolyData* input)
{
  std::vector<unsigned char> used(input->GetNumberOfPoints(), 0);
  for (vtkCellArray* cells :
    { input->GetVerts(), input->GetLines(), input->GetPolys(), input->GetStrips() })
  {
    // The connectivity is stored as 64-bit or 32-bit ids: read it through a plain pointer.
    auto mark = [&used](const auto* ids, vtkIdType count)
    {
      for (vtkIdType i = 0; i < count; ++i)
      {
        used[static_cast<vtkIdType>(ids[i])] = 1;
      }
    };
    if (cells->IsStorage64Bit())
    {
      vtkCellArray::ArrayType64* ids = cells->GetConnectivityArray64();
      mark(ids->GetPointer(0), ids->GetNumberOfValues());
    }
    else
    {
      vtkCellArray::ArrayType32* ids = cells->GetConnectivityArray32();
      mark(ids->GetPointer(0), ids->GetNumberOfValues());
    }
  }
  return static_cast<vtkIdType>(std::count(used.begin(), used.end(), 0));
}

// Merge map of the input points within tol (absolute); deterministic (point order).
std::vector<vtkIdType> MergeMapOf(vtkPolyData* input, double tol)
{
  vtkNew<vtkStaticPointLocator> locator;
  locator->SetDataSet(input);
  locator->SetTraversalOrder(vtkStaticPointLocator::POINT_ORDER);
  locator->BuildLocator();
  std::vector<vtkIdType> map(input->GetNumberOfPoints());
  locator->MergePoints(tol, map.data());
  return map;
}

// Maps a step's progress onto a range of the filter's progress, and its abort flag back.
class StepMonitor : public tritoquad::Monitor
{
public:
  StepMonitor(vtkAlgorithm* algorithm, double begin, double end)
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

// Step 8 (optional): per-cell quality arrays and their summary.
void AddQualityArrays(vtkPolyData* output)
{
  const vtkIdType n = output->GetNumberOfCells();
  const char* names[5] = { "QuadQuality", "ScaledJacobian", "AspectRatio", "MinimumAngle",
    "MaximumAngle" };
  vtkNew<vtkDoubleArray> arrays[5];
  for (int k = 0; k < 5; ++k)
  {
    arrays[k]->SetName(names[k]);
    arrays[k]->SetNumberOfValues(n);
  }
  output->BuildCells();
  vtkSMPThreadLocalObject<vtkGenericCell> cells;
  vtkSMPTools::For(0, n,
    [&](vtkIdType begin, vtkIdType end)
    {
      vtkGenericCell* cell = cells.Local();
      const double nan = vtkMath::Nan();
      for (vtkIdType c = begin; c < end; ++c)
      {
        output->GetCell(c, cell);
        double values[5] = { nan, nan, nan, nan, nan };
        if (cell->GetCellType() == VTK_QUAD)
        {
          double p[4][3], normal[3] = { 0, 0, 0 };
          for (int i = 0; i < 4; ++i)
          {
            cell->GetPoints()->GetPoint(i, p[i]);
          }
          for (int i = 0; i < 4; ++i) // Newell normal
          {
            const double* a = p[i];
            const double* b = p[(i + 1) % 4];
            normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
            normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
            normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
          }
          values[0] = std::max(0.0, tritoquad::QuadQuality(p[0], p[1], p[2], p[3], normal));
          values[1] = vtkMeshQuality::QuadScaledJacobian(cell);
          values[2] = vtkMeshQuality::QuadAspectRatio(cell);
          values[3] = vtkMeshQuality::QuadMinAngle(cell);
          values[4] = vtkMeshQuality::QuadMaxAngle(cell);
        }
        else if (cell->GetCellType() == VTK_TRIANGLE)
        {
          values[1] = vtkMeshQuality::TriangleScaledJacobian(cell);
          values[2] = vtkMeshQuality::TriangleAspectRatio(cell);
          values[3] = vtkMeshQuality::TriangleMinAngle(cell);
          values[4] = vtkMeshQuality::TriangleMaxAngle(cell);
        }
        for (int k = 0; k < 5; ++k)
        {
          arrays[k]->SetValue(c, values[k]);
        }
      }
    });
  double etaMin = VTK_DOUBLE_MAX, etaSum = 0.0, jacobianMin = VTK_DOUBLE_MAX;
  vtkIdType quads = 0, acceptable = 0;
  for (vtkIdType c = 0; c < n; ++c)
  {
    const double eta = arrays[0]->GetValue(c);
    if (std::isnan(eta))
    {
      continue;
    }
    ++quads;
    etaMin = std::min(etaMin, eta);
    etaSum += eta;
    jacobianMin = std::min(jacobianMin, arrays[1]->GetValue(c));
    acceptable += (arrays[1]->GetValue(c) >= 0.3 && arrays[3]->GetValue(c) >= 45.0 &&
                    arrays[4]->GetValue(c) <= 135.0)
      ? 1
      : 0;
  }
  for (auto& array : arrays)
  {
    output->GetCellData()->AddArray(array);
  }
  auto addDouble = [&](const char* name, double value)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->InsertNextValue(value);
    output->GetFieldData()->AddArray(a);
  };
  addDouble("QuadQualityMinimum", quads ? etaMin : vtkMath::Nan());
  addDouble("QuadQualityMean", quads ? etaSum / quads : vtkMath::Nan());
  addDouble("ScaledJacobianMinimum", quads ? jacobianMin : vtkMath::Nan());
  vtkNew<vtkIdTypeArray> a;
  a->SetName("AcceptableQuads");
  a->InsertNextValue(acceptable);
  output->GetFieldData()->AddArray(a);
}

template <typename T>
void AddFieldValue(vtkFieldData* fd, const char* name, T value)
{
  vtkNew<vtkIdTypeArray> array;
  array->SetName(name);
  array->InsertNextValue(static_cast<vtkIdType>(value));
  fd->AddArray(array);
}
} // namespace

//------------------------------------------------------------------------------
vtkTriangleToQuadFilter::vtkTriangleToQuadFilter() = default;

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
int vtkTriangleToQuadFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* inputData = vtkDataSet::GetData(inputVector[0]);
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  vtkSmartPointer<vtkPolyData> input = vtkPolyData::SafeDownCast(inputData);
  if (auto* grid = vtkUnstructuredGrid::SafeDownCast(inputData))
  {
    vtkIdType skipped = 0;
    input = SurfaceCells(grid, skipped);
    if (skipped > 0)
    {
      vtkWarningMacro(<< skipped
                      << " cells of the unstructured grid are not linear surface cells (3D or "
                         "higher-order cells): they were skipped.");
    }
  }
  if (!input || !output)
  {
    vtkErrorMacro("The input must be vtkPolyData or vtkUnstructuredGrid.");
    return 0;
  }
  this->StageSeconds.clear();
  this->StageStart = vtkTimerLog::GetUniversalTime();
  const vtkIdType numberOfPoints = input->GetNumberOfPoints();
  if (input->GetNumberOfCells() == 0 || numberOfPoints == 0)
  {
    vtkWarningMacro("Empty input (" << numberOfPoints << " points, " << input->GetNumberOfCells()
                                    << " cells): the output is empty.");
    return 1;
  }

  // Step 0: the triangles (with coincident points merged on request), their coordinates in
  // double precision, and which are usable.
  InputTriangles triangles;
  std::vector<vtkIdType> mergeMap;
  if (this->MergePoints)
  {
    mergeMap = MergeMapOf(input, this->MergeTolerance * input->GetLength());
    triangles.MergeMap = mergeMap.data();
  }
  CollectTriangles(input, triangles);
  const vtkIdType n = triangles.Size();
  if (triangles.NumberOfDropped > 0)
  {
    vtkWarningMacro(<< triangles.NumberOfDropped
                    << " triangles with a repeated point id have no area and were dropped.");
  }
  if (n == 0)
  {
    vtkWarningMacro("The input has no triangles: its cells are passed through unchanged.");
  }
  // Coordinates in double precision: double points are used in place, others converted.
  std::vector<double> converted;
  const double* coords = nullptr;
  auto* doublePoints = vtkDoubleArray::FastDownCast(input->GetPoints()->GetData());
  if (doublePoints && doublePoints->GetNumberOfComponents() == 3)
  {
    coords = doublePoints->GetPointer(0);
  }
  else
  {
    tritoquad::AssignLarge(converted, 3 * numberOfPoints, 0.0);
    CopyPoints(input->GetPoints()->GetData(), converted.data());
    coords = converted.data();
  }
  const vtkIdType* tris = triangles.Tris();
  std::vector<unsigned char> usable;
  const vtkIdType unusable = MarkUsableTriangles(coords, tris, n, usable);
  if (unusable > 0)
  {
    vtkWarningMacro(<< unusable
                    << " triangles have zero area or non-finite coordinates: they are kept as "
                       "triangles and never joined nor divided.");
  }
  if (!this->ReachedStage(0.1))
  {
    return 1;
  }

  // Step 1: edge topology.
  tritoquad::MeshTopology topology;
  // Edge ids are for stage 2's midpoints: a quad-dominant output needs the twins only.
  tritoquad::BuildMeshTopology(tris, n, topology, this->AllQuadMode != KEEP_TRIANGLES);
  if (topology.NumberOfNonManifoldEdges > 0)
  {
    vtkWarningMacro(
      << topology.NumberOfNonManifoldEdges
      << " non-manifold edges (used by 3 or more triangles): they are never removed.");
  }
  if (topology.NumberOfInconsistentEdges > 0)
  {
    vtkWarningMacro(<< topology.NumberOfInconsistentEdges
                    << " edges join neighbours of opposite orientation: they are never removed. "
                       "vtkPolyDataNormals (Consistency on) can reorient an orientable input; a "
                       "non-orientable surface (a Moebius strip) always keeps some.");
  }
  // An unmerged soup (a raw STL) has almost only boundary edges, through coincident points.
  if (!this->MergePoints && 4 * topology.NumberOfBoundaryEdges > topology.GetNumberOfEdges())
  {
    const std::vector<vtkIdType> exact = MergeMapOf(input, 0.0);
    vtkIdType coincident = 0;
    for (vtkIdType i = 0; i < numberOfPoints; ++i)
    {
      coincident += exact[i] != i ? 1 : 0;
    }
    if (coincident > 0)
    {
      vtkWarningMacro(<< coincident << " points coincide with another point and "
                      << topology.NumberOfBoundaryEdges << " of " << topology.GetNumberOfEdges()
                      << " edges are boundary edges: this looks like an unmerged triangle soup, "
                         "whose triangles cannot be joined. Turn MergePoints on.");
    }
  }
  const vtkIdType unusedPoints = CountUnusedPoints(input);
  if (unusedPoints > 0)
  {
    vtkWarningMacro(<< unusedPoints << " points are used by no cell: they are kept unchanged.");
  }
  if (!this->ReachedStage(0.25))
  {
    return 1; // aborted: the output stays empty
  }

  // Step 2: admissible pairs and their quality.
  std::vector<double> labels;
  tritoquad::PairingOptions pairing;
  pairing.FeatureAngle = this->FeatureAngle;
  pairing.MinimumQuality = this->MinimumQuality;
  pairing.Usable = usable.data();
  // "None" is what ParaView's array chooser passes for no array.
  if (!this->RegionArrayName.empty() && this->RegionArrayName != "None")
  {
    vtkDataArray* regions = input->GetCellData()->GetArray(this->RegionArrayName.c_str());
    if (!regions)
    {
      vtkWarningMacro("Region array '" << this->RegionArrayName
                                       << "' is not a cell data array of the input: ignored.");
    }
    else
    {
      labels.resize(n);
      for (vtkIdType t = 0; t < n; ++t)
      {
        labels[t] = regions->GetComponent(triangles.CellOf(t), 0);
      }
      pairing.RegionLabels = labels.data();
    }
  }
  std::vector<float> quality;
  tritoquad::ScoreCandidatePairs(coords, tris, topology, pairing, quality);
  if (!this->ReachedStage(0.4))
  {
    return 1; // aborted: the output stays empty
  }

  // Step 3: pairing, then repair of the isolated triangles.
  std::vector<vtkIdType> mate;
  StepMonitor pairingProgress(this, 0.4, 0.55);
  bool optimal = false;
  if (this->PairingStrategy == OPTIMAL)
  {
    optimal = tritoquad::HaveOptimalPairing();
    if (!optimal)
    {
      vtkWarningMacro("The Optimal strategy needs LEMON, which this build lacks: the advancing "
                      "front is used instead.");
    }
    else if (!tritoquad::PairOptimal(topology, quality, mate, &pairingProgress))
    {
      return 1; // aborted
    }
  }
  if (this->PairingStrategy == GREEDY)
  {
    tritoquad::PairGreedy(topology, quality, mate, &pairingProgress);
  }
  else if (!optimal)
  {
    tritoquad::PairByAdvancingFront(topology, quality, mate, &pairingProgress);
  }
  if (!this->ReachedStage(0.55))
  {
    return 1;
  }
  if (this->RepairLeftovers && !optimal) // an optimal pairing has nothing to repair
  {
    StepMonitor repairProgress(this, 0.55, 0.65);
    tritoquad::RepairLeftovers(topology, quality, mate, 4096, &repairProgress);
  }
  if (!this->ReachedStage(0.65))
  {
    return 1; // aborted: the output stays empty
  }

  // Step 4: stage 2 and the output cells.
  tritoquad::AllQuadOptions allQuad;
  allQuad.Mode = static_cast<tritoquad::AllQuadMode>(this->AllQuadMode);
  allQuad.Interior = static_cast<tritoquad::InteriorPoint>(this->InteriorPoint);
  allQuad.Usable = usable.data();
  tritoquad::AllQuadMesh mesh;
  StepMonitor allQuadProgress(this, 0.65, 0.8);
  std::vector<float>().swap(quality); // not needed any more: release before stage 2
  tritoquad::BuildAllQuadMesh(
    coords, numberOfPoints, tris, topology, mate, allQuad, mesh, &allQuadProgress);
  // The topology and the pairing are not needed any more: release them before the output.
  vtkIdType pairs = 0;
  for (vtkIdType t = 0; t < n; ++t)
  {
    pairs += mate[t] > t ? 1 : 0;
  }
  topology = tritoquad::MeshTopology();
  std::vector<vtkIdType>().swap(mate);
  std::vector<double>().swap(labels);
  if (mesh.NumberOfUnresolvedQuads > 0)
  {
    vtkWarningMacro(<< mesh.NumberOfUnresolvedQuads
                    << " quads could not be made conforming (no path to another split quad or "
                       "to the boundary): their hanging nodes are marked in HangingNode.");
  }
  if (!this->ReachedStage(0.8))
  {
    return 1; // aborted: the output stays empty
  }

  // Step 5: output points and point data; new points are weighted sums of input points.
  const vtkIdType numberOfNewPoints = static_cast<vtkIdType>(mesh.NewPoints.size());
  const vtkIdType totalPoints = numberOfPoints + numberOfNewPoints;
  vtkNew<vtkPoints> points;
  if (this->OutputPointsPrecision == vtkAlgorithm::DEFAULT_PRECISION)
  {
    points->SetDataType(input->GetPoints()->GetDataType());
  }
  else
  {
    points->SetDataType(
      this->OutputPointsPrecision == vtkAlgorithm::SINGLE_PRECISION ? VTK_FLOAT : VTK_DOUBLE);
  }
  points->SetNumberOfPoints(totalPoints);
  tritoquad::PrepareForWriting(
    points->GetData()->GetVoidPointer(0), totalPoints * 3 * points->GetData()->GetDataTypeSize());
  CopyPoints(coords, numberOfPoints, points->GetData());
  vtkPointData* inPD = input->GetPointData();
  vtkPointData* outPD = output->GetPointData();
  outPD->InterpolateAllocate(inPD, totalPoints);
  for (vtkIdType i = 0; i < numberOfPoints; ++i)
  {
    outPD->CopyData(inPD, i, i);
  }
  vtkNew<vtkIdList> ids;
  for (vtkIdType k = 0; k < numberOfNewPoints; ++k)
  {
    const tritoquad::NewPoint& np = mesh.NewPoints[k];
    double x[3] = { 0.0, 0.0, 0.0 };
    ids->SetNumberOfIds(np.NumberOfIds);
    for (int j = 0; j < np.NumberOfIds; ++j)
    {
      ids->SetId(j, np.Ids[j]);
      for (int c = 0; c < 3; ++c)
      {
        x[c] += np.Weights[j] * coords[3 * np.Ids[j] + c];
      }
    }
    points->SetPoint(numberOfPoints + k, x);
    outPD->InterpolatePoint(inPD, numberOfPoints + k, ids, const_cast<double*>(np.Weights));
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

  this->ReachedStage(0.9);

  // Step 6: output cells: verts and lines unchanged, then the converted surface, then the other
  // polygons. Every cell copies the cell data of its parent input cell.
  output->SetVerts(input->GetVerts());
  output->SetLines(input->GetLines());
  const vtkIdType numberOfVertsAndLines = input->GetNumberOfVerts() + input->GetNumberOfLines();
  const vtkIdType numberOfConverted = mesh.GetNumberOfCells();
  const vtkIdType numberOfOther = static_cast<vtkIdType>(triangles.OtherPolys.size());
  const vtkIdType numberOfCells = numberOfVertsAndLines + numberOfConverted + numberOfOther;

  // The cells' arrays are handed over as they are (malloc'd memory, freed by VTK).
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetArray(
    mesh.Offsets.release(), numberOfConverted + 1, 0, vtkAbstractArray::VTK_DATA_ARRAY_FREE);
  const vtkIdType numberOfCorners = static_cast<vtkIdType>(mesh.Connectivity.size());
  if (numberOfCorners > 0)
  {
    connectivity->SetArray(
      mesh.Connectivity.release(), numberOfCorners, 0, vtkAbstractArray::VTK_DATA_ARRAY_FREE);
  }
  // Counted now: passing other polygons through below may reallocate the arrays.
  vtkIdType quads = 0, keptTriangles = 0;
  const vtkIdType* cellOffsets = offsets->GetPointer(0);
  for (vtkIdType i = 0; i < numberOfConverted; ++i)
  {
    const vtkIdType size = cellOffsets[i + 1] - cellOffsets[i];
    quads += size == 4 ? 1 : 0;
    keptTriangles += size == 3 ? 1 : 0;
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
  vtkNew<vtkIdTypeArray> originalIds, pairedIds;
  originalIds->SetName("vtkOriginalCellIds");
  originalIds->SetNumberOfValues(numberOfCells);
  pairedIds->SetName("vtkPairedCellIds");
  pairedIds->SetNumberOfValues(numberOfCells);
  vtkNew<vtkUnsignedCharArray> origin;
  origin->SetName("TriToQuadOrigin");
  origin->SetNumberOfValues(numberOfCells);
  auto setCell = [&](vtkIdType outId, vtkIdType parent, vtkIdType partner, unsigned char what)
  {
    outCD->CopyData(inCD, parent, outId);
    originalIds->SetValue(outId, parent);
    pairedIds->SetValue(outId, partner);
    origin->SetValue(outId, what);
  };
  for (vtkIdType i = 0; i < numberOfVertsAndLines; ++i)
  {
    setCell(i, i, -1, tritoquad::PassedThrough);
  }
  for (vtkIdType i = 0; i < numberOfConverted; ++i)
  {
    const vtkIdType partner = mesh.Partner[i];
    setCell(numberOfVertsAndLines + i, triangles.CellOf(mesh.Parent[i]),
      partner < 0 ? -1 : triangles.CellOf(partner), mesh.Origin[i]);
  }
  for (vtkIdType i = 0; i < numberOfOther; ++i)
  {
    setCell(numberOfVertsAndLines + numberOfConverted + i, triangles.OtherPolys[i], -1,
      tritoquad::PassedThrough);
  }
  outCD->AddArray(originalIds);
  outCD->AddArray(pairedIds);
  outCD->AddArray(origin);

  this->ReachedStage(0.95);

  // Step 7: the summary.
  vtkFieldData* fd = output->GetFieldData();
  fd->PassData(input->GetFieldData());
  AddFieldValue(fd, "InputTriangles", n);
  AddFieldValue(fd, "JoinedPairs", pairs);
  AddFieldValue(fd, "OutputQuads", quads);
  AddFieldValue(fd, "KeptTriangles", keptTriangles);
  AddFieldValue(fd, "DividedTriangles", mesh.NumberOfDividedTriangles);
  AddFieldValue(fd, "SplitQuads", mesh.NumberOfSplitQuads);
  AddFieldValue(fd, "AddedPoints", numberOfNewPoints);
  AddFieldValue(fd, "HangingNodes", mesh.NumberOfHangingNodes);
  AddFieldValue(fd, "BoundaryPointsAdded", mesh.NumberOfBoundaryPoints);
  AddFieldValue(fd, "PassedThroughCells", numberOfVertsAndLines + numberOfOther);
  if (this->ComputeQuality)
  {
    AddQualityArrays(output);
  }
  // Wall time of each step, for benchmarks and for users wondering where the time goes.
  this->ReachedStage(1.0);
  const char* stageNames[] = { "input", "topology", "candidates", "pairing", "repair", "stage2",
    "points", "cells", "summary" };
  vtkNew<vtkDoubleArray> seconds;
  seconds->SetName("TriToQuadStageSeconds");
  seconds->SetNumberOfComponents(static_cast<int>(this->StageSeconds.size()));
  for (size_t k = 0; k < this->StageSeconds.size() && k < 9; ++k)
  {
    seconds->SetComponentName(static_cast<vtkIdType>(k), stageNames[k]);
  }
  seconds->InsertNextTuple(this->StageSeconds.data());
  fd->AddArray(seconds);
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
  os << indent << "OutputPointsPrecision: " << this->OutputPointsPrecision << "\n";
  os << indent << "ComputeQuality: " << (this->ComputeQuality ? "On" : "Off") << "\n";
  os << indent << "MergePoints: " << (this->MergePoints ? "On" : "Off") << "\n";
  os << indent << "MergeTolerance: " << this->MergeTolerance << "\n";
}
