// Stage 2: all-quad output (conforming, hanging nodes, subdivide everything).
#include "TestHelpers.h"
#include "tqAllQuad.h"
#include "tqGeometry.h"
#include "tqLeftoverRepair.h"
#include "tqMeshTopology.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkMath.h"
#include "vtkPointData.h"
#include "vtkPoints.h"

#include <gtest/gtest.h>

using namespace tqtest;

namespace
{
struct Case
{
  std::string Name;
  std::function<vtkSmartPointer<vtkPolyData>()> Make;
  bool Planar;
};

// The triangles of a grid of mu x mv cells whose corner (i, j) is point(i, j). Cell (i, j), number
// c = j * mu + i, gives its lower-right triangle 2c = (a, b, c), then its upper-left one
// 2c + 1 = (a, c, d), where a, b, c, d are its corners (i, j), (i + 1, j), (i + 1, j + 1) and
// (i, j + 1).
std::vector<std::vector<vtkIdType>> GridCells(
  int mu, int mv, const std::function<vtkIdType(int, int)>& point)
{
  std::vector<std::vector<vtkIdType>> cells;
  for (int j = 0; j < mv; ++j)
  {
    for (int i = 0; i < mu; ++i)
    {
      const vtkIdType a = point(i, j), b = point(i + 1, j), c = point(i + 1, j + 1),
                      d = point(i, j + 1);
      cells.push_back({ a, b, c });
      cells.push_back({ a, c, d });
    }
  }
  return cells;
}

// The points (i, j) of a torus (radii 1 and 0.3), mu around the axis and mv around the tube, row
// j after row j - 1; twisted: row j turned by j / mv of a cell, so that once around the tube is
// one cell further around the axis.
std::vector<double> TorusPoints(int mu, int mv, bool twisted)
{
  std::vector<double> xyz;
  for (int j = 0; j < mv; ++j)
  {
    for (int i = 0; i < mu; ++i)
    {
      const double u = 2.0 * vtkMath::Pi() * (i + (twisted ? double(j) / mv : 0.0)) / mu;
      const double v = 2.0 * vtkMath::Pi() * j / mv;
      xyz.insert(xyz.end(),
        { (1.0 + 0.3 * std::cos(v)) * std::cos(u), (1.0 + 0.3 * std::cos(v)) * std::sin(u),
          0.3 * std::sin(v) });
    }
  }
  return xyz;
}

// The cells stage 2 built on core (whose first numberOfPoints points are the input's), as a mesh:
// the input points, then the new points where they lie.
vtkSmartPointer<vtkPolyData> CellsAsMesh(
  const CoreMesh& core, vtkIdType numberOfPoints, const tritoquad::AllQuadMesh& mesh)
{
  std::vector<double> xyz(core.Coords.begin(), core.Coords.begin() + 3 * numberOfPoints);
  for (const tritoquad::NewPoint& p : mesh.NewPoints)
  {
    double x[3];
    tritoquad::EvaluatePoint(p, core.Coords.data(), x);
    xyz.insert(xyz.end(), x, x + 3);
  }
  std::vector<std::vector<vtkIdType>> faces;
  for (vtkIdType c = 0; c < mesh.GetNumberOfCells(); ++c)
  {
    faces.emplace_back(
      mesh.Connectivity.begin() + mesh.Offsets[c], mesh.Connectivity.begin() + mesh.Offsets[c + 1]);
  }
  return MakeMesh(xyz, faces);
}

// A regular polygon wheel: `sides` triangles around a centre (odd sides: odd triangles and odd
// boundary edges).
vtkSmartPointer<vtkPolyData> Wheel(int sides)
{
  std::vector<double> xyz = { 0, 0, 0 };
  std::vector<std::vector<vtkIdType>> cells;
  for (int i = 0; i < sides; ++i)
  {
    const double phi = 2 * vtkMath::Pi() * i / sides;
    xyz.insert(xyz.end(), { std::cos(phi), std::sin(phi), 0.0 });
    cells.push_back({ 0, 1 + i, 1 + (i + 1) % sides });
  }
  return MakeMesh(xyz, cells);
}

// A Delaunay disk whose triangle count, and so boundary edge count, is odd.
vtkSmartPointer<vtkPolyData> OddDelaunay()
{
  for (int seed = 1;; ++seed)
  {
    vtkSmartPointer<vtkPolyData> mesh = PlanarDelaunay(300, seed);
    if (mesh->GetNumberOfCells() % 2 == 1 && CheckEdges(mesh).Boundary % 2 == 1)
    {
      return mesh;
    }
  }
}

std::vector<Case> Cases()
{
  return {
    { "hemisphere_uniform", [] { return ReadData("hemisphere_uniform.vtp"); }, false },
    { "hemisphere_scattered", [] { return ReadData("hemisphere_scattered.vtp"); }, false },
    { "torus", [] { return ReadData("torus.vtp"); }, false },
    { "odd_delaunay_disk", [] { return OddDelaunay(); }, true },
    { "wheel_7", [] { return Wheel(7); }, true },
    // A triangle split in four: the centre triangle's three neighbours have no other neighbour,
    // so the dual graph (a star) has no perfect matching.
    { "split_triangle",
      []
      {
        return MakeMesh({ 0, 0, 0, 2, 0, 0, 1, 1.7, 0, 1, 0, 0, 1.5, 0.85, 0, 0.5, 0.85, 0 },
          { { 0, 3, 5 }, { 3, 1, 4 }, { 5, 4, 2 }, { 3, 4, 5 } });
      },
      true },
    { "fan_3",
      []
      {
        return MakeMesh({ 0, 0, 0, 1, 0, 0, 0.8, 0.6, 0, 0.2, 1, 0, -0.5, 0.85, 0 },
          { { 0, 1, 2 }, { 0, 2, 3 }, { 0, 3, 4 } });
      },
      true },
    { "delaunay_3000", [] { return PlanarDelaunay(3000, 11); }, true },
  };
}

vtkSmartPointer<vtkPolyData> ConvertMode(vtkPolyData* input, int mode, int interior = 0)
{
  return Convert(input,
    [&](vtkTriangleToQuadFilter* f)
    {
      f->SetAllQuadMode(mode);
      f->SetInteriorPoint(interior);
    });
}

// Only quads, every edge used at most twice and in opposite directions, no hanging node.
void ExpectConformingQuads(vtkPolyData* output)
{
  EXPECT_EQ(ConformingQuadsDefect(output), "");
}

void CheckConformingAllQuad(const Case& c, vtkPolyData* input, vtkPolyData* output)
{
  SCOPED_TRACE(c.Name);
  ExpectConformingQuads(output);
  EXPECT_EQ(FieldValue(output, "HangingNodes"), 0);
  // Every input point kept, with its id and position.
  ASSERT_GE(output->GetNumberOfPoints(), input->GetNumberOfPoints());
  for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
  {
    double a[3], b[3];
    input->GetPoint(i, a);
    output->GetPoint(i, b);
    ASSERT_EQ(vtkMath::Distance2BetweenPoints(a, b), 0.0) << "point " << i;
  }
  const double diagonal = Diagonal(input);
  EXPECT_LE(MaxDistanceToSurface(output, input), 1e-9 * diagonal);
  EXPECT_LE(MaxBoundaryDistance(output, input), 1e-9 * diagonal);
  if (c.Planar)
  {
    EXPECT_NEAR(SurfaceArea(output), SurfaceArea(input), 1e-9 * SurfaceArea(input));
  }
  EXPECT_EQ(CountFlippedFaces(output, input), 0);
  double minJ, meanJ, minEta, meanEta;
  ScaledJacobian(output, minJ, meanJ);
  QuadEta(output, minEta, meanEta);
  EXPECT_GT(minJ, 0.0);
  EXPECT_EQ(CountDegenerateQuads(output), 0); // no corner of 180 degrees or more, none collinear
}
} // namespace

