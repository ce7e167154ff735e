// Core-level tests of the method's steps, driven directly on plain arrays: the edge topology,
// the quality thresholds, the admissible pairs against an independent definition, each quad
// template, the front's forced moves, the repair's search limit, the faces of a pairing and the
// T-join paths, the large arrays' memory, and the driver against the filter.
#include "TestHelpers.h"
#include "tqAdvancingFront.h"
#include "tqCandidatePairs.h"
#include "tqConvert.h"
#include "tqGeometry.h"
#include "tqLeftoverRepair.h"
#include "tqMemory.h"
#include "tqMeshTopology.h"
#include "tqQuadFaces.h"
#include "tqQuadTemplates.h"
#include "tqTJoinPaths.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkIdTypeArray.h"
#include "vtkMath.h"
#include "vtkMinimalStandardRandomSequence.h"
#include "vtkNew.h"
#include "vtkUnsignedCharArray.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <set>
#include <utility>
#include <vector>

using namespace tqtest;

namespace
{
// The edge (lower, higher point) of half-edge h.
std::pair<vtkIdType, vtkIdType> EdgeOfHalfEdge(
  const tritoquad::LargeVector<vtkIdType>& tris, vtkIdType h)
{
  const vtkIdType a = tritoquad::HalfEdgeStart(tris.data(), h);
  const vtkIdType b = tritoquad::HalfEdgeEnd(tris.data(), h);
  return { std::min(a, b), std::max(a, b) };
}
} // namespace

TEST(Topology, BoundaryManifoldAndSharedEdges)
{
  // Two triangles sharing edge 0-2, consistently oriented: 5 edges, 4 on the boundary.
  const tritoquad::LargeVector<vtkIdType> tris = { 0, 1, 2, 0, 2, 3 };
  tritoquad::MeshTopology topology;
  tritoquad::BuildMeshTopology(tris.data(), 2, topology);
  EXPECT_EQ(topology.GetNumberOfEdges(), 5);
  EXPECT_EQ(topology.NumberOfBoundaryEdges, 4);
  EXPECT_EQ(topology.NumberOfNonManifoldEdges, 0);
  EXPECT_EQ(topology.NumberOfInconsistentEdges, 0);
  // Half-edge 2 (2 -> 0) and half-edge 3 (0 -> 2) are twins and one edge, used twice.
  EXPECT_EQ(topology.Twin[2], 3);
  EXPECT_EQ(topology.Twin[3], 2);
  EXPECT_EQ(topology.EdgeOf[2], topology.EdgeOf[3]);
  EXPECT_EQ(topology.GetNumberOfUses(topology.EdgeOf[2]), 2);
  // Every other half-edge is a boundary edge of its own: no twin, one use, distinct ids.
  std::set<vtkIdType> edges;
  for (vtkIdType h : { 0, 1, 4, 5 })
  {
    EXPECT_EQ(topology.Twin[h], -1) << h;
    EXPECT_EQ(topology.GetNumberOfUses(topology.EdgeOf[h]), 1) << h;
    edges.insert(topology.EdgeOf[h]);
  }
  EXPECT_EQ(edges.size(), 4u);
  // Edge ids follow the order of (lower, higher) point ids.
  std::map<std::pair<vtkIdType, vtkIdType>, vtkIdType> byPoints;
  for (vtkIdType h = 0; h < 6; ++h)
  {
    byPoints[EdgeOfHalfEdge(tris, h)] = topology.EdgeOf[h];
  }
  vtkIdType expected = 0;
  for (const auto& e : byPoints)
  {
    EXPECT_EQ(e.second, expected++);
  }
  // The quad of the pair across half-edge 2 (2 -> 0): its end, triangle 0's third corner, its
  // start, triangle 1's third corner.
  vtkIdType corners[4];
  tritoquad::QuadCorners(tris.data(), topology, 2, corners);
  EXPECT_EQ(corners[0], 0);
  EXPECT_EQ(corners[1], 1);
  EXPECT_EQ(corners[2], 2);
  EXPECT_EQ(corners[3], 3);
}

TEST(Topology, NonManifoldAndInconsistentEdges)
{
  // Three triangles on edge 0-1: non-manifold, no twins there, three uses.
  const tritoquad::LargeVector<vtkIdType> fan = { 0, 1, 2, 1, 0, 3, 0, 1, 4 };
  tritoquad::MeshTopology topology;
  tritoquad::BuildMeshTopology(fan.data(), 3, topology);
  EXPECT_EQ(topology.NumberOfNonManifoldEdges, 1);
  EXPECT_EQ(topology.NumberOfBoundaryEdges, 6);
  EXPECT_EQ(topology.GetNumberOfEdges(), 7);
  for (vtkIdType h : { 0, 3, 6 })
  {
    EXPECT_EQ(topology.Twin[h], -1) << h;
    EXPECT_EQ(topology.GetNumberOfUses(topology.EdgeOf[h]), 3) << h;
  }

  // Two triangles running edge 0-1 the same way: manifold (twins) but inconsistent, so the pair
  // is never admissible.
  const tritoquad::LargeVector<vtkIdType> flipped = { 0, 1, 2, 0, 1, 3 };
  const std::vector<double> xyz = { 0, 0, 0, 1, 0, 0, 0.5, 1, 0, 0.5, -1, 0 };
  tritoquad::BuildMeshTopology(flipped.data(), 2, topology);
  EXPECT_EQ(topology.NumberOfInconsistentEdges, 1);
  EXPECT_EQ(topology.Twin[0], 3);
  tritoquad::LargeVector<float> quality;
  tritoquad::ScoreCandidatePairs(xyz.data(), flipped.data(), topology, {}, quality);
  for (float q : quality)
  {
    EXPECT_LT(q, 0.0f);
  }
  // The same pair consistently oriented is admissible (a kite).
  const tritoquad::LargeVector<vtkIdType> consistent = { 0, 1, 2, 1, 0, 3 };
  tritoquad::BuildMeshTopology(consistent.data(), 2, topology);
  EXPECT_EQ(topology.NumberOfInconsistentEdges, 0);
  tritoquad::ScoreCandidatePairs(xyz.data(), consistent.data(), topology, {}, quality);
  EXPECT_GT(quality[0], 0.0f);
  EXPECT_EQ(quality[0], quality[3]);

  // Without edge ids: the same twins and counts, no edge arrays.
  tritoquad::MeshTopology twinsOnly;
  tritoquad::BuildMeshTopology(fan.data(), 3, twinsOnly, false);
  tritoquad::BuildMeshTopology(fan.data(), 3, topology, true);
  EXPECT_TRUE(twinsOnly.EdgeOf.empty());
  EXPECT_TRUE(twinsOnly.UseCount.empty());
  EXPECT_EQ(twinsOnly.Twin, topology.Twin);
  EXPECT_EQ(twinsOnly.GetNumberOfEdges(), topology.GetNumberOfEdges());
  EXPECT_EQ(twinsOnly.NumberOfNonManifoldEdges, 1);
}

namespace
{
// A planar quad with a corner of the given angle (degrees) at the tip (0,0), between two sides of
// length 1, closed by an end cap whose three corners are 120 - angle/2, 120 and 120 - angle/2
// degrees: for a tip below 60 or above 150 degrees, the tip is the corner farthest from 90.
double TipQuality(double degrees)
{
  const double a = vtkMath::RadiansFromDegrees(degrees);
  const double tip[3] = { 0, 0, 0 }, p0[3] = { 1, 0, 0 };
  const double p2[3] = { std::cos(a), std::sin(a), 0 };
  // The cap's apex on the bisector, beyond the chord p0-p2 by tan(30 deg) of its half-length.
  const double halfChord = std::sin(a / 2), height = halfChord * std::tan(vtkMath::Pi() / 6);
  const double along = std::cos(a / 2) + height;
  const double p3[3] = { along * std::cos(a / 2), along * std::sin(a / 2), 0 };
  const double normal[3] = { 0, 0, 1 };
  return tritoquad::QuadQuality(tip, p0, p3, p2, normal);
}
} // namespace

