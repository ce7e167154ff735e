// Real data in, nothing lost out: attributes, mixed cells, unstructured grids, composite data and
// bad input (each with its message, a well-defined output, and the usable area accounted for).
#include "TestHelpers.h"

#include "tqGeometry.h"
#include "tqOptions.h"

#include "vtkAppendFilter.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkMath.h"
#include "vtkMeshQuality.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkSTLReader.h"
#include "vtkTetra.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtkXMLUnstructuredGridWriter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>

#if defined(__linux__)
#include <sys/resource.h> // getrlimit, setrlimit
#include <unistd.h>       // sysconf
#endif
#if defined(__GLIBC__)
#include <malloc.h> // mallinfo2, malloc_trim
#endif

using namespace tqtest;

namespace
{
// Collects the warnings and errors an algorithm emits.
class MessageObserver : public vtkCommand
{
public:
  static MessageObserver* New() { return new MessageObserver; }
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    (event == vtkCommand::ErrorEvent ? this->Errors : this->Warnings) +=
      std::string(static_cast<const char*>(data)) + "\n";
  }
  std::string Warnings, Errors;
};

struct Observed
{
  vtkSmartPointer<vtkPolyData> Output;
  std::string Warnings, Errors;
};

Observed ConvertObserved(
  vtkDataObject* input, const std::function<void(vtkTriangleToQuadFilter*)>& configure = nullptr)
{
  vtkNew<vtkTriangleToQuadFilter> filter;
  vtkNew<MessageObserver> observer;
  filter->AddObserver(vtkCommand::WarningEvent, observer);
  filter->AddObserver(vtkCommand::ErrorEvent, observer);
  filter->SetInputData(input);
  if (configure)
  {
    configure(filter);
  }
  filter->Update();
  Observed run;
  run.Output = vtkSmartPointer<vtkPolyData>::New();
  run.Output->ShallowCopy(filter->GetOutput());
  run.Warnings = observer->Warnings;
  run.Errors = observer->Errors;
  return run;
}

// Area of the input's usable (finite, non-degenerate) triangles and other polygons.
double UsableArea(vtkPolyData* mesh)
{
  double area = 0.0;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    if (mesh->GetCellType(c) != VTK_TRIANGLE && mesh->GetCellType(c) != VTK_QUAD &&
      mesh->GetCellType(c) != VTK_POLYGON)
    {
      continue;
    }
    vtkIdType npts;
    const vtkIdType* pts;
    mesh->GetCellPoints(c, npts, pts);
    double p0[3], p1[3], p2[3], n[3];
    mesh->GetPoint(pts[0], p0);
    for (vtkIdType i = 1; i + 1 < npts; ++i)
    {
      mesh->GetPoint(pts[i], p1);
      mesh->GetPoint(pts[i + 1], p2);
      const double a = 0.5 * tritoquad::TriangleNormal(p0, p1, p2, n);
      area += std::isfinite(a) ? a : 0.0;
    }
  }
  return area;
}

bool Contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}

double Linear(const double* x)
{
  return 2.0 * x[0] - 3.0 * x[1] + 0.5 * x[2] + 1.0;
}

// A sample STL of OpenCASCADE (Debian package occt-misc), and an STL read, or null when the file
// is missing.
std::string OpenCascadeSample(const std::string& name)
{
  return "/usr/share/opencascade/data/stl/" + name;
}

vtkSmartPointer<vtkPolyData> ReadSTL(const std::string& path)
{
  if (!std::ifstream(path))
  {
    return nullptr;
  }
  vtkNew<vtkSTLReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkSmartPointer<vtkPolyData> mesh = reader->GetOutput();
  return mesh;
}
} // namespace

TEST(BadInput, EmptyInputWarnsAndGivesAnEmptyOutput)
{
  vtkNew<vtkPolyData> empty;
  const Observed run = ConvertObserved(empty);
  EXPECT_TRUE(Contains(run.Warnings, "Empty input")) << run.Warnings;
  EXPECT_EQ(run.Output->GetNumberOfCells(), 0);
  EXPECT_TRUE(run.Errors.empty());
}

