// Stage 3 (tqSmoothing.h), and the validity of every output quad with the stage on or off:
// generated meshes of the kinds users bring (scattered points, a strongly curved scattered
// surface, a CAD-like part of slivers along creases) and the bundled scattered hemisphere.
#include "TestHelpers.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkLine.h"
#include "vtkMath.h"
#include "vtkMeshQuality.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkSMPTools.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

using namespace tqtest;

namespace
{
// The 10k-triangle Delaunay square of the comparison script, whose points are single precision
// (as vtkPoints makes them by default): its slivers on the border have corners of almost 180
// degrees.
vtkSmartPointer<vtkPolyData> SinglePrecisionDelaunay()
{
  vtkSmartPointer<vtkPolyData> mesh = PlanarDelaunay(5000, 42);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->DeepCopy(mesh->GetPoints());
  mesh->SetPoints(points);
  return mesh;
}

std::vector<std::pair<std::string, vtkSmartPointer<vtkPolyData>>> UserMeshes()
{
  return { { "hemisphere_scattered", ReadData("hemisphere_scattered.vtp") },
    { "curved scattered", ScatteredDisk(300, 11, true) },
    { "slivered CAD part", SliveredCadPart(95) }, { "Delaunay 10k", SinglePrecisionDelaunay() },
    { "scattered disk", ScatteredDisk(3000, 7, false) } };
}

auto Settings(int mode, int smoothing, int strategy = vtkTriangleToQuadFilter::ADVANCING_FRONT)
{
  return [=](vtkTriangleToQuadFilter* f)
  {
    f->SetAllQuadMode(mode);
    f->SetSmoothing(smoothing);
    f->SetPairingStrategy(strategy);
  };
}

const int SmoothingModes[] = { vtkTriangleToQuadFilter::SMOOTHING_OFF,
  vtkTriangleToQuadFilter::NEW_POINTS, vtkTriangleToQuadFilter::ALL_POINTS };

// Input segments on walls: boundary edges, and edges whose two triangles' normals are more than
// featureAngle apart.
std::vector<std::pair<vtkIdType, vtkIdType>> WallSegments(vtkPolyData* input, double featureAngle)
{
  std::map<std::pair<vtkIdType, vtkIdType>, std::vector<vtkIdType>> uses;
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    input->GetCellPoints(c, npts, pts);
    for (vtkIdType i = 0; i < npts; ++i)
    {
      const vtkIdType a = pts[i], b = pts[(i + 1) % npts];
      uses[{ std::min(a, b), std::max(a, b) }].push_back(c);
    }
  }
  auto normal = [&](vtkIdType c, double n[3])
  {
    vtkIdType npts;
    const vtkIdType* pts;
    input->GetCellPoints(c, npts, pts);
    double a[3], b[3], d[3], u[3], v[3];
    input->GetPoint(pts[0], a);
    input->GetPoint(pts[1], b);
    input->GetPoint(pts[2], d);
    vtkMath::Subtract(b, a, u);
    vtkMath::Subtract(d, a, v);
    vtkMath::Cross(u, v, n);
  };
  std::vector<std::pair<vtkIdType, vtkIdType>> walls;
  for (const auto& entry : uses)
  {
    bool wall = entry.second.size() != 2;
    if (!wall)
    {
      double n1[3], n2[3];
      normal(entry.second[0], n1);
      normal(entry.second[1], n2);
      wall = vtkMath::DegreesFromRadians(vtkMath::AngleBetweenVectors(n1, n2)) > featureAngle;
    }
    if (wall)
    {
      walls.push_back(entry.first);
    }
  }
  return walls;
}

// The quads of two outputs with the same cells (the quality stage off, then on), face by face:
// how many cells differ in their points, how many quads end below min(their eta before,
// QualityFloor = 0.3), the worst and summed eta of each.
struct FaceByFace
{
  vtkIdType Quads = 0, Worse = 0, Different = 0;
  double WorstOff = 1.0, WorstOn = 1.0, SumOff = 0.0, SumOn = 0.0;
};
FaceByFace CompareQuads(vtkPolyData* off, vtkPolyData* on)
{
  FaceByFace r;
  for (vtkIdType c = 0; c < on->GetNumberOfCells(); ++c)
  {
    vtkIdType n1, n2;
    const vtkIdType *p1, *p2;
    off->GetCellPoints(c, n1, p1);
    on->GetCellPoints(c, n2, p2);
    if (n1 != n2 || !std::equal(p1, p1 + n1, p2))
    {
      ++r.Different;
      continue;
    }
    if (n1 != 4)
    {
      continue;
    }
    const double before = Shape(off, c).Eta, after = Shape(on, c).Eta;
    r.Worse += after < std::min(before, 0.3) - 1e-6 ? 1 : 0;
    r.WorstOff = std::min(r.WorstOff, before);
    r.WorstOn = std::min(r.WorstOn, after);
    r.SumOff += before;
    r.SumOn += after;
    ++r.Quads;
  }
  return r;
}

