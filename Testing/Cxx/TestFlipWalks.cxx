// Stage 2 in Flip Walks mode (tqFlipWalks.h): isolated triangles walked through the quads until
// two meet. Checked on generated meshes with isolated triangles (scattered disks and hemisphere,
// a slivered CAD-like part, a creased cube, a mesh with regions), against the definitions: all
// quads, conforming, the input's points kept, boundary and area kept, no quad across a crease or
// a region border, and fewer quads than the conforming division.
#include "TestHelpers.h"

#include "tqConvert.h"
#include "tqGeometry.h"
#include "tqLocality.h" // RenumberingThresholdForTesting

#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkIdTypeArray.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSMPTools.h"
#include "vtkUnsignedCharArray.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

using namespace tqtest;

namespace
{
auto Mode(int mode, bool repair = true)
{
  return [=](vtkTriangleToQuadFilter* f)
  {
    f->SetAllQuadMode(mode);
    f->SetRepairLeftovers(repair);
  };
}

// Components (a representative triangle per triangle) of the triangles that a pair or a walk may
// join (the walls of tqFlipWalks.h:
// boundary, non-manifold and inconsistent edges, creases above featureAngle, region borders),
// computed here with a union-find. A component with an odd count always keeps a triangle.
std::vector<vtkIdType> Components(vtkPolyData* mesh, double featureAngle, const char* region)
{
  const vtkIdType n = mesh->GetNumberOfCells();
  std::vector<vtkIdType> parent(n);
  for (vtkIdType t = 0; t < n; ++t)
  {
    parent[t] = t;
  }
  auto find = [&](vtkIdType t)
  {
    while (parent[t] != t)
    {
      t = parent[t] = parent[parent[t]];
    }
    return t;
  };
  std::map<std::pair<vtkIdType, vtkIdType>, std::vector<vtkIdType>> uses;
  std::vector<std::array<double, 3>> normal(n);
  for (vtkIdType t = 0; t < n; ++t)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    mesh->GetCellPoints(t, npts, pts);
    double nt[3];
    Newell(mesh, std::vector<vtkIdType>(pts, pts + 3), nt);
    vtkMath::Normalize(nt);
    std::copy(nt, nt + 3, normal[t].begin());
    for (int k = 0; k < 3; ++k)
    {
      uses[{ pts[k], pts[(k + 1) % 3] }].push_back(t);
    }
  }
  vtkDataArray* labels = region ? mesh->GetCellData()->GetArray(region) : nullptr;
  const double cosFeature = std::cos(vtkMath::RadiansFromDegrees(featureAngle));
  for (const auto& e : uses)
  {
    const auto back = uses.find({ e.first.second, e.first.first });
    if (e.first.first > e.first.second || e.second.size() != 1 || back == uses.end() ||
      back->second.size() != 1 || uses.count({ e.first.first, e.first.second }) != 1)
    {
      continue;
    }
    const vtkIdType t = e.second[0], u = back->second[0];
    if (vtkMath::Dot(normal[t].data(), normal[u].data()) < cosFeature ||
      (labels && labels->GetTuple1(t) != labels->GetTuple1(u)))
    {
      continue;
    }
    parent[find(t)] = find(u);
  }
  for (vtkIdType t = 0; t < n; ++t)
  {
    parent[t] = find(t);
  }
  return parent;
}

vtkIdType OddComponents(vtkPolyData* mesh, double featureAngle, const char* region = nullptr)
{
  std::map<vtkIdType, vtkIdType> size;
  for (vtkIdType c : Components(mesh, featureAngle, region))
  {
    ++size[c];
  }
  vtkIdType odd = 0;
  for (const auto& s : size)
  {
    odd += s.second % 2;
  }
  return odd;
}