TEST(BadInput, PointIdsOutsideThePointsGiveAnErrorAndAnEmptyOutput)
{
  // A cell whose point id is negative or beyond the last point, in each of the four cell arrays,
  // in 64-bit and in 32-bit storage, and in an unstructured grid: before the check the filter
  // read through such ids (a negative one crashed it; one beyond the points gave quads using a
  // point the output does not have).
  vtkSmartPointer<vtkPolyData> mesh = JitteredGrid(200, false);
  const vtkIdType n = mesh->GetNumberOfPoints();
  {
    const Observed valid = ConvertObserved(mesh);
    ASSERT_TRUE(valid.Errors.empty()) << valid.Errors;
    ASSERT_GT(CountCells(valid.Output).Quads, 0);
  }
  enum Where
  {
    Verts,
    Lines,
    Polys,
    Strips
  };
  struct Case
  {
    Where Array;
    std::vector<vtkIdType> Cell;
    bool Storage32;
  };
  const std::vector<Case> cases = { { Polys, { 0, 1, -1 }, false }, { Polys, { 0, n, 1 }, false },
    { Polys, { 0, 1, n + 1000, 2 }, false }, { Polys, { -5, 1, 2 }, true },
    { Polys, { 0, 1, n }, true }, { Verts, { n }, false }, { Lines, { 0, -1 }, false },
    { Strips, { 0, 1, 2, n }, false } };
  for (const Case& c : cases)
  {
    vtkNew<vtkPolyData> bad;
    bad->DeepCopy(mesh);
    vtkNew<vtkCellArray> extra;
    extra->InsertNextCell(static_cast<vtkIdType>(c.Cell.size()), c.Cell.data());
    switch (c.Array)
    {
      case Verts:
        bad->SetVerts(extra);
        break;
      case Lines:
        bad->SetLines(extra);
        break;
      case Polys:
        bad->GetPolys()->InsertNextCell(static_cast<vtkIdType>(c.Cell.size()), c.Cell.data());
        break;
      case Strips:
        bad->SetStrips(extra);
        break;
    }
    if (c.Storage32)
    {
      ASSERT_TRUE(bad->GetPolys()->ConvertTo32BitStorage());
    }
    const std::string label = "array " + std::to_string(c.Array) + ", id " +
      std::to_string(c.Cell.back()) + (c.Storage32 ? ", 32-bit" : "");
    const Observed run = ConvertObserved(bad);
    EXPECT_TRUE(Contains(
      run.Errors, "1 cells of the input use point ids outside 0.." + std::to_string(n - 1)))
      << label << ": " << run.Errors;
    EXPECT_EQ(run.Output->GetNumberOfCells(), 0) << label;
    EXPECT_EQ(run.Output->GetNumberOfPoints(), 0) << label;
  }
  // The same through an unstructured grid (its surface cells are collected first).
  vtkNew<vtkAppendFilter> toGrid;
  toGrid->SetInputData(mesh);
  toGrid->Update();
  vtkNew<vtkUnstructuredGrid> grid;
  grid->DeepCopy(toGrid->GetOutput());
  const vtkIdType corners[3] = { 0, 1, n };
  grid->InsertNextCell(VTK_TRIANGLE, 3, corners);
  const Observed run = ConvertObserved(grid);
  EXPECT_TRUE(Contains(run.Errors, "use point ids outside")) << run.Errors;
  EXPECT_EQ(run.Output->GetNumberOfCells(), 0);
}

TEST(BadInput, ArraysShorterThanTheMeshAreLeftOutWithAWarning)
{
  // A point array and a cell array with fewer tuples than the mesh has points and cells, beside
  // a whole point array: before, the short ones came out with no tuples at all in an output of
  // hundreds of points and cells (and VTK's copies reported errors). Now they are left out, with
  // a warning naming them, and the whole array is carried as before. The input is not changed.
  vtkSmartPointer<vtkPolyData> mesh = JitteredGrid(200, true);
  auto named = [](vtkDataArray* array, const char* name, vtkIdType tuples)
  {
    array->SetName(name);
    array->SetNumberOfTuples(tuples);
    array->Fill(1.0);
  };
  vtkNew<vtkDoubleArray> whole, shortPoints;
  vtkNew<vtkFloatArray> shortCells;
  named(whole, "whole", mesh->GetNumberOfPoints());
  named(shortPoints, "shortPoints", 3);
  named(shortCells, "shortCells", mesh->GetNumberOfCells() - 1);
  mesh->GetPointData()->AddArray(whole);
  mesh->GetPointData()->AddArray(shortPoints);
  mesh->GetCellData()->AddArray(shortCells);
  for (const int mode :
    { vtkTriangleToQuadFilter::KEEP_TRIANGLES, vtkTriangleToQuadFilter::CONFORMING })
  {
    const Observed run =
      ConvertObserved(mesh, [mode](vtkTriangleToQuadFilter* f) { f->SetAllQuadMode(mode); });
    EXPECT_TRUE(Contains(run.Warnings,
      "point data 'shortPoints' (3 tuples for " + std::to_string(mesh->GetNumberOfPoints()) + ")"))
      << run.Warnings;
    EXPECT_TRUE(Contains(run.Warnings,
      "cell data 'shortCells' (" + std::to_string(mesh->GetNumberOfCells() - 1) + " tuples for " +
        std::to_string(mesh->GetNumberOfCells()) + ")"))
      << run.Warnings;
    EXPECT_TRUE(run.Errors.empty()) << run.Errors;
    vtkPolyData* out = run.Output;
    ASSERT_GT(CountCells(out).Quads, 0);
    EXPECT_EQ(out->GetPointData()->GetAbstractArray("shortPoints"), nullptr);
    EXPECT_EQ(out->GetCellData()->GetAbstractArray("shortCells"), nullptr);
    ASSERT_NE(out->GetPointData()->GetArray("whole"), nullptr);
    EXPECT_EQ(
      out->GetPointData()->GetArray("whole")->GetNumberOfTuples(), out->GetNumberOfPoints());
    for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
    {
      ASSERT_EQ(out->GetPointData()->GetArray("whole")->GetComponent(p, 0), 1.0) << p;
    }
  }
  EXPECT_NE(mesh->GetPointData()->GetArray("shortPoints"), nullptr);
  EXPECT_NE(mesh->GetCellData()->GetArray("shortCells"), nullptr);
}