// The total length of the output's edges that lie on an input wall segment (both ends on the
// same segment, within tolerance).
double LengthOnWalls(vtkPolyData* output, vtkPolyData* input,
  const std::vector<std::pair<vtkIdType, vtkIdType>>& walls, double tolerance)
{
  auto onSegment = [&](const double x[3], const std::pair<vtkIdType, vtkIdType>& s)
  {
    double a[3], b[3], t, closest[3];
    input->GetPoint(s.first, a);
    input->GetPoint(s.second, b);
    return vtkLine::DistanceToLine(x, a, b, t, closest) <= tolerance * tolerance;
  };
  double length = 0.0;
  for (const auto& entry : EdgeUses(output))
  {
    double a[3], b[3];
    output->GetPoint(entry.first.first, a);
    output->GetPoint(entry.first.second, b);
    for (const auto& s : walls)
    {
      if (onSegment(a, s) && onSegment(b, s))
      {
        length += std::sqrt(vtkMath::Distance2BetweenPoints(a, b));
        break;
      }
    }
  }
  return length;
}
} // namespace

TEST(Validity, NoInvertedDegenerateOrFoldedQuadInAnyAllQuadMode)
{
  // Every all-quad mode, the quality stage off and on: every quad strictly convex with eta > 0,
  // a positive scaled Jacobian, and folded no more than the feature angle (30 degrees).
  for (const auto& named : UserMeshes())
  {
    for (int mode : { vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::HANGING_NODES,
           vtkTriangleToQuadFilter::SUBDIVIDE_ALL, vtkTriangleToQuadFilter::FLIP_WALKS })
    {
      for (int smoothing : SmoothingModes)
      {
        SCOPED_TRACE(named.first + ", mode " + std::to_string(mode) + ", smoothing " +
          std::to_string(smoothing));
        vtkSmartPointer<vtkPolyData> out = Convert(named.second, Settings(mode, smoothing));
        const std::vector<double> sj = ScaledJacobians(out);
        const CellCounts counts = CountCells(out);
        EXPECT_GT(counts.Quads, 0);
        if (mode != vtkTriangleToQuadFilter::HANGING_NODES)
        {
          EXPECT_EQ(counts.Triangles, 0);
        }
        vtkIdType bad = 0;
        for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
        {
          if (out->GetCellSize(c) != 4)
          {
            continue;
          }
          const QuadShape s = Shape(out, c);
          const bool ok = s.Convex && s.Eta > 0.0 && sj[c] > 0.0 && s.Fold <= 30.0 + 1e-9;
          bad += ok ? 0 : 1;
          if (!ok && bad <= 3)
          {
            ADD_FAILURE() << "cell " << c << ": eta " << s.Eta << ", scaled Jacobian " << sj[c]
                          << ", fold " << s.Fold << " degrees";
          }
        }
        EXPECT_EQ(bad, 0);
      }
    }
  }
}

TEST(Smoothing, NewPointsKeepsEveryInputPointAndAllPointsMovesSome)
{
  vtkSmartPointer<vtkPolyData> input = ReadData("hemisphere_scattered.vtp");
  auto movedInputPoints = [&](vtkPolyData* out)
  {
    vtkIdType moved = 0;
    for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
    {
      double a[3], b[3];
      input->GetPoint(i, a);
      out->GetPoint(i, b);
      moved += (a[0] != b[0] || a[1] != b[1] || a[2] != b[2]) ? 1 : 0;
    }
    return moved;
  };
  // The default is New Points: the input points keep their ids and positions, new points move.
  vtkSmartPointer<vtkPolyData> standard = Convert(input);
  vtkSmartPointer<vtkPolyData> off = Convert(
    input, Settings(vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::SMOOTHING_OFF));
  EXPECT_EQ(movedInputPoints(standard), 0);
  ASSERT_EQ(standard->GetNumberOfPoints(), off->GetNumberOfPoints());
  vtkIdType movedNew = 0;
  for (vtkIdType i = input->GetNumberOfPoints(); i < off->GetNumberOfPoints(); ++i)
  {
    double a[3], b[3];
    off->GetPoint(i, a);
    standard->GetPoint(i, b);
    movedNew += vtkMath::Distance2BetweenPoints(a, b) > 0.0 ? 1 : 0;
  }
  EXPECT_GT(movedNew, 100);
  EXPECT_GT(FieldValue(standard, "SmoothingMovedPoints"), 100);
  // All Points moves input points too.
  vtkSmartPointer<vtkPolyData> all = Convert(
    input, Settings(vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::ALL_POINTS));
  EXPECT_GT(movedInputPoints(all), input->GetNumberOfPoints() / 2);
}