class AllQuad : public ::testing::TestWithParam<int>
{
};

TEST_P(AllQuad, ConformingGivesOnlyQuadsWithoutHangingNodes)
{
  const Case c = Cases()[GetParam()];
  vtkSmartPointer<vtkPolyData> input = c.Make();
  for (int interior : { vtkTriangleToQuadFilter::INCENTER, vtkTriangleToQuadFilter::CENTROID })
  {
    vtkSmartPointer<vtkPolyData> output =
      ConvertMode(input, vtkTriangleToQuadFilter::CONFORMING, interior);
    CheckConformingAllQuad(c, input, output);
    std::cout << c.Name << " (interior " << interior << "): " << input->GetNumberOfCells()
              << " triangles -> " << CountCells(output).Quads << " quads, "
              << FieldValue(output, "DividedTriangles") << " divided, "
              << FieldValue(output, "SplitQuads") << " quads split, "
              << FieldValue(output, "BoundaryPointsAdded") << " boundary points added\n";
  }
}

TEST_P(AllQuad, SubdivideAllIsConformingWithFourQuadsPerQuad)
{
  const Case c = Cases()[GetParam()];
  vtkSmartPointer<vtkPolyData> input = c.Make();
  const CellCounts dominant =
    CountCells(ConvertMode(input, vtkTriangleToQuadFilter::KEEP_TRIANGLES));
  vtkSmartPointer<vtkPolyData> output = ConvertMode(input, vtkTriangleToQuadFilter::SUBDIVIDE_ALL);
  CheckConformingAllQuad(c, input, output);
  EXPECT_EQ(CountCells(output).Quads, 4 * dominant.Quads + 3 * dominant.Triangles);
}

