#include "TestHelpers.h"

#include "tqGeometry.h"

#include "vtkAlgorithm.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDelaunay2D.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkMath.h"
#include "vtkMeshQuality.h"
#include "vtkMinimalStandardRandomSequence.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkStaticCellLocator.h"
#include "vtkStaticPointLocator.h"
#include "vtkXMLPolyDataReader.h"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/max_cardinality_matching.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

namespace tqtest
{
namespace
{
std::vector<std::vector<vtkIdType>> Faces(vtkPolyData* mesh)
{
  std::vector<std::vector<vtkIdType>> faces;
  auto it = vtk::TakeSmartPointer(mesh->GetPolys()->NewIterator());
  vtkIdType n;
  const vtkIdType* ids;
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    it->GetCurrentCell(n, ids);
    faces.emplace_back(ids, ids + n);
  }
  return faces;
}

double TriangleArea(const double* a, const double* b, const double* c)
{
  double n[3];
  return 0.5 * tritoquad::TriangleNormal(a, b, c, n);
}

double SegmentDistance(const double* p, const double* a, const double* b)
{
  double ab[3], ap[3];
  for (int k = 0; k < 3; ++k)
  {
    ab[k] = b[k] - a[k];
    ap[k] = p[k] - a[k];
  }
  const double len2 = vtkMath::Dot(ab, ab);
  double t = len2 > 0 ? vtkMath::Dot(ap, ab) / len2 : 0.0;
  t = std::max(0.0, std::min(1.0, t));
  double q[3] = { a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2] };
  return std::sqrt(vtkMath::Distance2BetweenPoints(p, q));
}

std::set<vtkIdType> UsedPoints(vtkPolyData* mesh)
{
  std::set<vtkIdType> used;
  for (const auto& f : Faces(mesh))
  {
    used.insert(f.begin(), f.end());
  }
  return used;
}
// vtkDelaunay2D of points in the plane z = 0, as a mesh of its own.
vtkSmartPointer<vtkPolyData> Triangulate(vtkPoints* points)
{
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(points);
  vtkNew<vtkDelaunay2D> delaunay;
  delaunay->SetInputData(cloud);
  delaunay->Update();
  vtkSmartPointer<vtkPolyData> mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->DeepCopy(delaunay->GetOutput());
  return mesh;
}
} // namespace

std::map<std::pair<vtkIdType, vtkIdType>, std::vector<int>> EdgeUses(vtkPolyData* mesh)
{
  // value: +1 for a use a->b with a<b, -1 for b->a
  std::map<std::pair<vtkIdType, vtkIdType>, std::vector<int>> uses;
  for (const auto& f : Faces(mesh))
  {
    for (size_t i = 0; i < f.size(); ++i)
    {
      const vtkIdType a = f[i], b = f[(i + 1) % f.size()];
      uses[{ std::min(a, b), std::max(a, b) }].push_back(a < b ? 1 : -1);
    }
  }
  return uses;
}