TEST(Smoothing, EveryPointStaysOnTheInputSurface)
{
  for (const auto& named : UserMeshes())
  {
    for (int smoothing :
      { vtkTriangleToQuadFilter::NEW_POINTS, vtkTriangleToQuadFilter::ALL_POINTS })
    {
      // (Flip Walks: stage 2 runs on the walks' re-divided triangles, which are off a curved
      // input surface; its new points go back onto the input triangles, where stage 3 moves them.)
      for (int mode : { vtkTriangleToQuadFilter::CONFORMING,
             vtkTriangleToQuadFilter::KEEP_TRIANGLES, vtkTriangleToQuadFilter::FLIP_WALKS })
      {
        SCOPED_TRACE(named.first + ", smoothing " + std::to_string(smoothing) + ", mode " +
          std::to_string(mode));
        vtkSmartPointer<vtkPolyData> out = Convert(named.second, Settings(mode, smoothing));
        // Up to rounding: the output points have the input's precision.
        const double rounding = named.second->GetPoints()->GetDataType() == VTK_FLOAT ? 1e-6 : 1e-9;
        EXPECT_LE(MaxDistanceToSurface(out, named.second), rounding * Diagonal(named.second));
        EXPECT_EQ(CountFlippedFaces(out, named.second), 0);
        const EdgeReport edges = CheckEdges(out);
        EXPECT_EQ(edges.OverUsed, 0);
        EXPECT_EQ(edges.SameDirection, 0);
      }
    }
  }
}

TEST(Smoothing, BoundaryAndFeatureCurvesStayTheSame)
{
  // The disk's boundary circle, and the CAD part's creases (the bottom rim at 90 degrees and two
  // fillet rings above 30): the output's edges on them add up to exactly their length, with the
  // stage off and on, conforming and with Flip Walks (whose points are put back on the input
  // triangles), so no point left them and no edge cuts across them.
  const vtkSmartPointer<vtkPolyData> inputs[] = { ScatteredDisk(3000, 7, false),
    SliveredCadPart(95) };
  for (vtkPolyData* input : inputs)
  {
    const auto walls = WallSegments(input, 30.0);
    ASSERT_FALSE(walls.empty());
    double length = 0.0;
    for (const auto& s : walls)
    {
      double a[3], b[3];
      input->GetPoint(s.first, a);
      input->GetPoint(s.second, b);
      length += std::sqrt(vtkMath::Distance2BetweenPoints(a, b));
    }
    const double tolerance = 1e-9 * Diagonal(input);
    for (int mode : { vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::FLIP_WALKS })
    {
      for (int smoothing : SmoothingModes)
      {
        SCOPED_TRACE("mode " + std::to_string(mode) + ", smoothing " + std::to_string(smoothing));
        vtkSmartPointer<vtkPolyData> out = Convert(input, Settings(mode, smoothing));
        EXPECT_NEAR(LengthOnWalls(out, input, walls, tolerance), length, 1e-9 * length);
        EXPECT_LE(MaxBoundaryDistance(out, input), tolerance);
        EXPECT_NEAR(SurfaceArea(out), SurfaceArea(input), 1e-3 * SurfaceArea(input));
      }
    }
  }
}

