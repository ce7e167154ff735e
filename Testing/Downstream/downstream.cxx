// Converts a triangulated sphere with the installed vtkTriangleToQuadFilter and checks that
// the default (conforming) output has only quads and every input point.
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkSphereSource.h"
#include "vtkTriangleToQuadFilter.h"

#include <iostream>

int main()
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(32);
  sphere->SetPhiResolution(16);
  vtkNew<vtkTriangleToQuadFilter> filter;
  filter->SetInputConnection(sphere->GetOutputPort());
  filter->Update();
  vtkPolyData* out = filter->GetOutput();
  vtkIdType quads = 0, others = 0;
  for (vtkIdType i = 0; i < out->GetNumberOfCells(); ++i)
  {
    (out->GetCellType(i) == VTK_QUAD ? quads : others) += 1;
  }
  std::cout << "downstream: " << sphere->GetOutput()->GetNumberOfCells() << " triangles -> "
            << quads << " quads, " << others << " other cells\n";
  const bool ok = quads > 0 && others == 0 &&
    out->GetNumberOfPoints() >= sphere->GetOutput()->GetNumberOfPoints();
  return ok ? 0 : 1;
}
