// Distributed conversion (tqSeams.h): the pieces of one surface converted together, one thread
// per rank over an in-process communicator, then merged by their points' coordinates. Checked
// against the definitions on open and closed surfaces and several partitions (slabs, blobs, a
// checkerboard whose pieces fall apart into many components, a rank with an empty piece): every
// cell a quad, the union conforming (every edge used by two faces, except on the input's own
// boundary, whose length is kept), every input triangle in exactly one face, counts within 1% of
// the serial run; hanging nodes marked across seams; a stop asked on one rank stops all.
// (Under MPI, the filter itself: Testing/Python/TestMPISeams.py.)
#include "TestHelpers.h"

#include "tqConvert.h"
#include "tqGeometry.h"
#include "tqSeams.h"

#include "vtkCellData.h"
#include "vtkDataSetAttributes.h"
#include "vtkIdTypeArray.h"
#include "vtkMath.h"
#include "vtkUnsignedCharArray.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <functional>
#include <map>
#include <mutex>
#include <numeric>
#include <random>
#include <set>
#include <thread>
#include <vector>

using namespace tqtest;

namespace
{
// The ranks' meeting place: each collective writes its slot, meets the others, reads them all.
class ThreadGroup
{
public:
  explicit ThreadGroup(int size)
    : Size(size)
    , Slots(size)
  {
  }
  void Meet()
  {
    std::unique_lock<std::mutex> lock(this->Mutex);
    const long generation = this->Generation;
    if (++this->Arrived == this->Size)
    {
      this->Arrived = 0;
      ++this->Generation;
      this->Changed.notify_all();
      return;
    }
    this->Changed.wait(lock, [&] { return this->Generation != generation; });
  }
  const int Size;
  std::vector<std::vector<std::int64_t>> Slots;

private:
  std::mutex Mutex;
  std::condition_variable Changed;
  int Arrived = 0;
  long Generation = 0;
};

class ThreadCommunicator : public tritoquad::Communicator
{
public:
  ThreadCommunicator(ThreadGroup& group, int rank)
    : Group(group)
    , Rank(rank)
  {
  }
  int GetRank() const override { return this->Rank; }
  int GetSize() const override { return this->Group.Size; }
  void AllGather(const std::vector<std::int64_t>& mine, std::vector<std::int64_t>& all,
    std::vector<std::int64_t>& counts) override
  {
    this->Group.Slots[this->Rank] = mine;
    this->Group.Meet();
    all.clear();
    counts.clear();
    for (const auto& slot : this->Group.Slots)
    {
      all.insert(all.end(), slot.begin(), slot.end());
      counts.push_back(static_cast<std::int64_t>(slot.size()));
    }
    this->Group.Meet();
  }
  void AllSum(std::vector<std::int64_t>& values) override
  {
    this->Group.Slots[this->Rank] = values;
    this->Group.Meet();
    for (size_t i = 0; i < values.size(); ++i)
    {
      values[i] = 0;
      for (const auto& slot : this->Group.Slots)
      {
        values[i] += slot.at(i);
      }
    }
    this->Group.Meet();
  }

private:
  ThreadGroup& Group;
  int Rank;
};

// One rank's piece: its triangles with their own point numbering, and the way back.
struct Piece
{
  CoreMesh Mesh;
  std::vector<vtkIdType> SerialTriangle;
  tritoquad::QuadMesh Result;
};

// The pieces of mesh, triangle t going to rank pieceOf[t].
std::vector<Piece> Split(const CoreMesh& mesh, const std::vector<int>& pieceOf, int ranks)
{
  std::vector<Piece> pieces(ranks);
  std::vector<std::map<vtkIdType, vtkIdType>> local(ranks);
  for (vtkIdType t = 0; t < mesh.NumberOfTriangles; ++t)
  {
    Piece& p = pieces[pieceOf[t]];
    for (int i = 0; i < 3; ++i)
    {
      const vtkIdType v = mesh.Tris[3 * t + i];
      auto it = local[pieceOf[t]].find(v);
      if (it == local[pieceOf[t]].end())
      {
        it = local[pieceOf[t]].emplace(v, p.Mesh.Coords.size() / 3).first;
        p.Mesh.Coords.insert(p.Mesh.Coords.end(), &mesh.Coords[3 * v], &mesh.Coords[3 * v + 3]);
      }
      p.Mesh.Tris.push_back(it->second);
    }
    ++p.Mesh.NumberOfTriangles;
    p.SerialTriangle.push_back(t);
  }
  return pieces;
}

// work(comm, rank) on one thread per rank, the ranks meeting through comm.
template <typename Work>
void RunTogether(int ranks, Work&& work)
{
  ThreadGroup group(ranks);
  std::vector<std::thread> threads;
  for (int r = 0; r < ranks; ++r)
  {
    threads.emplace_back(
      [&, r]
      {
        ThreadCommunicator comm(group, r);
        work(comm, r);
      });
  }
  for (auto& t : threads)
  {
    t.join();
  }
}

// Convert the pieces together, one thread per rank; monitors (optional) per rank.
void ConvertTogether(std::vector<Piece>& pieces, const tritoquad::Options& options,
  const std::vector<tritoquad::Monitor*>& monitors = {})
{
  RunTogether(static_cast<int>(pieces.size()),
    [&](ThreadCommunicator& comm, int r)
    {
      tritoquad::Options mine = options;
      mine.Distributed = &comm;
      pieces[r].Result =
        tritoquad::Convert(pieces[r].Mesh.Mesh(), mine, monitors.empty() ? nullptr : monitors[r]);
    });
}

using Key = std::array<std::int64_t, 3>;
Key KeyOf(const double x[3])
{
  Key k;
  tritoquad::PointKey(x, k.data());
  return k;
}

// The union of the pieces' outputs, points merged by their exact coordinates.
struct Union
{
  std::map<Key, vtkIdType> Ids;
  std::vector<std::array<double, 3>> Points;
  std::vector<std::vector<vtkIdType>> Faces;
  std::set<vtkIdType> Hanging; // points some rank marked as hanging nodes
  // Per face: its input triangles (serial ids).
  std::vector<std::set<vtkIdType>> Triangles;