TEST(Smoothing, NeverWorseFaceByFace)
{
  // The same cells with the stage off and on; every quad keeps at least min(its eta before,
  // QualityFloor = 0.3), the worst quad is no worse, and the mean rises.
  for (const auto& named : UserMeshes())
  {
    for (int mode : { vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::KEEP_TRIANGLES,
           vtkTriangleToQuadFilter::FLIP_WALKS })
    {
      vtkSmartPointer<vtkPolyData> off =
        Convert(named.second, Settings(mode, vtkTriangleToQuadFilter::SMOOTHING_OFF));
      for (int smoothing :
        { vtkTriangleToQuadFilter::NEW_POINTS, vtkTriangleToQuadFilter::ALL_POINTS })
      {
        SCOPED_TRACE(named.first + ", mode " + std::to_string(mode) + ", smoothing " +
          std::to_string(smoothing));
        vtkSmartPointer<vtkPolyData> on = Convert(named.second, Settings(mode, smoothing));
        ASSERT_EQ(on->GetNumberOfCells(), off->GetNumberOfCells());
        const FaceByFace r = CompareQuads(off, on);
        ASSERT_EQ(r.Different, 0);
        EXPECT_EQ(r.Worse, 0);
        EXPECT_GE(r.WorstOn, r.WorstOff - 1e-9);
        EXPECT_GE(r.SumOn, r.SumOff);
        if (smoothing == vtkTriangleToQuadFilter::ALL_POINTS)
        {
          EXPECT_GT(r.SumOn / r.Quads, r.SumOff / r.Quads + 0.03)
            << "mean eta " << r.SumOff / r.Quads;
        }
      }
    }
  }
}

TEST(Smoothing, PointDataInterpolatedWhereThePointsLand)
{
  // A linear field interpolated on an input triangle is the same linear function of the landed
  // point: so every output point's value must be the field at its output coordinates.
  vtkSmartPointer<vtkPolyData> input = ScatteredDisk(400, 3, true);
  vtkNew<vtkDoubleArray> field;
  field->SetName("field");
  field->SetNumberOfComponents(2);
  auto f = [](const double x[3], int k)
  { return k == 0 ? 1.0 + x[0] + 2.0 * x[1] - 3.0 * x[2] : 4.0 * x[2] - x[0]; };
  for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
  {
    const double* x = input->GetPoint(i);
    field->InsertNextTuple2(f(x, 0), f(x, 1));
  }
  input->GetPointData()->AddArray(field);
  for (int smoothing : { vtkTriangleToQuadFilter::NEW_POINTS, vtkTriangleToQuadFilter::ALL_POINTS })
  {
    vtkSmartPointer<vtkPolyData> out =
      Convert(input, Settings(vtkTriangleToQuadFilter::CONFORMING, smoothing));
    vtkDataArray* values = out->GetPointData()->GetArray("field");
    ASSERT_NE(values, nullptr);
    double worst = 0.0;
    for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
    {
      const double* x = out->GetPoint(i);
      for (int k = 0; k < 2; ++k)
      {
        worst = std::max(worst, std::abs(values->GetComponent(i, k) - f(x, k)));
      }
    }
    EXPECT_LE(worst, 1e-9);
    EXPECT_GT(FieldValue(out, "SmoothingMovedPoints"), 10);
  }
}

TEST(Smoothing, SameOutputOnEveryBackend)
{
  // Large enough for every colour's loop to be split between threads.
  const vtkSmartPointer<vtkPolyData> inputs[] = { ReadData("hemisphere_scattered.vtp"),
    ScatteredDisk(30000, 5, true) };
  for (vtkPolyData* input : inputs)
  {
    for (int smoothing :
      { vtkTriangleToQuadFilter::NEW_POINTS, vtkTriangleToQuadFilter::ALL_POINTS })
    {
      auto run = [&](const char* backend)
      {
        EXPECT_TRUE(vtkSMPTools::SetBackend(backend));
        vtkSmartPointer<vtkPolyData> out =
          Convert(input, Settings(vtkTriangleToQuadFilter::CONFORMING, smoothing));
        std::vector<double> values;
        for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
        {
          const double* x = out->GetPoint(i);
          values.insert(values.end(), x, x + 3);
        }
        vtkDataArray* quality = out->GetFieldData()->GetArray("SmoothingQuadQuality");
        for (int k = 0; quality && k < 4; ++k)
        {
          values.push_back(quality->GetComponent(0, k));
        }
        return values;
      };
      const auto sequential = run("Sequential");
      EXPECT_EQ(sequential, run("STDThread"));
    }
  }
  vtkSMPTools::SetBackend("Sequential");
}

