// Prints a digest of vtkTriangleToQuadFilter's output for every mode on every sample mesh and on
// the benchmark meshes: one line per run with the counts and a hash of the points, the cells, and
// the point, cell and field data (every array, by name and value; the per-step timings excepted).
// Two builds whose digests are equal give the same output. Not a test: identity_check.sh runs it
// on two revisions of the tree and compares.
//
//   tritoquad_identity [large]     (large: also the million-triangle benchmark meshes)
#include "TestHelpers.h" // the sample and benchmark meshes
#include "vtkTriangleToQuadFilter.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace
{
// FNV-1a over bytes.
struct Hash
{
  std::uint64_t Value = 1469598103934665603ULL;
  void Bytes(const void* data, size_t size)
  {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i)
    {
      this->Value = (this->Value ^ p[i]) * 1099511628211ULL;
    }
  }
  void Double(double x) { this->Bytes(&x, sizeof(x)); }
  void Id(vtkIdType x)
  {
    const std::int64_t v = x;
    this->Bytes(&v, sizeof(v));
  }
  void Text(const char* s) { this->Bytes(s, s ? std::strlen(s) : 0); }
};

void HashCells(Hash& hash, vtkCellArray* cells)
{
  vtkIdType npts;
  const vtkIdType* pts;
  hash.Id(cells->GetNumberOfCells());
  for (cells->InitTraversal(); cells->GetNextCell(npts, pts);)
  {
    hash.Id(npts);
    for (vtkIdType i = 0; i < npts; ++i)
    {
      hash.Id(pts[i]);
    }
  }
}

void HashArrays(Hash& hash, vtkFieldData* data)
{
  for (int a = 0; a < data->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* array = data->GetArray(a);
    if (!array ||
      std::strcmp(array->GetName() ? array->GetName() : "", "TriToQuadStageSeconds") == 0)
    {
      continue; // timings differ from run to run
    }
    hash.Text(array->GetName());
    hash.Id(array->GetDataType());
    hash.Id(array->GetNumberOfComponents());
    hash.Id(array->GetNumberOfTuples());
    for (vtkIdType t = 0; t < array->GetNumberOfTuples(); ++t)
    {
      for (int c = 0; c < array->GetNumberOfComponents(); ++c)
      {
        hash.Double(array->GetComponent(t, c));
      }
    }
  }
}

void PrintDigest(const std::string& name, const std::string& options, vtkPolyData* out)
{
  Hash points, cells, pointData, cellData, fieldData;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double x[3];
    out->GetPoint(i, x);
    points.Double(x[0]);
    points.Double(x[1]);
    points.Double(x[2]);
  }
  if (out->GetPoints())
  {
    points.Id(out->GetPoints()->GetDataType());
  }
  for (vtkCellArray* c : { out->GetVerts(), out->GetLines(), out->GetPolys(), out->GetStrips() })
  {
    HashCells(cells, c);
  }
  HashArrays(pointData, out->GetPointData());
  HashArrays(cellData, out->GetCellData());
  HashArrays(fieldData, out->GetFieldData());
  std::printf("%-28s %-44s points %8lld cells %8lld | %016llx %016llx %016llx %016llx %016llx\n",
    name.c_str(), options.c_str(), static_cast<long long>(out->GetNumberOfPoints()),
    static_cast<long long>(out->GetNumberOfCells()), static_cast<unsigned long long>(points.Value),
    static_cast<unsigned long long>(cells.Value), static_cast<unsigned long long>(pointData.Value),
    static_cast<unsigned long long>(cellData.Value),
    static_cast<unsigned long long>(fieldData.Value));
  std::fflush(stdout);
}

// A mesh with what the VTK face must carry: float points, point and cell data, a region array,
// vertices, lines, a strip, a quad and a polygon passed through.
vtkSmartPointer<vtkPolyData> MixedMesh()
{
  vtkSmartPointer<vtkPolyData> grid = tqtest::JitteredGrid(2000, true);
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->DeepCopy(grid->GetPoints());
  mesh->SetPoints(points);
  const vtkIdType np = points->GetNumberOfPoints();
  vtkNew<vtkCellArray> verts, lines, polys, strips;
  const vtkIdType vert[1] = { 0 };
  verts->InsertNextCell(1, vert);
  const vtkIdType line[2] = { 0, 1 };
  lines->InsertNextCell(2, line);
  polys->DeepCopy(grid->GetPolys());
  const vtkIdType quad[4] = { 0, 1, 2, 3 };
  polys->InsertNextCell(4, quad);
  const vtkIdType strip[5] = { np - 1, np - 2, np - 3, np - 4, np - 5 };
  strips->InsertNextCell(5, strip);
  mesh->SetVerts(verts);
  mesh->SetLines(lines);
  mesh->SetPolys(polys);
  mesh->SetStrips(strips);
  vtkNew<vtkDoubleArray> temperature;
  temperature->SetName("Temperature");
  temperature->SetNumberOfComponents(2);
  for (vtkIdType i = 0; i < np; ++i)
  {
    double x[3];
    points->GetPoint(i, x);
    temperature->InsertNextTuple2(x[0] + 2 * x[1], x[2] - x[0]);
  }
  mesh->GetPointData()->AddArray(temperature);
  vtkNew<vtkIntArray> material;
  material->SetName("Material");
  vtkNew<vtkFloatArray> pressure;
  pressure->SetName("Pressure");
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    material->InsertNextValue(c % 97 < 60 ? 1 : 2);
    pressure->InsertNextValue(static_cast<float>(0.25 * c));
  }
  mesh->GetCellData()->AddArray(material);
  mesh->GetCellData()->AddArray(pressure);
  return mesh;
}