void Newell(vtkPolyData* mesh, const std::vector<vtkIdType>& f, double n[3])
{
  n[0] = n[1] = n[2] = 0.0;
  for (size_t i = 0; i < f.size(); ++i)
  {
    double a[3], b[3];
    mesh->GetPoint(f[i], a);
    mesh->GetPoint(f[(i + 1) % f.size()], b);
    n[0] += (a[1] - b[1]) * (a[2] + b[2]);
    n[1] += (a[2] - b[2]) * (a[0] + b[0]);
    n[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
}

vtkSmartPointer<vtkPolyData> ReadData(const std::string& name)
{
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName((std::string(TRITOQUAD_DATA_DIR) + "/" + name).c_str());
  reader->Update();
  vtkSmartPointer<vtkPolyData> mesh = reader->GetOutput();
  if (mesh->GetNumberOfCells() == 0)
  {
    throw std::runtime_error("cannot read sample " + name);
  }
  return mesh;
}

vtkSmartPointer<vtkPolyData> JitteredGrid(vtkIdType triangles, bool curved)
{
  const vtkIdType m = static_cast<vtkIdType>(std::lround(std::sqrt(triangles / 2.0)));
  vtkNew<vtkMinimalStandardRandomSequence> random;
  random->SetSeed(7);
  vtkNew<vtkFloatArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples((m + 1) * (m + 1));
  const double h = 1.0 / m;
  for (vtkIdType j = 0; j <= m; ++j)
  {
    for (vtkIdType i = 0; i <= m; ++i)
    {
      double x = i * h, y = j * h;
      if (i > 0 && i < m && j > 0 && j < m)
      {
        x += 0.3 * h * (2.0 * random->GetNextValue() - 1.0);
        y += 0.3 * h * (2.0 * random->GetNextValue() - 1.0);
      }
      const double z = curved ? 0.15 * std::sin(3.0 * x) * std::cos(2.0 * y) : 0.0;
      xyz->SetTuple3(j * (m + 1) + i, x, y, z);
    }
  }
  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(2 * m * m + 1);
  connectivity->SetNumberOfValues(6 * m * m);
  vtkIdType t = 0;
  for (vtkIdType j = 0; j < m; ++j)
  {
    for (vtkIdType i = 0; i < m; ++i)
    {
      const vtkIdType a = j * (m + 1) + i, b = a + 1, c = a + m + 2, d = a + m + 1;
      double pa[3], pb[3], pc[3], pd[3];
      points->GetPoint(a, pa);
      points->GetPoint(b, pb);
      points->GetPoint(c, pc);
      points->GetPoint(d, pd);
      const double ac = std::hypot(pc[0] - pa[0], pc[1] - pa[1]);
      const double bd = std::hypot(pd[0] - pb[0], pd[1] - pb[1]);
      const vtkIdType tris[2][3] = { { a, b, c }, { a, c, d } };
      const vtkIdType other[2][3] = { { a, b, d }, { b, c, d } };
      for (int k = 0; k < 2; ++k)
      {
        for (int v = 0; v < 3; ++v)
        {
          connectivity->SetValue(3 * t + v, ac <= bd ? tris[k][v] : other[k][v]);
        }
        offsets->SetValue(t, 3 * t);
        ++t;
      }
    }
  }
  offsets->SetValue(t, 3 * t);
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, connectivity);
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  return mesh;
}

vtkSmartPointer<vtkPolyData> EquilateralRows(int columns, int rows, int flips, int seed)
{
  const double h = std::sqrt(3.0) / 2.0;
  std::vector<double> xyz;
  for (int j = 0; j < rows; ++j)
  {
    for (int i = 0; i < columns; ++i)
    {
      xyz.insert(xyz.end(), { i + (j % 2 ? 0.5 : 0.0), j * h, 0.0 });
    }
  }
  auto id = [columns](int i, int j) { return vtkIdType(j) * columns + i; };
  std::vector<std::vector<vtkIdType>> cells;
  for (int j = 0; j + 1 < rows; ++j)
  {
    for (int i = 0; i + 1 < columns; ++i)
    {
      if (j % 2 == 0)
      {
        cells.push_back({ id(i, j), id(i + 1, j), id(i, j + 1) });
        cells.push_back({ id(i + 1, j), id(i + 1, j + 1), id(i, j + 1) });
      }
      else
      {
        cells.push_back({ id(i, j), id(i + 1, j), id(i + 1, j + 1) });
        cells.push_back({ id(i, j), id(i + 1, j + 1), id(i, j + 1) });
      }
    }
  }
  // The inner edges near the sides, each with its two triangles.
  std::map<std::pair<vtkIdType, vtkIdType>, std::vector<size_t>> uses;
  for (size_t t = 0; t < cells.size(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const vtkIdType a = cells[t][k], b = cells[t][(k + 1) % 3];
      uses[{ std::min(a, b), std::max(a, b) }].push_back(t);
    }
  }
  std::vector<std::pair<vtkIdType, vtkIdType>> near;
  for (const auto& edge : uses)
  {
    const double x = 0.5 * (xyz[3 * edge.first.first] + xyz[3 * edge.first.second]);
    const double side = std::min(x, columns - 1.5 - x);
    if (edge.second.size() == 2 && side >= 1.0 && side <= 3.0)
    {
      near.push_back(edge.first);
    }
  }
  vtkNew<vtkMinimalStandardRandomSequence> random;
  random->SetSeed(seed);
  std::vector<bool> flipped(cells.size(), false);
  for (int done = 0, tries = 0; done < flips && tries < 100 * flips; ++tries)
  {
    random->Next();
    const auto edge = near[static_cast<size_t>(random->GetValue() * near.size()) % near.size()];
    const size_t t0 = uses[edge][0], t1 = uses[edge][1];
    if (flipped[t0] || flipped[t1])
    {
      continue;
    }
    // t0 runs a -> b, t1 b -> a; their third corners c and e. The flipped pair keeps the
    // orientation: (c, a, e) and (e, b, c).
    const size_t k = std::find(cells[t0].begin(), cells[t0].end(), edge.first) - cells[t0].begin();
    const bool forward = cells[t0][(k + 1) % 3] == edge.second;
    const vtkIdType a = forward ? edge.first : edge.second;
    const vtkIdType b = forward ? edge.second : edge.first;
    auto third = [&](size_t t)
    {
      for (const vtkIdType p : cells[t])
      {
        if (p != a && p != b)
        {
          return p;
        }
      }
      return vtkIdType(-1);
    };
    const vtkIdType c = third(t0), e = third(t1);
    cells[t0] = { c, a, e };
    cells[t1] = { e, b, c };
    flipped[t0] = flipped[t1] = true;
    ++done;
  }
  return MakeMesh(xyz, cells);
}

vtkSmartPointer<vtkPolyData> PlanarDelaunay(int numberOfPoints, int seed)
{
  vtkNew<vtkMinimalStandardRandomSequence> random;
  random->SetSeed(seed);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int i = 0; i < numberOfPoints; ++i)
  {
    const double x = random->GetNextValue();
    const double y = random->GetNextValue();
    points->InsertNextPoint(x, y, 0.0);
  }
  return Triangulate(points);
}