TEST(Smoothing, SummaryReportsQualityBeforeAndAfter)
{
  // The report covers the quads the stage could change: in New Points mode (conforming, so no
  // hanging node is pinned) those with a new point.
  vtkSmartPointer<vtkPolyData> input = ScatteredDisk(1000, 9, true);
  const vtkIdType inputPoints = input->GetNumberOfPoints();
  auto meanEta = [&](vtkPolyData* mesh)
  {
    double sum = 0.0;
    vtkIdType quads = 0;
    for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
    {
      vtkIdType npts;
      const vtkIdType* pts;
      mesh->GetCellPoints(c, npts, pts);
      if (npts == 4 && *std::max_element(pts, pts + 4) >= inputPoints)
      {
        sum += Shape(mesh, c).Eta;
        ++quads;
      }
    }
    return sum / quads;
  };
  vtkSmartPointer<vtkPolyData> off = Convert(
    input, Settings(vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::SMOOTHING_OFF));
  EXPECT_EQ(off->GetFieldData()->GetArray("SmoothingQuadQuality"), nullptr);
  vtkSmartPointer<vtkPolyData> on = Convert(
    input, Settings(vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::NEW_POINTS));
  vtkDataArray* quality = on->GetFieldData()->GetArray("SmoothingQuadQuality");
  ASSERT_NE(quality, nullptr);
  EXPECT_NEAR(quality->GetComponent(0, 0), meanEta(off), 1e-6);
  EXPECT_NEAR(quality->GetComponent(0, 2), meanEta(on), 1e-6);
  EXPECT_GT(quality->GetComponent(0, 2), quality->GetComponent(0, 0));
  EXPECT_GE(quality->GetComponent(0, 3), quality->GetComponent(0, 1));
  EXPECT_EQ(FieldValue(on, "InvalidQuadsAfter"), 0);
  // A quad-dominant output has no new point: nothing to move, no report.
  vtkSmartPointer<vtkPolyData> dominant = Convert(
    input, Settings(vtkTriangleToQuadFilter::KEEP_TRIANGLES, vtkTriangleToQuadFilter::NEW_POINTS));
  EXPECT_EQ(dominant->GetFieldData()->GetArray("SmoothingQuadQuality"), nullptr);
}

TEST(Smoothing, PointsSharedWithOtherCellsAndHangingNodesStay)
{
  // A polyline through some input points: All Points must not move them. In Hanging Nodes mode
  // every hanging node must still lie on its neighbour's side (a geometric T-junction).
  vtkSmartPointer<vtkPolyData> input = ScatteredDisk(500, 4, true);
  vtkNew<vtkCellArray> lines;
  const vtkIdType polyline[] = { 40, 41, 42, 43, 44 };
  lines->InsertNextCell(5, polyline);
  input->SetLines(lines);
  vtkSmartPointer<vtkPolyData> out = Convert(
    input, Settings(vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::ALL_POINTS));
  for (vtkIdType id : polyline)
  {
    double a[3], b[3];
    out->GetPoint(id, a);
    input->GetPoint(id, b);
    EXPECT_EQ(vtkMath::Distance2BetweenPoints(a, b), 0.0);
  }
  input->SetLines(nullptr);
  vtkSmartPointer<vtkPolyData> hanging = Convert(
    input, Settings(vtkTriangleToQuadFilter::HANGING_NODES, vtkTriangleToQuadFilter::ALL_POINTS));
  vtkDataArray* marks = hanging->GetPointData()->GetArray("HangingNode");
  vtkIdType marked = 0;
  for (vtkIdType i = 0; i < hanging->GetNumberOfPoints(); ++i)
  {
    marked += marks->GetTuple1(i) != 0.0 ? 1 : 0;
  }
  EXPECT_GT(marked, 0);
  EXPECT_EQ(static_cast<vtkIdType>(HangingNodes(hanging).size()), marked);
}