struct Run
{
  int Strategy, Mode, Interior;
  bool Repair;
  double FeatureAngle, MinimumQuality;
  const char* Region;
  bool Quality;
};

std::string Describe(const Run& r)
{
  const char* strategies[] = { "front", "greedy", "optimal" };
  const char* modes[] = { "keep", "conforming", "hanging", "subdivide" };
  char text[160];
  std::snprintf(text, sizeof(text), "%s%s %s %s fa%g mq%g%s%s", strategies[r.Strategy],
    r.Repair ? "+repair" : "", modes[r.Mode], r.Interior ? "centroid" : "incenter", r.FeatureAngle,
    r.MinimumQuality, r.Region ? " region" : "", r.Quality ? " quality" : "");
  return text;
}

void Convert(const std::string& name, vtkPolyData* input, const Run& r)
{
  vtkNew<vtkTriangleToQuadFilter> filter;
  filter->SetInputData(input);
  filter->SetPairingStrategy(r.Strategy);
  filter->SetRepairLeftovers(r.Repair);
  filter->SetAllQuadMode(r.Mode);
  filter->SetInteriorPoint(r.Interior);
  filter->SetFeatureAngle(r.FeatureAngle);
  filter->SetMinimumQuality(r.MinimumQuality);
  filter->SetRegionArrayName(r.Region ? r.Region : "");
  filter->SetComputeQuality(r.Quality);
  filter->Update();
  PrintDigest(name, Describe(r), filter->GetOutput());
}

// Every combination of strategy, repair, mode and interior point; then the other options.
void AllRuns(const std::string& name, vtkPolyData* input, bool full)
{
  for (int strategy = 0; strategy < 3; ++strategy)
  {
    for (int repair = 0; repair < 2; ++repair)
    {
      if (strategy == 2 && repair == 0)
      {
        continue; // the optimal pairing has nothing to repair
      }
      for (int mode = 0; mode < 4; ++mode)
      {
        for (int interior = 0; interior < (full ? 2 : 1); ++interior)
        {
          Convert(
            name, input, { strategy, mode, interior, repair != 0, 30.0, 0.0, nullptr, false });
        }
      }
    }
  }
  if (full)
  {
    Convert(name, input, { 0, 1, 0, true, 10.0, 0.0, nullptr, false });
    Convert(name, input, { 0, 1, 0, true, 30.0, 0.4, nullptr, false });
    Convert(name, input, { 1, 3, 1, true, 60.0, 0.2, nullptr, true });
    Convert(name, input, { 0, 1, 0, true, 30.0, 0.0, nullptr, true });
  }
}
} // namespace

int main(int argc, char* argv[])
{
  vtkObject::GlobalWarningDisplayOff(); // the runs on bad input warn: only the digests matter
  const bool large = argc > 1 && std::string(argv[1]) == "large";
  for (const char* sample : { "hemisphere_uniform.vtp", "hemisphere_scattered.vtp", "torus.vtp" })
  {
    AllRuns(sample, tqtest::ReadData(sample), true);
  }
  AllRuns("delaunay_10k", tqtest::PlanarDelaunay(5000, 7), true);
  AllRuns("cube_12", tqtest::TriangulatedCube(12), true);
  AllRuns("cylinder_40", tqtest::TriangulatedCylinder(40), true);
  vtkSmartPointer<vtkPolyData> mixed = MixedMesh();
  AllRuns("mixed_float_attributes", mixed, true);
  Convert("mixed_float_attributes", mixed, { 0, 1, 0, true, 30.0, 0.0, "Material", true });
  Convert("mixed_float_attributes", mixed, { 2, 1, 1, true, 30.0, 0.0, "Material", false });
  AllRuns("grid_planar_200k", tqtest::JitteredGrid(200000, false), false);
  AllRuns("grid_curved_200k", tqtest::JitteredGrid(200000, true), false);
  if (large)
  {
    for (bool curved : { false, true })
    {
      vtkSmartPointer<vtkPolyData> grid = tqtest::JitteredGrid(1000000, curved);
      const std::string name = curved ? "grid_curved_1M" : "grid_planar_1M";
      for (int mode = 0; mode < 4; ++mode)
      {
        Convert(name, grid, { 0, mode, 0, true, 30.0, 0.0, nullptr, false });
      }
    }
  }
  return 0;
}