TEST_P(AllQuad, HangingNodesModeDividesEachIsolatedTriangleIntoThreeAndMarksTheNodes)
{
  const Case c = Cases()[GetParam()];
  vtkSmartPointer<vtkPolyData> input = c.Make();
  const CellCounts dominant =
    CountCells(ConvertMode(input, vtkTriangleToQuadFilter::KEEP_TRIANGLES));
  vtkSmartPointer<vtkPolyData> output = ConvertMode(input, vtkTriangleToQuadFilter::HANGING_NODES);
  const CellCounts counts = CountCells(output);
  EXPECT_EQ(counts.Triangles, 0);
  EXPECT_EQ(counts.Quads, dominant.Quads + 3 * dominant.Triangles);
  vtkDataArray* origin = output->GetCellData()->GetArray("TriToQuadOrigin");
  vtkIdType pieces = 0;
  for (vtkIdType i = 0; i < output->GetNumberOfCells(); ++i)
  {
    pieces += origin->GetTuple1(i) == 3 ? 1 : 0;
  }
  EXPECT_EQ(pieces, 3 * dominant.Triangles);
  // The marked points are exactly the geometric T-junctions.
  vtkDataArray* marks = output->GetPointData()->GetArray("HangingNode");
  ASSERT_NE(marks, nullptr);
  std::set<vtkIdType> marked;
  for (vtkIdType i = 0; i < output->GetNumberOfPoints(); ++i)
  {
    if (marks->GetTuple1(i) != 0)
    {
      marked.insert(i);
    }
  }
  EXPECT_EQ(marked, HangingNodes(output));
  EXPECT_EQ(FieldValue(output, "HangingNodes"), static_cast<vtkIdType>(marked.size()));
}

INSTANTIATE_TEST_SUITE_P(Meshes, AllQuad, ::testing::Range(0, 8));

TEST(AllQuadCounts, FewQuadsPerTriangle)
{
  // Conforming mode keeps the element count low: at most 0.55 quads per input triangle on the
  // uniform hemisphere and the torus, 0.75 on the scattered hemisphere.
  const std::pair<const char*, double> limits[] = { { "hemisphere_uniform.vtp", 0.55 },
    { "torus.vtp", 0.55 }, { "hemisphere_scattered.vtp", 0.75 } };
  for (const auto& limit : limits)
  {
    vtkSmartPointer<vtkPolyData> input = ReadData(limit.first);
    vtkSmartPointer<vtkPolyData> output = ConvertMode(input, vtkTriangleToQuadFilter::CONFORMING);
    const double ratio = static_cast<double>(CountCells(output).Quads) / input->GetNumberOfCells();
    std::cout << limit.first << ": " << ratio << " quads per input triangle\n";
    EXPECT_LE(ratio, limit.second) << limit.first;
  }
}