TEST(Smoothing, BestQualitySettingsGiveConformingQuadsOfHigherShape)
{
  // The settings the README gives for the best quads (Optimal pairing, Flip Walks, All Points,
  // 20 passes) on the bundled scattered hemisphere: all quads, conforming, every point on the
  // input surface and the boundary kept, every quad valid, and a shape well above the defaults'
  // and 1.2 times Gmsh's Blossom's on this mesh (mean eta 0.473, the README's comparison), with
  // the 90% of acceptable quads aimed at.
  vtkSmartPointer<vtkPolyData> input = ReadData("hemisphere_scattered.vtp");
  vtkSmartPointer<vtkPolyData> best = Convert(input,
    [](vtkTriangleToQuadFilter* f)
    {
      f->SetPairingStrategy(vtkTriangleToQuadFilter::OPTIMAL);
      f->SetAllQuadMode(vtkTriangleToQuadFilter::FLIP_WALKS);
      f->SetSmoothing(vtkTriangleToQuadFilter::ALL_POINTS);
      f->SetSmoothingIterations(20);
      f->ComputeQualityOn();
    });
  vtkSmartPointer<vtkPolyData> defaults =
    Convert(input, [](vtkTriangleToQuadFilter* f) { f->ComputeQualityOn(); });
  EXPECT_EQ(ConformingQuadsDefect(best), "");
  const vtkIdType quads = CountCells(best).Quads;
  EXPECT_NEAR(SurfaceArea(best), SurfaceArea(input), 0.01 * SurfaceArea(input));
  EXPECT_LE(MaxDistanceToSurface(best, input), 1e-9 * Diagonal(input));
  EXPECT_LE(MaxBoundaryDistance(best, input), 1e-9 * Diagonal(input));
  const std::vector<double> jacobians = ScaledJacobians(best);
  EXPECT_GT(*std::min_element(jacobians.begin(), jacobians.end()), 0.0);
  EXPECT_EQ(FieldValue(best, "InvalidQuadsAfter"), 0);
  double minEta, meanEta, defaultMin, defaultMean;
  QuadEta(best, minEta, meanEta);
  QuadEta(defaults, defaultMin, defaultMean);
  EXPECT_GT(meanEta, 1.2 * 0.473);
  EXPECT_GT(meanEta, defaultMean + 0.15);
  EXPECT_GE(FieldValue(best, "AcceptableQuads"), 0.9 * quads);
}

namespace
{
// A torus (tube radius 0.35 about a circle of radius 1) cut into nu x nv cells along its
// parameter lines, each split into two triangles by the same diagonal: paired, its quads are
// the cells, isosceles trapezoids that no one-point move improves.
vtkSmartPointer<vtkPolyData> StructuredTorus(int nu, int nv)
{
  std::vector<double> xyz;
  for (int i = 0; i < nu; ++i)
  {
    for (int j = 0; j < nv; ++j)
    {
      const double u = 2.0 * vtkMath::Pi() * i / nu, v = 2.0 * vtkMath::Pi() * j / nv;
      const double radius = 1.0 + 0.35 * std::cos(v);
      xyz.insert(xyz.end(), { radius * std::cos(u), radius * std::sin(u), 0.35 * std::sin(v) });
    }
  }
  auto id = [&](int i, int j) { return static_cast<vtkIdType>((i % nu) * nv + j % nv); };
  std::vector<std::vector<vtkIdType>> cells;
  for (int i = 0; i < nu; ++i)
  {
    for (int j = 0; j < nv; ++j)
    {
      cells.push_back({ id(i, j), id(i + 1, j), id(i + 1, j + 1) });
      cells.push_back({ id(i, j), id(i + 1, j + 1), id(i, j + 1) });
    }
  }
  return MakeMesh(xyz, cells);
}

// Face c's longest side over its shortest.
double SideRatio(vtkPolyData* mesh, vtkIdType c)
{
  vtkIdType npts;
  const vtkIdType* pts;
  mesh->GetCellPoints(c, npts, pts);
  double longest = 0.0, shortest = VTK_DOUBLE_MAX;
  for (vtkIdType i = 0; i < npts; ++i)
  {
    double a[3], b[3];
    mesh->GetPoint(pts[i], a);
    mesh->GetPoint(pts[(i + 1) % npts], b);
    const double l = std::sqrt(vtkMath::Distance2BetweenPoints(a, b));
    longest = std::max(longest, l);
    shortest = std::min(shortest, l);
  }
  return longest / shortest;
}
} // namespace