// What every Flip Walks output must be, checked on out (converted from the triangles of input):
// all quads, conforming (every edge used once on the boundary or twice the opposite ways, no
// hanging node), every quad strictly convex (every corner turning by more than 1 degree about
// the quad's normal) and folded no more than 30 degrees, input points where they were, the
// boundary curve kept, as many triangles divided as the walks left.
void ExpectValidFlipWalks(vtkPolyData* input, vtkPolyData* out)
{
  const CellCounts counts = CountCells(out);
  EXPECT_EQ(counts.Triangles, 0);
  EXPECT_EQ(counts.Other, 0);
  const EdgeReport edges = CheckEdges(out);
  EXPECT_EQ(edges.OverUsed, 0);
  EXPECT_EQ(edges.SameDirection, CheckEdges(input).SameDirection);
  EXPECT_TRUE(HangingNodes(out).empty());
  for (vtkIdType p = 0; p < input->GetNumberOfPoints(); ++p)
  {
    double a[3], b[3];
    input->GetPoint(p, a);
    out->GetPoint(p, b);
    ASSERT_EQ(vtkMath::Distance2BetweenPoints(a, b), 0.0) << "input point " << p << " moved";
  }
  EXPECT_LE(MaxBoundaryDistance(out, input), 1e-12 * Diagonal(input));
  const std::vector<double> sj = ScaledJacobians(out);
  vtkDataArray* origin = out->GetCellData()->GetArray("TriToQuadOrigin");
  vtkIdType invalid = 0;
  for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
  {
    // Walked quads (origin 5) turn by more than 1 degree at every corner, as admissible pairs
    // do; the conforming division's pieces are valid (tested in TestSmoothing as well).
    const QuadShape s = Shape(out, c);
    const double least = origin->GetTuple1(c) == tritoquad::WalkedQuad ? 1.0 / 90.0 : 0.0;
    const bool ok = s.Convex && s.Eta > least && sj[c] > 0.0 && s.Fold <= 30.0 + 1e-9;
    if (!ok && ++invalid <= 3)
    {
      ADD_FAILURE() << "cell " << c << " (origin " << origin->GetTuple1(c) << "): eta " << s.Eta
                    << ", scaled Jacobian " << sj[c] << ", fold " << s.Fold;
    }
  }
  EXPECT_EQ(invalid, 0);
}

vtkSmartPointer<vtkPolyData> WithRegions(vtkPolyData* mesh)
{
  // Two regions split by a wavy line, by triangle centroid.
  vtkSmartPointer<vtkPolyData> copy = vtkSmartPointer<vtkPolyData>::New();
  copy->DeepCopy(mesh);
  vtkNew<vtkDoubleArray> region;
  region->SetName("Region");
  for (vtkIdType c = 0; c < copy->GetNumberOfCells(); ++c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    copy->GetCellPoints(c, npts, pts);
    double x = 0.0, y = 0.0;
    for (vtkIdType i = 0; i < npts; ++i)
    {
      double p[3];
      copy->GetPoint(pts[i], p);
      x += p[0] / npts;
      y += p[1] / npts;
    }
    region->InsertNextValue(x < 0.1 * std::sin(8.0 * y) ? 1.0 : 2.0);
  }
  copy->GetCellData()->AddArray(region);
  return copy;
}
} // namespace

