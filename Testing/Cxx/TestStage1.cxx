// Stage 1: pairing by the advancing front (and greedy), with leftover repair.
#include "TestHelpers.h"

#include "tqGeometry.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkIntArray.h"
#include "vtkMath.h"
#include "vtkPoints.h"
#include "vtkSMPTools.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <string>

using namespace tqtest;

namespace
{
struct Case
{
  std::string Name;
  std::function<vtkSmartPointer<vtkPolyData>()> Make;
};

std::vector<Case> PaperCases()
{
  return {
    { "hemisphere_uniform", [] { return ReadData("hemisphere_uniform.vtp"); } },
    { "hemisphere_scattered", [] { return ReadData("hemisphere_scattered.vtp"); } },
    { "torus", [] { return ReadData("torus.vtp"); } },
    { "delaunay_2000_seed1", [] { return PlanarDelaunay(2000, 1); } },
    { "delaunay_5000_seed7", [] { return PlanarDelaunay(5000, 7); } },
  };
}

void TriangleNormalOf(vtkPolyData* mesh, vtkIdType cell, double n[3])
{
  vtkIdType npts;
  const vtkIdType* pts;
  mesh->GetCellPoints(cell, npts, pts);
  double a[3], b[3], c[3];
  mesh->GetPoint(pts[0], a);
  mesh->GetPoint(pts[1], b);
  mesh->GetPoint(pts[2], c);
  tritoquad::TriangleNormal(a, b, c, n);
}

// Checks of a quad-dominant output against its input: every input triangle in exactly one output
// cell; every quad made of its two parents, convex, oriented as both, within the feature angle.
void CheckPairing(vtkPolyData* input, vtkPolyData* output, double featureAngle, double minQuality)
{
  vtkDataArray* first = output->GetCellData()->GetArray("vtkOriginalCellIds");
  vtkDataArray* second = output->GetCellData()->GetArray("vtkPairedCellIds");
  ASSERT_NE(first, nullptr);
  ASSERT_NE(second, nullptr);
  std::vector<int> seen(input->GetNumberOfCells(), 0);
  for (vtkIdType c = 0; c < output->GetNumberOfCells(); ++c)
  {
    const vtkIdType a = static_cast<vtkIdType>(first->GetTuple1(c));
    const vtkIdType b = static_cast<vtkIdType>(second->GetTuple1(c));
    ++seen[a];
    vtkIdType npts;
    const vtkIdType* pts;
    output->GetCellPoints(c, npts, pts);
    if (output->GetCellType(c) == VTK_TRIANGLE)
    {
      EXPECT_EQ(b, -1);
      continue;
    }
    ASSERT_EQ(output->GetCellType(c), VTK_QUAD);
    ASSERT_GE(b, 0);
    ++seen[b];
    // The quad's directed sides must contain the parents' outer edges, same direction.
    std::set<std::pair<vtkIdType, vtkIdType>> sides;
    for (int i = 0; i < 4; ++i)
    {
      sides.insert({ pts[i], pts[(i + 1) % 4] });
    }
    int matched = 0;
    for (vtkIdType parent : { a, b })
    {
      vtkIdType tn;
      const vtkIdType* tp;
      input->GetCellPoints(parent, tn, tp);
      for (int i = 0; i < 3; ++i)
      {
        matched += sides.count({ tp[i], tp[(i + 1) % 3] }) ? 1 : 0;
      }
    }
    EXPECT_EQ(matched, 4) << "quad " << c << " is not its parents' union in their orientation";
    // Feature angle and strict convexity about the mean normal.
    double na[3], nb[3];
    TriangleNormalOf(input, a, na);
    TriangleNormalOf(input, b, nb);
    EXPECT_GE(vtkMath::Dot(na, nb), std::cos(vtkMath::RadiansFromDegrees(featureAngle)) - 1e-12);
    const double mean[3] = { na[0] + nb[0], na[1] + nb[1], na[2] + nb[2] };
    double p[4][3];
    for (int i = 0; i < 4; ++i)
    {
      output->GetPoint(pts[i], p[i]);
    }
    EXPECT_GE(tritoquad::QuadQuality(p[0], p[1], p[2], p[3], mean), minQuality);
  }
  for (vtkIdType t = 0; t < input->GetNumberOfCells(); ++t)
  {
    EXPECT_EQ(seen[t], 1) << "input triangle " << t;
  }
  const EdgeReport edges = CheckEdges(output);
  EXPECT_EQ(edges.OverUsed, 0);
  EXPECT_EQ(edges.SameDirection, 0);
  EXPECT_NEAR(SurfaceArea(output), SurfaceArea(input), 1e-9 * SurfaceArea(input));
}

vtkSmartPointer<vtkPolyData> QuadDominant(
  vtkPolyData* input, int strategy, bool repair, double minimumQuality = 0.0)
{
  return Convert(input,
    [&](vtkTriangleToQuadFilter* f)
    {
      f->SetAllQuadMode(vtkTriangleToQuadFilter::KEEP_TRIANGLES);
      f->SetPairingStrategy(strategy);
      f->SetRepairLeftovers(repair);
      f->SetMinimumQuality(minimumQuality);
    });
}
} // namespace