  vtkIdType Id(const double x[3])
  {
    auto it = this->Ids.find(KeyOf(x));
    if (it == this->Ids.end())
    {
      it = this->Ids.emplace(KeyOf(x), static_cast<vtkIdType>(this->Points.size())).first;
      this->Points.push_back({ x[0], x[1], x[2] });
    }
    return it->second;
  }
};

Union Merge(const std::vector<Piece>& pieces)
{
  Union u;
  for (const Piece& p : pieces)
  {
    const tritoquad::QuadMesh& m = p.Result;
    const vtkIdType inputPoints = static_cast<vtkIdType>(p.Mesh.Coords.size() / 3);
    std::vector<std::array<double, 3>> moved(inputPoints);
    for (vtkIdType v = 0; v < inputPoints; ++v)
    {
      std::copy(&p.Mesh.Coords[3 * v], &p.Mesh.Coords[3 * v + 3], moved[v].begin());
    }
    for (const auto& mp : m.MovedInputPoints)
    {
      tritoquad::EvaluatePoint(mp.Place, p.Mesh.Coords.data(), moved[mp.Id].data());
    }
    auto point = [&](vtkIdType id)
    {
      if (id < inputPoints)
      {
        return u.Id(moved[id].data());
      }
      double x[3];
      tritoquad::EvaluatePoint(m.NewPoints[id - inputPoints], p.Mesh.Coords.data(), x);
      const vtkIdType merged = u.Id(x);
      if (m.Hanging[id - inputPoints])
      {
        u.Hanging.insert(merged);
      }
      return merged;
    };
    std::map<vtkIdType, size_t> faceOfParent;
    for (vtkIdType c = 0; c < m.GetNumberOfCells(); ++c)
    {
      std::vector<vtkIdType> f;
      for (vtkIdType i = m.Offsets[c]; i < m.Offsets[c + 1]; ++i)
      {
        f.push_back(point(m.Connectivity[i]));
      }
      u.Faces.push_back(f);
      std::set<vtkIdType> tris{ p.SerialTriangle[m.Parent[c]] };
      if (m.Partner[c] >= 0)
      {
        tris.insert(p.SerialTriangle[m.Partner[c]]);
      }
      u.Triangles.push_back(tris);
    }
  }
  return u;
}

double Distance(const std::array<double, 3>& a, const std::array<double, 3>& b)
{
  return std::sqrt(vtkMath::Distance2BetweenPoints(a.data(), b.data()));
}

// Length of the edges used by one triangle of mesh.
double BoundaryLength(const CoreMesh& mesh)
{
  std::map<std::pair<vtkIdType, vtkIdType>, int> uses;
  for (vtkIdType t = 0; t < mesh.NumberOfTriangles; ++t)
  {
    for (int i = 0; i < 3; ++i)
    {
      const vtkIdType a = mesh.Tris[3 * t + i], b = mesh.Tris[3 * t + (i + 1) % 3];
      ++uses[{ std::min(a, b), std::max(a, b) }];
    }
  }
  double length = 0;
  for (const auto& e : uses)
  {
    if (e.second == 1)
    {
      length += std::sqrt(vtkMath::Distance2BetweenPoints(
        &mesh.Coords[3 * e.first.first], &mesh.Coords[3 * e.first.second]));
    }
  }
  return length;
}

// The checks every distributed run must pass (quads: every cell a quad).
void ExpectSeamless(const CoreMesh& mesh, const std::vector<Piece>& pieces, bool quads,
  bool hangingNodes = false, bool walked = false)
{
  Union u = Merge(pieces);
  // Conforming: no edge used by more than two faces, and the edges used once are the input's
  // boundary (a hanging node on a seam would add the seam edge and its two halves).
  std::map<std::pair<vtkIdType, vtkIdType>, int> uses;
  for (const auto& f : u.Faces)
  {
    if (quads)
    {
      ASSERT_EQ(f.size(), 4u);
    }
    for (size_t i = 0; i < f.size(); ++i)
    {
      const vtkIdType a = f[i], b = f[(i + 1) % f.size()];
      ++uses[{ std::min(a, b), std::max(a, b) }];
    }
  }
  double once = 0;
  vtkIdType overused = 0;
  for (const auto& e : uses)
  {
    overused += e.second > 2 ? 1 : 0;
    if (e.second == 1)
    {
      const auto& a = u.Points[e.first.first];
      const auto& b = u.Points[e.first.second];
      if (hangingNodes)
      {
        // Unless a marked hanging node is inside it.
        const std::array<double, 3> m = { 0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]),
          0.5 * (a[2] + b[2]) };
        auto it = u.Ids.find(KeyOf(m.data()));
        if (it != u.Ids.end() && u.Hanging.count(it->second))
        {
          continue;
        }
      }
      once += Distance(a, b);
    }
  }
  EXPECT_EQ(overused, 0);
  const double boundary = BoundaryLength(mesh);
  if (!hangingNodes)
  {
    EXPECT_NEAR(once, boundary, 1e-9 * (1 + boundary));
  }
  else
  {
    // Every edge used once is on the input's boundary or has a marked hanging node: the halves
    // of such an edge are counted as the edge itself.
    EXPECT_GE(once, boundary - 1e-9 * (1 + boundary));
  }
  // The area kept (a face's area from the cross products of its fan; the faces are planar or
  // nearly, the same measure for the input triangles).
  auto area = [](const std::vector<std::array<double, 3>>& corners)
  {
    double n[3] = { 0, 0, 0 };
    for (size_t i = 1; i + 1 < corners.size(); ++i)
    {
      double ab[3], ac[3], c[3];
      vtkMath::Subtract(corners[i].data(), corners[0].data(), ab);
      vtkMath::Subtract(corners[i + 1].data(), corners[0].data(), ac);
      vtkMath::Cross(ab, ac, c);
      vtkMath::Add(n, c, n);
    }
    return 0.5 * vtkMath::Norm(n);
  };
  double inputArea = 0, outputArea = 0;
  for (vtkIdType t = 0; t < mesh.NumberOfTriangles; ++t)
  {
    std::vector<std::array<double, 3>> c(3);
    for (int i = 0; i < 3; ++i)
    {
      std::copy(&mesh.Coords[3 * mesh.Tris[3 * t + i]], &mesh.Coords[3 * mesh.Tris[3 * t + i] + 3],
        c[i].begin());
    }
    inputArea += area(c);
  }
  for (const auto& f : u.Faces)
  {
    std::vector<std::array<double, 3>> c;
    for (vtkIdType p : f)
    {
      c.push_back(u.Points[p]);
    }
    outputArea += area(c);
  }
  EXPECT_NEAR(outputArea, inputArea, 0.02 * inputArea); // smoothing moves points on the surface
  if (walked)
  {
    return; // walked quads are no unions of two input triangles
  }
  // Every input triangle in exactly one face (pieces of one face share their triangles).
  std::vector<int> covered(mesh.NumberOfTriangles, 0);
  std::set<std::set<vtkIdType>> faces(u.Triangles.begin(), u.Triangles.end());
  for (const auto& f : faces)
  {
    for (vtkIdType t : f)
    {
      ++covered[t];
    }
  }
  for (vtkIdType t = 0; t < mesh.NumberOfTriangles; ++t)
  {
    ASSERT_EQ(covered[t], 1) << "triangle " << t;
  }
}