TEST(Quality, EtaAndTheOneAnd179DegreeThresholds)
{
  const double normal[3] = { 0, 0, 1 }, down[3] = { 0, 0, -1 };
  const double square[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 } };
  EXPECT_NEAR(
    tritoquad::QuadQuality(square[0], square[1], square[2], square[3], normal), 1.0, 1e-12);
  // Seen from below the square turns the wrong way: not strictly convex.
  EXPECT_EQ(tritoquad::QuadQuality(square[0], square[1], square[2], square[3], down), -1.0);
  // A rhombus with 60 and 120 degree corners: eta = 1 - 30/90.
  const double s = std::sqrt(3.0) / 2;
  const double rhombus[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1.5, s, 0 }, { 0.5, s, 0 } };
  EXPECT_NEAR(tritoquad::QuadQuality(rhombus[0], rhombus[1], rhombus[2], rhombus[3], normal),
    2.0 / 3.0, 1e-12);
  // A corner of 0.5 or 179.5 degrees is not strictly convex; 1.5 and 178.5 are, with the eta of
  // their deviation from 90 degrees (the other corners deviate less).
  EXPECT_EQ(TipQuality(0.5), -1.0);
  EXPECT_EQ(TipQuality(179.5), -1.0);
  EXPECT_NEAR(TipQuality(1.5), 1.5 / 90.0, 1e-9);
  EXPECT_NEAR(TipQuality(178.5), 1.5 / 90.0, 1e-9);
  EXPECT_NEAR(TipQuality(30.0), 30.0 / 90.0, 1e-9);
  // A repeated corner (a zero side) and a zero normal are rejected.
  EXPECT_EQ(tritoquad::QuadQuality(square[0], square[0], square[2], square[3], normal), -1.0);
  const double zero[3] = { 0, 0, 0 };
  EXPECT_EQ(tritoquad::QuadQuality(square[0], square[1], square[2], square[3], zero), -1.0);
}

TEST(Quality, ArcSineOfRootAgreesWithTheLibrary)
{
  // Every corner cosine from 0 to cos(1 degree) (beyond, a corner is rejected anyway), densely,
  // both sides of the switch at q = 1/2: within a relative 3e-15 of std::asin(std::sqrt(q)),
  // and the same float eta.
  const double largest = std::cos(vtkMath::RadiansFromDegrees(1.0));
  const int samples = 1000000;
  double worst = 0.0;
  int differentFloats = 0;
  for (int i = 0; i <= samples; ++i)
  {
    const double c = largest * i / samples;
    const double q = c * c;
    const double reference = std::asin(std::sqrt(q));
    const double value = tritoquad::ArcSineOfRoot(q);
    worst = std::max(worst, std::abs(value - reference) / std::max(reference, 1e-300));
    differentFloats += static_cast<float>(1.0 - reference / (vtkMath::Pi() / 2)) !=
      static_cast<float>(1.0 - value * (2.0 / vtkMath::Pi()));
  }
  EXPECT_LT(worst, 3e-15);
  EXPECT_EQ(differentFloats, 0);
  EXPECT_EQ(tritoquad::ArcSineOfRoot(0.0), 0.0);
  EXPECT_NEAR(tritoquad::ArcSineOfRoot(1.0), vtkMath::Pi() / 2, 1e-15);
  EXPECT_NEAR(tritoquad::ArcSineOfRoot(0.5), vtkMath::Pi() / 4, 1e-15);
}

TEST(Quality, EtaOfRandomQuadsIsTheirWorstCornerAngle)
{
  // Quads with random corners around a circle (convex, some nearly degenerate) and random
  // quadrilaterals (some not convex), tilted out of the plane: eta from the squared comparisons
  // equals 1 - max |90 - angle| / 90 computed from each corner's acos, and -1 exactly when a corner
  // turns the wrong way or by less than one degree.
  vtkNew<vtkMinimalStandardRandomSequence> random;
  random->SetSeed(11);
  auto next = [&]() { return random->GetNextValue(); };
  int valid = 0, rejected = 0;
  for (int trial = 0; trial < 20000; ++trial)
  {
    double x[4][3];
    const bool onCircle = trial % 2 == 0;
    double angles[4];
    for (double& angle : angles)
    {
      angle = 2.0 * vtkMath::Pi() * next();
    }
    std::sort(angles, angles + 4);
    for (int i = 0; i < 4; ++i)
    {
      const double r = onCircle ? 1.0 : 0.2 + next();
      x[i][0] = r * std::cos(angles[i]);
      x[i][1] = r * std::sin(angles[i]);
      x[i][2] = 0.0;
    }
    // Tilt: a rotation about the x axis by a random angle below 60 degrees.
    const double tilt = vtkMath::Pi() / 3 * next();
    for (auto& p : x)
    {
      const double y = p[1], z = p[2];
      p[1] = std::cos(tilt) * y - std::sin(tilt) * z;
      p[2] = std::sin(tilt) * y + std::cos(tilt) * z;
    }
    const double normal[3] = { 0.0, -std::sin(tilt) * 2.5, std::cos(tilt) * 2.5 };
    // Reference: the angle and the turn of each corner.
    bool convex = true, nearThreshold = false;
    double worst = 0.0;
    for (int i = 0; i < 4; ++i)
    {
      const double* prev = x[(i + 3) % 4];
      const double* next4 = x[(i + 1) % 4];
      double in[3], out[3], cross[3];
      for (int k = 0; k < 3; ++k)
      {
        in[k] = x[i][k] - prev[k];
        out[k] = next4[k] - x[i][k];
      }
      vtkMath::Cross(in, out, cross);
      const double lengths = vtkMath::Norm(in) * vtkMath::Norm(out);
      const double sine = vtkMath::Dot(cross, normal) / (lengths * vtkMath::Norm(normal));
      convex = convex && sine > tritoquad::MinimumCornerSine;
      nearThreshold = nearThreshold || std::abs(sine - tritoquad::MinimumCornerSine) < 1e-9;
      double a[3] = { -in[0], -in[1], -in[2] };
      const double angle = vtkMath::DegreesFromRadians(
        std::acos(std::max(-1.0, std::min(1.0, vtkMath::Dot(a, out) / lengths))));
      worst = std::max(worst, std::abs(90.0 - angle));
    }
    // At the one-degree threshold itself the two computations may round apart.
    if (nearThreshold)
    {
      continue;
    }
    const double eta = tritoquad::QuadQuality(x[0], x[1], x[2], x[3], normal);
    if (convex)
    {
      EXPECT_NEAR(eta, 1.0 - worst / 90.0, 1e-12);
      ++valid;
    }
    else
    {
      EXPECT_EQ(eta, -1.0);
      ++rejected;
    }
  }
  // Both kinds were tried.
  EXPECT_GT(valid, 5000);
  EXPECT_GT(rejected, 1000);
}

TEST(Geometry, ClosestPointOfATriangleBeatsEverySampleOfIt)
{
  // Points all around a scalene triangle, off its plane (beyond each corner, each side, and over
  // the inside): the closest point's weights are barycentric (0..1, summing to 1), its distance
  // is the one returned, and no point of a fine barycentric grid of the triangle is closer.
  const double a[3] = { 0.0, 0.0, 0.0 }, b[3] = { 3.0, 0.2, 0.1 }, c[3] = { 0.7, 2.0, -0.3 };
  int inside = 0, onSides = 0, atCorners = 0;
  for (double x = -2.0; x <= 5.0; x += 0.5)
  {
    for (double y = -2.0; y <= 4.0; y += 0.5)
    {
      const double p[3] = { x, y, 0.4 * std::sin(x + y) };
      double w[3];
      const double d2 = tritoquad::ClosestPointWeights(a, b, c, p, w);
      double q[3];
      for (int k = 0; k < 3; ++k)
      {
        EXPECT_GE(w[k], 0.0);
        EXPECT_LE(w[k], 1.0);
        q[k] = w[0] * a[k] + w[1] * b[k] + w[2] * c[k];
      }
      EXPECT_NEAR(w[0] + w[1] + w[2], 1.0, 1e-12);
      EXPECT_NEAR(vtkMath::Distance2BetweenPoints(p, q), d2, 1e-12);
      const int zeros = (w[0] == 0.0) + (w[1] == 0.0) + (w[2] == 0.0);
      inside += zeros == 0;
      onSides += zeros == 1;
      atCorners += zeros == 2;
      constexpr int Steps = 60;
      for (int i = 0; i <= Steps; ++i)
      {
        for (int j = 0; i + j <= Steps; ++j)
        {
          const double u = double(i) / Steps, v = double(j) / Steps;
          double r[3];
          for (int k = 0; k < 3; ++k)
          {
            r[k] = (1.0 - u - v) * a[k] + u * b[k] + v * c[k];
          }
          ASSERT_LE(d2, vtkMath::Distance2BetweenPoints(p, r) + 1e-12) << x << " " << y;
        }
      }
    }
  }
  // Every kind of region was met.
  EXPECT_GT(inside, 0);
  EXPECT_GT(onSides, 0);
  EXPECT_GT(atCorners, 0);
}