class PairingOnPaperCases : public ::testing::TestWithParam<std::tuple<int, int>>
{
};

TEST_P(PairingOnPaperCases, EveryTriangleOnceConvexOrientedNearMaximumMatching)
{
  const Case c = PaperCases()[std::get<0>(GetParam())];
  const int strategy = std::get<1>(GetParam());
  vtkSmartPointer<vtkPolyData> input = c.Make();
  const vtkIdType n = input->GetNumberOfCells();
  vtkSmartPointer<vtkPolyData> output = QuadDominant(input, strategy, true);
  SCOPED_TRACE(c.Name);
  CheckPairing(input, output, 30.0, 0.0);

  // Leftovers within 0.5% of the triangle count of a maximum-cardinality matching.
  const vtkIdType maximum = MaximumMatchingSize(input, 30.0, 0.0);
  const CellCounts counts = CountCells(output);
  const vtkIdType bestLeftover = n - 2 * maximum;
  EXPECT_EQ(counts.Quads + counts.Triangles, n - counts.Quads);
  EXPECT_LE(counts.Triangles, bestLeftover + static_cast<vtkIdType>(0.005 * n))
    << c.Name << ": leftovers " << counts.Triangles << ", maximum matching leaves " << bestLeftover;
  std::cout << c.Name << " strategy " << strategy << ": " << n << " triangles, " << counts.Quads
            << " quads, " << counts.Triangles << " leftovers (maximum matching: " << bestLeftover
            << ")\n";
}

INSTANTIATE_TEST_SUITE_P(Meshes, PairingOnPaperCases,
  ::testing::Combine(::testing::Range(0, 5),
    ::testing::Values(vtkTriangleToQuadFilter::ADVANCING_FRONT, vtkTriangleToQuadFilter::GREEDY)));

TEST(Pairing, TorusHasPerfectPairingWhenEveryPairIsAdmissible)
{
  vtkSmartPointer<vtkPolyData> torus = ReadData("torus.vtp");
  const vtkIdType n = torus->GetNumberOfCells();
  // A closed surface's dual graph has a perfect matching (Petersen); with every pair admissible
  // the reference finds it, and so must the filter.
  ASSERT_EQ(2 * MaximumMatchingSize(torus, 180.0, 0.0), n);
  for (int strategy : { vtkTriangleToQuadFilter::ADVANCING_FRONT, vtkTriangleToQuadFilter::GREEDY })
  {
    vtkSmartPointer<vtkPolyData> output = Convert(torus,
      [&](vtkTriangleToQuadFilter* f)
      {
        f->SetAllQuadMode(vtkTriangleToQuadFilter::KEEP_TRIANGLES);
        f->SetPairingStrategy(strategy);
        f->SetFeatureAngle(180.0);
        f->SetMinimumQuality(0.0);
      });
    const CellCounts counts = CountCells(output);
    EXPECT_EQ(counts.Triangles, 0);
    EXPECT_EQ(counts.Quads, n / 2);
    CheckPairing(torus, output, 180.0, 0.0);
  }
}

TEST(Pairing, NeverCrossesACrease)
{
  for (auto mesh : { TriangulatedCube(6), TriangulatedCylinder(24) })
  {
    vtkSmartPointer<vtkPolyData> output =
      QuadDominant(mesh, vtkTriangleToQuadFilter::ADVANCING_FRONT, true);
    CheckPairing(mesh, output, 30.0, 0.0); // includes: parents' normals within 30 degrees
    const CellCounts counts = CountCells(output);
    EXPECT_GT(counts.Quads, mesh->GetNumberOfCells() / 3);
  }
  // On the cube, every quad lies in one face plane.
  vtkSmartPointer<vtkPolyData> cube = TriangulatedCube(6);
  vtkSmartPointer<vtkPolyData> output =
    QuadDominant(cube, vtkTriangleToQuadFilter::ADVANCING_FRONT, true);
  for (vtkIdType c = 0; c < output->GetNumberOfCells(); ++c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    output->GetCellPoints(c, npts, pts);
    bool onePlane = false;
    for (int axis = 0; axis < 3; ++axis)
    {
      for (double side : { -1.0, 1.0 })
      {
        bool all = true;
        for (vtkIdType i = 0; i < npts; ++i)
        {
          all = all && std::abs(output->GetPoint(pts[i])[axis] - side) < 1e-12;
        }
        onePlane = onePlane || all;
      }
    }
    EXPECT_TRUE(onePlane) << "cell " << c << " crosses a cube edge";
  }
  // With the feature angle at 180 the same cube has pairs across its edges.
  vtkSmartPointer<vtkPolyData> loose = Convert(cube,
    [](vtkTriangleToQuadFilter* f)
    {
      f->SetAllQuadMode(vtkTriangleToQuadFilter::KEEP_TRIANGLES);
      f->SetFeatureAngle(180.0);
      f->SetMinimumQuality(0.0);
    });
  EXPECT_EQ(CountCells(loose).Triangles, 0);
}

