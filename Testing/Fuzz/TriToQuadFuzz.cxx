// libFuzzer target: meshes from random bytes through every step of the method, checking the
// output's invariants under AddressSanitizer and UndefinedBehaviorSanitizer.
//
// Bytes: [options][number of points][x y per point (a 16 x 16 grid, z = 0)][triangles: 3 point
// indices each]. Options: all-quad mode, strategy, repair, interior point, smoothing (New Points
// or All Points; the checks below run with smoothing off, then again with it). Invariants:
// - no crash, no sanitizer report;
// - the signed area of the output cells equals that of the input triangles (a linear invariant:
//   it holds for any subdivision, convex or not), so every input triangle's area is accounted for;
// - every triangle ends in exactly one output face (a pair's two triangles in the same one);
// - conforming mode: no hanging node. A new point that is the midpoint of an input edge (a, b)
//   must have replaced that edge: no output cell may still run from a to b. (Checked only when no
//   triangle is kept unchanged next to a split edge, and no quad was left unresolved; the filter
//   reports both.)
// - with smoothing: the same cells as without (the stage only moves points), every point finite,
//   and the same signed area (moved points stay on their triangles, points on the boundary slide
//   along straight edges, hanging nodes stay: the area's boundary terms do not change).
// The core runs through the driver (tqConvert.h), as the filter runs it; the VTK filter runs on
// the same mesh too, for crashes in the attribute and output code.
#include "tqConvert.h"
#include "tqGeometry.h"

#include "vtkCellArray.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkTriangleToQuadFilter.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <vector>