TEST(FlipWalks, AllQuadsConformingOnTheInputPointsWithFewerQuadsThanTheDivision)
{
  // Meshes whose pairing leaves isolated triangles: scattered points (planar, and strongly
  // curved), the bundled scattered hemisphere, a slivered CAD-like part, and a disk of odd count.
  const std::vector<std::pair<std::string, vtkSmartPointer<vtkPolyData>>> meshes = {
    { "hemisphere_scattered", ReadData("hemisphere_scattered.vtp") },
    { "scattered disk", ScatteredDisk(3000, 7, false) },
    { "curved scattered", ScatteredDisk(300, 11, true) },
    { "slivered CAD part", SliveredCadPart(95) }, { "Delaunay", PlanarDelaunay(2000, 5) }
  };
  bool odd = false;
  for (const auto& named : meshes)
  {
    SCOPED_TRACE(named.first);
    vtkPolyData* input = named.second;
    const vtkIdType n = input->GetNumberOfCells();
    odd = odd || n % 2 == 1;
    vtkSmartPointer<vtkPolyData> conforming =
      Convert(input, Mode(vtkTriangleToQuadFilter::CONFORMING));
    vtkSmartPointer<vtkPolyData> walked = Convert(input, Mode(vtkTriangleToQuadFilter::FLIP_WALKS));
    ExpectValidFlipWalks(input, walked);
    // The walks joined triangles the conforming mode divides: fewer quads and added points,
    // never fewer divided triangles than odd components, and every input triangle covered
    // (quads made by walks count two triangles, divided triangles one).
    const vtkIdType divided = FieldValue(walked, "DividedTriangles");
    const vtkIdType walks = FieldValue(walked, "FlipWalks");
    EXPECT_EQ(2 * walks + divided, FieldValue(conforming, "DividedTriangles"));
    EXPECT_GE(divided, OddComponents(input, 30.0));
    if (walks > 0)
    {
      EXPECT_LT(CountCells(walked).Quads, CountCells(conforming).Quads);
      EXPECT_LT(FieldValue(walked, "AddedPoints"), FieldValue(conforming, "AddedPoints"));
    }
    else
    {
      EXPECT_EQ(CountCells(walked).Quads, CountCells(conforming).Quads);
    }
    EXPECT_EQ(
      2 * (FieldValue(walked, "JoinedPairs") + FieldValue(walked, "WalkedQuads")) + divided, n);
    // On a plane the walked quads tile the same area.
    if (named.first == "scattered disk" || named.first == "Delaunay")
    {
      EXPECT_NEAR(SurfaceArea(walked), SurfaceArea(input), 1e-9 * SurfaceArea(input));
    }
    else
    {
      EXPECT_NEAR(SurfaceArea(walked), SurfaceArea(input), 2e-2 * SurfaceArea(input));
    }
  }
  EXPECT_TRUE(odd); // one mesh at least has an odd count
}

TEST(FlipWalks, NoPointAddedWhereEveryIsolatedTriangleCanWalk)
{
  // Every component even, and every isolated triangle joined: exactly one quad per two triangles
  // on the input's own points. The pairing is the greedy one, as in MeshLab, whose flip walks
  // follow its greedy recombination: it leaves isolated triangles all over, near each other (the
  // front's forced moves leave few, far apart). The bundled scattered hemisphere with the repair
  // (170 isolated triangles, some on the rim, which only walks along the rim join), and, without
  // the repair, a jittered grid (planar and curved).
  const std::vector<std::pair<std::string, vtkSmartPointer<vtkPolyData>>> meshes = {
    { "hemisphere_scattered", ReadData("hemisphere_scattered.vtp") },
    { "planar grid", JitteredGrid(20000, false) }, { "curved grid", JitteredGrid(20000, true) }
  };
  for (const auto& named : meshes)
  {
    SCOPED_TRACE(named.first);
    const bool curved = named.first != "planar grid";
    vtkPolyData* input = named.second;
    ASSERT_EQ(OddComponents(input, 30.0), 0);
    vtkSmartPointer<vtkPolyData> out = Convert(input,
      [&](vtkTriangleToQuadFilter* f)
      {
        Mode(vtkTriangleToQuadFilter::FLIP_WALKS, named.first == "hemisphere_scattered")(f);
        f->SetPairingStrategy(vtkTriangleToQuadFilter::GREEDY);
      });
    ExpectValidFlipWalks(input, out);
    EXPECT_GT(FieldValue(out, "FlipWalks"), 80);
    EXPECT_EQ(FieldValue(out, "DividedTriangles"), 0);
    EXPECT_EQ(FieldValue(out, "AddedPoints"), 0);
    EXPECT_EQ(out->GetNumberOfPoints(), input->GetNumberOfPoints());
    EXPECT_EQ(2 * CountCells(out).Quads, input->GetNumberOfCells());
    if (!curved)
    {
      EXPECT_NEAR(SurfaceArea(out), SurfaceArea(input), 1e-9 * SurfaceArea(input));
    }
  }
}