TEST(Pairing, RepairLeavesFewerLeftoversThanThePaperAlone)
{
  vtkSmartPointer<vtkPolyData> input = ReadData("hemisphere_scattered.vtp");
  const vtkIdType paper =
    CountCells(QuadDominant(input, vtkTriangleToQuadFilter::ADVANCING_FRONT, false)).Triangles;
  const vtkIdType repaired =
    CountCells(QuadDominant(input, vtkTriangleToQuadFilter::ADVANCING_FRONT, true)).Triangles;
  std::cout << "scattered hemisphere leftovers: paper " << paper << ", with repair " << repaired
            << "\n";
  EXPECT_LT(repaired, paper);
}

TEST(Pairing, RegionArrayIsNeverCrossed)
{
  vtkSmartPointer<vtkPolyData> input = PlanarDelaunay(1500, 3);
  vtkNew<vtkIntArray> region;
  region->SetName("Region");
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    input->GetCellPoints(c, npts, pts);
    const double x =
      (input->GetPoint(pts[0])[0] + input->GetPoint(pts[1])[0] + input->GetPoint(pts[2])[0]) / 3;
    region->InsertNextValue(x < 0.5 ? 1 : 2);
  }
  input->GetCellData()->AddArray(region);
  auto run = [&](const char* name)
  {
    return Convert(input,
      [&](vtkTriangleToQuadFilter* f)
      {
        f->SetAllQuadMode(vtkTriangleToQuadFilter::KEEP_TRIANGLES);
        f->SetRegionArrayName(name);
      });
  };
  auto crossings = [&](vtkPolyData* out)
  {
    vtkDataArray* a = out->GetCellData()->GetArray("vtkOriginalCellIds");
    vtkDataArray* b = out->GetCellData()->GetArray("vtkPairedCellIds");
    int count = 0;
    for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
    {
      const vtkIdType pb = static_cast<vtkIdType>(b->GetTuple1(c));
      if (pb >= 0)
      {
        count += region->GetValue(static_cast<vtkIdType>(a->GetTuple1(c))) != region->GetValue(pb);
      }
    }
    return count;
  };
  EXPECT_GT(crossings(run("")), 0); // without the option some pairs straddle the line
  vtkSmartPointer<vtkPolyData> out = run("Region");
  EXPECT_EQ(crossings(out), 0);
  CheckPairing(input, out, 30.0, 0.0);
}

TEST(Pairing, InconsistentlyOrientedNeighboursAreNotJoined)
{
  vtkSmartPointer<vtkPolyData> input = PlanarDelaunay(400, 5);
  // Reverse triangle 10: its three edges now run the same way as its neighbours'.
  vtkIdType npts;
  const vtkIdType* pts;
  input->GetCellPoints(10, npts, pts);
  const vtkIdType reversed[3] = { pts[0], pts[2], pts[1] };
  input->ReplaceCell(10, 3, reversed);
  vtkSmartPointer<vtkPolyData> out =
    QuadDominant(input, vtkTriangleToQuadFilter::ADVANCING_FRONT, true);
  vtkDataArray* a = out->GetCellData()->GetArray("vtkOriginalCellIds");
  vtkDataArray* b = out->GetCellData()->GetArray("vtkPairedCellIds");
  for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
  {
    EXPECT_FALSE(a->GetTuple1(c) == 10 && b->GetTuple1(c) >= 0);
    EXPECT_NE(b->GetTuple1(c), 10);
  }
}

