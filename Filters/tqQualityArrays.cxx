#include "tqQualityArrays.h"

#include "tqGeometry.h" // FaceScore

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkMath.h"
#include "vtkMeshQuality.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkQuad.h"
#include "vtkSMPThreadLocalObject.h"
#include "vtkSMPTools.h"
#include "vtkTriangle.h"

#include <algorithm>
#include <cmath>

namespace tritoquad
{

//------------------------------------------------------------------------------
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
  // Each face's corners straight from the connectivity into a quad or triangle of the thread
  // (cells are vertices and lines, then polygons: vtkPolyData::GetCell would do the same copy
  // through a generic cell, at several times the cost).
  const vtkIdType polyBase = output->GetNumberOfVerts() + output->GetNumberOfLines();
  vtkCellArray* polys = output->GetPolys();
  vtkPoints* points = output->GetPoints();
  vtkSMPThreadLocalObject<vtkQuad> localQuads;
  vtkSMPThreadLocalObject<vtkTriangle> localTriangles;
  vtkSMPThreadLocalObject<vtkIdList> localIds;
  vtkSMPTools::For(0, n,
    [&](vtkIdType begin, vtkIdType end)
    {
      vtkQuad* quad = localQuads.Local();
      vtkTriangle* triangle = localTriangles.Local();
      vtkIdList* cellIds = localIds.Local();
      const double nan = vtkMath::Nan();
      for (vtkIdType c = begin; c < end; ++c)
      {
        vtkCell* cell = nullptr;
        if (c >= polyBase)
        {
          polys->GetCellAtId(c - polyBase, cellIds);
          const vtkIdType size = cellIds->GetNumberOfIds();
          cell = size == 4 ? static_cast<vtkCell*>(quad)
                           : (size == 3 ? static_cast<vtkCell*>(triangle) : nullptr);
          for (vtkIdType i = 0; cell && i < size; ++i)
          {
            cell->GetPoints()->SetPoint(i, points->GetPoint(cellIds->GetId(i)));
          }
        }
        double values[5] = { nan, nan, nan, nan, nan };
        if (cell == quad)
        {
          double p[4][3];
          for (int i = 0; i < 4; ++i)
          {
            cell->GetPoints()->GetPoint(i, p[i]);
          }
          // eta as the quality stage scores it, without the input's normals nor the folds.
          const double* corners[4] = { p[0], p[1], p[2], p[3] };
          const double noReference[3] = { 0.0, 0.0, 0.0 };
          values[0] = std::max(0.0, FaceScore(4, corners, noReference, -1.0));
          values[1] = vtkMeshQuality::QuadScaledJacobian(cell);
          values[2] = vtkMeshQuality::QuadAspectRatio(cell);
          values[3] = vtkMeshQuality::QuadMinAngle(cell);
          values[4] = vtkMeshQuality::QuadMaxAngle(cell);
        }
        else if (cell == triangle)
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

} // namespace tritoquad