vtkSmartPointer<vtkPolyData> Shuffled(vtkPolyData* mesh, int seed)
{
  vtkNew<vtkMinimalStandardRandomSequence> random;
  random->SetSeed(seed);
  auto permutation = [&](vtkIdType n)
  {
    std::vector<vtkIdType> order(n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      order[i] = i;
    }
    for (vtkIdType i = n - 1; i > 0; --i) // Fisher-Yates
    {
      const vtkIdType j = std::min(i, static_cast<vtkIdType>(random->GetNextValue() * (i + 1)));
      std::swap(order[i], order[j]);
    }
    return order;
  };
  // newPoint[old] and the cells in a random order, each cell's corners renumbered.
  const std::vector<vtkIdType> pointOrder = permutation(mesh->GetNumberOfPoints());
  std::vector<vtkIdType> newPoint(pointOrder.size());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (vtkIdType i = 0; i < static_cast<vtkIdType>(pointOrder.size()); ++i)
  {
    newPoint[pointOrder[i]] = i;
    points->InsertNextPoint(mesh->GetPoint(pointOrder[i]));
  }
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkIdList> ids;
  for (const vtkIdType c : permutation(mesh->GetNumberOfCells()))
  {
    mesh->GetCellPoints(c, ids);
    for (vtkIdType i = 0; i < ids->GetNumberOfIds(); ++i)
    {
      ids->SetId(i, newPoint[ids->GetId(i)]);
    }
    polys->InsertNextCell(ids);
  }
  vtkNew<vtkPolyData> shuffled;
  shuffled->SetPoints(points);
  shuffled->SetPolys(polys);
  return shuffled;
}

vtkSmartPointer<vtkPolyData> ScatteredDisk(int numberOfPoints, int seed, bool curved)
{
  vtkNew<vtkMinimalStandardRandomSequence> random;
  random->SetSeed(seed);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  const int rim = static_cast<int>(2.0 * std::sqrt(static_cast<double>(numberOfPoints)));
  for (int i = 0; i < rim; ++i)
  {
    const double a = 2.0 * vtkMath::Pi() * i / rim;
    points->InsertNextPoint(std::cos(a), std::sin(a), 0.0);
  }
  while (points->GetNumberOfPoints() < numberOfPoints)
  {
    const double x = 2.0 * random->GetNextValue() - 1.0;
    const double y = 2.0 * random->GetNextValue() - 1.0;
    if (x * x + y * y < 0.95)
    {
      points->InsertNextPoint(x, y, 0.0);
    }
  }
  vtkSmartPointer<vtkPolyData> mesh = Triangulate(points);
  if (curved)
  {
    for (vtkIdType i = 0; i < mesh->GetNumberOfPoints(); ++i)
    {
      double x[3];
      mesh->GetPoint(i, x);
      x[2] = std::sqrt(std::max(0.0, 1.0 - x[0] * x[0] - x[1] * x[1]));
      mesh->GetPoints()->SetPoint(i, x);
    }
  }
  return mesh;
}

