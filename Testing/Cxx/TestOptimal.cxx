// The Optimal strategy: a maximum matching of the admissible pairs with the largest summed
// quality, checked against Boost's maximum matching and against exhaustive enumeration.
#include "TestHelpers.h"

#include "tqCandidatePairs.h"
#include "tqConvert.h"
#include "tqGeometry.h"
#include "tqMeshTopology.h"
#include "tqOptimalPairing.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkMinimalStandardRandomSequence.h"

#include <gtest/gtest.h>

#include <functional>

using namespace tqtest;

namespace
{
// Number of pairs and summed quality of a quad-dominant output, the quality of each quad being
// the one the pairing scored (eta about the two parents' mean normal).
std::pair<vtkIdType, double> PairsAndQuality(vtkPolyData* input, vtkPolyData* output)
{
  vtkDataArray* a = output->GetCellData()->GetArray("vtkOriginalCellIds");
  vtkDataArray* b = output->GetCellData()->GetArray("vtkPairedCellIds");
  vtkIdType pairs = 0;
  double sum = 0.0;
  for (vtkIdType c = 0; c < output->GetNumberOfCells(); ++c)
  {
    if (output->GetCellType(c) != VTK_QUAD)
    {
      continue;
    }
    double normal[3] = { 0, 0, 0 };
    for (vtkIdType parent :
      { static_cast<vtkIdType>(a->GetTuple1(c)), static_cast<vtkIdType>(b->GetTuple1(c)) })
    {
      vtkIdType npts;
      const vtkIdType* pts;
      input->GetCellPoints(parent, npts, pts);
      double p[3][3], n[3];
      for (int i = 0; i < 3; ++i)
      {
        input->GetPoint(pts[i], p[i]);
      }
      tritoquad::TriangleNormal(p[0], p[1], p[2], n);
      for (int k = 0; k < 3; ++k)
      {
        normal[k] += n[k];
      }
    }
    vtkIdType npts;
    const vtkIdType* pts;
    output->GetCellPoints(c, npts, pts);
    double q[4][3];
    for (int i = 0; i < 4; ++i)
    {
      output->GetPoint(pts[i], q[i]);
    }
    sum += tritoquad::QuadQuality(q[0], q[1], q[2], q[3], normal);
    ++pairs;
  }
  return { pairs, sum };
}

vtkSmartPointer<vtkPolyData> Paired(vtkPolyData* input, int strategy)
{
  return Convert(input,
    [&](vtkTriangleToQuadFilter* f)
    {
      f->SetPairingStrategy(strategy);
      f->SetAllQuadMode(vtkTriangleToQuadFilter::KEEP_TRIANGLES);
    });
}
} // namespace

TEST(Optimal, MaximumMatchingAndBestSummedQualityOnEverySample)
{
  if (!tritoquad::HaveOptimalPairing())
  {
    GTEST_SKIP() << "built without LEMON";
  }
  for (const char* name : { "hemisphere_uniform.vtp", "hemisphere_scattered.vtp", "torus.vtp" })
  {
    vtkSmartPointer<vtkPolyData> input = ReadData(name);
    const auto optimal = PairsAndQuality(input, Paired(input, vtkTriangleToQuadFilter::OPTIMAL));
    EXPECT_EQ(optimal.first, MaximumMatchingSize(input, 30.0, 0.0)) << name;
    for (int other : { vtkTriangleToQuadFilter::ADVANCING_FRONT, vtkTriangleToQuadFilter::GREEDY })
    {
      const auto result = PairsAndQuality(input, Paired(input, other));
      EXPECT_LE(result.first, optimal.first) << name;
      EXPECT_GE(optimal.second, result.second - 1e-4) << name << " strategy " << other;
      std::cout << name << ": optimal " << optimal.first << " pairs, quality " << optimal.second
                << "; strategy " << other << ": " << result.first << " pairs, quality "
                << result.second << "\n";
    }
  }
}