#if defined(__linux__)
TEST(BadInput, RunningOutOfMemoryGivesAnErrorAndAnEmptyOutput)
{
  // The process's address space capped a few megabytes above what it holds, so that the
  // conversion's large arrays cannot be had: the filter reports it and leaves an empty output,
  // and converts again once the memory is there. The mesh is large enough that those arrays
  // (some 100 bytes a triangle) cannot all come from the room the heap already holds free.
  auto freeInHeap = []() -> double
  {
#if defined(__GLIBC__)
    malloc_trim(0);
    return static_cast<double>(mallinfo2().fordblks);
#else
    return 0.0;
#endif
  };
  vtkIdType triangles = std::max(vtkIdType(400000), static_cast<vtkIdType>(freeInHeap() / 30));
  vtkSmartPointer<vtkPolyData> mesh = JitteredGrid(triangles, false);
  if (freeInHeap() > 50.0 * mesh->GetNumberOfCells())
  {
    mesh = JitteredGrid(static_cast<vtkIdType>(freeInHeap() / 30), false);
  }
  vtkNew<vtkTriangleToQuadFilter> filter;
  vtkNew<MessageObserver> observer;
  filter->AddObserver(vtkCommand::ErrorEvent, observer);
  filter->SetInputData(mesh);
  long pages = 0;
  {
    std::ifstream statm("/proc/self/statm");
    statm >> pages;
  }
  ASSERT_GT(pages, 0);
  rlimit before{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &before), 0);
  rlimit capped = before;
  capped.rlim_cur = static_cast<rlim_t>(pages) * sysconf(_SC_PAGESIZE) + (rlim_t(4) << 20);
  ASSERT_EQ(setrlimit(RLIMIT_AS, &capped), 0);
  // glibc falls back on the arenas of threads that ran before, whose room is already in the
  // address space: where that room would hold the conversion, the cap cannot stop it. (Under
  // CTest every test runs in a process of its own, and this one always runs.)
  if (void* probe = std::malloc(static_cast<size_t>(60) * mesh->GetNumberOfCells()))
  {
    std::free(probe);
    ASSERT_EQ(setrlimit(RLIMIT_AS, &before), 0);
    GTEST_SKIP() << "the memory of earlier tests' threads is enough for the conversion";
  }
  filter->Update();
  const vtkIdType cellsWhenCapped = filter->GetOutput()->GetNumberOfCells();
  ASSERT_EQ(setrlimit(RLIMIT_AS, &before), 0);
  EXPECT_EQ(cellsWhenCapped, 0);
  EXPECT_NE(observer->Errors.find("Not enough memory"), std::string::npos) << observer->Errors;
  // With the memory back, the same filter converts the whole mesh.
  observer->Errors.clear();
  filter->Modified();
  filter->Update();
  EXPECT_TRUE(observer->Errors.empty()) << observer->Errors;
  const CellCounts counts = CountCells(filter->GetOutput());
  EXPECT_EQ(counts.Triangles, 0);
  EXPECT_GT(counts.Quads, mesh->GetNumberOfCells() / 2);
}
#endif

TEST(BadInput, NoTrianglesPassesCellsThrough)
{
  vtkSmartPointer<vtkPolyData> mesh =
    MakeMesh({ 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0 }, { { 0, 1, 2, 3 }, { 1, 4, 2 } });
  // Make the triangle a line so that only the quad and a line remain.
  vtkSmartPointer<vtkPolyData> quadOnly =
    MakeMesh({ 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0 }, { { 0, 1, 2, 3 } });
  vtkNew<vtkCellArray> lines;
  const vtkIdType line[2] = { 0, 2 };
  lines->InsertNextCell(2, line);
  quadOnly->SetLines(lines);
  const Observed run = ConvertObserved(quadOnly);
  EXPECT_TRUE(Contains(run.Warnings, "no triangles")) << run.Warnings;
  EXPECT_EQ(run.Output->GetNumberOfCells(), 2);
  EXPECT_EQ(run.Output->GetNumberOfLines(), 1);
  EXPECT_EQ(CountCells(run.Output).Quads, 1);
  EXPECT_NEAR(SurfaceArea(run.Output), 1.0, 1e-12);
}

TEST(BadInput, NonManifoldEdgesAreReportedAndNeverRemoved)
{
  // A fin: three triangles on edge 0-1, plus a planar neighbour for each.
  vtkSmartPointer<vtkPolyData> mesh =
    MakeMesh({ 0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0, 0.5, 0, 1, 1.5, 1, 0, 1.5, -1, 0 },
      { { 0, 1, 2 }, { 1, 0, 3 }, { 0, 1, 4 }, { 1, 5, 2 }, { 3, 6, 1 } });
  const Observed run = ConvertObserved(mesh);
  EXPECT_TRUE(Contains(run.Warnings, "non-manifold")) << run.Warnings;
  EXPECT_NEAR(SurfaceArea(run.Output), UsableArea(mesh), 1e-12);
  vtkDataArray* a = run.Output->GetCellData()->GetArray("vtkOriginalCellIds");
  vtkDataArray* b = run.Output->GetCellData()->GetArray("vtkPairedCellIds");
  for (vtkIdType c = 0; c < run.Output->GetNumberOfCells(); ++c)
  {
    const std::set<vtkIdType> pair = { static_cast<vtkIdType>(a->GetTuple1(c)),
      static_cast<vtkIdType>(b->GetTuple1(c)) };
    EXPECT_FALSE(pair == std::set<vtkIdType>({ 0, 1 }) || pair == std::set<vtkIdType>({ 0, 2 }) ||
      pair == std::set<vtkIdType>({ 1, 2 }))
      << "a pair across the non-manifold edge";
  }
}