// Far from the boundary and from any other, an odd quad is joined to the boundary along its quad
// strip (step 3b of stage 2). A 100 x 100 grid, every cell split along the same diagonal and
// paired back into its cell, except that in row 50 the pairs of cells 0..50 are shifted across
// the vertical edges: the triangle of cell 0 on the boundary and the triangle of cell 50 in the
// middle are isolated. Around the middle one, three quads get one split side: two pair locally,
// the third is 50 quads from the boundary, beyond the bounded search.
TEST(AllQuadStrips, FarOddQuadIsJoinedAlongItsQuadStrip)
{
  const int m = 100, row = 50, shifted = 50;
  std::vector<double> xyz;
  for (int j = 0; j <= m; ++j)
  {
    for (int i = 0; i <= m; ++i)
    {
      xyz.insert(xyz.end(), { double(i), double(j), 0.0 });
    }
  }
  vtkSmartPointer<vtkPolyData> input =
    MakeMesh(xyz, GridCells(m, m, [m](int i, int j) { return vtkIdType(j) * (m + 1) + i; }));
  const CoreMesh core = ToCore(input);
  tritoquad::MeshTopology topology;
  tritoquad::BuildMeshTopology(core.Tris.data(), core.NumberOfTriangles, topology);
  tritoquad::LargeVector<vtkIdType> mate(core.NumberOfTriangles);
  for (vtkIdType t = 0; t < core.NumberOfTriangles; ++t)
  {
    mate[t] = t ^ 1;
  }
  const vtkIdType first = 2 * row * m;
  mate[first + 1] = -1;           // upper-left of cell 0: on the boundary
  mate[first + 2 * shifted] = -1; // lower-right of cell 50: in the middle
  for (int i = 1; i <= shifted; ++i)
  {
    const vtkIdType lowerRightOfLeft = first + 2 * (i - 1), upperLeft = first + 2 * i + 1;
    mate[lowerRightOfLeft] = upperLeft;
    mate[upperLeft] = lowerRightOfLeft;
  }
  tritoquad::AllQuadMesh mesh;
  tritoquad::BuildAllQuadMesh(
    core.Coords.data(), input->GetNumberOfPoints(), core.Tris.data(), topology, mate, {}, mesh);
  EXPECT_EQ(mesh.NumberOfDividedTriangles, 2);
  EXPECT_GE(mesh.NumberOfStripPaths, 1);
  EXPECT_EQ(mesh.NumberOfUnresolvedQuads, 0);

  // The cells as a mesh: only quads, conforming, the same area and boundary.
  vtkSmartPointer<vtkPolyData> output = CellsAsMesh(core, input->GetNumberOfPoints(), mesh);
  ExpectConformingQuads(output);
  EXPECT_NEAR(SurfaceArea(output), SurfaceArea(input), 1e-9 * SurfaceArea(input));
  EXPECT_LE(MaxBoundaryDistance(output, input), 1e-9 * Diagonal(input));
}