vtkSmartPointer<vtkPolyData> SliveredCadPart(int resolution)
{
  std::vector<double> xyz;
  std::vector<std::vector<vtkIdType>> cells;
  auto ring = [&](double r, double z, int n, double phase)
  {
    const vtkIdType first = static_cast<vtkIdType>(xyz.size() / 3);
    for (int i = 0; i < n; ++i)
    {
      const double a = 2.0 * vtkMath::Pi() * (i + phase) / n;
      xyz.insert(xyz.end(), { r * std::cos(a), r * std::sin(a), z });
    }
    return first;
  };
  // Two rings joined by slivers, walking both by angle (as CAD exporters do); a is below or
  // outside b, so that the band faces outwards.
  auto band = [&](vtkIdType a, int na, vtkIdType b, int nb)
  {
    int i = 0, j = 0;
    while (i < na || j < nb)
    {
      if (j >= nb || (i < na && (i + 1) * nb <= (j + 1) * na))
      {
        cells.push_back({ a + i % na, a + (i + 1) % na, b + j % nb });
        ++i;
      }
      else
      {
        cells.push_back({ a + i % na, b + (j + 1) % nb, b + j % nb });
        ++j;
      }
    }
  };
  const int n = resolution;
  const vtkIdType r0 = ring(1.0, 0.0, n, 0.0), r1 = ring(1.0, 0.9, n, 0.0);
  const vtkIdType f1 = ring(0.99, 0.96, n, 0.5), f2 = ring(0.96, 0.99, n, 0.0);
  const vtkIdType f3 = ring(0.9, 1.0, n, 0.5);
  const int n1 = n / 3 | 1, n2 = 7;
  const vtkIdType c1 = ring(0.5, 1.0, n1, 0.0), c2 = ring(0.15, 1.0, n2, 0.0);
  const vtkIdType top = static_cast<vtkIdType>(xyz.size() / 3);
  xyz.insert(xyz.end(), { 0.0, 0.0, 1.0 });
  band(r0, n, r1, n);
  band(r1, n, f1, n);
  band(f1, n, f2, n);
  band(f2, n, f3, n);
  band(f3, n, c1, n1);
  band(c1, n1, c2, n2);
  for (int i = 0; i < n2; ++i)
  {
    cells.push_back({ c2 + i, c2 + (i + 1) % n2, top });
  }
  for (int i = 1; i + 1 < n; ++i)
  {
    cells.push_back({ r0, r0 + i + 1, r0 + i });
  }
  return MakeMesh(xyz, cells);
}

vtkSmartPointer<vtkPolyData> MakeMesh(
  const std::vector<double>& xyz, const std::vector<std::vector<vtkIdType>>& cells)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (size_t i = 0; i + 2 < xyz.size(); i += 3)
  {
    points->InsertNextPoint(xyz[i], xyz[i + 1], xyz[i + 2]);
  }
  vtkNew<vtkCellArray> polys;
  for (const auto& c : cells)
  {
    polys->InsertNextCell(static_cast<vtkIdType>(c.size()), c.data());
  }
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  return mesh;
}

vtkSmartPointer<vtkPolyData> TriangulatedCube(int n)
{
  // Each face: (n+1)^2 own points (duplicates on shared edges are merged below by key).
  std::map<std::array<long, 3>, vtkIdType> ids;
  std::vector<double> xyz;
  auto point = [&](double x, double y, double z)
  {
    const std::array<long, 3> key = { std::lround(x * 1000), std::lround(y * 1000),
      std::lround(z * 1000) };
    auto it = ids.find(key);
    if (it != ids.end())
    {
      return it->second;
    }
    const vtkIdType id = static_cast<vtkIdType>(xyz.size() / 3);
    xyz.insert(xyz.end(), { x, y, z });
    ids[key] = id;
    return id;
  };
  std::vector<std::vector<vtkIdType>> cells;
  // Face frames (origin corner, u axis, v axis) with u x v pointing outward.
  const double frames[6][9] = {
    { 1, -1, -1, 0, 1, 0, 0, 0, 1 },
    { -1, -1, -1, 0, 0, 1, 0, 1, 0 },
    { -1, 1, -1, 0, 0, 1, 1, 0, 0 },
    { -1, -1, -1, 1, 0, 0, 0, 0, 1 },
    { -1, -1, 1, 1, 0, 0, 0, 1, 0 },
    { -1, -1, -1, 0, 1, 0, 1, 0, 0 },
  };
  for (const auto& f : frames)
  {
    auto at = [&](int i, int j)
    {
      const double s = 2.0 * i / n, t = 2.0 * j / n;
      return point(
        f[0] + s * f[3] + t * f[6], f[1] + s * f[4] + t * f[7], f[2] + s * f[5] + t * f[8]);
    };
    for (int i = 0; i < n; ++i)
    {
      for (int j = 0; j < n; ++j)
      {
        const vtkIdType a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
        if ((i + j) % 2 == 0)
        {
          cells.push_back({ a, b, c });
          cells.push_back({ a, c, d });
        }
        else
        {
          cells.push_back({ a, b, d });
          cells.push_back({ b, c, d });
        }
      }
    }
  }
  return MakeMesh(xyz, cells);
}