TEST(BadInput, DegenerateTrianglesAreReported)
{
  vtkSmartPointer<vtkPolyData> mesh = PlanarDelaunay(200, 9);
  const vtkIdType n = mesh->GetNumberOfCells();
  const double area = UsableArea(mesh);
  // A repeated point id, and a zero-area (collinear) triangle on a new point.
  vtkIdType npts;
  const vtkIdType* cellPoints;
  mesh->GetCellPoints(0, npts, cellPoints);
  const vtkIdType p0 = cellPoints[0], p1 = cellPoints[1]; // copies: inserting may reallocate
  const vtkIdType repeated[3] = { p0, p0, p1 };
  mesh->GetPolys()->InsertNextCell(3, repeated);
  double a[3], b[3];
  mesh->GetPoint(p0, a);
  mesh->GetPoint(p1, b);
  const vtkIdType middle =
    mesh->GetPoints()->InsertNextPoint(0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.0);
  const vtkIdType collinear[3] = { p0, middle, p1 };
  mesh->GetPolys()->InsertNextCell(3, collinear);
  mesh->BuildCells();
  const Observed run = ConvertObserved(mesh);
  EXPECT_TRUE(Contains(run.Warnings, "repeated point id")) << run.Warnings;
  EXPECT_TRUE(Contains(run.Warnings, "zero area")) << run.Warnings;
  EXPECT_NEAR(SurfaceArea(run.Output), area, 1e-9 * area);
  // The zero-area triangle is kept as it is; the one with a repeated id is the only cell gone.
  vtkDataArray* origin = run.Output->GetCellData()->GetArray("vtkOriginalCellIds");
  bool keptCollinear = false;
  for (vtkIdType c = 0; c < run.Output->GetNumberOfCells(); ++c)
  {
    keptCollinear = keptCollinear || origin->GetTuple1(c) == n + 1;
    EXPECT_NE(origin->GetTuple1(c), n);
  }
  EXPECT_TRUE(keptCollinear);
}

TEST(BadInput, TriangleSoupIsDetectedAndMergedOnRequest)
{
  vtkSmartPointer<vtkPolyData> mesh = PlanarDelaunay(300, 4);
  // Explode: every triangle gets its own three points, as a raw STL has.
  std::vector<double> xyz;
  std::vector<std::vector<vtkIdType>> cells;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    mesh->GetCellPoints(c, npts, pts);
    std::vector<vtkIdType> cell;
    for (vtkIdType i = 0; i < 3; ++i)
    {
      double x[3];
      mesh->GetPoint(pts[i], x);
      cell.push_back(static_cast<vtkIdType>(xyz.size() / 3));
      xyz.insert(xyz.end(), x, x + 3);
    }
    cells.push_back(cell);
  }
  vtkSmartPointer<vtkPolyData> soup = MakeMesh(xyz, cells);
  const Observed raw = ConvertObserved(soup,
    [](vtkTriangleToQuadFilter* f) { f->SetAllQuadMode(vtkTriangleToQuadFilter::KEEP_TRIANGLES); });
  EXPECT_TRUE(Contains(raw.Warnings, "triangle soup")) << raw.Warnings;
  EXPECT_EQ(CountCells(raw.Output).Quads, 0);
  const Observed merged = ConvertObserved(soup,
    [](vtkTriangleToQuadFilter* f)
    {
      f->SetAllQuadMode(vtkTriangleToQuadFilter::KEEP_TRIANGLES);
      f->MergePointsOn();
    });
  EXPECT_FALSE(Contains(merged.Warnings, "triangle soup")) << merged.Warnings;
  const CellCounts reference = CountCells(Convert(mesh,
    [](vtkTriangleToQuadFilter* f)
    { f->SetAllQuadMode(vtkTriangleToQuadFilter::KEEP_TRIANGLES); }));
  EXPECT_EQ(CountCells(merged.Output).Quads, reference.Quads);
  EXPECT_NEAR(SurfaceArea(merged.Output), UsableArea(soup), 1e-9);
  // Conforming output of the merged soup is conforming.
  const Observed conforming =
    ConvertObserved(soup, [](vtkTriangleToQuadFilter* f) { f->MergePointsOn(); });
  EXPECT_EQ(CountCells(conforming.Output).Triangles, 0);
  EXPECT_EQ(HangingNodes(conforming.Output).size(), 0u);
}