namespace
{
// ScoreCandidatePairs on a mesh with the given options (lanes: at most that many at once).
tritoquad::LargeVector<float> ScoredPairs(const CoreMesh& core,
  const tritoquad::MeshTopology& topology, double featureAngle, double minimumQuality,
  int lanes = 0)
{
  tritoquad::PairingOptions options;
  options.FeatureAngle = featureAngle;
  options.MinimumQuality = minimumQuality;
  options.MaximumLanes = lanes;
  tritoquad::LargeVector<float> quality;
  tritoquad::ScoreCandidatePairs(core.Coords.data(), core.Tris.data(), topology, options, quality);
  return quality;
}
} // namespace

TEST(CandidatePairs, AgreeWithAnIndependentAdmissibilityCheck)
{
  struct Case
  {
    const char* Name;
    vtkSmartPointer<vtkPolyData> Mesh;
  };
  const Case cases[] = { { "hemisphere_scattered", ReadData("hemisphere_scattered.vtp") },
    { "torus", ReadData("torus.vtp") }, { "delaunay", PlanarDelaunay(3000, 5) },
    { "cube", TriangulatedCube(6) }, { "cylinder", TriangulatedCylinder(24) },
    { "curved grid", JitteredGrid(20000, true) } };
  for (const Case& c : cases)
  {
    const CoreMesh core = ToCore(c.Mesh);
    tritoquad::MeshTopology topology;
    tritoquad::BuildMeshTopology(core.Tris.data(), core.NumberOfTriangles, topology);
    for (double featureAngle : { 30.0, 89.0, 180.0 })
    {
      for (double minimumQuality : { 0.0, 0.4 })
      {
        const tritoquad::LargeVector<float> quality =
          ScoredPairs(core, topology, featureAngle, minimumQuality);
        std::vector<std::pair<vtkIdType, vtkIdType>> scored;
        for (vtkIdType h = 0; h < 3 * core.NumberOfTriangles; ++h)
        {
          if (quality[h] >= 0.0f && h < topology.Twin[h])
          {
            const vtkIdType t = h / 3, u = topology.Twin[h] / 3;
            scored.emplace_back(std::min(t, u), std::max(t, u));
          }
        }
        std::sort(scored.begin(), scored.end());
        const auto reference = AdmissiblePairs(c.Mesh, featureAngle, minimumQuality);
        EXPECT_GT(reference.size(), 0u) << c.Name;
        EXPECT_EQ(scored, reference)
          << c.Name << ", feature angle " << featureAngle << ", minimum quality " << minimumQuality;
      }
    }
  }
}

TEST(CandidatePairs, BatchedScoresAreExactlyThoseOfEachPair)
{
  // ScoreCandidatePairs scores its candidates in batches, several at a time (2 with SSE2, 4 with
  // AVX2, 8 with AVX-512), and must give each pair CandidateScore's value exactly, as stored (a
  // float: the front's ties and every output depend on it), at every width this processor has:
  // meshes with slivers, creases, strongly curved parts, non-convex and flat pairs, every edge.
  std::vector<int> widths;
  for (int maximum : { 1, 2, 4, 8 })
  {
    const int lanes = tritoquad::ScoringLanes(maximum);
    ASSERT_LE(lanes, maximum);
    if (std::find(widths.begin(), widths.end(), lanes) == widths.end())
    {
      widths.push_back(lanes);
    }
  }
  EXPECT_EQ(widths.front(), 1);
  EXPECT_EQ(tritoquad::ScoringLanes(), widths.back()); // (no limit: the widest)
  std::cout << "scoring widths on this processor:";
  for (int lanes : widths)
  {
    std::cout << " " << lanes;
  }
  std::cout << std::endl;
  const std::pair<const char*, vtkSmartPointer<vtkPolyData>> cases[] = {
    { "curved scattered disk", ScatteredDisk(3000, 3, true) },
    { "slivered CAD part", SliveredCadPart(48) }, { "cube", TriangulatedCube(5) },
    { "shuffled curved grid", Shuffled(JitteredGrid(20000, true), 4) },
    { "hemisphere_scattered", ReadData("hemisphere_scattered.vtp") }
  };
  for (const auto& c : cases)
  {
    const CoreMesh core = ToCore(c.second);
    tritoquad::MeshTopology topology;
    tritoquad::BuildMeshTopology(core.Tris.data(), core.NumberOfTriangles, topology);
    for (int lanes : widths)
    {
      for (const auto& [featureAngle, minimumQuality] : { std::make_pair(30.0, 0.0),
             std::make_pair(30.0, 0.3), std::make_pair(180.0, 0.0), std::make_pair(180.0, 0.3) })
      {
        const tritoquad::LargeVector<float> quality =
          ScoredPairs(core, topology, featureAngle, minimumQuality, lanes);
        const double cosFeature = std::cos(vtkMath::RadiansFromDegrees(featureAngle));
        vtkIdType scored = 0, rejected = 0;
        for (vtkIdType h = 0; h < 3 * core.NumberOfTriangles; ++h)
        {
          const vtkIdType twin = topology.Twin[h];
          if (twin < 0 ||
            tritoquad::HalfEdgeStart(core.Tris.data(), h) !=
              tritoquad::HalfEdgeEnd(core.Tris.data(), twin))
          {
            ASSERT_EQ(quality[h], -1.0f) << c.first << ", half-edge " << h;
            continue;
          }
          // Scored from the lower half-edge of the two: its corners.
          const vtkIdType lower = std::min(h, twin);
          vtkIdType ids[4];
          tritoquad::QuadCorners(core.Tris.data(), topology, lower, ids);
          const double* corners[4];
          for (int k = 0; k < 4; ++k)
          {
            corners[k] = &core.Coords[3 * ids[k]];
          }
          const double eta = tritoquad::CandidateScore(corners, cosFeature);
          const float expected =
            eta >= 0.0 && eta >= minimumQuality ? static_cast<float>(eta) : -1.0f;
          ASSERT_EQ(std::memcmp(&quality[h], &expected, sizeof(float)), 0)
            << c.first << ", half-edge " << h << ": " << quality[h] << " against " << expected
            << ", feature angle " << featureAngle << ", minimum quality " << minimumQuality << ", "
            << lanes << " at once";
          (expected >= 0.0f ? scored : rejected) += h < twin ? 1 : 0;
        }
        EXPECT_GT(scored, 0) << c.first;
        if (featureAngle < 90.0 || minimumQuality > 0.0)
        {
          EXPECT_GT(rejected, 0) << c.first; // (every case has pairs the options refuse)
        }
      }
    }
  }
}

TEST(QuadTemplates, EachTemplateTilesTheQuadConformingly)
{
  // Local points of the unit square: corners 0-3, side midpoints 4-7, interior 8 (any point
  // inside serves: the template's topology is what is checked).
  const double local[9][2] = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 }, { 0.5, 0 }, { 1, 0.5 },
    { 0.5, 1 }, { 0, 0.5 }, { 0.45, 0.55 } };
  for (int mask = 0; mask < 16; ++mask)
  {
    const int sides = (mask & 1) + ((mask >> 1) & 1) + ((mask >> 2) & 1) + ((mask >> 3) & 1);
    EXPECT_EQ(tritoquad::HasOddSplitSides(mask), sides % 2 == 1) << mask;
    if (mask == 0 || sides % 2 == 1)
    {
      continue;
    }
    const std::vector<tritoquad::LocalQuad> pieces = tritoquad::QuadTemplate(mask);
    EXPECT_EQ(static_cast<int>(pieces.size()), tritoquad::NumberOfPieces(mask)) << mask;
    EXPECT_EQ(pieces.size(), sides == 4 ? 4u : (mask == 5 || mask == 10 ? 2u : 3u)) << mask;
    double area = 0.0;
    std::map<std::pair<int, int>, int> edgeUses;
    std::set<int> used;
    for (const tritoquad::LocalQuad& q : pieces)
    {
      // Each piece a strictly convex, counter-clockwise quad.
      double pieceArea = 0.0;
      for (int i = 0; i < 4; ++i)
      {
        const double* a = local[q[i]];
        const double* b = local[q[(i + 1) % 4]];
        const double* c = local[q[(i + 2) % 4]];
        pieceArea += a[0] * b[1] - a[1] * b[0];
        const double turn = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
        EXPECT_GT(turn, 1e-9) << "mask " << mask << ": a corner is not strictly convex";
        edgeUses[{ std::min(q[i], q[(i + 1) % 4]), std::max(q[i], q[(i + 1) % 4]) }] += 1;
        used.insert(q[i]);
      }
      area += 0.5 * pieceArea;
    }
    EXPECT_NEAR(area, 1.0, 1e-12) << mask; // the pieces tile the square
    // The split sides' midpoints are used and the others are not; the interior point only by
    // the 3- and 4-piece templates.
    for (int i = 0; i < 4; ++i)
    {
      EXPECT_EQ(used.count(4 + i), (mask >> i) & 1 ? 1u : 0u) << "mask " << mask << " side " << i;
    }
    EXPECT_EQ(used.count(tritoquad::InteriorCorner), pieces.size() > 2 ? 1u : 0u) << mask;
    // Conforming: an edge between pieces is used twice; an edge on the square's boundary once
    // (no piece has an unsplit side where its neighbour piece has a midpoint).
    for (const auto& e : edgeUses)
    {
      const double* a = local[e.first.first];
      const double* b = local[e.first.second];
      const bool onBoundary =
        (a[0] == b[0] && (a[0] == 0 || a[0] == 1)) || (a[1] == b[1] && (a[1] == 0 || a[1] == 1));
      EXPECT_EQ(e.second, onBoundary ? 1 : 2)
        << "mask " << mask << " edge " << e.first.first << "-" << e.first.second;
    }
  }
}