TEST(Smoothing, AllPointsMovesTheRingsOfAStructuredSurfaceTogether)
{
  // On a torus of parameter cells no point moved alone improves its quads, so the one-point
  // passes stop at once; the group steps then move whole rings towards the tube's equators. The
  // mean eta rises, every quad keeps its floor, the worst is no worse, no quad is stretched by
  // more than 25%, every point stays on the input surface, and the output is the same on every
  // backend.
  const vtkSmartPointer<vtkPolyData> inputs[] = { ReadData("torus.vtp"), StructuredTorus(96, 48) };
  for (vtkPolyData* input : inputs)
  {
    SCOPED_TRACE(std::to_string(input->GetNumberOfCells()) + " triangles");
    vtkSmartPointer<vtkPolyData> off = Convert(
      input, Settings(vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::SMOOTHING_OFF));
    auto run = [&](const char* backend)
    {
      EXPECT_TRUE(vtkSMPTools::SetBackend(backend));
      return Convert(
        input, Settings(vtkTriangleToQuadFilter::CONFORMING, vtkTriangleToQuadFilter::ALL_POINTS));
    };
    vtkSmartPointer<vtkPolyData> on = run("Sequential");
    EXPECT_GT(FieldValue(on, "SmoothingGroupSteps"), 0);
    ASSERT_EQ(on->GetNumberOfCells(), off->GetNumberOfCells());
    EXPECT_EQ(CountCells(on).Quads, on->GetNumberOfCells());
    const FaceByFace r = CompareQuads(off, on);
    ASSERT_EQ(r.Different, 0);
    double stretch = 0.0;
    for (vtkIdType c = 0; c < on->GetNumberOfCells(); ++c)
    {
      stretch = std::max(stretch, SideRatio(on, c) / SideRatio(off, c));
    }
    const double cells = static_cast<double>(r.Quads), sumOn = r.SumOn, sumOff = r.SumOff;
    EXPECT_EQ(r.Worse, 0);
    EXPECT_GE(r.WorstOn, r.WorstOff - 1e-9);
    // (The cells' shortfall 1 - eta falls by a few percent: on the bundled torus 7%, from a mean
    // eta of 0.973 to 0.975.)
    EXPECT_LT(1.0 - sumOn / cells, 0.98 * (1.0 - sumOff / cells))
      << "mean eta " << sumOff / cells << " -> " << sumOn / cells;
    EXPECT_LE(stretch, 1.25 + 1e-6);
    EXPECT_LE(MaxDistanceToSurface(on, input), 1e-9 * Diagonal(input));
    const EdgeReport edges = CheckEdges(on);
    EXPECT_EQ(edges.OverUsed, 0);
    EXPECT_EQ(edges.Boundary, 0);
    vtkSmartPointer<vtkPolyData> threaded = run("STDThread");
    ASSERT_EQ(threaded->GetNumberOfPoints(), on->GetNumberOfPoints());
    vtkIdType different = 0;
    for (vtkIdType i = 0; i < on->GetNumberOfPoints(); ++i)
    {
      const double *a = on->GetPoint(i), *b = threaded->GetPoint(i);
      different += (a[0] != b[0] || a[1] != b[1] || a[2] != b[2]) ? 1 : 0;
    }
    EXPECT_EQ(different, 0);
  }
  vtkSMPTools::SetBackend("Sequential");
}

TEST(Smoothing, BestQualitySettingsGiveConformingQuadsOnEveryMesh)
{
  // The best-quality settings on every mesh of the README's comparison kind (the torus and the
  // uniform hemisphere too): all quads, conforming, every quad valid, every point on the input.
  auto meshes = UserMeshes();
  meshes.push_back({ "torus", ReadData("torus.vtp") });
  meshes.push_back({ "hemisphere_uniform", ReadData("hemisphere_uniform.vtp") });
  for (const auto& named : meshes)
  {
    SCOPED_TRACE(named.first);
    vtkSmartPointer<vtkPolyData> best = Convert(named.second,
      [](vtkTriangleToQuadFilter* f)
      {
        f->SetPairingStrategy(vtkTriangleToQuadFilter::OPTIMAL);
        f->SetAllQuadMode(vtkTriangleToQuadFilter::FLIP_WALKS);
        f->SetSmoothing(vtkTriangleToQuadFilter::ALL_POINTS);
        f->SetSmoothingIterations(20);
      });
    EXPECT_EQ(ConformingQuadsDefect(best), "");
    const std::vector<double> jacobians = ScaledJacobians(best);
    EXPECT_GT(*std::min_element(jacobians.begin(), jacobians.end()), 0.0);
    EXPECT_EQ(FieldValue(best, "InvalidQuadsAfter"), 0);
    const double rounding = named.second->GetPoints()->GetDataType() == VTK_FLOAT ? 1e-6 : 1e-9;
    EXPECT_LE(MaxDistanceToSurface(best, named.second), rounding * Diagonal(named.second));
  }
}
