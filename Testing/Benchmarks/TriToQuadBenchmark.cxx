// Prints, for each sample mesh, pairing strategy and all-quad mode: output quads, leftover
// triangles, quads per input triangle, minimum and mean quad quality (Gmsh's eta and
// vtkMeshQuality's scaled Jacobian), and the time of the conversion call. Not a test: it only
// prints figures.
//
//   tritoquad_benchmark [DATA_DIR]
#include "vtkTriangleToQuadFilter.h"

#include "tqPairing.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDelaunay2D.h"
#include "vtkMeshQuality.h"
#include "vtkMinimalStandardRandomSequence.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkTimerLog.h"
#include "vtkXMLPolyDataReader.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace
{
vtkSmartPointer<vtkPolyData> Read(const std::string& path)
{
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader->GetOutput();
}

vtkSmartPointer<vtkPolyData> PlanarDelaunay(int numberOfPoints)
{
  vtkNew<vtkMinimalStandardRandomSequence> random;
  random->SetSeed(42);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int i = 0; i < numberOfPoints; ++i)
  {
    const double x = random->GetNextValue();
    const double y = random->GetNextValue();
    points->InsertNextPoint(x, y, 0.0);
  }
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(points);
  vtkNew<vtkDelaunay2D> delaunay;
  delaunay->SetInputData(cloud);
  delaunay->Update();
  return delaunay->GetOutput();
}

struct Quality
{
  double MinEta = 1.0, MeanEta = 0.0, MinJacobian = 1.0, MeanJacobian = 0.0;
};

Quality MeasureQuads(vtkPolyData* mesh)
{
  Quality q;
  vtkNew<vtkMeshQuality> quality;
  quality->SetInputData(mesh);
  quality->SetQuadQualityMeasureToScaledJacobian();
  quality->Update();
  vtkDataArray* jacobian = quality->GetOutput()->GetCellData()->GetArray("Quality");
  vtkIdType quads = 0;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    if (mesh->GetCellType(c) != VTK_QUAD)
    {
      continue;
    }
    vtkIdType npts;
    const vtkIdType* pts;
    mesh->GetCellPoints(c, npts, pts);
    double p[4][3], n[3] = { 0, 0, 0 };
    for (int i = 0; i < 4; ++i)
    {
      mesh->GetPoint(pts[i], p[i]);
    }
    // Newell normal of the quad.
    for (int i = 0; i < 4; ++i)
    {
      const double* a = p[i];
      const double* b = p[(i + 1) % 4];
      n[0] += (a[1] - b[1]) * (a[2] + b[2]);
      n[1] += (a[2] - b[2]) * (a[0] + b[0]);
      n[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    const double eta = std::max(0.0, tritoquad::QuadQuality(p[0], p[1], p[2], p[3], n));
    q.MinEta = std::min(q.MinEta, eta);
    q.MeanEta += eta;
    q.MinJacobian = std::min(q.MinJacobian, jacobian->GetTuple1(c));
    q.MeanJacobian += jacobian->GetTuple1(c);
    ++quads;
  }
  if (quads)
  {
    q.MeanEta /= quads;
    q.MeanJacobian /= quads;
  }
  return q;
}
} // namespace

int main(int argc, char* argv[])
{
  const std::string data = argc > 1 ? argv[1] : TRITOQUAD_DATA_DIR;
  struct Mesh
  {
    std::string Name;
    vtkSmartPointer<vtkPolyData> Data;
  };
  std::vector<Mesh> meshes = { { "hemisphere_uniform", Read(data + "/hemisphere_uniform.vtp") },
    { "hemisphere_scattered", Read(data + "/hemisphere_scattered.vtp") },
    { "torus", Read(data + "/torus.vtp") }, { "delaunay_10k", PlanarDelaunay(5000) },
    { "delaunay_100k", PlanarDelaunay(50000) } };
  struct Strategy
  {
    const char* Name;
    int Value;
    bool Repair;
  };
  const Strategy strategies[] = { { "front (paper)", vtkTriangleToQuadFilter::ADVANCING_FRONT,
                                    false },
    { "front+repair", vtkTriangleToQuadFilter::ADVANCING_FRONT, true },
    { "greedy+repair", vtkTriangleToQuadFilter::GREEDY, true },
    { "optimal (LEMON)", vtkTriangleToQuadFilter::OPTIMAL, false } };
  struct Mode
  {
    const char* Name;
    int Value;
    int Interior;
  };
  const Mode modes[] = { { "keep triangles", vtkTriangleToQuadFilter::KEEP_TRIANGLES, 0 },
    { "conforming", vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::INCENTER },
    { "conforming/centroid", vtkTriangleToQuadFilter::CONFORMING,
      vtkTriangleToQuadFilter::CENTROID },
    { "hanging nodes", vtkTriangleToQuadFilter::HANGING_NODES, 0 },
    { "subdivide all", vtkTriangleToQuadFilter::SUBDIVIDE_ALL, 0 } };

  std::printf("| mesh | triangles | strategy | mode | quads | triangles left | quads/triangle | "
              "eta min | eta mean | sJ min | sJ mean | time (ms) |\n");
  std::printf("|---|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Mesh& mesh : meshes)
  {
    const vtkIdType n = mesh.Data->GetNumberOfCells();
    for (const Strategy& strategy : strategies)
    {
      for (const Mode& mode : modes)
      {
        vtkNew<vtkTriangleToQuadFilter> filter;
        filter->SetInputData(mesh.Data);
        filter->SetPairingStrategy(strategy.Value);
        filter->SetRepairLeftovers(strategy.Repair);
        filter->SetAllQuadMode(mode.Value);
        filter->SetInteriorPoint(mode.Interior);
        vtkNew<vtkTimerLog> timer;
        timer->StartTimer();
        filter->Update();
        timer->StopTimer();
        vtkPolyData* out = filter->GetOutput();
        vtkIdType quads = 0, triangles = 0;
        for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
        {
          quads += out->GetCellType(c) == VTK_QUAD ? 1 : 0;
          triangles += out->GetCellType(c) == VTK_TRIANGLE ? 1 : 0;
        }
        const Quality q = MeasureQuads(out);
        std::printf(
          "| %s | %lld | %s | %s | %lld | %lld | %.3f | %.3f | %.3f | %.3f | %.3f | %.1f |\n",
          mesh.Name.c_str(), static_cast<long long>(n), strategy.Name, mode.Name,
          static_cast<long long>(quads), static_cast<long long>(triangles),
          static_cast<double>(quads) / n, q.MinEta, q.MeanEta, q.MinJacobian, q.MeanJacobian,
          1000.0 * timer->GetElapsedTime());
      }
    }
  }
  return 0;
}