namespace
{
// A strip of 2m triangles over a 1 x m row of unit squares, each split along the same diagonal,
// numbered along the strip (triangle k shares an edge with k - 1 and k + 1 only), with its
// topology and the qualities of its candidate pairs (every neighbour admissible).
struct Strip
{
  tritoquad::LargeVector<vtkIdType> Tris;
  std::vector<double> XYZ;
  tritoquad::MeshTopology Topology;
  tritoquad::LargeVector<float> Quality;

  explicit Strip(int m)
  {
    for (int i = 0; i <= m; ++i)
    {
      this->XYZ.insert(this->XYZ.end(), { double(i), 0.0, 0.0, double(i), 1.0, 0.0 });
    }
    for (int i = 0; i < m; ++i)
    {
      const vtkIdType a = 2 * i, b = 2 * i + 2, c = 2 * i + 3, d = 2 * i + 1;
      this->Tris.insert(this->Tris.end(), { a, c, d, a, b, c }); // upper-left, then lower-right
    }
    tritoquad::BuildMeshTopology(this->Tris.data(), 2 * m, this->Topology);
    tritoquad::PairingOptions options;
    options.FeatureAngle = 180.0;
    tritoquad::ScoreCandidatePairs(
      this->XYZ.data(), this->Tris.data(), this->Topology, options, this->Quality);
  }
};

// A Strip's n triangles paired (1,2), (3,4), ...: triangles 0 and n - 1 are left, joined only by
// the alternating path through all of them.
tritoquad::LargeVector<vtkIdType> ShiftedStripPairing(vtkIdType n)
{
  tritoquad::LargeVector<vtkIdType> mate(n, -1);
  for (vtkIdType t = 1; t + 1 < n; t += 2)
  {
    mate[t] = t + 1;
    mate[t + 1] = t;
  }
  return mate;
}

// Every triangle of a Strip paired, symmetrically, with a neighbour along it.
void ExpectPairedAlongTheStrip(const tritoquad::LargeVector<vtkIdType>& mate)
{
  for (vtkIdType t = 0; t < static_cast<vtkIdType>(mate.size()); ++t)
  {
    ASSERT_GE(mate[t], 0) << t;
    EXPECT_EQ(mate[mate[t]], t);
    EXPECT_EQ(std::abs(mate[t] - t), 1) << t;
  }
}

// The triangles of rows x m cells, cell c = j m + i split into a lower triangle 2c, (i,j)
// (i+1,j) (i+1,j+1), and an upper one 2c + 1, (i,j) (i+1,j+1) (i,j+1); point(i, j) numbers the
// corners (wrapping around for a torus).
template <typename PointId>
tritoquad::LargeVector<vtkIdType> CellTriangles(vtkIdType m, vtkIdType rows, PointId point)
{
  tritoquad::LargeVector<vtkIdType> tris;
  for (vtkIdType j = 0; j < rows; ++j)
  {
    for (vtkIdType i = 0; i < m; ++i)
    {
      const vtkIdType cell[6] = { point(i, j), point(i + 1, j), point(i + 1, j + 1), point(i, j),
        point(i + 1, j + 1), point(i, j + 1) };
      tris.insert(tris.end(), cell, cell + 6);
    }
  }
  return tris;
}

// Every quad of faces has an even number of sides split.
void ExpectEveryQuadEven(const tritoquad::QuadFaces& faces, const std::vector<unsigned char>& split)
{
  for (vtkIdType t = 0; t < faces.GetNumberOfTriangles(); ++t)
  {
    if (faces.IsQuad(t) && faces.FaceOf(t) == t)
    {
      EXPECT_FALSE(tritoquad::HasOddSplitSides(faces.SplitMask(t, split))) << "quad " << t;
    }
  }
}

// MakeSplitSidesEven from the sides marked split: its result, the split (every marked side
// kept: checked), the sides it split besides, how many of those are boundary edges; and every
// quad even (checked).
struct EvenedSides
{
  std::vector<unsigned char> Split;
  tritoquad::TJoinResult Result;
  vtkIdType Added = 0, OnBoundary = 0;
};
EvenedSides MakeEven(
  const tritoquad::QuadFaces& faces, const std::vector<unsigned char>& marked, bool alongStrips)
{
  EvenedSides evened;
  evened.Split = marked;
  EXPECT_TRUE(
    tritoquad::MakeSplitSidesEven(faces, evened.Split, evened.Result, nullptr, alongStrips));
  const tritoquad::MeshTopology& topology = faces.GetTopology();
  for (vtkIdType e = 0; e < topology.GetNumberOfEdges(); ++e)
  {
    EXPECT_TRUE(evened.Split[e] || !marked[e]);
    const bool added = evened.Split[e] && !marked[e];
    evened.Added += added ? 1 : 0;
    evened.OnBoundary += added && topology.GetNumberOfUses(e) == 1 ? 1 : 0;
  }
  ExpectEveryQuadEven(faces, evened.Split);
  return evened;
}

// Every quad was evened by one path: along strips a strip walk and no guided search, with the
// cheapest paths one guided search and no strip walk.
void ExpectOnePath(const EvenedSides& evened, bool alongStrips)
{
  EXPECT_EQ(evened.Result.NumberOfUnresolvedQuads, 0);
  EXPECT_EQ(evened.Result.NumberOfStripPaths, alongStrips ? 1 : 0);
  EXPECT_EQ(evened.Result.NumberOfGuidedSearches, alongStrips ? 0 : 1);
}

// A structured grid of 121 x 81 cells with a boundary, each cell's two triangles paired but the
// cells unpaired (Unpair); Bottom(i, j): the edge id of cell (i, j)'s bottom side.
struct PairedCellGrid
{
  static constexpr vtkIdType M = 121, Rows = 81;
  PairedCellGrid()
    : Tris(CellTriangles(M, Rows, [](vtkIdType i, vtkIdType j) { return j * (M + 1) + i; }))
    , N(static_cast<vtkIdType>(Tris.size() / 3))
  {
    tritoquad::BuildMeshTopology(this->Tris.data(), this->N, this->Topology);
    this->Mate.resize(this->N);
    for (vtkIdType c = 0; c < this->N / 2; ++c)
    {
      this->Mate[2 * c] = 2 * c + 1;
      this->Mate[2 * c + 1] = 2 * c;
    }
  }
  void Unpair(vtkIdType i, vtkIdType j)
  {
    const vtkIdType c = j * M + i;
    this->Mate[2 * c] = this->Mate[2 * c + 1] = -1;
  }
  vtkIdType Bottom(vtkIdType i, vtkIdType j) const
  {
    return this->Topology.EdgeOf[3 * 2 * (j * M + i)];
  }
  tritoquad::LargeVector<vtkIdType> Tris;
  vtkIdType N;
  tritoquad::MeshTopology Topology;
  tritoquad::LargeVector<vtkIdType> Mate;
};
} // namespace

