// The steps run on a copy renumbered for locality (tqLocality.h); the result must still be numbered
// as the input: cells face by face in the order of each face's lowest input triangle, input point
// ids kept, new points in the order the cells first use them, every triangle in one face. And the
// repair's forest must leave a maximum matching whatever the numbering.
#include "TestHelpers.h"

#include "tqAdvancingFront.h"
#include "tqCandidatePairs.h"
#include "tqConvert.h"
#include "tqLeftoverRepair.h"
#include "tqLocality.h"
#include "tqMeshTopology.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkIdTypeArray.h"
#include "vtkPointData.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

using namespace tqtest;

namespace
{
using Renumbering = tritoquad::Options::Renumbering;

// The output contract of a core conversion of mesh (see tqConvert.h and tqAllQuad.h).
void ExpectInputNumbering(const tritoquad::TriangleMesh& mesh, const tritoquad::QuadMesh& quads)
{
  const vtkIdType n = mesh.NumberOfTriangles;
  const vtkIdType numberOfPoints = mesh.NumberOfPoints;
  std::vector<int> covered(n, 0);
  vtkIdType previousParent = -1, nextNewPoint = numberOfPoints;
  for (vtkIdType c = 0; c < quads.GetNumberOfCells(); ++c)
  {
    const vtkIdType parent = quads.Parent[c], partner = quads.Partner[c];
    ASSERT_GE(parent, 0);
    ASSERT_LT(parent, n);
    if (c == 0 || parent != quads.Parent[c - 1])
    {
      // A new face: after the previous one in input order, its parent the lower of its pair.
      EXPECT_GT(parent, previousParent) << c;
      previousParent = parent;
      ++covered[parent];
      if (partner >= 0)
      {
        EXPECT_GT(partner, parent) << c;
        ++covered[partner];
      }
    }
    else
    {
      EXPECT_EQ(partner, quads.Partner[c - 1]) << c;
    }
    // Input corners come from the face's triangles; new points appear in order.
    std::set<vtkIdType> faceCorners(mesh.Triangles + 3 * parent, mesh.Triangles + 3 * parent + 3);
    if (partner >= 0)
    {
      faceCorners.insert(mesh.Triangles + 3 * partner, mesh.Triangles + 3 * partner + 3);
    }
    for (vtkIdType k = quads.Offsets[c]; k < quads.Offsets[c + 1]; ++k)
    {
      const vtkIdType id = quads.Connectivity[k];
      if (id < numberOfPoints)
      {
        EXPECT_TRUE(faceCorners.count(id)) << "cell " << c << " point " << id;
      }
      else
      {
        ASSERT_LE(id, nextNewPoint) << "new points numbered by first use";
        nextNewPoint += id == nextNewPoint ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(nextNewPoint - numberOfPoints, static_cast<vtkIdType>(quads.NewPoints.size()));
  for (vtkIdType t = 0; t < n; ++t)
  {
    EXPECT_EQ(covered[t], 1) << "triangle " << t;
  }
  // Each new point is a weighted sum of input points; where the input triangle it lies on is known,
  // of that triangle's corners.
  for (const tritoquad::NewPoint& p : quads.NewPoints)
  {
    ASSERT_LT(p.Triangle, n);
    double sum = 0.0;
    for (int j = 0; j < p.NumberOfIds; ++j)
    {
      ASSERT_GE(p.Ids[j], 0);
      ASSERT_LT(p.Ids[j], numberOfPoints);
      sum += p.Weights[j];
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    if (p.Triangle < 0)
    {
      continue;
    }
    const vtkIdType* corners = mesh.Triangles + 3 * p.Triangle;
    for (int j = 0; j < p.NumberOfIds; ++j)
    {
      EXPECT_TRUE(std::count(corners, corners + 3, p.Ids[j]) == 1);
    }
  }
}
// The steps before the repair on input, in its numbering (no renumbering), default options.
struct FrontSteps
{
  explicit FrontSteps(vtkPolyData* input)
    : Core(ToCore(input))
  {
    tritoquad::BuildMeshTopology(
      this->Core.Tris.data(), this->Core.NumberOfTriangles, this->Topology);
    tritoquad::PairingOptions pairing;
    tritoquad::ScoreCandidatePairs(
      this->Core.Coords.data(), this->Core.Tris.data(), this->Topology, pairing, this->Quality);
    tritoquad::PairByAdvancingFront(this->Topology, this->Quality, this->Front);
  }
  tritoquad::RepairGeometry Geometry() const
  {
    tritoquad::RepairGeometry geometry;
    geometry.Points = this->Core.Coords.data();
    geometry.Triangles = this->Core.Tris.data();
    geometry.NumberOfPoints = static_cast<vtkIdType>(this->Core.Coords.size() / 3);
    return geometry;
  }
  const CoreMesh Core;
  tritoquad::MeshTopology Topology;
  tritoquad::LargeVector<float> Quality;
  tritoquad::LargeVector<vtkIdType> Front;
};

vtkIdType Unpaired(const tritoquad::LargeVector<vtkIdType>& mate)
{
  return static_cast<vtkIdType>(std::count(mate.begin(), mate.end(), -1));
}

// Every pair of mate is a pair of neighbours, both ways.
void ExpectNeighbourPairs(
  const tritoquad::MeshTopology& topology, const tritoquad::LargeVector<vtkIdType>& mate)
{
  for (vtkIdType t = 0; t < static_cast<vtkIdType>(mate.size()); ++t)
  {
    if (mate[t] >= 0)
    {
      ASSERT_EQ(mate[mate[t]], t);
      int neighbours = 0;
      for (vtkIdType h = 3 * t; h < 3 * t + 3; ++h)
      {
        neighbours += topology.Twin[h] >= 0 && topology.Twin[h] / 3 == mate[t];
      }
      ASSERT_EQ(neighbours, 1) << t;
    }
  }
}
} // namespace

TEST(Locality, RenumberedStepsGiveTheInputsNumbering)
{
  struct Case
  {
    const char* Name;
    vtkSmartPointer<vtkPolyData> Mesh;
  };
  const Case cases[] = { { "shuffled scattered disk", Shuffled(ScatteredDisk(3000, 5, false), 9) },
    { "shuffled curved disk", Shuffled(ScatteredDisk(1500, 7, true), 3) },
    { "slivered CAD part", SliveredCadPart(48) },
    { "uniform hemisphere", ReadData("hemisphere_uniform.vtp") } };
  for (const Case& test : cases)
  {
    const CoreMesh core = ToCore(test.Mesh);
    // Two regions, so that labels are carried into the copy too.
    std::vector<double> labels(core.NumberOfTriangles);
    for (vtkIdType t = 0; t < core.NumberOfTriangles; ++t)
    {
      labels[t] = core.Coords[3 * core.Tris[3 * t]] > 0.1 ? 1.0 : 0.0;
    }
    tritoquad::TriangleMesh mesh;
    mesh.Points = core.Coords.data();
    mesh.NumberOfPoints = test.Mesh->GetNumberOfPoints();
    mesh.Triangles = core.Tris.data();
    mesh.NumberOfTriangles = core.NumberOfTriangles;
    for (const bool regions : { false, true })
    {
      mesh.RegionLabels = regions ? labels.data() : nullptr;
      for (const auto mode :
        { tritoquad::AllQuadMode::Conforming, tritoquad::AllQuadMode::KeepTriangles,
          tritoquad::AllQuadMode::HangingNodes, tritoquad::AllQuadMode::SubdivideAll })
      {
        vtkIdType pairs[2];
        for (const auto renumber : { Renumbering::Never, Renumbering::Always })
        {
          SCOPED_TRACE(std::string(test.Name) + (regions ? ", regions" : "") + ", mode " +
            std::to_string(static_cast<int>(mode)) +
            (renumber == Renumbering::Always ? ", renumbered" : ""));
          tritoquad::Options options;
          options.Mode = mode;
          options.Renumber = renumber;
          const tritoquad::QuadMesh quads = tritoquad::Convert(mesh, options);
          ASSERT_FALSE(quads.Aborted);
          EXPECT_EQ(quads.StepSeconds.size(), size_t(tritoquad::Step::NumberOfSteps));
          ExpectInputNumbering(mesh, quads);
          for (vtkIdType c = 0; c < quads.GetNumberOfCells(); ++c)
          {
            if (regions && quads.Partner[c] >= 0)
            {
              EXPECT_EQ(labels[quads.Parent[c]], labels[quads.Partner[c]]) << c;
            }
          }
          // The repair leaves a maximum matching in both numberings (before stage 2 undoes
          // the pairs it cannot cut).
          pairs[renumber == Renumbering::Always] = quads.NumberOfPairs + quads.NumberOfUndonePairs;
        }
        EXPECT_EQ(pairs[0], pairs[1]) << test.Name;
        if (!regions)
        {
          EXPECT_EQ(pairs[1], MaximumMatchingSize(test.Mesh, 30.0, 0.0)) << test.Name;
        }
      }
    }
  }
}

TEST(Locality, FilterOutputOfAMeshersNumberingIsNumberedAsItsInput)
{
  // Large enough for the filter to renumber on its own once tqLocality.h's threshold is lowered
  // to 32,768 triangles (a mesh of half a million would make a slow test), with point and cell
  // data that name their own ids.
  const tritoquad::RenumberingThresholdForTesting lowered(32768);
  vtkSmartPointer<vtkPolyData> original = ScatteredDisk(19000, 11, false);
  ASSERT_GE(original->GetNumberOfCells(), tritoquad::GetRenumberingThreshold());
  const vtkIdType maximum = MaximumMatchingSize(original, 30.0, 0.0);
  for (vtkSmartPointer<vtkPolyData> input : { original, Shuffled(original, 4) })
  {
    // (Point ids as doubles: VTK's interpolation of point data leaves id-type arrays out.)
    vtkNew<vtkDoubleArray> pointIds;
    vtkNew<vtkIdTypeArray> cellIds;
    pointIds->SetName("PointId");
    cellIds->SetName("CellId");
    for (vtkIdType p = 0; p < input->GetNumberOfPoints(); ++p)
    {
      pointIds->InsertNextValue(p);
    }
    for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
    {
      cellIds->InsertNextValue(c);
    }
    input->GetPointData()->AddArray(pointIds);
    input->GetCellData()->AddArray(cellIds);
    vtkSmartPointer<vtkPolyData> output = Convert(input);
    // All quads, conforming, on the surface, every pair a maximum matching's.
    EXPECT_EQ(CountCells(output).Triangles, 0);
    // (Delaunay2D leaves a few neighbours of opposite orientation in this mesh: those edges
    // stay, each in at most two pieces.)
    const EdgeReport edges = CheckEdges(output);
    EXPECT_EQ(edges.OverUsed, 0);
    EXPECT_LE(edges.SameDirection, 2 * CheckEdges(input).SameDirection);
    EXPECT_TRUE(HangingNodes(output).empty());
    EXPECT_NEAR(SurfaceArea(output), SurfaceArea(input), 1e-9 * SurfaceArea(input));
    EXPECT_EQ(FieldValue(output, "JoinedPairs") + FieldValue(output, "UndonePairs"), maximum);
    // Input points keep their ids, cells come in the order of their parent, and carry its data.
    vtkDataArray* outPointIds = output->GetPointData()->GetArray("PointId");
    ASSERT_NE(outPointIds, nullptr);
    for (vtkIdType p = 0; p < input->GetNumberOfPoints(); ++p)
    {
      ASSERT_EQ(outPointIds->GetTuple1(p), p);
      double in[3], out[3];
      input->GetPoint(p, in);
      output->GetPoint(p, out);
      ASSERT_EQ(in[0], out[0]);
    }
    vtkDataArray* parents = output->GetCellData()->GetArray("vtkOriginalCellIds");
    vtkDataArray* partners = output->GetCellData()->GetArray("vtkPairedCellIds");
    vtkDataArray* outCellIds = output->GetCellData()->GetArray("CellId");
    ASSERT_NE(parents, nullptr);
    ASSERT_NE(partners, nullptr);
    ASSERT_NE(outCellIds, nullptr);
    for (vtkIdType c = 0; c < output->GetNumberOfCells(); ++c)
    {
      ASSERT_EQ(outCellIds->GetTuple1(c), parents->GetTuple1(c));
      if (c > 0)
      {
        ASSERT_GE(parents->GetTuple1(c), parents->GetTuple1(c - 1)) << c;
      }
      if (partners->GetTuple1(c) >= 0)
      {
        ASSERT_GT(partners->GetTuple1(c), parents->GetTuple1(c)) << c;
      }
    }
  }
}

TEST(Repair, TheForestLeavesAMaximumMatchingOnAMeshersNumbering)
{
  // A Delaunay mesh of scattered points with shuffled ids, converted step by step without the
  // renumbering: the front leaves isolated triangles joined by long alternating paths; the
  // bounded searches and then the forest, or the forest alone, leave a maximum matching.
  vtkSmartPointer<vtkPolyData> input = Shuffled(PlanarDelaunay(12000, 21), 2);
  const FrontSteps steps(input);
  const tritoquad::MeshTopology& topology = steps.Topology;
  const tritoquad::LargeVector<float>& quality = steps.Quality;
  const tritoquad::LargeVector<vtkIdType>& front = steps.Front;
  const vtkIdType n = steps.Core.NumberOfTriangles;
  const vtkIdType maximum = MaximumMatchingSize(input, 30.0, 0.0);
  ASSERT_GT(Unpaired(front), n - 2 * maximum) << "the front alone should leave more";
  const tritoquad::RepairGeometry geometry = steps.Geometry();
  for (const vtkIdType limit : { vtkIdType(4096), vtkIdType(1) })
  {
    for (const bool guided : { false, true })
    {
      tritoquad::LargeVector<vtkIdType> mate = front;
      tritoquad::RepairReport report;
      tritoquad::RepairLeftovers(topology, quality, mate, limit, true, nullptr, &report, false,
        guided ? geometry : tritoquad::RepairGeometry());
      EXPECT_EQ(Unpaired(mate), n - 2 * maximum) << limit << (guided ? " guided" : "");
      // Vertices of odd degree everywhere: the phases stay breadth-first, even with many trees.
      EXPECT_FALSE(report.Guided);
      if (limit == 1)
      {
        ASSERT_FALSE(report.Phases.empty());
        EXPECT_GT(report.Phases[0].Roots, 8u);
        // Every bounded search runs out of its bound: they stop after 32, the forest does the
        // rest.
        EXPECT_EQ(report.Bounded.Roots, 32u);
      }
      else
      {
        EXPECT_GT(report.Bounded.Roots, 32u);
      }
      ExpectNeighbourPairs(topology, mate);
    }
  }
}

TEST(Repair, PhasesGuidedTowardsOddCyclesLeaveAMaximumMatching)
{
  // Rows of equilateral triangles whose only vertices of odd degree are on the boundary and near
  // the sides: the front leaves isolated triangles that only paths through those can pair, and
  // the phases are guided towards them. They leave a maximum matching, as breadth-first phases
  // do. (Large enough that more than 8 trees are left for the phases after the bounded searches
  // and the end game; on 230 rows of 200 the end game left too few for the phases to be guided.)
  vtkSmartPointer<vtkPolyData> input = EquilateralRows(240, 280, 200, 3);
  const FrontSteps steps(input);
  const vtkIdType n = steps.Core.NumberOfTriangles;
  tritoquad::RepairGeometry geometry = steps.Geometry();
  tritoquad::LargeVector<vtkIdType> guided = steps.Front, breadthFirst = steps.Front;
  tritoquad::RepairReport guidedReport, breadthFirstReport;
  tritoquad::RepairLeftovers(
    steps.Topology, steps.Quality, guided, 4096, true, nullptr, &guidedReport, false, geometry);
  geometry.GuidePhases = false;
  tritoquad::RepairLeftovers(steps.Topology, steps.Quality, breadthFirst, 4096, true, nullptr,
    &breadthFirstReport, false, geometry);
  ASSERT_TRUE(guidedReport.Guided);
  ASSERT_FALSE(breadthFirstReport.Guided);
  ASSERT_FALSE(guidedReport.Phases.empty());
  EXPECT_GT(guidedReport.Phases[0].Roots, 8u) << "few trees: the phases are not guided";
  EXPECT_GT(guidedReport.Phases[0].Paths, 0) << "the phases should have paths to find";
  const vtkIdType maximum = MaximumMatchingSize(input, 30.0, 0.0);
  EXPECT_EQ(Unpaired(guided), n - 2 * maximum);
  EXPECT_EQ(Unpaired(breadthFirst), n - 2 * maximum);
  ExpectNeighbourPairs(steps.Topology, guided);
}

TEST(Repair, SeamPointsAreNoOddCycles)
{
  // Rows of equilateral triangles without flips, with 48 holes of one downward triangle each:
  // every inner vertex has 6 triangles, and the triangles make two classes (upward, downward)
  // that alternate across every edge, 48 more upward than downward ones. So a maximum matching
  // leaves 48 or more triangles, and no alternating path joins two of them. Only the points on
  // the boundary (the holes' corners have 5 triangles) have an odd number. Taken as a piece of a
  // distributed surface whose boundary is all seam, those points are no odd cycles (their
  // triangles go on in the other pieces): the phases have nothing to head for and stay
  // breadth-first. Counted, they guide the phases. A maximum matching either way. Where only
  // part of the boundary is seam (a piece with a boundary of its own), the rest of the boundary
  // does not count either: no guidance then too.
  vtkSmartPointer<vtkPolyData> rows = EquilateralRows(200, 230, 0, 5);
  std::vector<double> xyz;
  for (vtkIdType p = 0; p < rows->GetNumberOfPoints(); ++p)
  {
    const double* x = rows->GetPoint(p);
    xyz.insert(xyz.end(), x, x + 3);
  }
  std::vector<std::vector<vtkIdType>> cells;
  const vtkIdType perRow = 2 * (200 - 1);
  for (vtkIdType c = 0; c < rows->GetNumberOfCells(); ++c)
  {
    // (EquilateralRows gives each row's triangles upward, downward in turn.)
    const vtkIdType row = c / perRow, column = c % perRow;
    if (column % 2 == 1 && row % 28 == 14 && column % 66 == 33)
    {
      continue;
    }
    vtkIdType count;
    const vtkIdType* ids;
    rows->GetCellPoints(c, count, ids);
    cells.emplace_back(ids, ids + count);
  }
  ASSERT_EQ(cells.size() + 48, static_cast<size_t>(rows->GetNumberOfCells()));
  vtkSmartPointer<vtkPolyData> input = MakeMesh(xyz, cells);
  const FrontSteps steps(input);
  const vtkIdType n = steps.Core.NumberOfTriangles;
  // The boundary points, and those of its left side (x below the middle: a seam on one side).
  std::vector<vtkIdType> seamPoints, leftPoints;
  double middle = 0.0;
  for (size_t k = 0; k < steps.Core.Coords.size(); k += 3)
  {
    middle = std::max(middle, 0.5 * steps.Core.Coords[k]);
  }
  for (vtkIdType h = 0; h < 3 * n; ++h)
  {
    if (steps.Topology.Twin[h] < 0)
    {
      for (const vtkIdType p : { steps.Core.Tris[h], steps.Core.Tris[tritoquad::NextHalfEdge(h)] })
      {
        seamPoints.push_back(p);
        if (steps.Core.Coords[3 * p] < middle)
        {
          leftPoints.push_back(p);
        }
      }
    }
  }
  ASSERT_FALSE(leftPoints.empty());
  ASSERT_LT(leftPoints.size(), seamPoints.size());
  tritoquad::RepairGeometry geometry = steps.Geometry();
  tritoquad::LargeVector<vtkIdType> boundary = steps.Front, seam = steps.Front, left = steps.Front;
  tritoquad::RepairReport boundaryReport, seamReport, leftReport;
  tritoquad::RepairLeftovers(
    steps.Topology, steps.Quality, boundary, 4096, true, nullptr, &boundaryReport, false, geometry);
  geometry.SeamPoints = seamPoints.data();
  geometry.NumberOfSeamPoints = static_cast<vtkIdType>(seamPoints.size());
  tritoquad::RepairLeftovers(
    steps.Topology, steps.Quality, seam, 4096, true, nullptr, &seamReport, false, geometry);
  geometry.SeamPoints = leftPoints.data();
  geometry.NumberOfSeamPoints = static_cast<vtkIdType>(leftPoints.size());
  tritoquad::RepairLeftovers(
    steps.Topology, steps.Quality, left, 4096, true, nullptr, &leftReport, false, geometry);
  ASSERT_FALSE(boundaryReport.Phases.empty());
  EXPECT_GT(boundaryReport.Phases[0].Roots, 8u) << "few trees: the phases are not guided";
  EXPECT_TRUE(boundaryReport.Guided);
  EXPECT_FALSE(seamReport.Guided);
  EXPECT_FALSE(leftReport.Guided) << "the boundary beside the seam counted";
  const vtkIdType maximum = MaximumMatchingSize(input, 30.0, 0.0);
  EXPECT_EQ(Unpaired(boundary), n - 2 * maximum);
  EXPECT_EQ(Unpaired(seam), n - 2 * maximum);
  EXPECT_EQ(Unpaired(left), n - 2 * maximum);
  ExpectNeighbourPairs(steps.Topology, left);
  ExpectNeighbourPairs(steps.Topology, seam);
}

TEST(Repair, EndGameSearchesJoinTheLastFarTriangles)
{
  // On the speed benchmark's jittered grid the bounded searches pair all but a few of the
  // front's isolated triangles; the last ones are too far apart for their bound. Searched from
  // towards each other (the end game), they pair without the forest, whose phases would grow
  // from every root over much of the mesh; the matching is maximum (Boost's count), and the
  // pairs are neighbours.
  vtkSmartPointer<vtkPolyData> input = JitteredGrid(50000, false);
  const FrontSteps steps(input);
  const vtkIdType n = steps.Core.NumberOfTriangles;
  tritoquad::LargeVector<vtkIdType> mate = steps.Front;
  tritoquad::RepairReport report;
  tritoquad::RepairLeftovers(
    steps.Topology, steps.Quality, mate, 4096, true, nullptr, &report, false, steps.Geometry());
  ASSERT_GT(Unpaired(steps.Front), 100) << "the front should leave isolated triangles to repair";
  EXPECT_GT(report.Bounded.Paths, Unpaired(steps.Front) / 2 - 5);
  EXPECT_TRUE(report.Phases.empty()) << "the end game should have left the forest nothing";
  EXPECT_EQ(Unpaired(mate), n - 2 * MaximumMatchingSize(input, 30.0, 0.0));
  ExpectNeighbourPairs(steps.Topology, mate);
}

TEST(Repair, GuidedSearchesPairAsManyAndTakeFarFewerTriangles)
{
  // On the speed benchmark's jittered grid the front leaves isolated triangles in close pairs
  // (about 15 pairs apart): a breadth-first search covers a disc around its root before it
  // reaches the other end, a search guided towards the nearest unpaired triangle goes mostly
  // straight to it. Both leave a maximum matching (the forest afterwards proves it).
  const FrontSteps steps(JitteredGrid(200000, false));
  const tritoquad::MeshTopology& topology = steps.Topology;
  const tritoquad::LargeVector<float>& quality = steps.Quality;
  const tritoquad::LargeVector<vtkIdType>& front = steps.Front;
  const vtkIdType n = steps.Core.NumberOfTriangles;
  ASSERT_GT(Unpaired(front), 200) << "the front should leave isolated triangles to repair";
  const tritoquad::RepairGeometry geometry = steps.Geometry();
  tritoquad::LargeVector<vtkIdType> breadthFirst = front, guided = front;
  tritoquad::RepairReport breadthFirstReport, guidedReport;
  tritoquad::RepairLeftovers(
    topology, quality, breadthFirst, 4096, true, nullptr, &breadthFirstReport, false);
  tritoquad::RepairLeftovers(
    topology, quality, guided, 4096, true, nullptr, &guidedReport, false, geometry);
  EXPECT_EQ(Unpaired(guided), Unpaired(breadthFirst));
  EXPECT_LT(Unpaired(guided), 10);
  // Most paths are found by the bounded searches either way, the guided ones taking less than a
  // quarter of the triangles from their queue.
  EXPECT_GT(guidedReport.Bounded.Paths, Unpaired(front) / 2 - 10);
  EXPECT_LT(4 * guidedReport.Bounded.QueueEntries, breadthFirstReport.Bounded.QueueEntries);
  for (vtkIdType t = 0; t < n; ++t)
  {
    if (guided[t] >= 0)
    {
      ASSERT_EQ(guided[guided[t]], t);
      // Paired with a neighbour, across an admissible edge.
      int admissibleSides = 0;
      for (vtkIdType h = 3 * t; h < 3 * t + 3; ++h)
      {
        admissibleSides +=
          topology.Twin[h] >= 0 && topology.Twin[h] / 3 == guided[t] && quality[h] >= 0.0f;
      }
      ASSERT_EQ(admissibleSides, 1) << t;
    }
  }
}

TEST(Locality, RowByRowGridsAreLeftAsTheyAreMeshersNumberingsAreNot)
{
  // Auto renumbers only where it pays: not a grid numbered row by row (the benchmark's), but the
  // same grid shuffled, or a Delaunay mesh of scattered points.
  auto numberedLocally = [](vtkPolyData* input)
  {
    const CoreMesh core = ToCore(input);
    tritoquad::TriangleMesh mesh = core.Mesh();
    return tritoquad::IsNumberedLocally(mesh);
  };
  vtkSmartPointer<vtkPolyData> grid = JitteredGrid(200000, true);
  EXPECT_TRUE(numberedLocally(grid));
  EXPECT_FALSE(numberedLocally(Shuffled(grid, 1)));
  EXPECT_FALSE(numberedLocally(ScatteredDisk(19000, 11, false)));
}

TEST(Locality, AFlatSurfacesOrderHardlyDependsOnTheInputsNumbering)
{
  // A flat mesh large enough that the row order's cells (512 rows of 1,024) hold about a
  // triangle each: ties among their triangles would follow the input's numbering. Along its rows
  // the order is 64 times finer, so that the grid and a shuffled copy of it are renumbered in
  // nearly the same order: the same triangle at nearly every place of the copy.
  const vtkSmartPointer<vtkPolyData> grid = JitteredGrid(600000, false);
  const vtkSmartPointer<vtkPolyData> shuffled = Shuffled(grid, 5);
  auto centroids = [](vtkPolyData* input)
  {
    const CoreMesh core = ToCore(input);
    tritoquad::LocalMesh local;
    tritoquad::RenumberForLocality(core.Mesh(), local);
    std::vector<std::pair<double, double>> result(core.NumberOfTriangles);
    for (vtkIdType t = 0; t < core.NumberOfTriangles; ++t)
    {
      const vtkIdType* corners = local.Mesh.Triangles + 3 * t;
      for (int k = 0; k < 3; ++k)
      {
        result[t].first += local.Mesh.Points[3 * corners[k]] / 3.0;
        result[t].second += local.Mesh.Points[3 * corners[k] + 1] / 3.0;
      }
    }
    return result;
  };
  const auto a = centroids(grid), b = centroids(shuffled);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), size_t(524288));
  vtkIdType same = 0;
  for (size_t t = 0; t < a.size(); ++t)
  {
    same += std::abs(a[t].first - b[t].first) < 1e-9 && std::abs(a[t].second - b[t].second) < 1e-9;
  }
  EXPECT_GE(same, static_cast<vtkIdType>(0.95 * a.size())) << same << " of " << a.size();
}