TEST(BadInput, InconsistentOrientationAndMoebiusStripAreReported)
{
  // A Moebius strip: a band of 40 quads, each split in two, closed with a half twist.
  std::vector<double> xyz;
  const int segments = 40;
  for (int i = 0; i < segments; ++i)
  {
    const double u = 2 * vtkMath::Pi() * i / segments;
    for (double v : { -0.3, 0.3 })
    {
      xyz.insert(xyz.end(),
        { (1 + v * std::cos(u / 2)) * std::cos(u), (1 + v * std::cos(u / 2)) * std::sin(u),
          v * std::sin(u / 2) });
    }
  }
  std::vector<std::vector<vtkIdType>> cells;
  for (int i = 0; i < segments; ++i)
  {
    const vtkIdType a = 2 * i, b = 2 * i + 1;
    // The last segment joins back with the two edge points swapped (the half twist).
    const vtkIdType c = i + 1 < segments ? 2 * (i + 1) + 1 : 0;
    const vtkIdType d = i + 1 < segments ? 2 * (i + 1) : 1;
    cells.push_back({ a, d, c });
    cells.push_back({ a, c, b });
  }
  vtkSmartPointer<vtkPolyData> strip = MakeMesh(xyz, cells);
  const Observed run =
    ConvertObserved(strip, [](vtkTriangleToQuadFilter* f) { f->SetFeatureAngle(60); });
  EXPECT_TRUE(Contains(run.Warnings, "opposite orientation")) << run.Warnings;
  EXPECT_TRUE(Contains(run.Warnings, "non-orientable")) << run.Warnings;
  EXPECT_EQ(CountCells(run.Output).Triangles, 0);
  EXPECT_GT(CountCells(run.Output).Quads, 0);
  EXPECT_EQ(HangingNodes(run.Output).size(), 0u);
}

TEST(BadInput, NonFiniteCoordinatesAreReportedAndTheirTrianglesKept)
{
  vtkSmartPointer<vtkPolyData> mesh = PlanarDelaunay(200, 12);
  const double area = UsableArea(mesh);
  const vtkIdType nan = mesh->GetPoints()->InsertNextPoint(
    std::numeric_limits<double>::quiet_NaN(), 0.0, std::numeric_limits<double>::infinity());
  const vtkIdType tri[3] = { 0, 1, nan };
  mesh->GetPolys()->InsertNextCell(3, tri);
  mesh->BuildCells();
  const Observed run = ConvertObserved(mesh);
  EXPECT_TRUE(Contains(run.Warnings, "non-finite")) << run.Warnings;
  EXPECT_EQ(CountCells(run.Output).Triangles, 1);
  EXPECT_NEAR(UsableArea(run.Output), area, 1e-9 * area);
}

TEST(BadInput, UnusedPointsAreReportedAndKept)
{
  vtkSmartPointer<vtkPolyData> mesh = PlanarDelaunay(200, 13);
  const vtkIdType unused = mesh->GetPoints()->InsertNextPoint(5.0, 5.0, 5.0);
  const Observed run = ConvertObserved(mesh);
  EXPECT_TRUE(Contains(run.Warnings, "used by no cell")) << run.Warnings;
  double x[3];
  run.Output->GetPoint(unused, x);
  EXPECT_EQ(x[0], 5.0);
  EXPECT_EQ(x[2], 5.0);
  static_assert(sizeof(vtkIdType) == 8, "ids beyond 2^31 need a 64-bit vtkIdType");
}

TEST(Attributes, PointDataIsInterpolatedExactlyForLinearFieldsAndCellDataCopied)
{
  for (const char* name : { "hemisphere_scattered.vtp", "hemisphere_uniform.vtp" })
  {
    vtkSmartPointer<vtkPolyData> mesh = ReadData(name);
    vtkNew<vtkDoubleArray> field, vectors;
    field->SetName("Linear");
    vectors->SetName("Position");
    vectors->SetNumberOfComponents(3);
    for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
    {
      double x[3];
      mesh->GetPoint(i, x);
      field->InsertNextValue(Linear(x));
      vectors->InsertNextTuple(x);
    }
    mesh->GetPointData()->AddArray(field);
    mesh->GetPointData()->SetVectors(vectors);
    vtkNew<vtkIdTypeArray> ids;
    ids->SetName("InputId");
    for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
    {
      ids->InsertNextValue(c);
    }
    mesh->GetCellData()->AddArray(ids);
    for (int mode : { vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::HANGING_NODES,
           vtkTriangleToQuadFilter::SUBDIVIDE_ALL })
    {
      for (int interior : { vtkTriangleToQuadFilter::INCENTER, vtkTriangleToQuadFilter::CENTROID })
      {
        vtkSmartPointer<vtkPolyData> out = Convert(mesh,
          [&](vtkTriangleToQuadFilter* f)
          {
            f->SetAllQuadMode(mode);
            f->SetInteriorPoint(interior);
          });
        ASSERT_GT(out->GetNumberOfPoints(), mesh->GetNumberOfPoints());
        vtkDataArray* linear = out->GetPointData()->GetArray("Linear");
        vtkDataArray* position = out->GetPointData()->GetVectors();
        ASSERT_NE(linear, nullptr);
        ASSERT_NE(position, nullptr);
        EXPECT_STREQ(position->GetName(), "Position");
        for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
        {
          double x[3], p[3];
          out->GetPoint(i, x);
          position->GetTuple(i, p);
          ASSERT_NEAR(linear->GetTuple1(i), Linear(x), 1e-12) << name << " point " << i;
          ASSERT_LT(std::sqrt(vtkMath::Distance2BetweenPoints(x, p)), 1e-12);
        }
        vtkDataArray* copied = out->GetCellData()->GetArray("InputId");
        vtkDataArray* parent = out->GetCellData()->GetArray("vtkOriginalCellIds");
        ASSERT_NE(copied, nullptr);
        for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
        {
          ASSERT_EQ(copied->GetTuple1(c), parent->GetTuple1(c));
        }
        // The summary counts what the output holds.
        EXPECT_EQ(FieldValue(out, "OutputQuads"), CountCells(out).Quads);
        EXPECT_EQ(
          FieldValue(out, "AddedPoints"), out->GetNumberOfPoints() - mesh->GetNumberOfPoints());
        EXPECT_EQ(FieldValue(out, "InputTriangles"), mesh->GetNumberOfCells());
      }
    }
  }
}