TEST(FlipWalks, NeverAcrossACreaseOrARegionBorder)
{
  // Creases (the slivered part's fillet rings; a strongly curved scattered hemisphere, whose
  // coarse triangles meet at more than 30 degrees in places) and region borders (a wavy line
  // through a Delaunay mesh): every output cell's corners are points of the triangles of one
  // component (walls computed here from the definitions), and no component keeps fewer divided
  // triangles than its parity demands.
  struct Case
  {
    std::string Name;
    vtkSmartPointer<vtkPolyData> Mesh;
    const char* Region;
    bool Repair;
    int Pairing;
  };
  // The slivered part with the greedy pairing: the front's forced moves leave it no isolated
  // triangle to walk.
  const int front = vtkTriangleToQuadFilter::ADVANCING_FRONT;
  const std::vector<Case> cases = { { "slivered CAD part", SliveredCadPart(95), nullptr, false,
                                      vtkTriangleToQuadFilter::GREEDY },
    { "curved scattered", ScatteredDisk(400, 3, true), nullptr, true, front },
    { "regions", WithRegions(PlanarDelaunay(2000, 5)), "Region", false, front },
    { "regions, repaired", WithRegions(PlanarDelaunay(2000, 5)), "Region", true, front } };
  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.Name);
    vtkSmartPointer<vtkPolyData> out = Convert(c.Mesh,
      [&](vtkTriangleToQuadFilter* f)
      {
        f->SetAllQuadMode(vtkTriangleToQuadFilter::FLIP_WALKS);
        f->SetRepairLeftovers(c.Repair);
        f->SetPairingStrategy(c.Pairing);
        if (c.Region)
        {
          f->SetRegionArrayName(c.Region);
        }
      });
    ExpectValidFlipWalks(c.Mesh, out);
    EXPECT_GT(FieldValue(out, "FlipWalks"), 0);
    EXPECT_GE(FieldValue(out, "DividedTriangles"), OddComponents(c.Mesh, 30.0, c.Region));
    // The points of each component's triangles.
    const std::vector<vtkIdType> component = Components(c.Mesh, 30.0, c.Region);
    std::map<vtkIdType, std::set<vtkIdType>> pointsOf;
    for (vtkIdType t = 0; t < c.Mesh->GetNumberOfCells(); ++t)
    {
      vtkIdType npts;
      const vtkIdType* pts;
      c.Mesh->GetCellPoints(t, npts, pts);
      pointsOf[component[t]].insert(pts, pts + npts);
    }
    vtkDataArray* parent = out->GetCellData()->GetArray("vtkOriginalCellIds");
    vtkIdType across = 0;
    for (vtkIdType cell = 0; cell < out->GetNumberOfCells(); ++cell)
    {
      const std::set<vtkIdType>& own =
        pointsOf[component[static_cast<vtkIdType>(parent->GetTuple1(cell))]];
      vtkIdType npts;
      const vtkIdType* pts;
      out->GetCellPoints(cell, npts, pts);
      for (vtkIdType i = 0; i < npts; ++i)
      {
        // Points added by the conforming division lie on or inside their own triangles.
        across += pts[i] < c.Mesh->GetNumberOfPoints() && !own.count(pts[i]) ? 1 : 0;
      }
    }
    EXPECT_EQ(across, 0);
  }
}