vtkSmartPointer<vtkPolyData> TriangulatedCylinder(int resolution)
{
  // Side: 4 rings of `resolution` points, z in [0, 1]; caps: fans around a centre point.
  std::vector<double> xyz;
  const int rings = 4;
  for (int r = 0; r < rings; ++r)
  {
    for (int i = 0; i < resolution; ++i)
    {
      const double phi = 2.0 * vtkMath::Pi() * i / resolution;
      xyz.insert(xyz.end(), { std::cos(phi), std::sin(phi), r / (rings - 1.0) });
    }
  }
  const vtkIdType bottom = static_cast<vtkIdType>(xyz.size() / 3);
  xyz.insert(xyz.end(), { 0.0, 0.0, 0.0 });
  const vtkIdType top = bottom + 1;
  xyz.insert(xyz.end(), { 0.0, 0.0, 1.0 });
  std::vector<std::vector<vtkIdType>> cells;
  for (int r = 0; r + 1 < rings; ++r)
  {
    for (int i = 0; i < resolution; ++i)
    {
      const vtkIdType a = r * resolution + i, b = r * resolution + (i + 1) % resolution;
      const vtkIdType c = b + resolution, d = a + resolution;
      cells.push_back({ a, b, c });
      cells.push_back({ a, c, d });
    }
  }
  for (int i = 0; i < resolution; ++i)
  {
    const vtkIdType a = i, b = (i + 1) % resolution;
    cells.push_back({ bottom, b, a });
    const vtkIdType c = (rings - 1) * resolution + i,
                    d = (rings - 1) * resolution + (i + 1) % resolution;
    cells.push_back({ top, c, d });
  }
  return MakeMesh(xyz, cells);
}

vtkSmartPointer<vtkPolyData> Convert(
  vtkPolyData* input, const std::function<void(vtkTriangleToQuadFilter*)>& configure)
{
  vtkNew<vtkTriangleToQuadFilter> filter;
  filter->SetInputData(input);
  if (configure)
  {
    configure(filter);
  }
  filter->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->ShallowCopy(filter->GetOutput());
  return out;
}

CellCounts CountCells(vtkPolyData* mesh)
{
  CellCounts counts;
  for (vtkIdType i = 0; i < mesh->GetNumberOfCells(); ++i)
  {
    switch (mesh->GetCellType(i))
    {
      case VTK_TRIANGLE:
        ++counts.Triangles;
        break;
      case VTK_QUAD:
        ++counts.Quads;
        break;
      default:
        ++counts.Other;
    }
  }
  return counts;
}

EdgeReport CheckEdges(vtkPolyData* mesh)
{
  EdgeReport report;
  for (const auto& entry : EdgeUses(mesh))
  {
    const auto& uses = entry.second;
    if (uses.size() == 1)
    {
      ++report.Boundary;
    }
    else if (uses.size() == 2)
    {
      ++report.Interior;
      report.SameDirection += uses[0] == uses[1] ? 1 : 0;
    }
    else
    {
      ++report.OverUsed;
    }
  }
  return report;
}

