// libFuzzer target: meshes from random bytes through every step of the method, checking the
// output's invariants under AddressSanitizer and UndefinedBehaviorSanitizer.
//
// Bytes: [options][number of points][x y per point (a 16 x 16 grid, z = 0)][triangles: 3 point
// indices each]. Options: all-quad mode, strategy, repair, interior point. Invariants:
// - no crash, no sanitizer report;
// - the signed area of the output cells equals that of the input triangles (a linear invariant:
//   it holds for any subdivision, convex or not), so every input triangle's area is accounted for;
// - conforming mode: no hanging node. A new point that is the midpoint of an input edge (a, b)
//   must have replaced that edge: no output cell may still run from a to b. (Checked only when no
//   triangle is kept unchanged next to a split edge, and no quad was left unresolved; the filter
//   reports both.)
// The VTK filter runs on the same mesh too, for crashes in the attribute and output code.
#include "tqAllQuad.h"
#include "tqMeshTopology.h"
#include "tqPairing.h"

#include "vtkCellArray.h"
#include "vtkNew.h"
#include "vtkObject.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkTriangleToQuadFilter.h"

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
  const uint8_t options = data[0];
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
  const auto mode = static_cast<tritoquad::AllQuadMode>(options & 3);
  std::vector<unsigned char> usable(n, 1);
  double inputArea = 0.0;
  for (vtkIdType t = 0; t < n; ++t)
  {
    const double area = SignedArea(xyz, &tris[3 * t], 3);
    usable[t] = std::abs(area) > 1e-12 ? 1 : 0;
    inputArea += area;
  }
  tritoquad::MeshTopology topology;
  tritoquad::BuildMeshTopology(tris.data(), n, topology);
  tritoquad::PairingOptions pairing;
  pairing.FeatureAngle = 180.0;
  pairing.Usable = usable.data();
  std::vector<float> quality;
  tritoquad::ScoreCandidatePairs(xyz.data(), tris.data(), topology, pairing, quality);
  std::vector<vtkIdType> mate;
  if (options & 4)
  {
    tritoquad::PairGreedy(topology, quality, mate);
  }
  else
  {
    tritoquad::PairByAdvancingFront(topology, quality, mate);
  }
  if (options & 8)
  {
    tritoquad::RepairLeftovers(topology, quality, mate, 64);
  }
  for (vtkIdType t = 0; t < n; ++t)
  {
    if (mate[t] >= 0 && mate[mate[t]] != t)
    {
      Fail("pairing is not symmetric");
    }
  }
  tritoquad::AllQuadOptions allQuad;
  allQuad.Mode = mode;
  allQuad.Interior =
    (options & 16) ? tritoquad::InteriorPoint::Centroid : tritoquad::InteriorPoint::Incenter;
  allQuad.Usable = usable.data();
  tritoquad::AllQuadMesh mesh;
  tritoquad::BuildAllQuadMesh(
    xyz.data(), numberOfPoints, tris.data(), topology, mate, allQuad, mesh);

  // New points, then the output's signed area.
  std::vector<double> all = xyz;
  for (const tritoquad::NewPoint& p : mesh.NewPoints)
  {
    double x[3] = { 0, 0, 0 };
    for (int j = 0; j < p.NumberOfIds; ++j)
    {
      for (int k = 0; k < 3; ++k)
      {
        x[k] += p.Weights[j] * xyz[3 * p.Ids[j] + k];
      }
    }
    all.insert(all.end(), x, x + 3);
  }
  double outputArea = 0.0;
  std::set<std::pair<vtkIdType, vtkIdType>> outputEdges;
  for (vtkIdType c = 0; c < mesh.GetNumberOfCells(); ++c)
  {
    const vtkIdType* ids = &mesh.Connectivity[mesh.Offsets[c]];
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
  if (mode == tritoquad::AllQuadMode::Conforming && mesh.NumberOfUnresolvedQuads == 0)
  {
    bool keptTriangles = false;
    for (vtkIdType t = 0; t < n; ++t)
    {
      keptTriangles = keptTriangles || !usable[t];
    }
    for (size_t k = 0; k < mesh.NewPoints.size() && !keptTriangles; ++k)
    {
      const tritoquad::NewPoint& p = mesh.NewPoints[k];
      if (p.NumberOfIds != 2 || p.Weights[0] != 0.5)
      {
        continue;
      }
      const vtkIdType a = std::min(p.Ids[0], p.Ids[1]), b = std::max(p.Ids[0], p.Ids[1]);
      // A midpoint on an input edge (not a point on a quad's removed diagonal).
      bool inputEdge = false;
      for (vtkIdType h = 0; h < 3 * n && !inputEdge; ++h)
      {
        const vtkIdType u = tritoquad::HalfEdgeStart(tris.data(), h);
        const vtkIdType v = tritoquad::HalfEdgeEnd(tris.data(), h);
        inputEdge = std::min(u, v) == a && std::max(u, v) == b &&
          (mate[h / 3] < 0 || tritoquad::PairHalfEdge(topology, mate, h / 3) != h);
      }
      if (inputEdge && outputEdges.count({ a, b }))
      {
        Fail("a hanging node: an output cell still uses an edge that got a midpoint");
      }
    }
    if (mesh.NumberOfHangingNodes != 0 && !keptTriangles)
    {
      Fail("the filter marks hanging nodes in conforming mode");
    }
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
  filter->SetAllQuadMode(options & 3);
  filter->SetFeatureAngle(180.0);
  filter->SetMergePoints((options & 32) != 0);
  filter->SetComputeQuality((options & 64) != 0);
  filter->Update();
  return 0;
}