TEST(Attributes, OutputPointPrecision)
{
  vtkSmartPointer<vtkPolyData> mesh = PlanarDelaunay(100, 2);
  vtkNew<vtkPoints> single;
  single->SetDataTypeToFloat();
  single->DeepCopy(mesh->GetPoints());
  mesh->SetPoints(single);
  EXPECT_EQ(Convert(mesh)->GetPoints()->GetDataType(), VTK_FLOAT);
  EXPECT_EQ(Convert(mesh,
              [](vtkTriangleToQuadFilter* f)
              { f->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION); })
              ->GetPoints()
              ->GetDataType(),
    VTK_DOUBLE);
  EXPECT_EQ(ReadData("torus.vtp")->GetPoints()->GetDataType(), VTK_DOUBLE);
  EXPECT_EQ(Convert(ReadData("torus.vtp"),
              [](vtkTriangleToQuadFilter* f)
              { f->SetOutputPointsPrecision(vtkAlgorithm::SINGLE_PRECISION); })
              ->GetPoints()
              ->GetDataType(),
    VTK_FLOAT);
}

TEST(Attributes, IntegerCoordinatesGiveNewPointsInDoublePrecision)
{
  // The same mesh with integer and with double coordinates (the same values): with added points
  // (Subdivide All, Smoothing Off) the default precision gives double points for both, and the
  // same ones; before, the integer output truncated every midpoint and interior point. Without
  // added points (quad-dominant) the integer points are passed on as they are.
  vtkSmartPointer<vtkPolyData> mesh = JitteredGrid(2000, true);
  vtkNew<vtkPoints> integer, real;
  integer->SetDataType(VTK_INT);
  real->SetDataTypeToDouble();
  for (vtkIdType p = 0; p < mesh->GetNumberOfPoints(); ++p)
  {
    double x[3];
    mesh->GetPoint(p, x);
    for (double& c : x)
    {
      c = std::round(1000.0 * c);
    }
    integer->InsertNextPoint(x);
    real->InsertNextPoint(x);
  }
  vtkNew<vtkPolyData> integerMesh, realMesh;
  integerMesh->ShallowCopy(mesh);
  integerMesh->SetPoints(integer);
  realMesh->ShallowCopy(mesh);
  realMesh->SetPoints(real);
  auto subdivide = [](vtkTriangleToQuadFilter* f)
  {
    f->SetAllQuadMode(vtkTriangleToQuadFilter::SUBDIVIDE_ALL);
    f->SetSmoothing(vtkTriangleToQuadFilter::SMOOTHING_OFF);
  };
  vtkSmartPointer<vtkPolyData> fromInteger = Convert(integerMesh, subdivide);
  vtkSmartPointer<vtkPolyData> fromReal = Convert(realMesh, subdivide);
  ASSERT_EQ(fromInteger->GetPoints()->GetDataType(), VTK_DOUBLE);
  ASSERT_GT(fromInteger->GetNumberOfPoints(), integerMesh->GetNumberOfPoints());
  ASSERT_EQ(fromInteger->GetNumberOfPoints(), fromReal->GetNumberOfPoints());
  vtkIdType fractional = 0;
  for (vtkIdType p = 0; p < fromReal->GetNumberOfPoints(); ++p)
  {
    double a[3], b[3];
    fromInteger->GetPoint(p, a);
    fromReal->GetPoint(p, b);
    for (int c = 0; c < 3; ++c)
    {
      ASSERT_EQ(a[c], b[c]) << "point " << p;
      fractional += a[c] != std::round(a[c]) ? 1 : 0;
    }
  }
  EXPECT_GT(fractional, 0); // (new points that integers could not have held)
  vtkSmartPointer<vtkPolyData> quadDominant = Convert(integerMesh,
    [](vtkTriangleToQuadFilter* f) { f->SetAllQuadMode(vtkTriangleToQuadFilter::KEEP_TRIANGLES); });
  EXPECT_EQ(quadDominant->GetPoints()->GetDataType(), VTK_INT);
}