double Diagonal(vtkPolyData* mesh)
{
  double b[6];
  mesh->GetBounds(b);
  return std::sqrt(
    (b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
}

std::set<vtkIdType> HangingNodes(vtkPolyData* mesh, double relativeTolerance)
{
  const double tol = relativeTolerance * Diagonal(mesh);
  vtkNew<vtkStaticPointLocator> locator;
  locator->SetDataSet(mesh);
  locator->BuildLocator();
  const std::set<vtkIdType> used = UsedPoints(mesh);
  std::set<vtkIdType> hanging;
  vtkNew<vtkIdList> near;
  for (const auto& entry : EdgeUses(mesh))
  {
    double a[3], b[3], mid[3];
    mesh->GetPoint(entry.first.first, a);
    mesh->GetPoint(entry.first.second, b);
    for (int k = 0; k < 3; ++k)
    {
      mid[k] = 0.5 * (a[k] + b[k]);
    }
    const double radius = 0.5 * std::sqrt(vtkMath::Distance2BetweenPoints(a, b)) + tol;
    locator->FindPointsWithinRadius(radius, mid, near);
    for (vtkIdType i = 0; i < near->GetNumberOfIds(); ++i)
    {
      const vtkIdType p = near->GetId(i);
      if (p == entry.first.first || p == entry.first.second || !used.count(p))
      {
        continue;
      }
      double x[3];
      mesh->GetPoint(p, x);
      if (SegmentDistance(x, a, b) <= tol && vtkMath::Distance2BetweenPoints(x, a) > tol * tol &&
        vtkMath::Distance2BetweenPoints(x, b) > tol * tol)
      {
        hanging.insert(p);
      }
    }
  }
  return hanging;
}

std::string ConformingQuadsDefect(vtkPolyData* mesh)
{
  const CellCounts counts = CountCells(mesh);
  const EdgeReport edges = CheckEdges(mesh);
  std::string defect;
  auto add = [&defect](vtkIdType count, const char* what)
  {
    if (count > 0)
    {
      defect += (defect.empty() ? "" : ", ") + std::to_string(count) + " " + what;
    }
  };
  if (counts.Quads == 0)
  {
    defect = "no quad";
  }
  add(counts.Triangles, "triangles");
  add(counts.Other, "other cells");
  add(edges.OverUsed, "edges used by more than two faces");
  add(edges.SameDirection, "edges used twice the same way");
  add(static_cast<vtkIdType>(HangingNodes(mesh).size()), "hanging nodes");
  return defect;
}

double SurfaceArea(vtkPolyData* mesh)
{
  double area = 0.0;
  for (const auto& f : Faces(mesh))
  {
    double p0[3], p1[3], p2[3];
    mesh->GetPoint(f[0], p0);
    for (size_t i = 1; i + 1 < f.size(); ++i)
    {
      mesh->GetPoint(f[i], p1);
      mesh->GetPoint(f[i + 1], p2);
      area += TriangleArea(p0, p1, p2);
    }
  }
  return area;
}

double MaxDistanceToSurface(vtkPolyData* mesh, vtkPolyData* input)
{
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(input);
  locator->BuildLocator();
  vtkNew<vtkGenericCell> cell;
  double worst = 0.0;
  for (vtkIdType p : UsedPoints(mesh))
  {
    double x[3], closest[3], dist2;
    vtkIdType cellId;
    int subId;
    mesh->GetPoint(p, x);
    locator->FindClosestPoint(x, closest, cell, cellId, subId, dist2);
    worst = std::max(worst, std::sqrt(dist2));
  }
  return worst;
}

double MaxBoundaryDistance(vtkPolyData* mesh, vtkPolyData* input)
{
  std::vector<std::pair<vtkIdType, vtkIdType>> inputBoundary;
  for (const auto& entry : EdgeUses(input))
  {
    if (entry.second.size() == 1)
    {
      inputBoundary.push_back(entry.first);
    }
  }
  std::set<vtkIdType> outputBoundaryPoints;
  for (const auto& entry : EdgeUses(mesh))
  {
    if (entry.second.size() == 1)
    {
      outputBoundaryPoints.insert(entry.first.first);
      outputBoundaryPoints.insert(entry.first.second);
    }
  }
  double worst = 0.0;
  for (vtkIdType p : outputBoundaryPoints)
  {
    double x[3];
    mesh->GetPoint(p, x);
    double best = VTK_DOUBLE_MAX;
    for (const auto& e : inputBoundary)
    {
      double a[3], b[3];
      input->GetPoint(e.first, a);
      input->GetPoint(e.second, b);
      best = std::min(best, SegmentDistance(x, a, b));
    }
    worst = std::max(worst, best);
  }
  return worst;
}

vtkIdType CountFlippedFaces(vtkPolyData* output, vtkPolyData* input)
{
  vtkDataArray* parents = output->GetCellData()->GetArray("vtkOriginalCellIds");
  if (!parents)
  {
    return -1;
  }
  const vtkIdType firstPoly = output->GetNumberOfVerts() + output->GetNumberOfLines();
  vtkIdType flipped = 0;
  vtkIdType i = 0;
  for (const auto& f : Faces(output))
  {
    double n[3], m[3];
    Newell(output, f, n);
    vtkIdType npts;
    const vtkIdType* pts;
    input->GetCellPoints(static_cast<vtkIdType>(parents->GetTuple1(firstPoly + i)), npts, pts);
    Newell(input, std::vector<vtkIdType>(pts, pts + npts), m);
    flipped += vtkMath::Dot(n, m) > 0.0 ? 0 : 1;
    ++i;
  }
  return flipped;
}

void ScaledJacobian(vtkPolyData* mesh, double& minimum, double& mean)
{
  vtkNew<vtkMeshQuality> quality;
  quality->SetInputData(mesh);
  quality->SetQuadQualityMeasureToScaledJacobian();
  quality->Update();
  vtkDataArray* values = quality->GetOutput()->GetCellData()->GetArray("Quality");
  minimum = VTK_DOUBLE_MAX;
  double sum = 0.0;
  vtkIdType count = 0;
  for (vtkIdType i = 0; i < mesh->GetNumberOfCells(); ++i)
  {
    if (mesh->GetCellType(i) == VTK_QUAD)
    {
      minimum = std::min(minimum, values->GetTuple1(i));
      sum += values->GetTuple1(i);
      ++count;
    }
  }
  mean = count ? sum / count : 0.0;
}

void QuadEta(vtkPolyData* mesh, double& minimum, double& mean)
{
  minimum = VTK_DOUBLE_MAX;
  double sum = 0.0;
  vtkIdType count = 0;
  for (const auto& f : Faces(mesh))
  {
    if (f.size() != 4)
    {
      continue;
    }
    double p[4][3], n[3];
    for (int i = 0; i < 4; ++i)
    {
      mesh->GetPoint(f[i], p[i]);
    }
    Newell(mesh, f, n);
    const double eta = tritoquad::QuadQuality(p[0], p[1], p[2], p[3], n);
    minimum = std::min(minimum, eta);
    sum += eta;
    ++count;
  }
  mean = count ? sum / count : 0.0;
}

vtkIdType CountDegenerateQuads(vtkPolyData* mesh)
{
  vtkIdType bad = 0;
  for (const auto& f : Faces(mesh))
  {
    if (f.size() != 4)
    {
      continue;
    }
    double n[3];
    Newell(mesh, f, n);
    vtkMath::Normalize(n);
    bool ok = true;
    for (int i = 0; i < 4; ++i)
    {
      double p[3], next[3], prev[3], a[3], b[3], c[3];
      mesh->GetPoint(f[i], p);
      mesh->GetPoint(f[(i + 1) % 4], next);
      mesh->GetPoint(f[(i + 3) % 4], prev);
      vtkMath::Subtract(next, p, a);
      vtkMath::Subtract(prev, p, b);
      vtkMath::Cross(a, b, c);
      const double lengths = vtkMath::Norm(a) * vtkMath::Norm(b);
      ok = ok && lengths > 0.0 && vtkMath::Dot(c, n) > 1e-9 * lengths;
    }
    bad += ok ? 0 : 1;
  }
  return bad;
}

CoreMesh ToCore(vtkPolyData* triangles)
{
  CoreMesh core;
  for (const auto& f : Faces(triangles))
  {
    if (f.size() != 3)
    {
      throw std::runtime_error("ToCore needs a pure triangle mesh");
    }
    core.Tris.insert(core.Tris.end(), f.begin(), f.end());
  }
  core.NumberOfTriangles = static_cast<vtkIdType>(core.Tris.size() / 3);
  core.Coords.resize(3 * triangles->GetNumberOfPoints());
  for (vtkIdType i = 0; i < triangles->GetNumberOfPoints(); ++i)
  {
    triangles->GetPoint(i, &core.Coords[3 * i]);
  }
  return core;
}

std::vector<std::pair<vtkIdType, vtkIdType>> AdmissiblePairs(
  vtkPolyData* triangles, double featureAngle, double minimumQuality)
{
  // From first principles, sharing no code with tritoquad::ScoreCandidatePairs: the edges of a
  // map of point pairs, the corners' angles by acos.
  const CoreMesh core = ToCore(triangles);
  const vtkIdType n = core.NumberOfTriangles;
  auto point = [&core](vtkIdType id) { return &core.Coords[3 * id]; };
  auto unitNormal = [&](vtkIdType t, double normal[3])
  {
    const vtkIdType* c = &core.Tris[3 * t];
    double ab[3], ac[3];
    vtkMath::Subtract(point(c[1]), point(c[0]), ab);
    vtkMath::Subtract(point(c[2]), point(c[0]), ac);
    vtkMath::Cross(ab, ac, normal);
    vtkMath::Normalize(normal);
  };
  // Edge (lower, higher point) -> its uses (triangle, whether it runs lower -> higher).
  std::map<std::pair<vtkIdType, vtkIdType>, std::vector<std::pair<vtkIdType, bool>>> uses;
  for (vtkIdType t = 0; t < n; ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      const vtkIdType a = core.Tris[3 * t + k], b = core.Tris[3 * t + (k + 1) % 3];
      uses[{ std::min(a, b), std::max(a, b) }].push_back({ t, a < b });
    }
  }
  std::vector<std::pair<vtkIdType, vtkIdType>> pairs;
  for (const auto& edge : uses)
  {
    const auto& u = edge.second;
    // A manifold edge, run in opposite directions by its two triangles.
    if (u.size() != 2 || u[0].second == u[1].second)
    {
      continue;
    }
    const vtkIdType t = u[0].first, v = u[1].first;
    double nt[3], nv[3];
    unitNormal(t, nt);
    unitNormal(v, nv);
    const double dihedral =
      vtkMath::DegreesFromRadians(std::acos(std::max(-1.0, std::min(1.0, vtkMath::Dot(nt, nv)))));
    if (dihedral > featureAngle)
    {
      continue;
    }
    // The quad: t's corners from the edge's end around to its start, then v's opposite corner.
    const vtkIdType lower = edge.first.first, higher = edge.first.second;
    const vtkIdType from = u[0].second ? lower : higher, to = u[0].second ? higher : lower;
    auto opposite = [&](vtkIdType tri)
    {
      for (int k = 0; k < 3; ++k)
      {
        const vtkIdType p = core.Tris[3 * tri + k];
        if (p != lower && p != higher)
        {
          return p;
        }
      }
      return vtkIdType(-1);
    };
    const vtkIdType quad[4] = { to, opposite(t), from, opposite(v) };
    const double mean[3] = { nt[0] + nv[0], nt[1] + nv[1], nt[2] + nv[2] };
    const double meanLength = vtkMath::Norm(mean);
    bool convex = meanLength > 0.0;
    double worst = 0.0; // largest deviation from 90 degrees
    for (int i = 0; i < 4 && convex; ++i)
    {
      double in[3], out[3], turn[3];
      vtkMath::Subtract(point(quad[i]), point(quad[(i + 3) % 4]), in);
      vtkMath::Subtract(point(quad[(i + 1) % 4]), point(quad[i]), out);
      const double lengths = vtkMath::Norm(in) * vtkMath::Norm(out);
      vtkMath::Cross(in, out, turn);
      // Strictly convex: each corner turns the same way about the mean normal, by more than 1
      // degree (and less than 179).
      convex = lengths > 0.0 &&
        vtkMath::Dot(turn, mean) / (lengths * meanLength) >
          std::sin(vtkMath::RadiansFromDegrees(1.0));
      double back[3] = { -in[0], -in[1], -in[2] };
      const double corner = vtkMath::DegreesFromRadians(
        std::acos(std::max(-1.0, std::min(1.0, vtkMath::Dot(back, out) / lengths))));
      worst = std::max(worst, std::abs(90.0 - corner));
    }
    if (convex && std::max(0.0, 1.0 - worst / 90.0) >= minimumQuality)
    {
      pairs.emplace_back(std::min(t, v), std::max(t, v));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

vtkIdType MaximumMatchingSize(vtkPolyData* triangles, double featureAngle, double minimumQuality)
{
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;
  Graph graph(triangles->GetNumberOfCells());
  for (const auto& pair : AdmissiblePairs(triangles, featureAngle, minimumQuality))
  {
    boost::add_edge(pair.first, pair.second, graph);
  }
  std::vector<boost::graph_traits<Graph>::vertex_descriptor> mate(triangles->GetNumberOfCells());
  boost::edmonds_maximum_cardinality_matching(graph, &mate[0]);
  return static_cast<vtkIdType>(boost::matching_size(graph, &mate[0]));
}

vtkIdType FieldValue(vtkPolyData* mesh, const char* name)
{
  vtkDataArray* a = mesh->GetFieldData()->GetArray(name);
  return a ? static_cast<vtkIdType>(a->GetTuple1(0)) : -1;
}

//------------------------------------------------------------------------------
void ProgressRecorder::Execute(vtkObject* caller, unsigned long, void* data)
{
  const double value = *static_cast<double*>(data);
  this->Values.push_back(value);
  if (this->AbortAt >= 0 && value >= this->AbortAt)
  {
    static_cast<vtkAlgorithm*>(caller)->AbortExecuteOn();
  }
}

//------------------------------------------------------------------------------
QuadShape Shape(vtkPolyData* mesh, vtkIdType cell)
{
  vtkIdType npts;
  const vtkIdType* pts;
  mesh->GetCellPoints(cell, npts, pts);
  double p[4][3];
  for (int i = 0; i < 4; ++i)
  {
    mesh->GetPoint(pts[i], p[i]);
  }
  double n[3];
  Newell(mesh, std::vector<vtkIdType>(pts, pts + 4), n);
  QuadShape shape;
  shape.Convex = true;
  double worst = 0.0;
  for (int i = 0; i < 4; ++i)
  {
    double u[3], v[3], c[3];
    vtkMath::Subtract(p[(i + 1) % 4], p[i], u);
    vtkMath::Subtract(p[(i + 3) % 4], p[i], v);
    vtkMath::Cross(u, v, c);
    shape.Convex = shape.Convex && vtkMath::Dot(c, n) > 0.0;
    const double angle = vtkMath::DegreesFromRadians(std::acos(
      std::max(-1.0, std::min(1.0, vtkMath::Dot(u, v) / (vtkMath::Norm(u) * vtkMath::Norm(v))))));
    worst = std::max(worst, std::abs(angle - 90.0));
  }
  shape.Eta = shape.Convex ? std::max(0.0, 1.0 - worst / 90.0) : 0.0;
  shape.Fold = 180.0;
  for (int d = 0; d < 2; ++d)
  {
    double ab[3], ac[3], ae[3], n1[3], n2[3];
    vtkMath::Subtract(p[d + 1], p[d], ab);
    vtkMath::Subtract(p[d + 2], p[d], ac);
    vtkMath::Subtract(p[(d + 3) % 4], p[d], ae);
    vtkMath::Cross(ab, ac, n1);
    vtkMath::Cross(ac, ae, n2);
    shape.Fold =
      std::min(shape.Fold, vtkMath::DegreesFromRadians(vtkMath::AngleBetweenVectors(n1, n2)));
  }
  return shape;
}

std::vector<double> ScaledJacobians(vtkPolyData* mesh)
{
  vtkNew<vtkMeshQuality> quality;
  quality->SetInputData(mesh);
  quality->SetQuadQualityMeasureToScaledJacobian();
  quality->Update();
  vtkDataArray* values = quality->GetOutput()->GetCellData()->GetArray("Quality");
  std::vector<double> result(mesh->GetNumberOfCells());
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    result[c] = values->GetTuple1(c);
  }
  return result;
}
}