TEST(FlipWalks, WalkedQuadsCarryTheDataOfTheTriangleUnderThem)
{
  // Cell data by input triangle (its id as a double) and point data (a linear field): a walked
  // quad (origin 5) is no union of two input triangles, so it has no partner and takes the data
  // of the input triangle under its centroid, which lies within the quad's reach of it; the
  // quads of joined pairs and divided triangles keep theirs.
  vtkSmartPointer<vtkPolyData> input = ReadData("hemisphere_scattered.vtp");
  vtkNew<vtkDoubleArray> id;
  id->SetName("InputId");
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    id->InsertNextValue(static_cast<double>(c));
  }
  input->GetCellData()->AddArray(id);
  vtkSmartPointer<vtkPolyData> out = Convert(input, Mode(vtkTriangleToQuadFilter::FLIP_WALKS));
  vtkDataArray* origin = out->GetCellData()->GetArray("TriToQuadOrigin");
  vtkDataArray* parent = out->GetCellData()->GetArray("vtkOriginalCellIds");
  vtkDataArray* partner = out->GetCellData()->GetArray("vtkPairedCellIds");
  vtkDataArray* copied = out->GetCellData()->GetArray("InputId");
  ASSERT_TRUE(origin && parent && partner && copied);
  vtkIdType walked = 0, splitPieces = 0;
  std::set<vtkIdType> covered;
  for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
  {
    const vtkIdType t = static_cast<vtkIdType>(parent->GetTuple1(c));
    EXPECT_EQ(copied->GetTuple1(c), static_cast<double>(t));
    // Cells of a walked quad: the quad itself, or its pieces where stage 2 split it for a
    // divided triangle's midpoints (a split quad with no partner).
    const bool split = origin->GetTuple1(c) == tritoquad::SplitQuad && partner->GetTuple1(c) < 0;
    splitPieces += split ? 1 : 0;
    if (origin->GetTuple1(c) != tritoquad::WalkedQuad && !split)
    {
      covered.insert(t);
      if (partner->GetTuple1(c) >= 0)
      {
        covered.insert(static_cast<vtkIdType>(partner->GetTuple1(c)));
      }
      continue;
    }
    if (split)
    {
      continue;
    }
    ++walked;
    EXPECT_EQ(partner->GetTuple1(c), -1.0);
    // The quad's centroid and its size against the triangle's centroid.
    vtkIdType npts;
    const vtkIdType* pts;
    out->GetCellPoints(c, npts, pts);
    double centroid[3] = { 0, 0, 0 }, size = 0.0;
    for (vtkIdType i = 0; i < npts; ++i)
    {
      double p[3], q[3];
      out->GetPoint(pts[i], p);
      out->GetPoint(pts[(i + 2) % npts], q);
      size = std::max(size, std::sqrt(vtkMath::Distance2BetweenPoints(p, q)));
      for (int k = 0; k < 3; ++k)
      {
        centroid[k] += p[k] / npts;
      }
    }
    input->GetCellPoints(t, npts, pts);
    double center[3] = { 0, 0, 0 };
    for (vtkIdType i = 0; i < npts; ++i)
    {
      double p[3];
      input->GetPoint(pts[i], p);
      for (int k = 0; k < 3; ++k)
      {
        center[k] += p[k] / npts;
      }
    }
    EXPECT_LE(std::sqrt(vtkMath::Distance2BetweenPoints(centroid, center)), size);
  }
  // Every walked quad is output whole or in 2 to 4 pieces.
  const vtkIdType walkedQuads = FieldValue(out, "WalkedQuads");
  EXPECT_GT(walked, 100);
  EXPECT_LE(walked, walkedQuads);
  EXPECT_GE(walked + splitPieces / 2, walkedQuads);
  // The other cells are the pairs and divided triangles the walks left alone: with the walked
  // quads' two triangles each, every input triangle once.
  EXPECT_EQ(static_cast<vtkIdType>(covered.size()) + 2 * walkedQuads, input->GetNumberOfCells());
}