TEST(MixedCells, VertsLinesPolygonsPassThroughAndStripsAreConverted)
{
  // 0-3 a square split in two triangles, 4-7 a quad, 8-12 a pentagon, 13-18 a strip of 4.
  std::vector<double> xyz = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0, 3, 0, 0, 3, 1, 0, 2, 1,
    0, 4, 0, 0, 5, 0, 0, 5.5, 1, 0, 4.5, 1.8, 0, 3.8, 1, 0, 0, 2, 0, 1, 2, 0, 0, 3, 0, 1, 3, 0, 0,
    4, 0, 1, 4, 0 };
  vtkSmartPointer<vtkPolyData> mesh =
    MakeMesh(xyz, { { 0, 1, 2 }, { 0, 2, 3 }, { 4, 5, 6, 7 }, { 8, 9, 10, 11, 12 } });
  vtkNew<vtkCellArray> verts, lines, strips;
  const vtkIdType v[1] = { 8 }, l[2] = { 4, 9 }, s[6] = { 13, 14, 15, 16, 17, 18 };
  verts->InsertNextCell(1, v);
  lines->InsertNextCell(2, l);
  strips->InsertNextCell(6, s);
  mesh->SetVerts(verts);
  mesh->SetLines(lines);
  mesh->SetStrips(strips);
  const double area = UsableArea(mesh) + 2.0; // the strip's 4 triangles cover 1 x 2
  const Observed run = ConvertObserved(mesh);
  vtkPolyData* out = run.Output;
  EXPECT_EQ(out->GetNumberOfVerts(), 1);
  EXPECT_EQ(out->GetNumberOfLines(), 1);
  EXPECT_EQ(out->GetNumberOfStrips(), 0);
  // Polys: the square as one quad, the strip's 4 triangles as 2 quads, then the quad and the
  // pentagon unchanged.
  vtkDataArray* origin = out->GetCellData()->GetArray("TriToQuadOrigin");
  vtkDataArray* parent = out->GetCellData()->GetArray("vtkOriginalCellIds");
  ASSERT_EQ(out->GetNumberOfCells(), 7);
  EXPECT_EQ(origin->GetTuple1(0), tritoquad::PassedThrough);
  EXPECT_EQ(origin->GetTuple1(1), tritoquad::PassedThrough);
  EXPECT_EQ(parent->GetTuple1(0), 0); // the vertex
  EXPECT_EQ(parent->GetTuple1(1), 1); // the line
  EXPECT_EQ(origin->GetTuple1(2), tritoquad::JoinedPair);
  EXPECT_EQ(parent->GetTuple1(2), 2); // the square's first triangle (verts and lines come first)
  EXPECT_EQ(parent->GetTuple1(3), 6); // the strip
  EXPECT_EQ(parent->GetTuple1(4), 6);
  EXPECT_EQ(origin->GetTuple1(5), tritoquad::PassedThrough);
  EXPECT_EQ(out->GetCellType(5), VTK_QUAD);
  EXPECT_EQ(out->GetCellType(6), VTK_POLYGON);
  EXPECT_EQ(parent->GetTuple1(6), 5);
  EXPECT_NEAR(SurfaceArea(out), area, 1e-12);
  EXPECT_EQ(CheckEdges(out).SameDirection, 0);
}

TEST(RealData, STLFromOpenCascadeConverts)
{
  const std::string path = OpenCascadeSample("propeller.stl");
  vtkSmartPointer<vtkPolyData> mesh = ReadSTL(path);
  if (!mesh)
  {
    GTEST_SKIP() << path << " is missing (Debian package occt-misc)";
  }
  ASSERT_GT(mesh->GetNumberOfCells(), 1000);
  const Observed run =
    ConvertObserved(mesh, [](vtkTriangleToQuadFilter* f) { f->MergePointsOn(); });
  const CellCounts counts = CountCells(run.Output);
  EXPECT_GT(counts.Quads, mesh->GetNumberOfCells() / 3);
  EXPECT_EQ(counts.Triangles, 0);
  EXPECT_EQ(CheckEdges(run.Output).OverUsed, CheckEdges(mesh).OverUsed);
  std::cout << path << ": " << mesh->GetNumberOfCells() << " triangles -> " << counts.Quads
            << " quads; messages: " << run.Warnings << "\n";
}