namespace
{
double SignedArea(const std::vector<double>& xyz, const vtkIdType* ids, int n)
{
  double area = 0.0;
  for (int i = 0; i < n; ++i)
  {
    const double* a = &xyz[3 * ids[i]];
    const double* b = &xyz[3 * ids[(i + 1) % n]];
    area += a[0] * b[1] - a[1] * b[0];
  }
  return 0.5 * area;
}

[[noreturn]] void Fail(const char* what)
{
  std::fprintf(stderr, "invariant violated: %s\n", what);
  std::abort();
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  static const bool quiet = (vtkObject::GlobalWarningDisplayOff(), true);
  (void)quiet;
  if (size < 2)
  {
    return 0;
  }
  const uint8_t flags = data[0];
  const vtkIdType numberOfPoints = 3 + data[1] % 62;
  size_t at = 2;
  std::vector<double> xyz;
  for (vtkIdType i = 0; i < numberOfPoints; ++i)
  {
    const uint8_t b = at < size ? data[at++] : static_cast<uint8_t>(i * 37);
    xyz.insert(xyz.end(), { static_cast<double>(b & 15), static_cast<double>(b >> 4), 0.0 });
  }
  std::vector<vtkIdType> tris;
  for (; at + 2 < size && tris.size() < 3 * 400; at += 3)
  {
    const vtkIdType a = data[at] % numberOfPoints, b = data[at + 1] % numberOfPoints,
                    c = data[at + 2] % numberOfPoints;
    if (a != b && b != c && c != a) // the filter drops these; the core requires it
    {
      tris.insert(tris.end(), { a, b, c });
    }
  }
  const vtkIdType n = static_cast<vtkIdType>(tris.size() / 3);

  // The method's steps, as the filter runs them.
  tritoquad::Options options;
  // Modes 0..3 by the low bits; Subdivide All with bit 16 set is Flip Walks instead.
  const int mode = (flags & 3) == 3 && (flags & 16) ? 4 : (flags & 3);
  options.Mode = static_cast<tritoquad::AllQuadMode>(mode);
  options.Strategy =
    (flags & 4) ? tritoquad::PairingStrategy::Greedy : tritoquad::PairingStrategy::AdvancingFront;
  options.RepairLeftovers = (flags & 8) != 0;
  options.RepairSearchLimit = 64;
  options.Interior =
    (flags & 16) ? tritoquad::InteriorPoint::Centroid : tritoquad::InteriorPoint::Incenter;
  options.FeatureAngle = 180.0;
  options.SmoothingMode = tritoquad::Smoothing::Off;
  tritoquad::TriangleMesh triangles;
  triangles.Points = xyz.data();
  triangles.NumberOfPoints = numberOfPoints;
  triangles.Triangles = tris.data();
  triangles.NumberOfTriangles = n;
  const tritoquad::QuadMesh mesh = tritoquad::Convert(triangles, options);
  double inputArea = 0.0;
  for (vtkIdType t = 0; t < n; ++t)
  {
    inputArea += SignedArea(xyz, &tris[3 * t], 3);
  }

  // Every triangle in exactly one face: the cells of a face share their (parent, partner). The
  // quads of flip walks (whole or split) are no pairs of input triangles: they cover two
  // triangles each, whose ids they do not carry.
  std::vector<std::pair<vtkIdType, vtkIdType>> faceOf(n, { -2, -2 });
  for (vtkIdType c = 0; c < mesh.GetNumberOfCells(); ++c)
  {
    if (mesh.Origin[c] == tritoquad::WalkedQuad ||
      (mode == 4 && mesh.Origin[c] == tritoquad::SplitQuad && mesh.Partner[c] < 0))
    {
      continue;
    }
    const std::pair<vtkIdType, vtkIdType> face(mesh.Parent[c], mesh.Partner[c]);
    if (face.second >= 0 && face.second <= face.first)
    {
      Fail("a pair's parent is not its lower triangle");
    }
    for (const vtkIdType t : { face.first, face.second })
    {
      if (t >= 0 && faceOf[t].first != -2 && faceOf[t] != face)
      {
        Fail("a triangle is in two faces");
      }
      if (t >= 0)
      {
        faceOf[t] = face;
      }
    }
  }
  vtkIdType uncovered = 0;
  for (vtkIdType t = 0; t < n; ++t)
  {
    uncovered += faceOf[t].first == -2 ? 1 : 0;
  }
  if (uncovered != 2 * mesh.NumberOfWalkedQuads)
  {
    Fail("a triangle is in no output cell");
  }

  // New points, then the output's signed area.
  std::vector<double> all = xyz;
  for (const tritoquad::NewPoint& p : mesh.NewPoints)
  {
    double x[3];
    tritoquad::EvaluatePoint(p, xyz.data(), x);
    all.insert(all.end(), x, x + 3);
  }
  double outputArea = 0.0;
  std::set<std::pair<vtkIdType, vtkIdType>> outputEdges;
  for (vtkIdType c = 0; c < mesh.GetNumberOfCells(); ++c)
  {
    const vtkIdType* ids = mesh.Connectivity.begin() + mesh.Offsets[c];
    const int count = static_cast<int>(mesh.Offsets[c + 1] - mesh.Offsets[c]);
    for (int i = 0; i < count; ++i)
    {
      const vtkIdType a = ids[i], b = ids[(i + 1) % count];
      outputEdges.insert({ std::min(a, b), std::max(a, b) });
    }
    outputArea += SignedArea(all, ids, count);
  }
  if (std::abs(outputArea - inputArea) > 1e-9 * (1.0 + std::abs(inputArea)) + 1e-9 * n)
  {
    Fail("the output's area differs from the input's");
  }
  if ((options.Mode == tritoquad::AllQuadMode::Conforming ||
        options.Mode == tritoquad::AllQuadMode::FlipWalks) &&
    mesh.NumberOfUnresolvedQuads == 0)
  {
    const bool keptTriangles = mesh.NumberOfUnusableTriangles > 0;
    for (size_t k = 0; k < mesh.NewPoints.size() && !keptTriangles; ++k)
    {
      const tritoquad::NewPoint& p = mesh.NewPoints[k];
      if (p.NumberOfIds != 2 || p.Weights[0] != 0.5)
      {
        continue;
      }
      // A midpoint of a face's side (a removed diagonal never gets one, and is no output edge).
      const vtkIdType a = std::min(p.Ids[0], p.Ids[1]), b = std::max(p.Ids[0], p.Ids[1]);
      if (outputEdges.count({ a, b }))
      {
        Fail("a hanging node: an output cell still uses an edge that got a midpoint");
      }
    }
    if (mesh.NumberOfHangingNodes != 0 && !keptTriangles)
    {
      Fail("the filter marks hanging nodes in conforming mode");
    }
  }

  // The quality stage: the same cells, finite points, the same signed area.
  options.SmoothingMode =
    (flags & 128) ? tritoquad::Smoothing::AllPoints : tritoquad::Smoothing::NewPoints;
  const tritoquad::QuadMesh smoothed = tritoquad::Convert(triangles, options);
  if (smoothed.Connectivity.size() != mesh.Connectivity.size() ||
    !std::equal(mesh.Connectivity.begin(), mesh.Connectivity.end(), smoothed.Connectivity.begin()))
  {
    Fail("the quality stage changed the cells");
  }
  std::vector<double> moved = xyz;
  for (const tritoquad::MovedPoint& p : smoothed.MovedInputPoints)
  {
    tritoquad::EvaluatePoint(p.Place, xyz.data(), &moved[3 * p.Id]);
  }
  for (const tritoquad::NewPoint& p : smoothed.NewPoints)
  {
    double x[3];
    tritoquad::EvaluatePoint(p, xyz.data(), x);
    moved.insert(moved.end(), x, x + 3);
  }
  double smoothedArea = 0.0;
  for (vtkIdType c = 0; c < smoothed.GetNumberOfCells(); ++c)
  {
    const vtkIdType* ids = smoothed.Connectivity.begin() + smoothed.Offsets[c];
    smoothedArea +=
      SignedArea(moved, ids, static_cast<int>(smoothed.Offsets[c + 1] - smoothed.Offsets[c]));
  }
  for (double x : moved)
  {
    if (!std::isfinite(x))
    {
      Fail("the quality stage made a point that is not finite");
    }
  }
  if (std::abs(smoothedArea - inputArea) > 1e-9 * (1.0 + std::abs(inputArea)) + 1e-9 * n)
  {
    Fail("the quality stage changed the area");
  }

  // The VTK face on the same mesh.
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (vtkIdType i = 0; i < numberOfPoints; ++i)
  {
    points->InsertNextPoint(&xyz[3 * i]);
  }
  vtkNew<vtkCellArray> cells;
  for (vtkIdType t = 0; t < n; ++t)
  {
    cells->InsertNextCell(3, &tris[3 * t]);
  }
  vtkNew<vtkPolyData> input;
  input->SetPoints(points);
  input->SetPolys(cells);
  vtkNew<vtkTriangleToQuadFilter> filter;
  filter->SetInputData(input);
  filter->SetAllQuadMode(mode);
  filter->SetFeatureAngle(180.0);
  filter->SetMergePoints((flags & 32) != 0);
  filter->SetComputeQuality((flags & 64) != 0);
  filter->SetSmoothing(
    (flags & 128) ? vtkTriangleToQuadFilter::ALL_POINTS : vtkTriangleToQuadFilter::NEW_POINTS);
  filter->Update();

  // The VTK face on the raw triangles: repeated ids, and ids below 0 or beyond the last point
  // (byte - 8). An input with an id out of range is not converted: an empty output.
  vtkNew<vtkCellArray> raw;
  bool outOfRange = false;
  for (size_t k = 2 + numberOfPoints; k + 2 < size && raw->GetNumberOfCells() < 400; k += 3)
  {
    const vtkIdType ids[3] = { data[k] - 8, data[k + 1] - 8, data[k + 2] - 8 };
    for (const vtkIdType id : ids)
    {
      outOfRange = outOfRange || id < 0 || id >= numberOfPoints;
    }
    raw->InsertNextCell(3, ids);
  }
  vtkNew<vtkPolyData> rawInput;
  rawInput->SetPoints(points);
  rawInput->SetPolys(raw);
  filter->SetInputData(rawInput);
  filter->Update();
  if (outOfRange && filter->GetOutput()->GetNumberOfCells() != 0)
  {
    Fail("an input with point ids out of range was converted");
  }
  return 0;
}