TEST(Optimal, SmallMeshMatchesExhaustiveEnumeration)
{
  if (!tritoquad::HaveOptimalPairing())
  {
    GTEST_SKIP() << "built without LEMON";
  }
  // A jittered 4 x 3 grid of points: 12 triangles; every matching is enumerated.
  vtkNew<vtkMinimalStandardRandomSequence> random;
  random->SetSeed(3);
  std::vector<double> xyz;
  for (int j = 0; j < 3; ++j)
  {
    for (int i = 0; i < 4; ++i)
    {
      const double dx = 0.35 * (random->GetNextValue() - 0.5);
      const double dy = 0.35 * (random->GetNextValue() - 0.5);
      xyz.insert(xyz.end(), { i + dx, j + dy, 0.0 });
    }
  }
  std::vector<std::vector<vtkIdType>> cells;
  for (int j = 0; j < 2; ++j)
  {
    for (int i = 0; i < 3; ++i)
    {
      const vtkIdType a = j * 4 + i, b = a + 1, c = a + 5, d = a + 4;
      if ((i + j) % 2)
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
  vtkSmartPointer<vtkPolyData> mesh = MakeMesh(xyz, cells);
  tritoquad::LargeVector<vtkIdType> tris;
  for (const auto& c : cells)
  {
    tris.insert(tris.end(), c.begin(), c.end());
  }
  const vtkIdType n = static_cast<vtkIdType>(cells.size());
  tritoquad::MeshTopology topology;
  tritoquad::BuildMeshTopology(tris.data(), n, topology);
  tritoquad::LargeVector<float> quality;
  tritoquad::ScoreCandidatePairs(xyz.data(), tris.data(), topology, {}, quality);

  // Every matching of the admissible pairs, by recursion over the triangles.
  tritoquad::LargeVector<vtkIdType> mate(n, -1);
  int bestPairs = -1;
  double bestQuality = -1.0;
  std::function<void(vtkIdType, int, double)> enumerate = [&](vtkIdType t, int pairs, double q)
  {
    while (t < n && mate[t] >= 0)
    {
      ++t;
    }
    if (t == n)
    {
      if (pairs > bestPairs || (pairs == bestPairs && q > bestQuality))
      {
        bestPairs = pairs;
        bestQuality = q;
      }
      return;
    }
    enumerate(t + 1, pairs, q); // t stays unpaired
    for (vtkIdType h = 3 * t; h < 3 * t + 3; ++h)
    {
      const vtkIdType u = quality[h] >= 0.0f ? topology.Twin[h] / 3 : -1;
      if (u > t && mate[u] < 0)
      {
        mate[t] = u;
        mate[u] = t;
        enumerate(t + 1, pairs + 1, q + quality[h]);
        mate[t] = mate[u] = -1;
      }
    }
  };
  enumerate(0, 0, 0.0);
  ASSERT_GT(bestPairs, 3);

  tritoquad::LargeVector<vtkIdType> optimal;
  ASSERT_TRUE(tritoquad::PairOptimal(topology, quality, optimal));
  int pairs = 0;
  double sum = 0.0;
  for (vtkIdType t = 0; t < n; ++t)
  {
    if (optimal[t] > t)
    {
      ++pairs;
      for (vtkIdType h = 3 * t; h < 3 * t + 3; ++h)
      {
        sum += topology.Twin[h] >= 0 && topology.Twin[h] / 3 == optimal[t] ? quality[h] : 0.0;
      }
    }
  }
  EXPECT_EQ(pairs, bestPairs);
  EXPECT_NEAR(sum, bestQuality, 1e-5);
  // And through the filter.
  const auto viaFilter = PairsAndQuality(mesh, Paired(mesh, vtkTriangleToQuadFilter::OPTIMAL));
  EXPECT_EQ(viaFilter.first, bestPairs);
  EXPECT_NEAR(viaFilter.second, bestQuality, 1e-5);
}

TEST(Optimal, AboveItsLimitTheFrontAndTheRepairPairAsMany)
{
  // Past MaximumTrianglesForOptimal the driver does not run the weighted matching (it grows much
  // faster than the mesh): it says so, and the front with the repair still leaves a maximum
  // matching (on a jittered grid, every triangle paired).
  vtkSmartPointer<vtkPolyData> input =
    JitteredGrid(tritoquad::MaximumTrianglesForOptimal + 20000, false);
  const CoreMesh core = ToCore(input);
  ASSERT_GT(core.NumberOfTriangles, tritoquad::MaximumTrianglesForOptimal);
  tritoquad::TriangleMesh mesh = core.Mesh();
  tritoquad::Options options;
  options.Strategy = tritoquad::PairingStrategy::Optimal;
  options.Mode = tritoquad::AllQuadMode::KeepTriangles;
  const tritoquad::QuadMesh quads = tritoquad::Convert(mesh, options);
  EXPECT_TRUE(quads.OptimalTooLarge);
  EXPECT_EQ(2 * quads.NumberOfPairs, core.NumberOfTriangles);
  // Below the limit it runs.
  options.Strategy = tritoquad::PairingStrategy::Optimal;
  vtkSmartPointer<vtkPolyData> small = JitteredGrid(2000, false);
  const CoreMesh smallCore = ToCore(small);
  mesh.Points = smallCore.Coords.data();
  mesh.NumberOfPoints = small->GetNumberOfPoints();
  mesh.Triangles = smallCore.Tris.data();
  mesh.NumberOfTriangles = smallCore.NumberOfTriangles;
  EXPECT_FALSE(tritoquad::Convert(mesh, options).OptimalTooLarge);
}