TEST(RealData, CadSTLGivesOnlyValidQuadsAndWarnsWhereSinglePrecisionSpoilsThem)
{
  // OpenCASCADE's machined "head": slivers along creases, sides of 2e-5 at coordinates of 250.
  // In double precision every quad is valid in every all-quad mode, smoothing off or on (pairs
  // that no template cuts validly are undone); in the input's single precision, rounding spoils
  // a few quads of the smallest triangles, and the filter says how many.
  const std::string path = OpenCascadeSample("head.stl");
  vtkSmartPointer<vtkPolyData> mesh = ReadSTL(path);
  if (!mesh)
  {
    GTEST_SKIP() << path << " is missing (Debian package occt-misc)";
  }
  auto badQuads = [](vtkPolyData* out)
  {
    vtkNew<vtkMeshQuality> quality;
    quality->SetInputData(out);
    quality->SetQuadQualityMeasureToScaledJacobian();
    quality->Update();
    vtkDataArray* sj = quality->GetOutput()->GetCellData()->GetArray("Quality");
    vtkIdType bad = 0;
    for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
    {
      bad += out->GetCellSize(c) == 4 && !(sj->GetTuple1(c) > 0.0) ? 1 : 0;
    }
    return bad;
  };
  for (int mode : { vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::SUBDIVIDE_ALL })
  {
    for (int smoothing : { vtkTriangleToQuadFilter::SMOOTHING_OFF,
           vtkTriangleToQuadFilter::NEW_POINTS, vtkTriangleToQuadFilter::ALL_POINTS })
    {
      SCOPED_TRACE("mode " + std::to_string(mode) + ", smoothing " + std::to_string(smoothing));
      const Observed run = ConvertObserved(mesh,
        [&](vtkTriangleToQuadFilter* f)
        {
          f->SetAllQuadMode(mode);
          f->SetSmoothing(smoothing);
          f->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
        });
      EXPECT_EQ(badQuads(run.Output), 0);
      EXPECT_EQ(CountCells(run.Output).Triangles, 0);
      EXPECT_FALSE(Contains(run.Warnings, "single precision")) << run.Warnings;
    }
  }
  const Observed single = ConvertObserved(mesh);
  const vtkIdType spoiled = badQuads(single.Output);
  EXPECT_GT(spoiled, 0);
  EXPECT_TRUE(Contains(single.Warnings,
    std::to_string(spoiled) +
      " output quads are flat or inverted once their points are stored in "
      "single precision"))
    << single.Warnings;
}

TEST(RealData, UnstructuredGridFromVTUConvertsAndSkipsVolumeCells)
{
  vtkSmartPointer<vtkPolyData> mesh = ReadData("hemisphere_uniform.vtp");
  vtkNew<vtkAppendFilter> append;
  append->AddInputData(mesh);
  append->Update();
  vtkNew<vtkUnstructuredGrid> grid;
  grid->DeepCopy(append->GetOutput());
  const vtkIdType tet[4] = { 0, 1, 2, 10 };
  grid->InsertNextCell(VTK_TETRA, 4, tet);
  const std::string path = ::testing::TempDir() + "tritoquad_grid.vtu";
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(grid);
  writer->SetFileName(path.c_str());
  writer->SetDataModeToBinary();
  ASSERT_EQ(writer->Write(), 1);
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  ASSERT_EQ(reader->GetOutput()->GetNumberOfCells(), mesh->GetNumberOfCells() + 1);
  const Observed run = ConvertObserved(reader->GetOutput());
  std::remove(path.c_str());
  EXPECT_TRUE(Contains(run.Warnings, "1 cells of the unstructured grid")) << run.Warnings;
  const CellCounts fromGrid = CountCells(run.Output);
  const CellCounts fromPoly = CountCells(Convert(mesh));
  EXPECT_EQ(fromGrid.Quads, fromPoly.Quads);
  EXPECT_EQ(fromGrid.Triangles, 0);
}

TEST(RealData, MultiblockIsConvertedBlockByBlock)
{
  vtkNew<vtkMultiBlockDataSet> blocks;
  blocks->SetBlock(0, ReadData("torus.vtp"));
  blocks->SetBlock(1, ReadData("hemisphere_uniform.vtp"));
  vtkNew<vtkTriangleToQuadFilter> filter;
  filter->SetInputData(blocks);
  filter->Update();
  auto* out = vtkMultiBlockDataSet::SafeDownCast(filter->GetOutputDataObject(0));
  ASSERT_NE(out, nullptr);
  ASSERT_EQ(out->GetNumberOfBlocks(), 2u);
  for (unsigned int b = 0; b < 2; ++b)
  {
    auto* block = vtkPolyData::SafeDownCast(out->GetBlock(b));
    ASSERT_NE(block, nullptr);
    EXPECT_EQ(CountCells(block).Triangles, 0);
    EXPECT_GT(CountCells(block).Quads, 1000);
  }
}

TEST(Progress, IncreasesThroughTheStagesAndAbortStopsTheFilter)
{
  vtkSmartPointer<vtkPolyData> mesh = PlanarDelaunay(15000, 21);
  vtkNew<ProgressRecorder> progress;
  vtkNew<vtkTriangleToQuadFilter> filter;
  filter->AddObserver(vtkCommand::ProgressEvent, progress);
  filter->SetInputData(mesh);
  filter->Update();
  ASSERT_GT(progress->Values.size(), 8u);
  EXPECT_TRUE(std::is_sorted(progress->Values.begin(), progress->Values.end()));
  EXPECT_EQ(progress->Values.back(), 1.0);
  // Values inside the pairing and stage-2 steps, not only at their ends.
  EXPECT_TRUE(std::any_of(progress->Values.begin(), progress->Values.end(),
    [](double v) { return v > 0.4 && v < 0.55; }));
  EXPECT_GT(filter->GetOutput()->GetNumberOfCells(), 0);

  // Abort from inside the pairing: the filter stops there and leaves an empty output.
  progress->Values.clear();
  progress->AbortAt = 0.41;
  filter->SetFeatureAngle(31.0); // a change, so that the filter runs again
  filter->Update();
  // (The pipeline itself reports 1.0 when the filter returns.)
  EXPECT_FALSE(std::any_of(progress->Values.begin(), progress->Values.end(),
    [](double v) { return v >= 0.55 && v < 1.0; }));
  EXPECT_EQ(filter->GetOutput()->GetNumberOfCells(), 0);
}
