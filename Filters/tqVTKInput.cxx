#include "tqVTKInput.h"

#include "tqMemory.h" // AssignLarge

#include "vtkAbstractArray.h"
#include "vtkArrayDispatch.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDataArrayRange.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkStaticPointLocator.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cstdint>

namespace tritoquad
{

//------------------------------------------------------------------------------
void InputTriangles::Add(vtkIdType a, vtkIdType b, vtkIdType c, vtkIdType cellId)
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

namespace
{
// The triangles: polygons of 3 points, and the triangles of strips.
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

} // namespace

//------------------------------------------------------------------------------
void CopyPoints(const double* from, vtkIdType count, vtkDataArray* to)
{
  using Dispatcher = vtkArrayDispatch::DispatchByValueType<vtkArrayDispatch::Reals>;
  if (!Dispatcher::Execute(to, PointCopier(), from, count))
  {
    PointCopier()(to, from, count);
  }
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkPolyData> SurfaceCells(vtkUnstructuredGrid* grid, vtkIdType& skipped)
{
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(grid->GetPoints());
  poly->GetPointData()->ShallowCopy(grid->GetPointData());
  poly->GetFieldData()->ShallowCopy(grid->GetFieldData());
  vtkNew<vtkCellArray> cells[4]; // verts, lines, polys, strips
  LargeVector<vtkIdType> sources[4];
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

//------------------------------------------------------------------------------
PointIdReport CheckPointIds(vtkPolyData* input)
{
  // (A negative id, taken as unsigned, is out of range too: one comparison per id.)
  const vtkIdType numberOfPoints = input->GetNumberOfPoints();
  auto outOfRange = [numberOfPoints](vtkIdType id)
  { return static_cast<std::uint64_t>(id) >= static_cast<std::uint64_t>(numberOfPoints); };
  PointIdReport report;
  LargeVector<unsigned char> used;
  AssignLarge<unsigned char>(used, numberOfPoints, 0);
  for (vtkCellArray* cells :
    { input->GetVerts(), input->GetLines(), input->GetPolys(), input->GetStrips() })
  {
    // The connectivity is stored as 64-bit or 32-bit ids: read it through plain pointers.
    auto scan = [&](const auto* ids, const auto* offsets)
    {
      bool any = false;
      for (vtkIdType i = 0; i < cells->GetNumberOfConnectivityIds(); ++i)
      {
        const auto id = static_cast<vtkIdType>(ids[i]);
        if (outOfRange(id))
        {
          any = true;
        }
        else
        {
          used[id] = 1;
        }
      }
      for (vtkIdType c = 0; any && c < cells->GetNumberOfCells(); ++c)
      {
        for (vtkIdType k = offsets[c]; k < offsets[c + 1]; ++k)
        {
          if (outOfRange(static_cast<vtkIdType>(ids[k])))
          {
            ++report.CellsWithInvalidIds;
            break;
          }
        }
      }
    };
    if (cells->IsStorage64Bit())
    {
      scan(
        cells->GetConnectivityArray64()->GetPointer(0), cells->GetOffsetsArray64()->GetPointer(0));
    }
    else
    {
      scan(
        cells->GetConnectivityArray32()->GetPointer(0), cells->GetOffsetsArray32()->GetPointer(0));
    }
  }
  if (report.CellsWithInvalidIds == 0)
  {
    report.UnusedPoints = static_cast<vtkIdType>(std::count(used.begin(), used.end(), 0));
  }
  return report;
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkPolyData> WithoutShortArrays(vtkPolyData* input, std::string& dropped)
{
  dropped.clear();
  vtkSmartPointer<vtkPolyData> result = input;
  for (const bool points : { true, false })
  {
    const vtkIdType needed = points ? input->GetNumberOfPoints() : input->GetNumberOfCells();
    vtkDataSetAttributes* data =
      points ? static_cast<vtkDataSetAttributes*>(input->GetPointData()) : input->GetCellData();
    std::vector<int> shortOnes;
    for (int i = 0; i < data->GetNumberOfArrays(); ++i)
    {
      vtkAbstractArray* array = data->GetAbstractArray(i);
      if (array->GetNumberOfTuples() < needed)
      {
        shortOnes.push_back(i);
        dropped += std::string(dropped.empty() ? "" : ", ") + (points ? "point" : "cell") +
          " data '" + (array->GetName() ? array->GetName() : "") + "' (" +
          std::to_string(array->GetNumberOfTuples()) + " tuples for " + std::to_string(needed) +
          ")";
      }
    }
    if (shortOnes.empty())
    {
      continue;
    }
    if (result == input)
    {
      result = vtkSmartPointer<vtkPolyData>::New();
      result->ShallowCopy(input); // (its attributes hold the same arrays, in the same order)
    }
    vtkDataSetAttributes* own =
      points ? static_cast<vtkDataSetAttributes*>(result->GetPointData()) : result->GetCellData();
    for (auto i = shortOnes.rbegin(); i != shortOnes.rend(); ++i)
    {
      own->RemoveArray(*i);
    }
  }
  return result;
}

//------------------------------------------------------------------------------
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

//------------------------------------------------------------------------------
TriangleMesh VTKInput::Mesh() const
{
  TriangleMesh mesh;
  mesh.Points = this->Points;
  mesh.NumberOfPoints = this->NumberOfPoints;
  mesh.Triangles = this->Triangles.Tris();
  mesh.NumberOfTriangles = this->Triangles.Size();
  mesh.RegionLabels = this->RegionLabels.empty() ? nullptr : this->RegionLabels.data();
  mesh.PinnedPoints = this->PinnedPoints.empty() ? nullptr : this->PinnedPoints.data();
  return mesh;
}

//------------------------------------------------------------------------------
void CollectInput(
  vtkPolyData* input, double mergeTolerance, vtkDataArray* regions, VTKInput& collected)
{
  // The triangles, with coincident points merged on request.
  if (mergeTolerance >= 0.0)
  {
    collected.MergeMap = MergeMapOf(input, mergeTolerance);
    collected.Triangles.MergeMap = collected.MergeMap.data();
  }
  CollectTriangles(input, collected.Triangles);
  // Coordinates in double precision: double points are used in place, others converted.
  collected.NumberOfPoints = input->GetNumberOfPoints();
  auto* doublePoints = vtkDoubleArray::FastDownCast(input->GetPoints()->GetData());
  if (doublePoints && doublePoints->GetNumberOfComponents() == 3)
  {
    collected.Points = doublePoints->GetPointer(0);
  }
  else
  {
    AssignLarge(collected.ConvertedPoints, 3 * collected.NumberOfPoints, 0.0);
    CopyPoints(input->GetPoints()->GetData(), collected.ConvertedPoints.data());
    collected.Points = collected.ConvertedPoints.data();
  }
  // Points that other cells share: the quality stage must not move them.
  if (input->GetNumberOfVerts() + input->GetNumberOfLines() > 0 ||
    !collected.Triangles.OtherPolys.empty())
  {
    collected.PinnedPoints.assign(collected.NumberOfPoints, 0);
    auto pin = [&](vtkCellArray* cells)
    {
      vtkIdType count;
      const vtkIdType* ids;
      for (cells->InitTraversal(); cells->GetNextCell(count, ids);)
      {
        for (vtkIdType i = 0; i < count; ++i)
        {
          collected.PinnedPoints[ids[i]] = 1;
        }
      }
    };
    pin(input->GetVerts());
    pin(input->GetLines());
    vtkNew<vtkIdList> ids;
    for (vtkIdType cell : collected.Triangles.OtherPolys)
    {
      input->GetCellPoints(cell, ids);
      for (vtkIdType i = 0; i < ids->GetNumberOfIds(); ++i)
      {
        collected.PinnedPoints[ids->GetId(i)] = 1;
      }
    }
  }
  // Region labels, per triangle.
  if (regions)
  {
    const vtkIdType n = collected.Triangles.Size();
    collected.RegionLabels.resize(n);
    for (vtkIdType t = 0; t < n; ++t)
    {
      collected.RegionLabels[t] = regions->GetComponent(collected.Triangles.CellOf(t), 0);
    }
  }
}

} // namespace tritoquad