TEST(AdvancingFront, ForcedMovesPairAStripWhateverTheOrderAndTheQualities)
{
  // A strip's only perfect pairing is (0, 1), (2, 3), ... along it, but the qualities favour the
  // pairs across the other edges (1, 2), (3, 4), ..., and the triangles are numbered in a shuffled
  // order, so the front meets them in no particular order. Pairing a middle triangle with its
  // best neighbour would leave triangles isolated on both sides; the forced moves (a triangle
  // left with one unpaired neighbour is joined with it at once) zip the strip from its ends.
  const int m = 200;
  const Strip strip(m);
  const vtkIdType n = 2 * m;
  tritoquad::LargeVector<vtkIdType> position(
    n); // the shuffled triangle t lies at position[t] on the strip
  for (vtkIdType t = 0; t < n; ++t)
  {
    position[t] = (t * 151) % n; // 151 is prime to 400: a permutation
  }
  tritoquad::LargeVector<vtkIdType> tris(3 * n);
  for (vtkIdType t = 0; t < n; ++t)
  {
    std::copy_n(strip.Tris.begin() + 3 * position[t], 3, tris.begin() + 3 * t);
  }
  tritoquad::MeshTopology topology;
  tritoquad::BuildMeshTopology(tris.data(), n, topology);
  tritoquad::LargeVector<float> quality(3 * n, -1.0f);
  for (vtkIdType h = 0; h < 3 * n; ++h)
  {
    const vtkIdType twin = topology.Twin[h];
    if (twin >= 0)
    {
      const vtkIdType first = std::min(position[h / 3], position[twin / 3]);
      quality[h] = first % 2 == 0 ? 0.5f : 0.9f;
    }
  }
  tritoquad::LargeVector<vtkIdType> mate;
  tritoquad::PairByAdvancingFront(topology, quality, mate);
  for (vtkIdType t = 0; t < n; ++t)
  {
    ASSERT_GE(mate[t], 0) << "triangle " << t << " at " << position[t] << " left unpaired";
    EXPECT_EQ(mate[mate[t]], t);
    EXPECT_EQ(position[mate[t]], position[t] ^ 1) << t;
  }
}

TEST(Repair, SearchLimitBoundsTheSearchesAndThePhasesReachFurther)
{
  // The shifted pairing (ShiftedStripPairing).
  const int m = 60;
  const Strip strip(m);
  const tritoquad::MeshTopology& topology = strip.Topology;
  const tritoquad::LargeVector<float>& quality = strip.Quality;
  const vtkIdType n = 2 * m;
  const tritoquad::LargeVector<vtkIdType> shifted = ShiftedStripPairing(n);
  // A search that may touch fewer triangles than the path has does not find it.
  tritoquad::LargeVector<vtkIdType> mate = shifted;
  EXPECT_EQ(tritoquad::RepairLeftovers(topology, quality, mate, n / 2, false), 0);
  EXPECT_EQ(mate, shifted);
  // One that may touch them all does, and so do the phases from all leftovers at once after the
  // bounded searches: every triangle paired, with a neighbour, symmetrically.
  for (const vtkIdType limit : { 2 * n, n / 2 })
  {
    mate = shifted;
    EXPECT_EQ(tritoquad::RepairLeftovers(topology, quality, mate, limit), 1) << limit;
    ExpectPairedAlongTheStrip(mate);
  }
}

TEST(Repair, ASideMarkedAdmissibleOnTheBoundaryJoinsNothing)
{
  // The same strip and pairing, every side of every triangle marked admissible, the strip's
  // boundary sides too (a mask made by hand, not by AdmissibleSides): those sides have no
  // triangle across, so the repair still pairs only neighbours, along the strip's one path. (A
  // boundary side once read as triangle 0, which the search from the last triangle then joined.)
  const int m = 20;
  const Strip strip(m);
  const vtkIdType n = 2 * m;
  const tritoquad::LargeVector<vtkIdType> shifted = ShiftedStripPairing(n);
  const tritoquad::LargeVector<unsigned char> everySide(n, 7);
  // Bounded searches that cannot reach along the path find nothing.
  tritoquad::LargeVector<vtkIdType> mate = shifted;
  EXPECT_EQ(tritoquad::RepairLeftovers(strip.Topology, everySide, mate, n / 2, false), 0);
  EXPECT_EQ(mate, shifted);
  mate = shifted;
  EXPECT_EQ(tritoquad::RepairLeftovers(strip.Topology, everySide, mate), 1);
  ExpectPairedAlongTheStrip(mate);
}

TEST(Repair, PhasesReachAMaximumMatchingWherePathsAreLong)
{
  // A pairing shifted along the whole of a long strip with breaks: many leftovers, each joined
  // to its partner only by a path far longer than the bounded searches reach.
  const int m = 3000;
  const Strip strip(m);
  const tritoquad::MeshTopology& topology = strip.Topology;
  const tritoquad::LargeVector<float>& quality = strip.Quality;
  const vtkIdType n = 2 * m;
  // Segments of 1200 triangles, each paired shifted by one: its two ends are left. The bounded
  // searches join the ends of neighbouring segments; the first and the last triangle of the
  // strip are left, 6000 triangles apart.
  tritoquad::LargeVector<vtkIdType> mate(n, -1);
  for (vtkIdType start = 0; start < n; start += 1200)
  {
    for (vtkIdType t = start + 1; t + 2 < start + 1200; t += 2)
    {
      mate[t] = t + 1;
      mate[t + 1] = t;
    }
  }
  const vtkIdType leftBefore = std::count(mate.begin(), mate.end(), -1);
  ASSERT_EQ(leftBefore, 2 * (n / 1200));
  tritoquad::LargeVector<vtkIdType> bounded = mate;
  EXPECT_EQ(tritoquad::RepairLeftovers(topology, quality, bounded, 256, false), leftBefore / 2 - 1);
  EXPECT_EQ(bounded.front(), -1);
  EXPECT_EQ(bounded.back(), -1);
  tritoquad::RepairReport report;
  EXPECT_EQ(tritoquad::RepairLeftovers(topology, quality, mate, 256, true, nullptr, &report),
    leftBefore / 2);
  EXPECT_EQ(std::count(mate.begin(), mate.end(), -1), 0);
  // The report tells the steps apart: the bounded searches joined neighbouring segments' ends,
  // which touch (a path of one pair each); a phase then found the one path left, through the
  // whole strip (n / 2 pairs swapped), taking at least as many triangles from its queue.
  EXPECT_EQ(report.Bounded.Paths, leftBefore / 2 - 1);
  EXPECT_EQ(report.Bounded.LongestPath, 1);
  EXPECT_EQ(report.Bounded.PairsSwapped, report.Bounded.Paths);
  ASSERT_FALSE(report.Phases.empty());
  vtkIdType phasePaths = 0, longest = 0;
  size_t entries = 0;
  for (const tritoquad::RepairReport::Step& phase : report.Phases)
  {
    phasePaths += phase.Paths;
    longest = std::max(longest, phase.LongestPath);
    entries += phase.QueueEntries;
  }
  EXPECT_EQ(report.Phases.front().Roots, 2u);
  EXPECT_EQ(phasePaths, 1);
  EXPECT_EQ(longest, n / 2);
  EXPECT_GE(entries, static_cast<size_t>(n / 2));
  for (vtkIdType t = 0; t < n; ++t)
  {
    ASSERT_GE(mate[t], 0);
    EXPECT_EQ(mate[mate[t]], t);
  }
}

TEST(Repair, ATriangleProvenUnpairableEndsTheSearchOnceTheLastPathIsFound)
{
  // A strip cut into three parts by two sides that may not be joined: triangles 0-99 (even),
  // 100-102 (odd: one of them stays unpaired whatever the pairing) and 103-4999 (odd: one more).
  // In the pairing to repair, 100 is unpaired in the short part and 103, 704 and 4999 in the long
  // one, farther apart than the bounded searches reach. A maximum matching leaves two: 100 and
  // one of the long part's three.
  const int m = 2500;
  Strip strip(m);
  const vtkIdType n = 2 * m;
  tritoquad::LargeVector<float>& quality = strip.Quality;
  for (const vtkIdType t : { vtkIdType(99), vtkIdType(102) })
  {
    for (vtkIdType h = 3 * t; h < 3 * t + 3; ++h)
    {
      const vtkIdType twin = strip.Topology.Twin[h];
      if (twin >= 0 && twin / 3 == t + 1)
      {
        quality[h] = quality[twin] = -1.0f;
      }
    }
  }
  tritoquad::LargeVector<vtkIdType> start(n, -1);
  auto pairRun = [&start](vtkIdType first, vtkIdType last)
  {
    for (vtkIdType t = first; t < last; t += 2)
    {
      start[t] = t + 1;
      start[t + 1] = t;
    }
  };
  pairRun(0, 99);
  pairRun(101, 102);
  pairRun(104, 703);
  pairRun(705, 4998);
  // The bounded search from 100 grows its whole tree (3 triangles) and proves it unpairable; the
  // search from all the others then ends as soon as it has paired two of the long part's three,
  // with one tree left that could be paired: that tree is not grown over the rest of the strip,
  // with the holes gathered (Conforming mode) or not.
  for (const bool gatherHoles : { false, true })
  {
    tritoquad::LargeVector<vtkIdType> mate = start;
    tritoquad::RepairReport report;
    EXPECT_EQ(tritoquad::RepairLeftovers(
                strip.Topology, quality, mate, 256, true, nullptr, &report, gatherHoles),
      1);
    EXPECT_EQ(std::count(mate.begin(), mate.end(), -1), 2) << gatherHoles;
    EXPECT_EQ(mate[100], -1) << gatherHoles;
    for (vtkIdType t = 0; t < n; ++t)
    {
      if (mate[t] >= 0)
      {
        ASSERT_EQ(mate[mate[t]], t);
        ASSERT_EQ(std::abs(mate[t] - t), 1);
        ASSERT_FALSE((t == 99 && mate[t] == 100) || (t == 102 && mate[t] == 103)) << t; // cut
      }
    }
    EXPECT_EQ(report.Unpairable, 1u);
    size_t entries = 0;
    for (const tritoquad::RepairReport::Step& phase : report.Phases)
    {
      entries += phase.QueueEntries;
    }
    // (A tree takes from the queue its outer triangles: every other one along the strip; the
    // holes are not gathered on a surface with no closed part.)
    const size_t longPart = static_cast<size_t>(n - 103);
    EXPECT_EQ(report.Phases.front().Roots, 3u);
    EXPECT_LT(entries, longPart / 4);
  }
}