TEST(FlipWalks, SameOutputOnEveryBackend)
{
  // About 40 thousand triangles: with tqLocality.h's threshold lowered to 32,768 triangles the
  // conversion runs on a copy renumbered for locality, and the walks search in parallel; the
  // output is the same whatever the backend, and valid.
  const tritoquad::RenumberingThresholdForTesting lowered(32768);
  vtkSmartPointer<vtkPolyData> input = ScatteredDisk(20000, 3, false);
  ASSERT_GE(input->GetNumberOfCells(), tritoquad::GetRenumberingThreshold());
  std::vector<vtkSmartPointer<vtkPolyData>> outs;
  const std::string before = vtkSMPTools::GetBackend() ? vtkSMPTools::GetBackend() : "Sequential";
  for (const char* backend : { "Sequential", "STDThread" })
  {
    vtkSMPTools::SetBackend(backend);
    outs.push_back(Convert(input, Mode(vtkTriangleToQuadFilter::FLIP_WALKS)));
  }
  vtkSMPTools::SetBackend(before.c_str());
  ExpectValidFlipWalks(input, outs[0]);
  EXPECT_GT(FieldValue(outs[0], "FlipWalks"), 100);
  ASSERT_EQ(outs[0]->GetNumberOfCells(), outs[1]->GetNumberOfCells());
  ASSERT_EQ(outs[0]->GetNumberOfPoints(), outs[1]->GetNumberOfPoints());
  for (vtkIdType c = 0; c < outs[0]->GetNumberOfCells(); ++c)
  {
    vtkIdType n0, n1;
    const vtkIdType *p0, *p1;
    outs[0]->GetCellPoints(c, n0, p0);
    outs[1]->GetCellPoints(c, n1, p1);
    ASSERT_EQ(std::vector<vtkIdType>(p0, p0 + n0), std::vector<vtkIdType>(p1, p1 + n1));
  }
  for (vtkIdType p = 0; p < outs[0]->GetNumberOfPoints(); ++p)
  {
    double a[3], b[3];
    outs[0]->GetPoint(p, a);
    outs[1]->GetPoint(p, b);
    ASSERT_EQ(vtkMath::Distance2BetweenPoints(a, b), 0.0);
  }
}

TEST(FlipWalks, NoWalkedQuadBelowTheMinimumQuality)
{
  // With a Minimum Quality the pairs must reach, the walks' quads reach it too (their own floor,
  // eta 0.2 or the worst quad they replace, never goes below the user's).
  vtkSmartPointer<vtkPolyData> input = ReadData("hemisphere_scattered.vtp");
  vtkSmartPointer<vtkPolyData> out = Convert(input,
    [](vtkTriangleToQuadFilter* f)
    {
      f->SetAllQuadMode(vtkTriangleToQuadFilter::FLIP_WALKS);
      f->SetMinimumQuality(0.3);
      f->SetSmoothing(vtkTriangleToQuadFilter::SMOOTHING_OFF);
    });
  ExpectValidFlipWalks(input, out);
  vtkDataArray* origin = out->GetCellData()->GetArray("TriToQuadOrigin");
  vtkIdType walked = 0;
  for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
  {
    if (origin->GetTuple1(c) == tritoquad::WalkedQuad)
    {
      ++walked;
      EXPECT_GE(Shape(out, c).Eta, 0.3 - 1e-9) << "walked quad " << c;
    }
  }
  EXPECT_GT(walked, 100);
}

TEST(FlipWalks, ProgressIncreasesAndAbortStopsTheWalks)
{
  // Progress goes on rising through the walks (stage 2 runs from 0.72 to 0.9 of the conversion),
  // and an abort there stops the filter with an empty output.
  vtkSmartPointer<vtkPolyData> input = ScatteredDisk(3000, 7, false);
  vtkNew<ProgressRecorder> progress;
  vtkNew<vtkTriangleToQuadFilter> filter;
  filter->AddObserver(vtkCommand::ProgressEvent, progress);
  filter->SetInputData(input);
  filter->SetAllQuadMode(vtkTriangleToQuadFilter::FLIP_WALKS);
  filter->Update();
  EXPECT_TRUE(std::is_sorted(progress->Values.begin(), progress->Values.end()));
  EXPECT_TRUE(std::any_of(progress->Values.begin(), progress->Values.end(),
    [](double v) { return v > 0.72 && v < 0.9; }));
  EXPECT_GT(FieldValue(filter->GetOutput(), "FlipWalks"), 0);
  progress->Values.clear();
  progress->AbortAt = 0.73;
  filter->SetFeatureAngle(31.0); // a change, so that the filter runs again
  filter->Update();
  EXPECT_FALSE(std::any_of(progress->Values.begin(), progress->Values.end(),
    [](double v) { return v >= 0.9 && v < 1.0; }));
  EXPECT_EQ(filter->GetOutput()->GetNumberOfCells(), 0);
}