// A quad strip may wind around a closed surface: then the strip walk gives up, and the far odd
// quads are joined by their cheapest path instead of along the whole winding strip. A torus of
// 40 x 80 cells twisted by one cell, so that the strip around the tube turns helically through
// every cell (3,200 quads), each cell split along one diagonal and paired back, except that in
// the cells' column 0 the pairs of rows 0..40 are shifted across the horizontal edges: the lower
// triangle of row 0 and the upper one of row 40 are isolated, 40 quads apart along the strip.
TEST(AllQuadStrips, WindingStripIsNotSplitAllAround)
{
  const int mu = 40, mv = 80, shifted = 40;
  const std::vector<double> xyz = TorusPoints(mu, mv, true);
  // Point (i, mv), once around the tube, is point (i + 1, 0): the twist.
  auto point = [&](int i, int j) -> vtkIdType
  {
    if (j == mv)
    {
      j = 0;
      ++i;
    }
    return vtkIdType(j) * mu + i % mu;
  };
  vtkSmartPointer<vtkPolyData> input = MakeMesh(xyz, GridCells(mu, mv, point));
  const CoreMesh core = ToCore(input);
  tritoquad::MeshTopology topology;
  tritoquad::BuildMeshTopology(core.Tris.data(), core.NumberOfTriangles, topology);
  ASSERT_EQ(topology.NumberOfBoundaryEdges, 0);
  tritoquad::LargeVector<vtkIdType> mate(core.NumberOfTriangles);
  for (vtkIdType t = 0; t < core.NumberOfTriangles; ++t)
  {
    mate[t] = t ^ 1;
  }
  auto lowerOfRow = [mu](int j) { return 2 * vtkIdType(j) * mu; }; // in column 0
  mate[lowerOfRow(0)] = -1;
  mate[lowerOfRow(shifted) + 1] = -1;
  for (int j = 1; j <= shifted; ++j)
  {
    mate[lowerOfRow(j - 1) + 1] = lowerOfRow(j);
    mate[lowerOfRow(j)] = lowerOfRow(j - 1) + 1;
  }
  tritoquad::AllQuadMesh mesh;
  tritoquad::BuildAllQuadMesh(
    core.Coords.data(), input->GetNumberOfPoints(), core.Tris.data(), topology, mate, {}, mesh);
  EXPECT_EQ(mesh.NumberOfDividedTriangles, 2);
  EXPECT_EQ(mesh.NumberOfUnresolvedQuads, 0);
  // The path between the two runs along the 40 quads between them, not around the torus
  // (walked to its end, the strip split 3,161 of the 3,200 quads).
  EXPECT_LE(mesh.NumberOfSplitQuads, 2 * shifted);

  // The cells as a mesh: only quads, conforming, the same area.
  vtkSmartPointer<vtkPolyData> output = CellsAsMesh(core, input->GetNumberOfPoints(), mesh);
  ExpectConformingQuads(output);
  EXPECT_NEAR(SurfaceArea(output), SurfaceArea(input), 1e-6 * SurfaceArea(input));
}

// On a closed surface a T-join path can end only at another divided triangle, so in Conforming
// mode the repair moves the triangles a maximum matching leaves there next to each other (along
// even alternating paths: as many pairs). A torus of 48 x 24 cells, each split along a diagonal,
// cut into two bands of odd size (the cells of one half, plus the upper-left triangle of cell
// (24, 0)): no pair may cross a band's border, so each band keeps one unpaired triangle. The
// pairing given to the repair is the cells' diagonals, except in column 24, where the pairs of
// the other band are shifted down by half the tube: its unpaired triangle is the lower-right one
// of cell (24, 12), 12 quads from the first band's.
namespace
{
// For a repaired pairing of a mesh of two parts, each of odd size, whose pairs may only join
// triangles of the same part: still a maximum matching of admissible pairs (one unpaired triangle
// per part), and stage 2's cells conforming, with its two divided triangles, on the surface;
// splitQuads: how many quads stage 2 split.
void ConvertWithOneHolePerPart(const CoreMesh& core, vtkPolyData* input,
  const tritoquad::MeshTopology& topology, const tritoquad::LargeVector<vtkIdType>& mate,
  const std::vector<int>& part, vtkIdType& splitQuads)
{
  tritoquad::LargeVector<vtkIdType> unpaired;
  for (vtkIdType t = 0; t < core.NumberOfTriangles; ++t)
  {
    if (mate[t] < 0)
    {
      unpaired.push_back(t);
      continue;
    }
    ASSERT_EQ(mate[mate[t]], t);
    ASSERT_EQ(part[t], part[mate[t]]) << t;
  }
  ASSERT_EQ(unpaired.size(), 2u);
  EXPECT_NE(part[unpaired[0]], part[unpaired[1]]);
  tritoquad::AllQuadMesh mesh;
  tritoquad::BuildAllQuadMesh(
    core.Coords.data(), input->GetNumberOfPoints(), core.Tris.data(), topology, mate, {}, mesh);
  EXPECT_EQ(mesh.NumberOfDividedTriangles, 2);
  EXPECT_EQ(mesh.NumberOfUnresolvedQuads, 0);
  vtkSmartPointer<vtkPolyData> output = CellsAsMesh(core, input->GetNumberOfPoints(), mesh);
  ExpectConformingQuads(output);
  EXPECT_LE(MaxDistanceToSurface(output, input), 1e-9 * Diagonal(input));
  splitQuads = mesh.NumberOfSplitQuads;
}
} // namespace