TEST(TJoinPaths, EveryQuadEndsWithAnEvenNumberOfSplitSides)
{
  // A front pairing of a jittered grid with every 37th pair broken up: the isolated triangles'
  // edges are split (as stage 2 marks them), and the paths must make every quad even.
  const CoreMesh core = ToCore(JitteredGrid(6000, false));
  const vtkIdType n = core.NumberOfTriangles;
  tritoquad::MeshTopology topology;
  tritoquad::BuildMeshTopology(core.Tris.data(), n, topology);
  tritoquad::LargeVector<float> quality;
  tritoquad::ScoreCandidatePairs(core.Coords.data(), core.Tris.data(), topology, {}, quality);
  tritoquad::LargeVector<vtkIdType> mate;
  tritoquad::PairByAdvancingFront(topology, quality, mate);
  vtkIdType broken = 0;
  for (vtkIdType t = 0; t < n; ++t)
  {
    if (mate[t] > t && t % 37 == 0)
    {
      mate[mate[t]] = -1;
      mate[t] = -1;
      ++broken;
    }
  }
  ASSERT_GT(broken, 20);
  const tritoquad::QuadFaces faces(topology, mate);
  std::vector<unsigned char> split(topology.GetNumberOfEdges(), 0);
  std::vector<unsigned char> forced(topology.GetNumberOfEdges(), 0);
  vtkIdType oddBefore = 0;
  for (vtkIdType t = 0; t < n; ++t)
  {
    vtkIdType sides[4];
    if (!faces.IsQuad(t))
    {
      ASSERT_EQ(faces.Sides(t, sides), 3);
      for (int i = 0; i < 3; ++i)
      {
        split[topology.EdgeOf[sides[i]]] = forced[topology.EdgeOf[sides[i]]] = 1;
      }
      continue;
    }
    if (faces.FaceOf(t) != t)
    {
      continue;
    }
    // A quad's sides run from corner i to corner i + 1, as QuadCorners numbers them.
    vtkIdType corners[4];
    ASSERT_EQ(faces.Sides(t, sides), 4);
    tritoquad::QuadCorners(core.Tris.data(), topology, faces.PairEdge(t), corners);
    for (int i = 0; i < 4; ++i)
    {
      EXPECT_EQ(tritoquad::HalfEdgeStart(core.Tris.data(), sides[i]), corners[i]);
      EXPECT_EQ(tritoquad::HalfEdgeEnd(core.Tris.data(), sides[i]), corners[(i + 1) % 4]);
      EXPECT_EQ(faces.SideIndex(t, sides[i]), i);
    }
  }
  for (vtkIdType t = 0; t < n; ++t)
  {
    oddBefore += faces.IsQuad(t) && faces.FaceOf(t) == t &&
        tritoquad::HasOddSplitSides(faces.SplitMask(t, split))
      ? 1
      : 0;
  }
  ASSERT_GT(oddBefore, 0);
  // Both ways of laying the far paths (along quad strips, or each by its cheapest path) leave
  // every quad even.
  const std::vector<unsigned char> marked = split;
  for (bool alongStrips : { true, false })
  {
    SCOPED_TRACE(alongStrips ? "along strips" : "cheapest paths");
    split = marked;
    tritoquad::TJoinResult result;
    ASSERT_TRUE(tritoquad::MakeSplitSidesEven(faces, split, result, nullptr, alongStrips));
    EXPECT_EQ(result.NumberOfUnresolvedQuads, 0);
    if (!alongStrips)
    {
      EXPECT_EQ(result.NumberOfStripPaths, 0);
    }
    vtkIdType extra = 0;
    for (vtkIdType e = 0; e < topology.GetNumberOfEdges(); ++e)
    {
      EXPECT_TRUE(split[e] || !forced[e]) << "a divided triangle's edge lost its midpoint";
      extra += split[e] && !forced[e] ? 1 : 0;
    }
    EXPECT_GT(extra, 0); // the paths split edges of their own
    ExpectEveryQuadEven(faces, split);
    // Told only the faces across the divided triangles' edges (as stage 2 tells it; here in
    // reverse order and some twice), it splits the same edges as when it looks at every quad.
    std::vector<vtkIdType> across;
    for (vtkIdType t = n - 1; t >= 0; --t)
    {
      for (vtkIdType h = 3 * t; !faces.IsQuad(t) && h < 3 * t + 3; ++h)
      {
        if (topology.Twin[h] >= 0)
        {
          across.push_back(faces.FaceOf(tritoquad::TriangleOf(topology.Twin[h])));
        }
      }
    }
    const std::vector<vtkIdType> firstHalf(across.begin(), across.begin() + across.size() / 2);
    across.insert(across.end(), firstHalf.begin(), firstHalf.end());
    std::vector<unsigned char> told = marked;
    ASSERT_TRUE(tritoquad::MakeSplitSidesEven(
      faces, told, result, nullptr, alongStrips, nullptr, true, &across));
    EXPECT_TRUE(told == split) << "the paths differ when told where the odd quads are";
  }
}

TEST(TJoinPaths, FarOddQuadsOnAClosedSurfaceGetACheapestPath)
{
  // A structured torus of 100 x 10 cells, each cell's two triangles paired, except along k cells
  // of ring 0, where each lower triangle is paired with the next cell's upper one: a strip of
  // k - 1 parallelograms, each joined to the next through a cell diagonal (opposite sides), with
  // an unpaired triangle at each end. One edge of each end triangle is split, the diagonal it
  // shares with the strip, so the strip's two end quads are the only odd quads, k - 2 quads
  // apart: farther than the near searches reach, on a closed surface, so the last search is a
  // guided one. The cheapest path leaves the first end quad opposite its split side (cost 1),
  // crosses the k - 2 quads between straight (1 each) and enters the last one opposite its split
  // side (1): cost k, splitting the k - 1 diagonals between the ends. Any other path turns
  // (2 a turn) or goes the long way round the ring.
  const vtkIdType m = 100, rows = 10, k = 45;
  auto point = [](vtkIdType i, vtkIdType j) { return (j % rows) * m + i % m; };
  const tritoquad::LargeVector<vtkIdType> tris = CellTriangles(m, rows, point);
  const vtkIdType n = static_cast<vtkIdType>(tris.size() / 3);
  tritoquad::MeshTopology topology;
  tritoquad::BuildMeshTopology(tris.data(), n, topology);
  ASSERT_EQ(topology.NumberOfBoundaryEdges, 0);
  tritoquad::LargeVector<vtkIdType> mate(n);
  for (vtkIdType c = 0; c < n / 2; ++c)
  {
    mate[2 * c] = 2 * c + 1;
    mate[2 * c + 1] = 2 * c;
  }
  for (vtkIdType i = 0; i < k; ++i) // the lower triangle of cell i borders cell i + 1's upper one
  {
    mate[2 * i] = 2 * (i + 1) + 1;
    mate[2 * (i + 1) + 1] = 2 * i;
  }
  mate[1] = mate[2 * k] = -1; // the upper triangle of cell 0 and the lower one of cell k
  const tritoquad::QuadFaces faces(topology, mate);
  std::vector<unsigned char> marked(topology.GetNumberOfEdges(), 0);
  auto diagonal = [&topology](vtkIdType t) { return topology.EdgeOf[t % 2 ? 3 * t : 3 * t + 2]; };
  marked[diagonal(1)] = marked[diagonal(2 * k)] = 1;
  tritoquad::LargeVector<vtkIdType> oddQuads;
  for (vtkIdType t = 0; t < n; ++t)
  {
    if (faces.IsQuad(t) && faces.FaceOf(t) == t &&
      tritoquad::HasOddSplitSides(faces.SplitMask(t, marked)))
    {
      oddQuads.push_back(t);
    }
  }
  ASSERT_EQ(oddQuads.size(), 2u);
  for (bool alongStrips : { false, true })
  {
    SCOPED_TRACE(alongStrips ? "along strips" : "cheapest paths");
    const EvenedSides evened = MakeEven(faces, marked, alongStrips);
    ExpectOnePath(evened, alongStrips);
    EXPECT_EQ(evened.Added, k - 1);
    for (vtkIdType i = 1; i < k; ++i) // the diagonals between the ends, the strip's
    {
      EXPECT_TRUE(evened.Split[diagonal(2 * i)]) << "cell " << i;
    }
  }
}