namespace
{
// A planar mesh of 10 points on a 16 x 16 grid and 8 triangles, as the fuzzer builds them.
struct PlanarCase
{
  std::vector<double> Xyz;
  std::vector<vtkIdType> Tris;
  PlanarCase(const double (&corners)[10][2], std::vector<vtkIdType> tris)
    : Tris(std::move(tris))
  {
    for (const auto& c : corners)
    {
      this->Xyz.insert(this->Xyz.end(), { c[0], c[1], 0.0 });
    }
  }
  tritoquad::TriangleMesh Mesh() const
  {
    tritoquad::TriangleMesh mesh;
    mesh.Points = this->Xyz.data();
    mesh.NumberOfPoints = static_cast<vtkIdType>(this->Xyz.size() / 3);
    mesh.Triangles = this->Tris.data();
    mesh.NumberOfTriangles = static_cast<vtkIdType>(this->Tris.size() / 3);
    return mesh;
  }
  // The signed area (about +z) of a polygon of points x.
  static double SignedArea(const std::vector<double>& x, const vtkIdType* ids, vtkIdType count)
  {
    double area = 0.0;
    for (vtkIdType i = 0; i < count; ++i)
    {
      const double* p = &x[3 * ids[i]];
      const double* q = &x[3 * ids[(i + 1) % count]];
      area += 0.5 * (p[0] * q[1] - q[0] * p[1]);
    }
    return area;
  }
  double InputArea() const
  {
    double area = 0.0;
    for (size_t t = 0; t < this->Tris.size(); t += 3)
    {
      area += SignedArea(this->Xyz, &this->Tris[t], 3);
    }
    return area;
  }
  // The output's points (input points moved by the quality stage, then the new points).
  std::vector<double> OutputPoints(const tritoquad::QuadMesh& quads) const
  {
    std::vector<double> all = this->Xyz;
    for (const tritoquad::MovedPoint& p : quads.MovedInputPoints)
    {
      tritoquad::EvaluatePoint(p.Place, this->Xyz.data(), &all[3 * p.Id]);
    }
    for (const tritoquad::NewPoint& p : quads.NewPoints)
    {
      double x[3];
      tritoquad::EvaluatePoint(p, this->Xyz.data(), x);
      all.insert(all.end(), x, x + 3);
    }
    return all;
  }
  static double OutputArea(const tritoquad::QuadMesh& quads, const std::vector<double>& all)
  {
    double area = 0.0;
    for (vtkIdType c = 0; c < quads.GetNumberOfCells(); ++c)
    {
      area += SignedArea(all, quads.Connectivity.begin() + quads.Offsets[c],
        quads.Offsets[c + 1] - quads.Offsets[c]);
    }
    return area;
  }
};

// Flip Walks as the fuzzer ran it (Greedy pairing, a repair bound of 64, no feature angle).
tritoquad::Options FuzzedFlipWalks(tritoquad::Smoothing smoothing)
{
  tritoquad::Options options;
  options.Mode = tritoquad::AllQuadMode::FlipWalks;
  options.Strategy = tritoquad::PairingStrategy::Greedy;
  options.RepairSearchLimit = 64;
  options.Interior = tritoquad::InteriorPoint::Centroid;
  options.FeatureAngle = 180.0;
  options.SmoothingMode = smoothing;
  return options;
}
} // namespace