TEST(AllQuadStrips, UnpairedTrianglesOfAClosedSurfaceEndNextToEachOther)
{
  const int mu = 48, mv = 24, column = mu / 2, shifted = mv / 2;
  const std::vector<double> xyz = TorusPoints(mu, mv, false);
  vtkSmartPointer<vtkPolyData> input =
    MakeMesh(xyz, GridCells(mu, mv, [&](int i, int j) { return vtkIdType(j % mv) * mu + i % mu; }));
  const CoreMesh core = ToCore(input);
  tritoquad::MeshTopology topology;
  tritoquad::BuildMeshTopology(core.Tris.data(), core.NumberOfTriangles, topology);
  ASSERT_EQ(topology.NumberOfBoundaryEdges, 0);
  auto lowerRight = [mu](int i, int j) { return 2 * (vtkIdType(j) * mu + i); };
  auto upperLeft = [&](int i, int j) { return lowerRight(i, j) + 1; };
  std::vector<int> band(core.NumberOfTriangles);
  for (vtkIdType t = 0; t < core.NumberOfTriangles; ++t)
  {
    band[t] = (t / 2) % mu < column ? 1 : 2;
  }
  band[upperLeft(column, 0)] = 1;
  // Admissible: across a manifold edge inside a band.
  tritoquad::LargeVector<float> quality(3 * core.NumberOfTriangles);
  for (vtkIdType h = 0; h < 3 * core.NumberOfTriangles; ++h)
  {
    quality[h] = band[h / 3] == band[topology.Twin[h] / 3] ? 1.0f : -1.0f;
  }
  tritoquad::LargeVector<vtkIdType> given(core.NumberOfTriangles);
  for (vtkIdType t = 0; t < core.NumberOfTriangles; ++t)
  {
    given[t] = t ^ 1;
  }
  given[upperLeft(column, 0)] = -1;
  given[lowerRight(column, shifted)] = -1;
  // In column 24, for the 12 cells from row 0 downwards (rows 0, 23, ..., 13, around the tube):
  // the lower-right triangle of a cell paired with the upper-left one of the cell below.
  for (int s = 0; s < shifted; ++s)
  {
    const int j = (mv - s) % mv;
    given[lowerRight(column, j)] = upperLeft(column, (j + mv - 1) % mv);
    given[upperLeft(column, (j + mv - 1) % mv)] = lowerRight(column, j);
  }
  // With the gathering (Conforming mode's: both bands are odd, so the bounded searches prove both
  // triangles unpairable, and the gathering searches from one towards the other's tree), with
  // the geometry to guide that search and without, and not gathered.
  tritoquad::RepairGeometry geometry;
  geometry.Points = core.Coords.data();
  geometry.Triangles = core.Tris.data();
  vtkIdType splitQuads[3] = { 0, 0, 0 };
  for (const int run : { 0, 1, 2 })
  {
    const bool gather = run < 2;
    SCOPED_TRACE(run == 0 ? "gathered" : run == 1 ? "gathered, guided" : "not gathered");
    tritoquad::LargeVector<vtkIdType> mate = given;
    tritoquad::RepairReport report;
    tritoquad::RepairLeftovers(topology, quality, mate, 4096, true, nullptr, &report, gather,
      run == 1 ? geometry : tritoquad::RepairGeometry());
    EXPECT_EQ(report.Unpairable, 2u);
    ASSERT_NO_FATAL_FAILURE(
      ConvertWithOneHolePerPart(core, input, topology, mate, band, splitQuads[run]));
  }
  // Next to each other, the divided triangles leave a few quads with one midpoint to join; 12
  // quads apart, the path between them splits the quads in between.
  EXPECT_LE(splitQuads[0], 6);
  EXPECT_LE(splitQuads[1], 6);
  EXPECT_GE(splitQuads[2], shifted);
}

