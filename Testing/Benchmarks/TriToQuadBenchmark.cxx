// Prints, for each sample mesh, pairing strategy and all-quad mode: output quads, leftover
// triangles, quads per input triangle, minimum and mean quad quality (Gmsh's eta and
// vtkMeshQuality's scaled Jacobian), and the time of the conversion call. Not a test: it only
// prints figures.
//
//   tritoquad_benchmark [DATA_DIR]
#include "vtkTriangleToQuadFilter.h"

#include "TestHelpers.h" // PlanarDelaunay

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkNew.h"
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

struct Quality
{
  double MinEta = 1.0, MeanEta = 0.0, MinJacobian = 1.0, MeanJacobian = 0.0;
};

// Quad quality from the filter's own quality arrays (QuadQuality is NaN on non-quads).
Quality MeasureQuads(vtkPolyData* mesh)
{
  Quality q;
  vtkDataArray* eta = mesh->GetCellData()->GetArray("QuadQuality");
  vtkDataArray* jacobian = mesh->GetCellData()->GetArray("ScaledJacobian");
  vtkIdType quads = 0;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    if (mesh->GetCellType(c) == VTK_QUAD)
    {
      q.MinEta = std::min(q.MinEta, eta->GetTuple1(c));
      q.MeanEta += eta->GetTuple1(c);
      q.MinJacobian = std::min(q.MinJacobian, jacobian->GetTuple1(c));
      q.MeanJacobian += jacobian->GetTuple1(c);
      ++quads;
    }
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
    { "torus", Read(data + "/torus.vtp") }, { "delaunay_10k", tqtest::PlanarDelaunay(5000, 42) },
    { "delaunay_100k", tqtest::PlanarDelaunay(50000, 42) } };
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
    int Smoothing;
  };
  constexpr int newPoints = vtkTriangleToQuadFilter::NEW_POINTS;
  const Mode modes[] = { { "keep triangles", vtkTriangleToQuadFilter::KEEP_TRIANGLES, 0,
                           newPoints },
    { "keep triangles/all points", vtkTriangleToQuadFilter::KEEP_TRIANGLES, 0,
      vtkTriangleToQuadFilter::ALL_POINTS },
    { "conforming", vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::INCENTER,
      newPoints },
    { "conforming/smoothing off", vtkTriangleToQuadFilter::CONFORMING,
      vtkTriangleToQuadFilter::INCENTER, vtkTriangleToQuadFilter::SMOOTHING_OFF },
    { "conforming/all points", vtkTriangleToQuadFilter::CONFORMING,
      vtkTriangleToQuadFilter::INCENTER, vtkTriangleToQuadFilter::ALL_POINTS },
    { "conforming/centroid", vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::CENTROID,
      newPoints },
    { "hanging nodes", vtkTriangleToQuadFilter::HANGING_NODES, 0, newPoints },
    { "subdivide all", vtkTriangleToQuadFilter::SUBDIVIDE_ALL, 0, newPoints } };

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
        filter->SetSmoothing(mode.Smoothing);
        vtkNew<vtkTimerLog> timer;
        timer->StartTimer();
        filter->Update();
        timer->StopTimer();
        // Quality from a second, untimed run with the quality arrays on.
        filter->ComputeQualityOn();
        filter->Update();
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