TEST(Pairing, SameOutputOnEveryRunAndEveryBackend)
{
  // A sample and a mesh large enough for every parallel loop to be split between threads; both
  // stage-2 settings. Cells, points and parent ids must be identical.
  const vtkSmartPointer<vtkPolyData> inputs[] = { ReadData("hemisphere_scattered.vtp"),
    JitteredGrid(200000, true) };
  for (vtkPolyData* input : inputs)
  {
    for (int mode :
      { vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::KEEP_TRIANGLES })
    {
      auto run = [&](const char* backend)
      {
        EXPECT_TRUE(vtkSMPTools::SetBackend(backend));
        vtkSmartPointer<vtkPolyData> out =
          Convert(input, [mode](vtkTriangleToQuadFilter* f) { f->SetAllQuadMode(mode); });
        std::vector<double> values;
        for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
        {
          vtkIdType npts;
          const vtkIdType* pts;
          out->GetCellPoints(c, npts, pts);
          values.insert(values.end(), pts, pts + npts);
          values.push_back(-1);
          values.push_back(out->GetCellData()->GetArray("vtkOriginalCellIds")->GetTuple1(c));
        }
        for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
        {
          const double* x = out->GetPoint(i);
          values.insert(values.end(), x, x + 3);
        }
        return values;
      };
      const auto sequential = run("Sequential");
      EXPECT_GT(sequential.size(), 0u);
      EXPECT_EQ(sequential, run("Sequential"));
      EXPECT_EQ(sequential, run("STDThread"));
    }
  }
  vtkSMPTools::SetBackend("Sequential");
}

TEST(Pairing, MinimumQualityIsHonouredAndStillNearMaximumMatching)
{
  vtkSmartPointer<vtkPolyData> input = ReadData("hemisphere_scattered.vtp");
  const vtkIdType n = input->GetNumberOfCells();
  vtkSmartPointer<vtkPolyData> output =
    QuadDominant(input, vtkTriangleToQuadFilter::ADVANCING_FRONT, true, 0.4);
  CheckPairing(input, output, 30.0, 0.4);
  const vtkIdType best = n - 2 * MaximumMatchingSize(input, 30.0, 0.4);
  EXPECT_LE(CountCells(output).Triangles, best + static_cast<vtkIdType>(0.005 * n));
}

TEST(Pairing, RepairLeavesAMaximumMatchingOnAClosedSurfaceWithUnpairableTriangles)
{
  // The bundled torus with its points moved at random (seeded), and a minimum quality that
  // forbids many pairs: its admissible pairs then leave small odd parts (triangles no path can
  // pair, which the repair proves so and keeps out of its forest) on a surface with no boundary
  // (where Conforming mode gathers what a maximum matching leaves). In every mode the pairs are
  // as many as the reference's maximum matching, and the conforming output all quads, conforming.
  vtkSmartPointer<vtkPolyData> torus = ReadData("torus.vtp");
  const vtkIdType n = torus->GetNumberOfCells();
  for (const int seed : { 1, 2, 3 })
  {
    vtkSmartPointer<vtkPolyData> input = vtkSmartPointer<vtkPolyData>::New();
    input->DeepCopy(torus);
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> offset(-0.02, 0.02);
    for (vtkIdType p = 0; p < input->GetNumberOfPoints(); ++p)
    {
      double x[3];
      input->GetPoint(p, x);
      for (double& c : x)
      {
        c += offset(random);
      }
      input->GetPoints()->SetPoint(p, x);
    }
    for (const double minimumQuality : { 0.6, 0.8 })
    {
      SCOPED_TRACE(
        "seed " + std::to_string(seed) + ", minimum quality " + std::to_string(minimumQuality));
      const vtkIdType left = n - 2 * MaximumMatchingSize(input, 30.0, minimumQuality);
      ASSERT_GT(left, 2); // the case meant: several triangles no pairing covers
      for (const int mode : { vtkTriangleToQuadFilter::KEEP_TRIANGLES,
             vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::FLIP_WALKS })
      {
        vtkSmartPointer<vtkPolyData> output = Convert(input,
          [&](vtkTriangleToQuadFilter* f)
          {
            f->SetAllQuadMode(mode);
            f->SetMinimumQuality(minimumQuality);
          });
        if (mode == vtkTriangleToQuadFilter::KEEP_TRIANGLES)
        {
          CheckPairing(input, output, 30.0, minimumQuality);
          EXPECT_EQ(CountCells(output).Triangles, left);
        }
        else
        {
          EXPECT_EQ(CountCells(output).Triangles, 0) << mode;
          EXPECT_EQ(ConformingQuadsDefect(output), "") << mode;
          if (mode == vtkTriangleToQuadFilter::CONFORMING)
          {
            EXPECT_EQ(FieldValue(output, "DividedTriangles"), left);
          }
        }
      }
    }
  }
}