TEST(AllQuadStrips, AnUnpairableTriangleAndAFarHoleEndNextToEachOther)
{
  // A torus whose row 0 is a cycle of triangles r(0), r(1), ... (upper-left, lower-right of each
  // cell). r(0), r(1), r(2) may only be paired among themselves (an odd part: one of them stays
  // unpaired, r(2) in the pairing given, which the bounded search proves); the rest is odd too,
  // and its hole is r(49), half way round the row: its bounded search reaches the limit first
  // (it is not proven unpairable), so the gathering searches from it towards r(2)'s tree.
  const int mu = 48, mv = 24;
  const std::vector<double> xyz = TorusPoints(mu, mv, false);
  vtkSmartPointer<vtkPolyData> input =
    MakeMesh(xyz, GridCells(mu, mv, [&](int i, int j) { return vtkIdType(j % mv) * mu + i % mu; }));
  const CoreMesh core = ToCore(input);
  const vtkIdType n = core.NumberOfTriangles;
  tritoquad::MeshTopology topology;
  tritoquad::BuildMeshTopology(core.Tris.data(), n, topology);
  ASSERT_EQ(topology.NumberOfBoundaryEdges, 0);
  auto row = [](int k) { return k % 2 == 0 ? 2 * vtkIdType(k / 2) + 1 : 2 * vtkIdType(k / 2); };
  auto adjacent = [&](vtkIdType a, vtkIdType b)
  {
    for (vtkIdType h = 3 * a; h < 3 * a + 3; ++h)
    {
      if (topology.Twin[h] >= 0 && topology.Twin[h] / 3 == b)
      {
        return true;
      }
    }
    return false;
  };
  for (int k = 0; k < 2 * mu; ++k)
  {
    ASSERT_TRUE(adjacent(row(k), row((k + 1) % (2 * mu)))) << k;
  }
  std::vector<int> part(n, 2);
  for (const int k : { 0, 1, 2 })
  {
    part[row(k)] = 1;
  }
  tritoquad::LargeVector<float> quality(3 * n);
  for (vtkIdType h = 0; h < 3 * n; ++h)
  {
    quality[h] = part[h / 3] == part[topology.Twin[h] / 3] ? 1.0f : -1.0f;
  }
  // Cells paired with themselves but in row 0, which is paired along the row.
  tritoquad::LargeVector<vtkIdType> given(n);
  for (vtkIdType t = 0; t < n; ++t)
  {
    given[t] = t ^ 1;
  }
  auto pair = [&given](vtkIdType a, vtkIdType b)
  {
    given[a] = b;
    given[b] = a;
  };
  const int far = 49;
  pair(row(0), row(1));
  given[row(2)] = -1;
  for (int k = 3; k < far; k += 2)
  {
    pair(row(k), row(k + 1));
  }
  given[row(far)] = -1;
  for (int k = far + 1; k < 2 * mu; k += 2)
  {
    pair(row(k), row(k + 1));
  }
  tritoquad::RepairGeometry geometry;
  geometry.Points = core.Coords.data();
  geometry.Triangles = core.Tris.data();
  vtkIdType splitQuads[2] = { 0, 0 };
  for (const bool gather : { true, false })
  {
    SCOPED_TRACE(gather ? "gathered" : "not gathered");
    tritoquad::LargeVector<vtkIdType> mate = given;
    tritoquad::RepairReport report;
    tritoquad::RepairLeftovers(
      topology, quality, mate, 256, true, nullptr, &report, gather, geometry);
    EXPECT_EQ(report.Unpairable, 1u);
    ASSERT_NO_FATAL_FAILURE(
      ConvertWithOneHolePerPart(core, input, topology, mate, part, splitQuads[gather ? 0 : 1]));
  }
  // Gathered, the divided triangles are next to each other; 23 cells apart, the path between
  // them splits the quads in between.
  EXPECT_LE(splitQuads[0], 6);
  EXPECT_GE(splitQuads[1], 12);
}