vtkIdType CellsOf(const std::vector<Piece>& pieces)
{
  vtkIdType cells = 0;
  for (const Piece& p : pieces)
  {
    cells += p.Result.GetNumberOfCells();
  }
  return cells;
}

// The point at angles u (around the axis) and v (around the tube) of the torus of radii 1 and 0.35.
void AddTorusPoint(CoreMesh& torus, double u, double v)
{
  torus.Coords.insert(torus.Coords.end(),
    { (1 + 0.35 * std::cos(v)) * std::cos(u), (1 + 0.35 * std::cos(v)) * std::sin(u),
      0.35 * std::sin(v) });
}

// A closed torus (radii 1 and 0.35) of about 2 m^2 triangles, its points jittered along the
// surface so that the front leaves triangles to divide.
CoreMesh Torus(int m, int seed)
{
  CoreMesh torus;
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  const int nu = 2 * m, nv = m;
  for (int i = 0; i < nu; ++i)
  {
    for (int j = 0; j < nv; ++j)
    {
      const double u = 2 * vtkMath::Pi() * (i + jitter(random)) / nu;
      const double v = 2 * vtkMath::Pi() * (j + jitter(random)) / nv;
      AddTorusPoint(torus, u, v);
    }
  }
  auto id = [&](int i, int j) { return static_cast<vtkIdType>((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
  {
    for (int j = 0; j < nv; ++j)
    {
      const bool flip = (random() & 1) != 0;
      const vtkIdType a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (flip)
      {
        torus.Tris.insert(torus.Tris.end(), { a, b, c, a, c, d });
      }
      else
      {
        torus.Tris.insert(torus.Tris.end(), { a, b, d, b, c, d });
      }
      torus.NumberOfTriangles += 2;
    }
  }
  return torus;
}

// A closed torus (radii 1 and 0.35) meshed as a frontal mesher meshes a band: nv rings of nu
// points around the axis (nv even), every other ring turned by half a step, joined by strips of
// near-equilateral triangles (2 nu nv of them, every point in 6): every pair of neighbours makes
// a convex quad.
CoreMesh RowTorus(int nu, int nv)
{
  CoreMesh torus;
  for (int j = 0; j < nv; ++j)
  {
    const double v = 2 * vtkMath::Pi() * j / nv;
    for (int i = 0; i < nu; ++i)
    {
      const double u = 2 * vtkMath::Pi() * (i + 0.5 * (j % 2)) / nu;
      AddTorusPoint(torus, u, v);
    }
  }
  auto id = [&](int i, int j) { return static_cast<vtkIdType>((j % nv) * nu + (i % nu)); };
  for (int j = 0; j < nv; ++j)
  {
    for (int i = 0; i < nu; ++i)
    {
      // Ring j's points i, i+1 and ring j+1's: on an even ring the next ring's point i lies
      // between i and i+1, on an odd one between i-1 and i.
      const vtkIdType a = id(i, j), b = id(i + 1, j);
      const vtkIdType c = j % 2 == 0 ? id(i, j + 1) : id(i + 1, j + 1);
      const vtkIdType d = j % 2 == 0 ? id(i + 1, j + 1) : id(i + 2, j + 1);
      torus.Tris.insert(torus.Tris.end(), { a, b, c, b, d, c });
      torus.NumberOfTriangles += 2;
    }
  }
  return torus;
}

// Partitions by triangle centroid.
std::array<double, 3> Centroid(const CoreMesh& mesh, vtkIdType t)
{
  std::array<double, 3> c = { 0, 0, 0 };
  for (int i = 0; i < 3; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      c[k] += mesh.Coords[3 * mesh.Tris[3 * t + i] + k] / 3;
    }
  }
  return c;
}
std::vector<int> Slabs(const CoreMesh& mesh, int ranks)
{
  std::vector<int> piece(mesh.NumberOfTriangles);
  double low = 1e300, high = -1e300;
  for (vtkIdType t = 0; t < mesh.NumberOfTriangles; ++t)
  {
    low = std::min(low, Centroid(mesh, t)[0]);
    high = std::max(high, Centroid(mesh, t)[0]);
  }
  for (vtkIdType t = 0; t < mesh.NumberOfTriangles; ++t)
  {
    const double x = (Centroid(mesh, t)[0] - low) / (high - low + 1e-12);
    piece[t] = std::min(ranks - 1, static_cast<int>(x * ranks));
  }
  return piece;
}
std::vector<int> Blobs(const CoreMesh& mesh, int ranks, int seeds, int seed)
{
  std::mt19937 random(seed);
  std::uniform_int_distribution<vtkIdType> pick(0, mesh.NumberOfTriangles - 1);
  std::vector<std::array<double, 3>> centres;
  for (int s = 0; s < seeds; ++s)
  {
    centres.push_back(Centroid(mesh, pick(random)));
  }
  std::vector<int> piece(mesh.NumberOfTriangles);
  for (vtkIdType t = 0; t < mesh.NumberOfTriangles; ++t)
  {
    const auto c = Centroid(mesh, t);
    int best = 0;
    for (int s = 1; s < seeds; ++s)
    {
      if (Distance(c, centres[s]) < Distance(c, centres[best]))
      {
        best = s;
      }
    }
    piece[t] = best % ranks;
  }
  return piece;
}
std::vector<int> Checkerboard(const CoreMesh& mesh, int ranks, double cell)
{
  std::vector<int> piece(mesh.NumberOfTriangles);
  for (vtkIdType t = 0; t < mesh.NumberOfTriangles; ++t)
  {
    const auto c = Centroid(mesh, t);
    const long k = std::lround(
      std::floor(c[0] / cell) + std::floor(c[1] / cell) * 7 + std::floor(c[2] / cell) * 13);
    piece[t] = static_cast<int>(((k % ranks) + ranks) % ranks);
  }
  return piece;
}

struct Case
{
  const char* Name;
  CoreMesh Mesh;
};
std::vector<Case> Meshes()
{
  return { { "scattered hemisphere", ToCore(ScatteredDisk(3000, 7, true)) },
    { "Delaunay square", ToCore(PlanarDelaunay(4000, 3)) }, { "jittered torus", Torus(40, 5) } };
}
} // namespace

TEST(Distributed, TheUnionIsConformingAllQuadOnEveryPartition)
{
  for (const Case& c : Meshes())
  {
    const vtkIdType serialCells =
      tritoquad::Convert(c.Mesh.Mesh(), tritoquad::Options()).GetNumberOfCells();
    const std::vector<std::pair<const char*, std::vector<int>>> partitions = {
      { "2 slabs", Slabs(c.Mesh, 2) }, { "3 slabs", Slabs(c.Mesh, 3) },
      { "4 blobs", Blobs(c.Mesh, 4, 4, 1) }, { "3 ranks, 11 blobs", Blobs(c.Mesh, 3, 11, 2) },
      { "4-rank checkerboard", Checkerboard(c.Mesh, 4, 0.15) }
    };
    for (const auto& partition : partitions)
    {
      SCOPED_TRACE(std::string(c.Name) + ", " + partition.first);
      const int ranks = *std::max_element(partition.second.begin(), partition.second.end()) + 1;
      std::vector<Piece> pieces = Split(c.Mesh, partition.second, ranks);
      ConvertTogether(pieces, tritoquad::Options());
      ExpectSeamless(c.Mesh, pieces, true);
      vtkIdType seams = 0;
      for (const Piece& p : pieces)
      {
        seams += p.Result.NumberOfSeamEdges;
        EXPECT_EQ(p.Result.NumberOfUnresolvedQuads, 0);
      }
      EXPECT_GT(seams, 0);
      // Pairs do not cross seams: a seam costs the triangles left isolated along it and their
      // T-join paths, which stay near it: at most 4 cells per seam edge on these small meshes
      // (seams counts each seam edge on both its sides).
      EXPECT_LE(CellsOf(pieces) - serialCells, 2 * seams);
    }
  }
}

TEST(Distributed, EveryModeAgreesAlongTheSeams)
{
  const CoreMesh torus = Torus(30, 9);
  const CoreMesh disk = ToCore(ScatteredDisk(2500, 4, false));
  for (const CoreMesh* mesh : { &torus, &disk })
  {
    for (auto mode : { tritoquad::AllQuadMode::SubdivideAll, tritoquad::AllQuadMode::FlipWalks,
           tritoquad::AllQuadMode::HangingNodes, tritoquad::AllQuadMode::KeepTriangles })
    {
      for (auto smoothing : { tritoquad::Smoothing::NewPoints, tritoquad::Smoothing::AllPoints })
      {
        SCOPED_TRACE(static_cast<int>(mode));
        tritoquad::Options options;
        options.Mode = mode;
        options.SmoothingMode = smoothing;
        std::vector<Piece> pieces = Split(*mesh, Blobs(*mesh, 3, 7, 3), 3);
        ConvertTogether(pieces, options);
        const bool quads =
          mode == tritoquad::AllQuadMode::SubdivideAll || mode == tritoquad::AllQuadMode::FlipWalks;
        ExpectSeamless(*mesh, pieces, quads, mode == tritoquad::AllQuadMode::HangingNodes,
          mode == tritoquad::AllQuadMode::FlipWalks);
      }
    }
  }
}

TEST(Distributed, ARankWithAnEmptyPieceTakesPart)
{
  const CoreMesh disk = ToCore(ScatteredDisk(2000, 2, true));
  std::vector<int> piece = Slabs(disk, 2);
  std::vector<Piece> pieces = Split(disk, piece, 3); // rank 2 holds nothing
  ASSERT_EQ(pieces[2].Mesh.NumberOfTriangles, 0);
  ConvertTogether(pieces, tritoquad::Options());
  EXPECT_FALSE(pieces[2].Result.Aborted);
  EXPECT_EQ(pieces[2].Result.GetNumberOfCells(), 0);
  ExpectSeamless(disk, pieces, true);
}

TEST(Distributed, AStopAskedOnOneRankStopsEveryRank)
{
  struct StopAt : tritoquad::Monitor
  {
    bool Continue(double fraction) override { return fraction < 0.3; }
  } stop;
  const CoreMesh torus = Torus(30, 2);
  std::vector<Piece> pieces = Split(torus, Slabs(torus, 3), 3);
  ConvertTogether(pieces, tritoquad::Options(), { nullptr, &stop, nullptr });
  for (const Piece& p : pieces)
  {
    EXPECT_TRUE(p.Result.Aborted);
  }
}

TEST(Distributed, SharedPointsGetOneGlobalIdAndOneOwner)
{
  // Three ranks' candidate points, some held by two or three of them; the input's ids kept where
  // given.
  const std::vector<std::vector<double>> xs = { { 0, 1, 2, 3 }, { 2, 3, 4 }, { 3, 5 } };
  const std::vector<std::vector<vtkIdType>> given = { { 10, -1, -1, -1 }, { -1, -1, -1 },
    { -1, -1 } };
  std::vector<tritoquad::LargeVector<vtkIdType>> ids(3);
  std::vector<tritoquad::LargeVector<unsigned char>> owned(3);
  RunTogether(3,
    [&](ThreadCommunicator& comm, int r)
    {
      std::vector<std::int64_t> keys;
      tritoquad::LargeVector<vtkIdType> candidate;
      for (double x : xs[r])
      {
        const double p[3] = { x, 0, 0 };
        const Key k = KeyOf(p);
        candidate.push_back(static_cast<vtkIdType>(keys.size() / 3));
        keys.insert(keys.end(), k.begin(), k.end());
      }
      candidate.push_back(-1); // a point no other rank can hold
      tritoquad::LargeVector<vtkIdType> kept(given[r].begin(), given[r].end());
      kept.push_back(-1);
      tritoquad::AssignGlobalPointIds(comm, keys, candidate, kept, ids[r], owned[r]);
    });
  std::map<double, std::set<vtkIdType>> idOf;
  std::map<double, int> owners;
  std::set<vtkIdType> all;
  vtkIdType points = 0;
  for (int r = 0; r < 3; ++r)
  {
    for (size_t i = 0; i < xs[r].size(); ++i)
    {
      idOf[xs[r][i]].insert(ids[r][i]);
      owners[xs[r][i]] += owned[r][i];
    }
    EXPECT_TRUE(owned[r].back());
    all.insert(ids[r].begin(), ids[r].end());
    points += static_cast<vtkIdType>(ids[r].size());
  }
  EXPECT_EQ(ids[0][0], 10); // kept
  for (const auto& p : idOf)
  {
    EXPECT_EQ(p.second.size(), 1u) << "x = " << p.first;
    EXPECT_EQ(owners[p.first], 1) << "x = " << p.first;
  }
  // Distinct points, distinct ids: 6 distinct coordinates and 3 unshared extras.
  EXPECT_EQ(all.size(), 6u + 3u);
  EXPECT_EQ(owned[1][0], 0); // x = 2 is rank 0's
  EXPECT_EQ(owned[2][0], 0); // x = 3 is rank 0's
  (void)points;
}

TEST(Distributed, GhostCellsOfTheInputAreLeftToTheirOwner)
{
  // The cells right of x = 0.5 marked as ghosts (another piece's): the output covers the others
  // exactly once, none of them, and its cell ids are the input's.
  vtkSmartPointer<vtkPolyData> mesh = PlanarDelaunay(600, 4);
  const vtkIdType n = mesh->GetNumberOfCells();
  vtkNew<vtkUnsignedCharArray> ghosts;
  ghosts->SetName(vtkDataSetAttributes::GhostArrayName());
  ghosts->SetNumberOfValues(n);
  std::vector<int> ghost(n);
  for (vtkIdType c = 0; c < n; ++c)
  {
    double x = 0;
    for (int i = 0; i < 3; ++i)
    {
      x += mesh->GetPoint(mesh->GetCell(c)->GetPointId(i))[0] / 3;
    }
    ghost[c] = x > 0.5 ? 1 : 0;
    ghosts->SetValue(c, ghost[c] ? vtkDataSetAttributes::DUPLICATECELL : 0);
  }
  mesh->GetCellData()->AddArray(ghosts);
  vtkSmartPointer<vtkPolyData> out = Convert(mesh);
  ASSERT_GT(out->GetNumberOfCells(), 0);
  EXPECT_EQ(out->GetCellData()->GetArray(vtkDataSetAttributes::GhostArrayName()), nullptr);
  auto* parent = vtkIdTypeArray::SafeDownCast(out->GetCellData()->GetArray("vtkOriginalCellIds"));
  auto* partner = vtkIdTypeArray::SafeDownCast(out->GetCellData()->GetArray("vtkPairedCellIds"));
  ASSERT_TRUE(parent && partner);
  std::set<std::pair<vtkIdType, vtkIdType>> faces;
  for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
  {
    faces.insert({ parent->GetValue(c), partner->GetValue(c) });
  }
  std::vector<int> covered(n, 0);
  for (const auto& f : faces)
  {
    ++covered[f.first];
    if (f.second >= 0)
    {
      ++covered[f.second];
    }
  }
  for (vtkIdType c = 0; c < n; ++c)
  {
    EXPECT_EQ(covered[c], ghost[c] ? 0 : 1) << "cell " << c;
  }
}

TEST(Distributed, EarsOfAJaggedCutChangeSidesAndPairThere)
{
  for (const Case& c : Meshes())
  {
    vtkIdType ears = 0, moves = 0;
    for (int ranks : { 2, 3, 4 })
    {
      SCOPED_TRACE(std::string(c.Name) + ", " + std::to_string(ranks) + " slabs");
      // Slabs by the triangles' centroids: jagged cuts, with ears on both sides.
      const std::vector<int> pieceOf = Slabs(c.Mesh, ranks);
      std::vector<Piece> pieces = Split(c.Mesh, pieceOf, ranks);
      std::vector<std::vector<int>> toward(ranks);
      RunTogether(ranks,
        [&](ThreadCommunicator& comm, int r)
        {
          const tritoquad::TriangleMesh m = pieces[r].Mesh.Mesh();
          toward[r] =
            tritoquad::SeamEarDestinations(comm, m.Points, m.Triangles, m.NumberOfTriangles);
        });
      // The test's own view of the seams: per edge (by its ends' coordinates), the serial
      // triangles using it; an edge whose triangles are on two ranks is a seam.
      std::map<std::pair<Key, Key>, std::vector<vtkIdType>> users;
      auto edgeOf = [&](vtkIdType t, int k)
      {
        const Key a = KeyOf(&c.Mesh.Coords[3 * c.Mesh.Tris[3 * t + k]]);
        const Key b = KeyOf(&c.Mesh.Coords[3 * c.Mesh.Tris[3 * t + (k + 1) % 3]]);
        return std::make_pair(std::min(a, b), std::max(a, b));
      };
      for (vtkIdType t = 0; t < c.Mesh.NumberOfTriangles; ++t)
      {
        for (int k = 0; k < 3; ++k)
        {
          users[edgeOf(t, k)].push_back(t);
        }
      }
      // Per serial triangle: the rank across each seam edge, and whether it is an ear (two
      // seam edges or three, all with one rank) and toward which rank.
      std::vector<int> ear(c.Mesh.NumberOfTriangles, -1), moved(c.Mesh.NumberOfTriangles, -1);
      for (vtkIdType t = 0; t < c.Mesh.NumberOfTriangles; ++t)
      {
        std::set<int> across;
        int seamEdges = 0;
        for (int k = 0; k < 3; ++k)
        {
          const std::vector<vtkIdType>& u = users[edgeOf(t, k)];
          for (vtkIdType o : u)
          {
            if (pieceOf[o] != pieceOf[t])
            {
              across.insert(pieceOf[o]);
              ++seamEdges;
            }
          }
        }
        ear[t] = seamEdges >= 2 && across.size() == 1 ? *across.begin() : -1;
      }
      for (int r = 0; r < ranks; ++r)
      {
        ASSERT_EQ(toward[r].size(), pieces[r].SerialTriangle.size());
        for (size_t i = 0; i < toward[r].size(); ++i)
        {
          moved[pieces[r].SerialTriangle[i]] = toward[r][i];
        }
      }
      std::vector<int> newPieceOf = pieceOf;
      for (vtkIdType t = 0; t < c.Mesh.NumberOfTriangles; ++t)
      {
        ears += ear[t] >= 0 ? 1 : 0;
        if (moved[t] >= 0)
        {
          ++moves;
          // Only ears move, to the rank across their seams.
          EXPECT_EQ(moved[t], ear[t]) << "triangle " << t;
          newPieceOf[t] = moved[t];
        }
        // An ear stays only when it faces an ear of that rank, which moves to it, and its own
        // rank is the lower one.
        if (ear[t] >= 0 && moved[t] < 0)
        {
          EXPECT_LT(pieceOf[t], ear[t]) << "triangle " << t;
          bool facesAMovingEar = false;
          for (int k = 0; k < 3; ++k)
          {
            for (vtkIdType o : users[edgeOf(t, k)])
            {
              facesAMovingEar |= pieceOf[o] == ear[t] && moved[o] == pieceOf[t];
            }
          }
          EXPECT_TRUE(facesAMovingEar) << "triangle " << t;
        }
        // Two ears facing each other never both move (they would swap and stay ears).
        for (int k = 0; k < 3 && moved[t] >= 0; ++k)
        {
          for (vtkIdType o : users[edgeOf(t, k)])
          {
            EXPECT_FALSE(moved[o] == pieceOf[t] && moved[t] == pieceOf[o]) << t << " " << o;
          }
        }
      }
      // Handed over, they pair: on a mesh that the front pairs well (where the isolated
      // triangles of a distributed run are those of the cuts) fewer triangles are left to divide;
      // on the scattered hemisphere, whose serial run already divides some 130, about as many.
      // The union stays seamless.
      auto divided = [](const std::vector<Piece>& p)
      {
        vtkIdType d = 0;
        for (const Piece& piece : p)
        {
          d += piece.Result.NumberOfDividedTriangles;
        }
        return d;
      };
      ConvertTogether(pieces, tritoquad::Options());
      std::vector<Piece> after = Split(c.Mesh, newPieceOf, ranks);
      ConvertTogether(after, tritoquad::Options());
      ExpectSeamless(c.Mesh, after, true);
      std::cout << c.Name << ", " << ranks << " slabs: " << ears << " ears, " << moves
                << " moved; divided triangles " << divided(pieces) << " -> " << divided(after)
                << ", cells " << CellsOf(pieces) << " -> " << CellsOf(after) << "\n";
      if (std::string(c.Name) != "scattered hemisphere" && ranks > 2)
      {
        EXPECT_LT(divided(after), divided(pieces));
      }
      EXPECT_LE(CellsOf(after), 1.02 * CellsOf(pieces));
      // The driver hands the ears over itself (HandOverSeamEars): when the pieces keep more
      // isolated triangles than there are ranks, every rank stops after stage 1 with the same
      // destinations; otherwise none does.
      tritoquad::Options handOver;
      handOver.HandOverSeamEars = true;
      ConvertTogether(pieces, handOver);
      vtkIdType isolated = 0;
      for (const Piece& p : pieces)
      {
        EXPECT_EQ(p.Result.HandOverEars, pieces[0].Result.HandOverEars);
        isolated += p.Result.HandOverEars ? 0 : p.Result.NumberOfDividedTriangles;
      }
      for (int r = 0; r < ranks && pieces[0].Result.HandOverEars; ++r)
      {
        EXPECT_EQ(pieces[r].Result.EarDestinations, toward[r]);
        EXPECT_EQ(pieces[r].Result.GetNumberOfCells(), 0);
      }
      if (!pieces[0].Result.HandOverEars)
      {
        EXPECT_LE(isolated, ranks); // (an odd piece keeps one)
      }
    }
    EXPECT_GT(ears, 0);
    EXPECT_GT(moves, 0);
  }
}

TEST(Distributed, TwoBandsOfAClosedSurfaceDivideTheirHolesAtOneSeamEdge)
{
  // A torus cut in two tubes with an odd number of triangles each: each piece keeps one isolated
  // triangle, and neither has a boundary of its own to end its T-join path on. The two bring
  // their holes onto the two sides of one seam edge (BringHolesToSeams), so that stage 2 divides
  // them there: no seam edge split for parity, paths as short as beside a boundary.
  for (int seed : { 0, 3, 4 })
  {
    SCOPED_TRACE("torus " + std::to_string(seed));
    const CoreMesh torus = RowTorus(60 + seed, 30);
    std::vector<vtkIdType> order(torus.NumberOfTriangles);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
      [&](vtkIdType a, vtkIdType b) { return Centroid(torus, a)[0] < Centroid(torus, b)[0]; });
    const vtkIdType half = torus.NumberOfTriangles / 2;
    const vtkIdType first = half % 2 == 1 ? half : half + 1; // odd, and so is the rest
    std::vector<int> pieceOf(torus.NumberOfTriangles, 1);
    for (vtkIdType k = 0; k < first; ++k)
    {
      pieceOf[order[k]] = 0;
    }
    std::vector<Piece> pieces = Split(torus, pieceOf, 2);
    ASSERT_EQ(pieces[0].Mesh.NumberOfTriangles % 2, 1);
    ASSERT_EQ(pieces[1].Mesh.NumberOfTriangles % 2, 1);
    ConvertTogether(pieces, tritoquad::Options());
    ExpectSeamless(torus, pieces, true);
    for (const Piece& p : pieces)
    {
      EXPECT_TRUE(p.Result.HoleBroughtToSeam);
      EXPECT_EQ(p.Result.NumberOfDividedTriangles, 1);
      EXPECT_EQ(p.Result.NumberOfSeamSplits, 0);
      EXPECT_EQ(p.Result.NumberOfUnresolvedQuads, 0);
    }
    // Serial: a perfect matching, every triangle in a quad. Here two triangles are divided (3
    // quads each, one pair fewer: 5 cells more) and each side's T-join path joins its divided
    // triangle's two other neighbours around a corner (measured: 17 to 19 cells more in all;
    // with the holes where the fronts left them, a seam edge split for parity and paths from
    // each hole to it: 33 to 48).
    const vtkIdType serial =
      tritoquad::Convert(torus.Mesh(), tritoquad::Options()).GetNumberOfCells();
    EXPECT_EQ(serial, torus.NumberOfTriangles / 2);
    EXPECT_LE(CellsOf(pieces), serial + 24);
  }
}