TEST(FlipWalks, AMidpointOnAnInputBoundaryBesideAWalkStaysOnIt)
{
  // A self-overlapping planar mesh (found by the fuzzer). Its walk made a quad with side 1-3, an
  // edge of the mesh outside the walk's region (a boundary edge of triangle (1, 3, 0), which is
  // divided), and with the quality stage that side's midpoint, put back onto the nearest walked
  // input triangle as a point free to move, moved off the boundary: the output's signed area was
  // no longer the input's. Such walks are undone now. The midpoint of edge 1-3 (the division's)
  // stays on its edge, and the signed area stays the input's, in both smoothing modes.
  const double corners[10][2] = { { 15, 15 }, { 11, 1 }, { 9, 12 }, { 14, 2 }, { 1, 0 }, { 0, 2 },
    { 0, 6 }, { 0, 0 }, { 0, 0 }, { 9, 7 } };
  const PlanarCase input(
    corners, { 6, 1, 7, 1, 2, 5, 0, 3, 7, 2, 9, 0, 2, 8, 1, 1, 3, 0, 9, 7, 3, 7, 9, 6 });
  for (const auto smoothing : { tritoquad::Smoothing::NewPoints, tritoquad::Smoothing::AllPoints })
  {
    SCOPED_TRACE(smoothing == tritoquad::Smoothing::NewPoints ? "New Points" : "All Points");
    const tritoquad::QuadMesh quads = tritoquad::Convert(input.Mesh(), FuzzedFlipWalks(smoothing));
    EXPECT_TRUE(quads.WalksUndone);
    const std::vector<double> all = input.OutputPoints(quads);
    bool midpointFound = false;
    for (size_t k = 0; k < quads.NewPoints.size(); ++k)
    {
      const tritoquad::NewPoint& p = quads.NewPoints[k];
      if (p.NumberOfIds == 2 && std::min(p.Ids[0], p.Ids[1]) == 1 &&
        std::max(p.Ids[0], p.Ids[1]) == 3)
      {
        // On the line through 1 (11, 1) and 3 (14, 2).
        midpointFound = true;
        const double* x = &all[3 * (10 + k)];
        EXPECT_NEAR((x[0] - 11.0) * 1.0 - (x[1] - 1.0) * 3.0, 0.0, 1e-9);
      }
    }
    EXPECT_TRUE(midpointFound);
    EXPECT_NEAR(PlanarCase::OutputArea(quads, all), input.InputArea(),
      1e-9 * (1.0 + std::abs(input.InputArea())));
  }
}

TEST(FlipWalks, WalksThatWouldChangeTheSurfacesEdgesAreUndone)
{
  // A self-overlapping planar mesh (found by the fuzzer): triangles fold over each other and two
  // points share a place, so a walk's re-divided triangles repeat an edge of the mesh outside
  // its region, and stage 2 made a "quad" with a repeated corner, changing the signed area. The
  // walks are undone then (reported), and the output is stage 2's Conforming division: every
  // cell with distinct corners, and the input's signed area.
  const double corners[10][2] = { { 15, 15 }, { 11, 1 }, { 9, 12 }, { 12, 2 }, { 1, 0 }, { 0, 2 },
    { 0, 6 }, { 0, 0 }, { 0, 0 }, { 9, 7 } };
  const PlanarCase input(
    corners, { 6, 1, 7, 1, 2, 9, 0, 3, 7, 2, 9, 0, 2, 8, 1, 1, 2, 0, 9, 7, 3, 7, 9, 6 });
  const tritoquad::QuadMesh quads =
    tritoquad::Convert(input.Mesh(), FuzzedFlipWalks(tritoquad::Smoothing::Off));
  EXPECT_TRUE(quads.WalksUndone);
  EXPECT_EQ(quads.NumberOfWalks, 0);
  for (vtkIdType c = 0; c < quads.GetNumberOfCells(); ++c)
  {
    const vtkIdType* ids = quads.Connectivity.begin() + quads.Offsets[c];
    const vtkIdType count = quads.Offsets[c + 1] - quads.Offsets[c];
    const std::set<vtkIdType> distinct(ids, ids + count);
    EXPECT_EQ(static_cast<vtkIdType>(distinct.size()), count) << "cell " << c;
  }
  EXPECT_NEAR(PlanarCase::OutputArea(quads, input.OutputPoints(quads)), input.InputArea(),
    1e-9 * (1.0 + std::abs(input.InputArea())));
}