TEST(TJoinPaths, AFarOddQuadOnAnOpenSurfaceGetsTheCheapestPathToTheBoundary)
{
  // A structured grid of 121 x 81 cells, each cell's two triangles paired, except the cell
  // (60, 40), whose two triangles are left unpaired. The bottom edge of its lower triangle is
  // split, so the quad below it, (60, 39), is the only odd quad: 40 quads above the bottom
  // boundary, 41 below the top (behind the unpaired cell) and 60 from the sides, beyond what the
  // near searches reach, so the last search joins it to the boundary, guided towards it. The
  // cheapest path goes straight down, splitting the bottom edges of the 40 cells (60, 39) to
  // (60, 0), the last one a boundary edge; any other path turns (2 a turn) or is longer.
  const vtkIdType ci = 60, cj = 40;
  PairedCellGrid grid;
  const tritoquad::MeshTopology& topology = grid.Topology;
  ASSERT_EQ(topology.NumberOfBoundaryEdges, 2 * (PairedCellGrid::M + PairedCellGrid::Rows));
  grid.Unpair(ci, cj);
  const tritoquad::QuadFaces faces(topology, grid.Mate);
  std::vector<unsigned char> marked(topology.GetNumberOfEdges(), 0);
  marked[grid.Bottom(ci, cj)] = 1;
  const EvenedSides evened = MakeEven(faces, marked, false);
  EXPECT_EQ(evened.Result.NumberOfUnresolvedQuads, 0);
  EXPECT_EQ(evened.Result.NumberOfGuidedSearches, 1);
  EXPECT_EQ(evened.Added, cj);
  for (vtkIdType j = 0; j < cj; ++j)
  {
    EXPECT_TRUE(evened.Split[grid.Bottom(ci, j)]) << "cell (" << ci << ", " << j << ")";
  }
}

TEST(TJoinPaths, AnOddQuadWhoseStripsAreAllBlockedTurnsOnceInsteadOfAFarSearch)
{
  // The grid of the test above, with the same odd quad (60, 39) below the unpaired cell (60, 40),
  // and three more unpaired cells across its other strips: (60, 35) below it, (50, 39) to its
  // left, (70, 39) to its right. Every straight walk from it ends on a triangle, and the boundary
  // is beyond the near searches, so without turned walks only the last search (which numbers most
  // of the mesh first) would join it. A walk that turns once does: left into (59, 39), down to the
  // bottom boundary, the cheapest path there is (the last search finds one of the same cost).
  const vtkIdType ci = 60, cj = 40;
  PairedCellGrid grid;
  const tritoquad::MeshTopology& topology = grid.Topology;
  grid.Unpair(ci, cj);
  grid.Unpair(ci, cj - 5);
  grid.Unpair(ci - 10, cj - 1);
  grid.Unpair(ci + 10, cj - 1);
  const tritoquad::QuadFaces faces(topology, grid.Mate);
  std::vector<unsigned char> marked(topology.GetNumberOfEdges(), 0);
  marked[grid.Bottom(ci, cj)] = 1;
  vtkIdType added[2] = { 0, 0 };
  for (bool alongStrips : { true, false })
  {
    SCOPED_TRACE(alongStrips ? "along strips" : "cheapest paths");
    const EvenedSides evened = MakeEven(faces, marked, alongStrips);
    ExpectOnePath(evened, alongStrips);
    EXPECT_EQ(evened.OnBoundary, 1); // the path ends on the boundary
    added[alongStrips] = evened.Added;
  }
  // Into (59, 39) through its right side, out through its bottom, then the bottom sides of
  // (59, 38) .. (59, 0): 1 + 39 + 1 sides, the last one on the boundary.
  EXPECT_EQ(added[true], 41);
  EXPECT_EQ(added[true], added[false]);
}

TEST(Memory, AllocateLargeKeepsEveryByteAndReusesFreedMappingsInsideAScope)
{
  constexpr std::size_t MiB = std::size_t(1) << 20;
  // Every byte of a block written and read back, with a pattern unique to the block; a block is
  // aligned to cache lines from the size where it gets a mapping of its own.
  auto fill = [](unsigned char* data, std::size_t bytes, unsigned seed)
  {
    for (std::size_t i = 0; i < bytes; ++i)
    {
      data[i] = static_cast<unsigned char>(i * 7 + seed);
    }
  };
  auto wrong = [](const unsigned char* data, std::size_t bytes, unsigned seed)
  {
    std::size_t count = 0;
    for (std::size_t i = 0; i < bytes; ++i)
    {
      count += data[i] != static_cast<unsigned char>(i * 7 + seed) ? 1 : 0;
    }
    return count;
  };
  const std::size_t sizes[] = { 0, 100, tritoquad::LargeAllocationBytes - 1,
    tritoquad::LargeAllocationBytes, 3 * MiB + 5, 8 * MiB };
  {
    tritoquad::LargeBlockScope scope;
    // A large block freed inside the scope is handed out again (cut when larger), while the
    // blocks still held keep their bytes.
    auto* big = static_cast<unsigned char*>(tritoquad::AllocateLarge(12 * MiB));
    auto* kept = static_cast<unsigned char*>(tritoquad::AllocateLarge(2 * MiB));
    fill(kept, 2 * MiB, 3);
    std::fill(big, big + 12 * MiB, static_cast<unsigned char>(0xAB));
    tritoquad::FreeLarge(big);
    std::vector<unsigned char*> blocks;
    unsigned seed = 10;
    for (const std::size_t bytes : sizes)
    {
      SCOPED_TRACE(bytes);
      auto* data = static_cast<unsigned char*>(tritoquad::AllocateLarge(bytes));
      ASSERT_NE(data, nullptr);
#if defined(__linux__)
      if (bytes >= tritoquad::LargeAllocationBytes)
      {
        EXPECT_EQ(reinterpret_cast<std::uintptr_t>(data) % 64, 0u);
        // The first large block after the 12 MiB were freed is cut from them: it holds their
        // bytes (a fresh mapping would hold zeros).
        if (bytes == tritoquad::LargeAllocationBytes)
        {
          EXPECT_EQ(std::count(data, data + bytes, static_cast<unsigned char>(0xAB)),
            static_cast<std::ptrdiff_t>(bytes))
            << "not reused";
        }
      }
#endif
      fill(data, bytes, ++seed);
      blocks.push_back(data);
    }
    seed = 10;
    for (std::size_t k = 0; k < blocks.size(); ++k)
    {
      EXPECT_EQ(wrong(blocks[k], sizes[k], ++seed), 0u) << sizes[k];
      tritoquad::FreeLarge(blocks[k]);
    }
    EXPECT_EQ(wrong(kept, 2 * MiB, 3), 0u);
    tritoquad::FreeLarge(kept);
    tritoquad::FreeLarge(nullptr);
  }
  // A vector of the steps' kind holds its values through growth and copies.
  tritoquad::LargeVector<vtkIdType> values;
  for (vtkIdType i = 0; i < 300000; ++i)
  {
    values.push_back(3 * i + 1);
  }
  const tritoquad::LargeVector<vtkIdType> copy = values;
  vtkIdType mismatches = 0;
  for (vtkIdType i = 0; i < 300000; ++i)
  {
    mismatches += copy[i] != 3 * i + 1 ? 1 : 0;
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(Memory, MidSizeBlocksShareHugePagesInsideAScopeAndOutliveIt)
{
  constexpr std::size_t KiB = std::size_t(1) << 10;
  const std::size_t sizes[] = { tritoquad::MidSizeAllocationBytes, 200 * KiB, 700 * KiB,
    tritoquad::LargeAllocationBytes - 1 };
  unsigned char* outliving = nullptr;
  {
    tritoquad::LargeBlockScope scope;
    // Blocks held at once keep their own bytes (a pattern per block), are aligned to cache
    // lines, and a freed one is handed out again (the same address for a block that fits).
    std::vector<unsigned char*> blocks;
    for (std::size_t k = 0; k < 4; ++k)
    {
      auto* data = static_cast<unsigned char*>(tritoquad::AllocateLarge(sizes[k]));
      ASSERT_NE(data, nullptr);
#if defined(__linux__)
      EXPECT_EQ(reinterpret_cast<std::uintptr_t>(data) % 64, 0u) << sizes[k];
#endif
      std::fill(data, data + sizes[k], static_cast<unsigned char>(k + 1));
      blocks.push_back(data);
    }
    for (std::size_t k = 0; k < 4; ++k)
    {
      EXPECT_EQ(std::count(blocks[k], blocks[k] + sizes[k], static_cast<unsigned char>(k + 1)),
        static_cast<std::ptrdiff_t>(sizes[k]))
        << sizes[k];
    }
    unsigned char* const second = blocks[1];
    tritoquad::FreeLarge(second);
    auto* again = static_cast<unsigned char*>(tritoquad::AllocateLarge(150 * KiB));
#if defined(__linux__)
    EXPECT_EQ(again, second) << "a freed block of the scope is not reused";
#endif
    tritoquad::FreeLarge(again);
    // A large block needing a fresh mapping leaves the small kept blocks as they are: the freed
    // one is handed out again after it, and the held ones keep their bytes.
    auto* large = static_cast<unsigned char*>(tritoquad::AllocateLarge(24 << 20));
    std::fill(large, large + (24 << 20), static_cast<unsigned char>(9));
    auto* afterLarge = static_cast<unsigned char*>(tritoquad::AllocateLarge(150 * KiB));
#if defined(__linux__)
    EXPECT_EQ(afterLarge, second) << "a large request unmapped the small kept blocks";
#endif
    tritoquad::FreeLarge(afterLarge);
    EXPECT_EQ(std::count(blocks[3], blocks[3] + sizes[3], static_cast<unsigned char>(4)),
      static_cast<std::ptrdiff_t>(sizes[3]));
    tritoquad::FreeLarge(large);
    tritoquad::FreeLarge(blocks[0]);
    tritoquad::FreeLarge(blocks[2]);
    outliving = blocks[3]; // freed after the scope, as VTK frees the output's arrays
  }
  EXPECT_EQ(std::count(outliving, outliving + sizes[3], static_cast<unsigned char>(4)),
    static_cast<std::ptrdiff_t>(sizes[3]));
  tritoquad::FreeLarge(outliving);
  // Outside a scope they come from malloc, and keep their bytes too.
  auto* data = static_cast<unsigned char*>(tritoquad::AllocateLarge(300 * KiB));
  std::fill(data, data + 300 * KiB, static_cast<unsigned char>(7));
  EXPECT_EQ(std::count(data, data + 300 * KiB, static_cast<unsigned char>(7)),
    static_cast<std::ptrdiff_t>(300 * KiB));
  tritoquad::FreeLarge(data);
}

TEST(Memory, SmallBlocksTakeTheScopesFreedPages)
{
  constexpr std::size_t KiB = std::size_t(1) << 10;
  const std::size_t small = 40 * KiB; // a 10-thousand-triangle output's array
  ASSERT_GE(small, tritoquad::SmallReuseAllocationBytes);
  ASSERT_LT(small, tritoquad::MidSizeAllocationBytes);
  unsigned char* outliving = nullptr;
  {
    tritoquad::LargeBlockScope scope;
    // A step's array freed: the next smaller block lies in its pages (mapped already), not in
    // fresh ones of malloc's, and keeps its bytes while the rest is handed out again.
    auto* freed = static_cast<unsigned char*>(tritoquad::AllocateLarge(200 * KiB));
    std::fill(freed, freed + 200 * KiB, static_cast<unsigned char>(1));
    tritoquad::FreeLarge(freed);
    auto* first = static_cast<unsigned char*>(tritoquad::AllocateLarge(small));
    auto* second = static_cast<unsigned char*>(tritoquad::AllocateLarge(small));
#if defined(__linux__)
    EXPECT_EQ(first, freed) << "a small block inside a scope did not reuse a freed block";
    EXPECT_TRUE(second > first && second < freed + 200 * KiB)
      << "the second small block is not in the rest of the freed block";
#endif
    std::fill(first, first + small, static_cast<unsigned char>(2));
    std::fill(second, second + small, static_cast<unsigned char>(3));
    EXPECT_EQ(std::count(first, first + small, static_cast<unsigned char>(2)),
      static_cast<std::ptrdiff_t>(small));
    tritoquad::FreeLarge(second);
    outliving = first; // freed after the scope, as VTK frees the output's arrays
  }
  EXPECT_EQ(std::count(outliving, outliving + small, static_cast<unsigned char>(2)),
    static_cast<std::ptrdiff_t>(small));
  tritoquad::FreeLarge(outliving);
  // With nothing kept (outside a scope), from malloc: the bytes are kept there too.
  auto* data = static_cast<unsigned char*>(tritoquad::AllocateLarge(small));
  std::fill(data, data + small, static_cast<unsigned char>(4));
  EXPECT_EQ(std::count(data, data + small, static_cast<unsigned char>(4)),
    static_cast<std::ptrdiff_t>(small));
  tritoquad::FreeLarge(data);
}

TEST(Driver, GivesTheFiltersCellsAndPoints)
{
  // The driver on plain arrays and the filter on the same mesh: the same cells, parents and
  // new points, in every mode.
  vtkSmartPointer<vtkPolyData> input = ReadData("hemisphere_scattered.vtp");
  const CoreMesh core = ToCore(input);
  tritoquad::TriangleMesh mesh = core.Mesh();
  for (int mode = 0; mode < 4; ++mode)
  {
    tritoquad::Options options;
    options.Mode = static_cast<tritoquad::AllQuadMode>(mode);
    const tritoquad::QuadMesh quads = tritoquad::Convert(mesh, options);
    ASSERT_FALSE(quads.Aborted);
    EXPECT_EQ(quads.StepSeconds.size(), static_cast<size_t>(tritoquad::Step::NumberOfSteps));
    vtkSmartPointer<vtkPolyData> output = Convert(input,
      [mode](vtkTriangleToQuadFilter* f)
      {
        f->SetAllQuadMode(mode);
        f->SetOutputPointsPrecision(vtkAlgorithm::DOUBLE_PRECISION);
      });
    ASSERT_EQ(quads.GetNumberOfCells(), output->GetNumberOfCells()) << mode;
    ASSERT_EQ(mesh.NumberOfPoints + static_cast<vtkIdType>(quads.NewPoints.size()),
      output->GetNumberOfPoints());
    EXPECT_EQ(quads.NumberOfPairs, FieldValue(output, "JoinedPairs"));
    auto* parents =
      vtkIdTypeArray::SafeDownCast(output->GetCellData()->GetArray("vtkOriginalCellIds"));
    ASSERT_NE(parents, nullptr);
    vtkIdType npts;
    const vtkIdType* pts;
    vtkCellArray* polys = output->GetPolys();
    polys->InitTraversal();
    for (vtkIdType c = 0; c < quads.GetNumberOfCells(); ++c)
    {
      ASSERT_TRUE(polys->GetNextCell(npts, pts));
      ASSERT_EQ(npts, quads.Offsets[c + 1] - quads.Offsets[c]);
      for (vtkIdType i = 0; i < npts; ++i)
      {
        EXPECT_EQ(pts[i], quads.Connectivity[quads.Offsets[c] + i]);
      }
      EXPECT_EQ(parents->GetValue(c), quads.Parent[c]);
    }
    for (size_t k = 0; k < quads.NewPoints.size(); ++k)
    {
      double x[3], y[3];
      tritoquad::EvaluatePoint(quads.NewPoints[k], core.Coords.data(), x);
      output->GetPoint(mesh.NumberOfPoints + static_cast<vtkIdType>(k), y);
      EXPECT_EQ(x[0], y[0]);
      EXPECT_EQ(x[1], y[1]);
      EXPECT_EQ(x[2], y[2]);
    }
  }
}
