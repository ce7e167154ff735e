#include "tqSeams.h"

#include "tqLeftoverRepair.h" // HoleMover, RepairGeometry
#include "tqQuadFaces.h"      // QuadFaces
#include "tqQuadTemplates.h"  // HasOddSplitSides

#include "vtkMath.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <numeric>

namespace tritoquad
{
namespace
{
using EdgeKey = std::array<std::int64_t, 6>;

// The key of the edge from a to b: both ends' keys, the smaller first, so that the two sides of
// a seam (which run it in opposite directions) give the same key.
EdgeKey KeyOf(const double* points, vtkIdType a, vtkIdType b)
{
  std::array<std::int64_t, 3> ka, kb;
  PointKey(points + 3 * a, ka.data());
  PointKey(points + 3 * b, kb.data());
  if (kb < ka)
  {
    std::swap(ka, kb);
  }
  return { ka[0], ka[1], ka[2], kb[0], kb[1], kb[2] };
}

EdgeKey KeyAt(const std::vector<std::int64_t>& keys, vtkIdType i)
{
  EdgeKey k;
  std::copy(keys.begin() + 6 * i, keys.begin() + 6 * i + 6, k.begin());
  return k;
}

// The seam edges of this side as (edge id, seam) pairs, in edge order.
std::vector<std::pair<vtkIdType, std::int32_t>> SeamEdgeList(const SeamEdges& seams)
{
  std::vector<std::pair<vtkIdType, std::int32_t>> list;
  const LargeVector<std::int32_t>& seamOf = *seams.SeamOf;
  for (vtkIdType e = 0; e < static_cast<vtkIdType>(seamOf.size()); ++e)
  {
    if (seamOf[e] >= 0)
    {
      list.emplace_back(e, seamOf[e]);
    }
  }
  return list;
}

// Every rank's keys (width int64 each), gathered in rank order and sorted (ties by position, so
// that every rank sees the same order): the runs of equal keys, and which rank gave each entry.
struct GatheredKeys
{
  GatheredKeys(Communicator& comm, const std::vector<std::int64_t>& mine, int width)
    : Width(width)
  {
    std::vector<std::int64_t> counts;
    comm.AllGather(mine, this->All, counts);
    const vtkIdType total = static_cast<vtkIdType>(this->All.size()) / width;
    this->RankOf.reserve(total);
    for (size_t r = 0; r < counts.size(); ++r)
    {
      this->First += static_cast<int>(r) < comm.GetRank() ? counts[r] / width : 0;
      this->RankOf.insert(this->RankOf.end(), static_cast<size_t>(counts[r] / width), int(r));
    }
    this->Order.resize(total);
    std::iota(this->Order.begin(), this->Order.end(), 0);
    std::sort(this->Order.begin(), this->Order.end(),
      [this](vtkIdType x, vtkIdType y)
      { return this->Less(x, y) || (!this->Less(y, x) && x < y); });
  }
  bool Less(vtkIdType x, vtkIdType y) const
  {
    return std::lexicographical_compare(this->All.begin() + this->Width * x,
      this->All.begin() + this->Width * (x + 1), this->All.begin() + this->Width * y,
      this->All.begin() + this->Width * (y + 1));
  }
  /// visit(i, j, otherRank) for each run Order[i..j) of equal keys; otherRank: given by two
  /// ranks or more.
  template <typename Visit>
  void ForEachRun(Visit&& visit) const
  {
    const vtkIdType total = static_cast<vtkIdType>(this->Order.size());
    for (vtkIdType i = 0; i < total;)
    {
      vtkIdType j = i + 1;
      bool otherRank = false;
      while (j < total && !this->Less(this->Order[i], this->Order[j]))
      {
        otherRank |= this->RankOf[this->Order[j]] != this->RankOf[this->Order[i]];
        ++j;
      }
      visit(i, j, otherRank);
      i = j;
    }
  }

  const int Width;
  std::vector<std::int64_t> All;
  std::vector<int> RankOf;
  std::vector<vtkIdType> Order;
  vtkIdType First = 0; // this rank's first entry in All
};
} // namespace

//------------------------------------------------------------------------------
bool Communicator::AnyRank(bool flag)
{
  std::vector<std::int64_t> value(1, flag ? 1 : 0);
  this->AllSum(value);
  return value[0] > 0;
}

//------------------------------------------------------------------------------
void PointKey(const double x[3], std::int64_t key[3])
{
  for (int k = 0; k < 3; ++k)
  {
    const double v = x[k] == 0.0 ? 0.0 : x[k]; // -0 and +0 are the same point
    std::memcpy(key + k, &v, sizeof(double));
  }
}

//------------------------------------------------------------------------------
void PieceSeams::Identify(const double* points, const vtkIdType* tris, const MeshTopology& topology)
{
  // This piece's boundary half-edges, by key.
  std::vector<std::int64_t> mine;
  this->BoundaryEnds.clear();
  const vtkIdType numberOfHalfEdges = 3 * topology.NumberOfTriangles;
  for (vtkIdType h = 0; h < numberOfHalfEdges; ++h)
  {
    if (topology.Twin[h] < 0)
    {
      const vtkIdType a = HalfEdgeStart(tris, h), b = HalfEdgeEnd(tris, h);
      const EdgeKey key = KeyOf(points, a, b);
      mine.insert(mine.end(), key.begin(), key.end());
      this->BoundaryEnds.push_back(a);
      this->BoundaryEnds.push_back(b);
    }
  }
  std::sort(this->BoundaryEnds.begin(), this->BoundaryEnds.end());
  this->BoundaryEnds.erase(
    std::unique(this->BoundaryEnds.begin(), this->BoundaryEnds.end()), this->BoundaryEnds.end());

  // Every piece's, in the same order on every rank: the keys given more than once by different
  // ranks are the seams.
  const GatheredKeys gathered(this->Comm, mine, 6);
  const int rank = this->Comm.GetRank();
  this->Keys.clear();
  this->Sides.clear();
  this->TwoRanks.clear();
  this->OtherRank.clear();
  this->LocalSeams = this->LocalCoincident = 0;
  gathered.ForEachRun(
    [&](vtkIdType i, vtkIdType j, bool otherRank)
    {
      vtkIdType here = 0; // this piece's entries in the run
      for (vtkIdType k = i; k < j; ++k)
      {
        here += gathered.RankOf[gathered.Order[k]] == rank ? 1 : 0;
      }
      if (otherRank)
      {
        const vtkIdType at = 6 * gathered.Order[i];
        this->Keys.insert(
          this->Keys.end(), gathered.All.begin() + at, gathered.All.begin() + at + 6);
        this->Sides.push_back(static_cast<int>(j - i));
        this->TwoRanks.push_back(j - i == 2 ? 1 : 0);
        int other = -1;
        for (vtkIdType k = i; k < j && other < 0; ++k)
        {
          const int r = gathered.RankOf[gathered.Order[k]];
          other = r != rank ? r : -1;
        }
        this->OtherRank.push_back(other);
        this->LocalSeams += here;
      }
      else if (here >= 2)
      {
        ++this->LocalCoincident; // this piece's own boundary, twice: duplicated points
      }
    });
}

//------------------------------------------------------------------------------
vtkIdType PieceSeams::Find(const std::array<std::int64_t, 6>& key) const
{
  const vtkIdType seams = this->GetNumberOfSeams();
  vtkIdType low = 0, high = seams;
  while (low < high) // the first seam not below key
  {
    const vtkIdType mid = (low + high) / 2;
    if (KeyAt(this->Keys, mid) < key)
    {
      low = mid + 1;
    }
    else
    {
      high = mid;
    }
  }
  return low < seams && KeyAt(this->Keys, low) == key ? low : -1;
}

//------------------------------------------------------------------------------
vtkIdType PieceSeams::SeamOf(const double* points, vtkIdType a, vtkIdType b) const
{
  return this->Find(KeyOf(points, a, b));
}

//------------------------------------------------------------------------------
std::vector<vtkIdType> PieceSeams::GetSeamPoints(
  const double* points, const vtkIdType* tris, const MeshTopology& topology) const
{
  std::vector<vtkIdType> ends;
  if (this->LocalSeams == 0)
  {
    return ends;
  }
  const vtkIdType halfEdges = 3 * topology.NumberOfTriangles;
  for (vtkIdType h = 0; h < halfEdges; ++h)
  {
    if (topology.Twin[h] < 0)
    {
      const vtkIdType a = HalfEdgeStart(tris, h), b = HalfEdgeEnd(tris, h);
      if (this->SeamOf(points, a, b) >= 0)
      {
        ends.push_back(a);
        ends.push_back(b);
      }
    }
  }
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
  return ends;
}

//------------------------------------------------------------------------------
std::vector<int> SeamEarDestinations(
  Communicator& comm, const double* points, const vtkIdType* tris, vtkIdType numberOfTriangles)
{
  // The piece's seams (the twins are enough).
  MeshTopology topology;
  BuildMeshTopology(tris, numberOfTriangles, topology, false);
  PieceSeams seams(comm);
  seams.Identify(points, tris, topology);
  return SeamEarDestinations(seams, points, tris, topology);
}

//------------------------------------------------------------------------------
std::vector<int> SeamEarDestinations(const PieceSeams& seams, const double* points,
  const vtkIdType* tris, const MeshTopology& topology)
{
  Communicator& comm = seams.GetCommunicator();
  const int rank = comm.GetRank();
  const vtkIdType numberOfTriangles = topology.NumberOfTriangles;

  // The ears: triangles whose seam edges, two or three, are all with one other rank. Their seam
  // edges are gathered, so that each side knows the ears facing it.
  std::vector<int> toward(numberOfTriangles, -1);
  std::vector<std::int64_t> earSeams;
  auto forEachSeamEdge = [&](vtkIdType t, auto&& visit)
  {
    for (vtkIdType h = 3 * t; h < 3 * t + 3; ++h)
    {
      if (topology.Twin[h] < 0)
      {
        const vtkIdType seam = seams.SeamOf(points, HalfEdgeStart(tris, h), HalfEdgeEnd(tris, h));
        if (seam >= 0)
        {
          visit(seam);
        }
      }
    }
  };
  for (vtkIdType t = 0; t < numberOfTriangles && seams.GetNumberOfSeams() > 0; ++t)
  {
    if ((topology.Twin[3 * t] < 0) + (topology.Twin[3 * t + 1] < 0) +
        (topology.Twin[3 * t + 2] < 0) <
      2)
    {
      continue; // (two inner edges: no ear)
    }
    int other = -1, count = 0;
    bool ear = true;
    forEachSeamEdge(t,
      [&](vtkIdType seam)
      {
        const int r = seams.GetOtherRank(seam);
        ear = ear && r >= 0 && (other < 0 || r == other);
        other = r;
        ++count;
      });
    if (ear && count >= 2)
    {
      toward[t] = other;
      forEachSeamEdge(t, [&](vtkIdType seam) { earSeams.push_back(seam); });
    }
  }
  std::vector<std::int64_t> all, counts;
  comm.AllGather(earSeams, all, counts);

  // An ear facing an ear of its destination across a seam stays if its rank is the lower.
  std::vector<std::pair<std::int64_t, int>> facing; // (seam, rank of the ear on it)
  for (size_t r = 0, at = 0; r < counts.size(); at += static_cast<size_t>(counts[r]), ++r)
  {
    for (size_t k = at; k < at + static_cast<size_t>(counts[r]); ++k)
    {
      facing.emplace_back(all[k], static_cast<int>(r));
    }
  }
  std::sort(facing.begin(), facing.end());
  for (vtkIdType t = 0; t < numberOfTriangles; ++t)
  {
    if (toward[t] >= 0 && rank < toward[t])
    {
      bool faced = false;
      forEachSeamEdge(t,
        [&](vtkIdType seam)
        {
          faced = faced ||
            std::binary_search(facing.begin(), facing.end(),
              std::make_pair(static_cast<std::int64_t>(seam), toward[t]));
        });
      toward[t] = faced ? -1 : toward[t];
    }
  }
  return toward;
}

//------------------------------------------------------------------------------
vtkIdType CountIsolated(Communicator& comm, const LargeVector<vtkIdType>& mate,
  const LargeVector<unsigned char>& pairable)
{
  vtkIdType isolated = 0;
  for (size_t t = 0; t < mate.size(); ++t)
  {
    isolated += mate[t] < 0 && pairable[t] ? 1 : 0;
  }
  std::vector<std::int64_t> total(1, isolated);
  comm.AllSum(total);
  return static_cast<vtkIdType>(total[0]);
}

//------------------------------------------------------------------------------
namespace
{
// A coordinate of a point key (PointKey).
double FromBits(std::int64_t b)
{
  double x;
  std::memcpy(&x, &b, sizeof(x));
  return x;
}
// How many of the seam triangles the two sides' trees reach outer before they agree on one: the
// triangles of a seam edge need not both be outer (where the mesh's triangles fall into two
// classes, half of each side's are), and the two trees come to the seam from either side.
constexpr std::size_t SeamHoleCandidates = 32;
} // namespace

bool BringHolesToSeams(const PieceSeams& seams, const double* points, const vtkIdType* tris,
  const MeshTopology& topology, const LargeVector<unsigned char>* admissible,
  LargeVector<vtkIdType>& mate, const RepairGeometry& geometry)
{
  Communicator& comm = seams.GetCommunicator();
  const int rank = comm.GetRank();
  const vtkIdType n = topology.NumberOfTriangles;
  // (1) Whether this piece takes part: its boundary is all manifold seams, and one hole is left.
  // Its record: taking part, the hole's first point, the ranks across its seams.
  vtkIdType hole = -1;
  if (admissible && n > 0 && topology.NumberOfNonManifoldEdges == 0 &&
    topology.NumberOfBoundaryEdges > 0 &&
    seams.GetNumberOfLocalSeams() == topology.NumberOfBoundaryEdges &&
    seams.GetNumberOfCoincidentBoundaryEdges() == 0)
  {
    vtkIdType holes = 0;
    for (vtkIdType t = 0; t < n && holes < 2; ++t)
    {
      if (mate[t] < 0 && (*admissible)[t] != 0)
      {
        hole = holes++ == 0 ? t : hole;
      }
    }
    hole = holes == 1 ? hole : -1;
  }
  // Per boundary half-edge: its seam and the rank across (manifold seams only).
  std::vector<std::pair<vtkIdType, vtkIdType>> seamSides; // (half-edge, seam)
  std::vector<int> across;
  if (hole >= 0)
  {
    for (vtkIdType h = 0; h < 3 * n; ++h)
    {
      if (topology.Twin[h] < 0)
      {
        const vtkIdType s = seams.SeamOf(points, HalfEdgeStart(tris, h), HalfEdgeEnd(tris, h));
        const int other = s >= 0 ? seams.GetOtherRank(s) : -1;
        if (other >= 0)
        {
          seamSides.emplace_back(h, s);
          across.push_back(other);
        }
      }
    }
    std::sort(across.begin(), across.end());
    across.erase(std::unique(across.begin(), across.end()), across.end());
  }
  std::vector<std::int64_t> record(1, hole >= 0 ? 1 : 0);
  if (hole >= 0)
  {
    record.resize(4);
    PointKey(points + 3 * tris[3 * hole], &record[1]);
    record.insert(record.end(), across.begin(), across.end());
  }
  std::vector<std::int64_t> all, counts;
  comm.AllGather(record, all, counts);

  // (2) The pairs of pieces that move their holes, the same on every rank: each piece taking
  // part, in rank order, with the lowest-ranked piece across its seams that takes part and has
  // no partner yet.
  const int size = comm.GetSize();
  std::vector<std::size_t> start(size + 1, 0);
  for (int r = 0; r < size; ++r)
  {
    start[r + 1] = start[r] + static_cast<std::size_t>(counts[r]);
  }
  auto takesPart = [&](int r) { return counts[r] > 0 && all[start[r]] == 1; };
  auto holeOf = [&](int r, double x[3])
  {
    for (int c = 0; c < 3; ++c)
    {
      x[c] = FromBits(all[start[r] + 1 + c]);
    }
  };
  std::vector<int> partner(size, -1);
  for (int r = 0; r < size; ++r)
  {
    for (std::size_t k = start[r] + 4; takesPart(r) && partner[r] < 0 && k < start[r + 1]; ++k)
    {
      const int q = static_cast<int>(all[k]);
      if (q > r && takesPart(q) && partner[q] < 0)
      {
        partner[r] = q;
        partner[q] = r;
      }
    }
  }
  const int other = hole >= 0 ? partner[rank] : -1;

  // (3) Where to grow towards: the seam edge between the two whose midpoint is nearest both
  // holes (the sum of the distances, the lower rank's first: the same bits on both sides), and
  // the candidates: this piece's triangles on the seams with the other.
  auto midpointOf = [&](vtkIdType h, double mid[3])
  {
    const double* a = points + 3 * HalfEdgeStart(tris, h);
    const double* b = points + 3 * HalfEdgeEnd(tris, h);
    for (int c = 0; c < 3; ++c)
    {
      mid[c] = 0.5 * (a[c] + b[c]);
    }
  };
  std::vector<vtkIdType> candidates;
  double target[3] = { 0.0, 0.0, 0.0 };
  if (other >= 0)
  {
    double low[3], high[3];
    holeOf(std::min(rank, other), low);
    holeOf(std::max(rank, other), high);
    double best = 0.0;
    vtkIdType bestSeam = -1;
    for (const auto& side : seamSides)
    {
      if (seams.GetOtherRank(side.second) != other)
      {
        continue;
      }
      double mid[3];
      midpointOf(side.first, mid);
      const double d = std::sqrt(vtkMath::Distance2BetweenPoints(mid, low)) +
        std::sqrt(vtkMath::Distance2BetweenPoints(mid, high));
      if (bestSeam < 0 || d < best || (d == best && side.second < bestSeam))
      {
        best = d;
        bestSeam = side.second;
        std::copy(mid, mid + 3, target);
      }
      // Only a triangle with one seam edge: dividing one with two would split a second seam
      // edge, whose quad on the other side would be odd with no odd partner near it.
      const vtkIdType t = TriangleOf(side.first);
      int boundarySides = 0;
      for (vtkIdType h = 3 * t; h < 3 * t + 3; ++h)
      {
        boundarySides += topology.Twin[h] < 0 ? 1 : 0;
      }
      if (boundarySides == 1)
      {
        candidates.push_back(t);
      }
    }
  }

  // (4) Each side's tree reaches some of its seam triangles as outer (those it can give its hole
  // to); the two agree on a seam edge whose two triangles both are: of those, the one the two
  // reached soonest in all (the sum of its places in the two lists; the lower seam number on a
  // tie). Exchanged as each side's list of seam numbers in the order its tree reached them,
  // after whether the tree was grown to its end.
  auto seamOf = [&](vtkIdType t) -> std::int64_t
  {
    for (vtkIdType h = 3 * t; h < 3 * t + 3; ++h)
    {
      auto it =
        std::lower_bound(seamSides.begin(), seamSides.end(), std::make_pair(h, vtkIdType(-1)));
      if (it != seamSides.end() && it->first == h)
      {
        return it->second;
      }
    }
    return -1;
  };
  // The other's record of an exchange every rank takes part in (empty without a partner).
  auto exchange = [&](const std::vector<std::int64_t>& mine)
  {
    std::vector<std::int64_t> every, lengths;
    comm.AllGather(mine, every, lengths);
    std::vector<std::int64_t> theirs;
    if (other >= 0)
    {
      std::size_t from = 0;
      for (int r = 0; r < other; ++r)
      {
        from += static_cast<std::size_t>(lengths[r]);
      }
      theirs.assign(every.begin() + from, every.begin() + from + lengths[other]);
    }
    return theirs;
  };
  std::unique_ptr<HoleMover> mover;
  std::vector<std::int64_t> mine(1, 0); // exhausted, then the seams reached
  std::vector<vtkIdType> reached;       // the triangles of those seams
  if (other >= 0)
  {
    mover.reset(new HoleMover(topology, *admissible, mate, geometry));
    reached = mover->Grow(hole, candidates, target, SeamHoleCandidates, n);
    mine[0] = mover->Exhausted() ? 1 : 0;
    for (const vtkIdType t : reached)
    {
      mine.push_back(seamOf(t));
    }
  }
  const std::vector<std::int64_t> theirs = exchange(mine);
  vtkIdType agreed = -1; // this side's triangle of the edge the two agree on
  std::size_t bestScore = 0;
  for (std::size_t i = 1; i < mine.size() && !theirs.empty(); ++i)
  {
    for (std::size_t j = 1; j < theirs.size(); ++j)
    {
      if (theirs[j] == mine[i] &&
        (agreed < 0 || i + j < bestScore || (i + j == bestScore && mine[i] < seamOf(agreed))))
      {
        bestScore = i + j;
        agreed = reached[i - 1];
      }
    }
  }
  // (5) No edge in common: one side keeps its tree (one grown to its end, whose hole can go
  // nowhere else; else the shorter list's, else the lower rank's) and the other grows a new one
  // towards the keeper's seam edges, until one of its own triangles there is outer.
  const bool haveLists = mine.size() > 1 && theirs.size() > 1;
  const bool keeper = agreed < 0 && haveLists &&
    (mine[0] != theirs[0]
        ? mine[0] == 1
        : (mine.size() != theirs.size() ? mine.size() < theirs.size() : rank < other));
  std::vector<std::int64_t> second;
  if (agreed < 0 && haveLists && !keeper)
  {
    std::vector<vtkIdType> across; // this side's triangles of the keeper's seam edges
    double toward[3] = { target[0], target[1], target[2] };
    for (const auto& side : seamSides)
    {
      const vtkIdType t = TriangleOf(side.first);
      if (std::find(theirs.begin() + 1, theirs.end(), side.second) != theirs.end() &&
        std::binary_search(candidates.begin(), candidates.end(), t))
      {
        across.push_back(t);
        if (side.second == theirs[1]) // towards the keeper's first (nearest its hole)
        {
          midpointOf(side.first, toward);
        }
      }
    }
    std::sort(across.begin(), across.end());
    const std::vector<vtkIdType> found = mover->Grow(hole, across, toward, 1, n);
    if (!found.empty())
    {
      agreed = found[0];
      second.push_back(seamOf(agreed));
    }
  }
  const std::vector<std::int64_t> answer = exchange(second);
  if (keeper && !answer.empty())
  {
    for (std::size_t i = 1; i < mine.size(); ++i)
    {
      agreed = mine[i] == answer[0] ? reached[i - 1] : agreed;
    }
  }
  return agreed >= 0 && mover && mover->GiveHoleTo(agreed);
}

//------------------------------------------------------------------------------
LargeVector<std::int32_t> PieceSeams::MapEdges(
  const double* points, const vtkIdType* tris, const MeshTopology& topology) const
{
  LargeVector<std::int32_t> seamOf(topology.GetNumberOfEdges(), -1);
  const vtkIdType seams = this->GetNumberOfSeams();
  if (seams == 0)
  {
    return seamOf;
  }
  const vtkIdType numberOfHalfEdges = 3 * topology.NumberOfTriangles;
  for (vtkIdType h = 0; h < numberOfHalfEdges; ++h)
  {
    if (topology.Twin[h] >= 0)
    {
      continue;
    }
    const vtkIdType seam = this->Find(KeyOf(points, HalfEdgeStart(tris, h), HalfEdgeEnd(tris, h)));
    if (seam >= 0)
    {
      seamOf[topology.EdgeOf[h]] = static_cast<std::int32_t>(seam);
    }
  }
  return seamOf;
}

//------------------------------------------------------------------------------
void ShareSeamSplits(const SeamEdges& seams, std::vector<unsigned char>& split)
{
  const auto list = SeamEdgeList(seams);
  std::vector<std::int64_t> flags(seams.Seams->GetNumberOfSeams(), 0);
  for (const auto& es : list)
  {
    flags[es.second] |= split[es.first];
  }
  seams.Seams->GetCommunicator().AllSum(flags);
  for (const auto& es : list)
  {
    split[es.first] = flags[es.second] > 0 ? 1 : split[es.first];
  }
}

//------------------------------------------------------------------------------
vtkIdType EvenSeamParity(const SeamEdges& seams, const QuadFaces& faces,
  std::vector<unsigned char>& split, const std::vector<vtkIdType>* candidates)
{
  Communicator& comm = seams.Seams->GetCommunicator();
  const MeshTopology& topology = faces.GetTopology();
  const LargeVector<std::int32_t>& seamOf = *seams.SeamOf;
  const vtkIdType n = topology.NumberOfTriangles;

  // (1) The groups of quads a T-join path can go through (joined by manifold edges), each with
  // the parity of its odd quads and whether it has a boundary edge of its own to end a path on,
  // numbered in the order of their lowest quad; per quad its group. Found by a union-find over
  // the quads in id order whose links all point to a lower id, so that one more pass in that
  // order numbers them (a flood from each quad not in a group yet, whose order jumps around the
  // mesh, took 0.024-0.028 s on each half of Gmsh's million-triangle torus). (A half-edge with a
  // twin is on a manifold edge: only the others are read further.)
  auto isQuadFace = [&faces](vtkIdType t) { return faces.IsQuad(t) && faces.FaceOf(t) == t; };
  LargeVector<std::int32_t> group; // (triangle ids fit 32 bits: MaximumNumberOfTriangles)
  AssignLarge<std::int32_t>(group, n, -1);
  std::vector<std::int64_t> state;    // per group: bit 0 odd, bit 1 has its own boundary
  std::vector<std::int32_t> oddQuads; // the quads with an odd number of split sides
  {
    auto root = [&group](std::int32_t x)
    {
      while (group[x] != x)
      {
        x = group[x] = group[group[x]];
      }
      return x;
    };
    std::vector<std::int32_t> ownBoundary; // quads with a boundary edge of their own
    for (vtkIdType f = 0; f < n; ++f)
    {
      if (faces.MateOf(f) < f)
      {
        continue; // no quad, or not its lower triangle
      }
      // f's root as it is linked (to a lower one, or a higher one linked to it).
      std::int32_t rf = static_cast<std::int32_t>(f);
      group[f] = rf;
      vtkIdType sides[4];
      faces.Sides(f, sides);
      for (vtkIdType h : sides)
      {
        const vtkIdType q = faces.QuadFaceAcross(h);
        if (q >= 0 && q < f)
        {
          const std::int32_t rq = root(static_cast<std::int32_t>(q));
          group[std::max(rf, rq)] = std::min(rf, rq);
          rf = std::min(rf, rq);
        }
        else if (topology.Twin[h] < 0 && topology.GetNumberOfUses(topology.EdgeOf[h]) == 1 &&
          seamOf[topology.EdgeOf[h]] < 0)
        {
          ownBoundary.push_back(static_cast<std::int32_t>(f));
        }
      }
    }
    // (A quad's link is to a lower quad, numbered before it.)
    std::int32_t groups = 0;
    for (vtkIdType f = 0; f < n; ++f)
    {
      if (isQuadFace(f))
      {
        group[f] = group[f] == f ? groups++ : group[group[f]];
      }
    }
    state.assign(groups, 0);
    for (const std::int32_t f : ownBoundary)
    {
      state[group[f]] |= 2;
    }
    // The odd quads: among the candidates when given (see MakeSplitSidesEven), else every quad.
    auto lookAt = [&](vtkIdType f)
    {
      if (isQuadFace(f) && HasOddSplitSides(faces.SplitMask(f, split)))
      {
        oddQuads.push_back(static_cast<std::int32_t>(f));
      }
    };
    if (candidates)
    {
      std::for_each(candidates->begin(), candidates->end(), lookAt);
    }
    else
    {
      for (vtkIdType f = 0; f < n; ++f)
      {
        lookAt(f);
      }
    }
    std::sort(oddQuads.begin(), oddQuads.end());
    oddQuads.erase(std::unique(oddQuads.begin(), oddQuads.end()), oddQuads.end());
    for (const std::int32_t f : oddQuads)
    {
      state[group[f]] ^= 1;
    }
  }
  std::vector<std::int64_t> states, groupCounts;
  comm.AllGather(state, states, groupCounts);
  std::int64_t offset = 0;
  for (int r = 0; r < comm.GetRank(); ++r)
  {
    offset += groupCounts[r];
  }

  // (2) The seam edges a split can cross: manifold seams, unsplit, with a quad on this side; as
  // (seam, group, distance) over all ranks. The distance (in quads, from the nearest odd quad of
  // this side, by a breadth-first pass over the quads of the odd groups) makes the split land
  // near the odd quads whose parity it fixes, so that their T-join paths stay short.
  // (Only the odd groups without a boundary of their own need it: the others end a path there.)
  LargeVector<std::int32_t> distance;
  LargeVector<std::int32_t> via; // per quad reached: its side toward the quad it was reached from
  bool anyOdd = false;
  for (std::int64_t s : state)
  {
    anyOdd |= (s & 3) == 1;
  }
  if (anyOdd)
  {
    distance.assign(n, -1);
    via.assign(n, -1);
    LargeVector<vtkIdType> queue;
    for (const vtkIdType f : oddQuads)
    {
      if ((state[group[f]] & 3) == 1)
      {
        distance[f] = 0;
        queue.push_back(f);
      }
    }
    // A group's search stops a few quads beyond the first seam edge it reaches: the splits
    // are chosen among the seam edges nearest its odd quads.
    constexpr std::int32_t Beyond = 8;
    std::vector<std::int32_t> seamAt(state.size(), -1);
    for (size_t k = 0; k < queue.size(); ++k)
    {
      vtkIdType sides[4];
      faces.Sides(queue[k], sides);
      std::int32_t& reached = seamAt[group[queue[k]]];
      for (vtkIdType h : sides)
      {
        reached = reached < 0 && topology.Twin[h] < 0 && seamOf[topology.EdgeOf[h]] >= 0
          ? distance[queue[k]]
          : reached;
      }
      if (reached >= 0 && distance[queue[k]] > reached + Beyond)
      {
        continue;
      }
      for (vtkIdType h : sides)
      {
        const vtkIdType g = faces.QuadFaceAcross(h);
        if (g >= 0 && distance[g] < 0)
        {
          distance[g] = distance[queue[k]] + 1;
          via[g] = topology.Twin[h];
          queue.push_back(g);
        }
      }
    }
  }
  std::vector<std::int64_t> mine, ends, endCounts;
  for (vtkIdType h = 0; h < 3 * n; ++h)
  {
    if (topology.Twin[h] >= 0)
    {
      continue; // (a seam edge is on this piece's boundary)
    }
    const vtkIdType e = topology.EdgeOf[h];
    if (seamOf[e] >= 0 && seams.Seams->IsManifold(seamOf[e]) && !split[e] &&
      topology.GetNumberOfUses(e) == 1 && faces.IsQuad(TriangleOf(h)))
    {
      const vtkIdType f = faces.FaceOf(TriangleOf(h));
      mine.push_back(seamOf[e]);
      mine.push_back(offset + group[f]);
      mine.push_back(distance.empty() ? 0 : distance[f] < 0 ? VTK_INT_MAX : distance[f]);
    }
  }
  comm.AllGather(mine, ends, endCounts);

  // (3) The T-join on the graph of groups (the same on every rank): breadth-first trees grown
  // from the groups with a boundary of their own, then from the others; walking each tree from
  // its leaves, an odd group is joined to its parent by splitting the seam edge between them.
  const vtkIdType numberOfGroups = static_cast<vtkIdType>(states.size());
  // The links between groups: for each pair of groups, its seam edge of least distance.
  std::vector<std::array<std::int64_t, 4>> links; // (group, group, distance, seam)
  {
    std::vector<std::array<std::int64_t, 3>> bySeam;
    for (size_t k = 0; k < ends.size(); k += 3)
    {
      bySeam.push_back({ ends[k], ends[k + 1], ends[k + 2] });
    }
    std::sort(bySeam.begin(), bySeam.end());
    for (size_t k = 0; k + 1 < bySeam.size(); ++k)
    {
      if (bySeam[k][0] == bySeam[k + 1][0])
      {
        const std::int64_t a = bySeam[k][1], b = bySeam[k + 1][1];
        links.push_back(
          { std::min(a, b), std::max(a, b), bySeam[k][2] + bySeam[k + 1][2], bySeam[k][0] });
        ++k;
      }
    }
    std::sort(links.begin(), links.end());
    links.erase(std::unique(links.begin(), links.end(),
                  [](const std::array<std::int64_t, 4>& x, const std::array<std::int64_t, 4>& y)
                  { return x[0] == y[0] && x[1] == y[1]; }),
      links.end());
  }
  std::vector<std::vector<std::pair<std::int64_t, std::int64_t>>> adjacent(numberOfGroups);
  for (const auto& l : links)
  {
    adjacent[l[0]].emplace_back(l[1], l[3]);
    adjacent[l[1]].emplace_back(l[0], l[3]);
  }
  std::vector<std::int64_t> parentGroup(numberOfGroups, -2), parentSeam(numberOfGroups, -1);
  std::vector<std::int64_t> order;
  order.reserve(numberOfGroups);
  auto grow = [&](size_t from)
  {
    for (size_t k = from; k < order.size(); ++k)
    {
      for (const auto& a : adjacent[order[k]])
      {
        if (parentGroup[a.first] == -2)
        {
          parentGroup[a.first] = order[k];
          parentSeam[a.first] = a.second;
          order.push_back(a.first);
        }
      }
    }
  };
  for (vtkIdType g = 0; g < numberOfGroups; ++g)
  {
    if (states[g] & 2)
    {
      parentGroup[g] = -1;
      order.push_back(g);
    }
  }
  grow(0);
  for (vtkIdType g = 0; g < numberOfGroups; ++g)
  {
    if (parentGroup[g] == -2)
    {
      parentGroup[g] = -1;
      const size_t from = order.size();
      order.push_back(g);
      grow(from);
    }
  }
  std::vector<unsigned char> chosen(seams.Seams->GetNumberOfSeams(), 0);
  std::vector<unsigned char> odd(numberOfGroups);
  for (vtkIdType g = 0; g < numberOfGroups; ++g)
  {
    odd[g] = states[g] & 1;
  }
  for (auto it = order.rbegin(); it != order.rend(); ++it)
  {
    const std::int64_t g = *it;
    if (odd[g] && parentGroup[g] >= 0)
    {
      chosen[parentSeam[g]] = 1;
      odd[g] = 0;
      odd[parentGroup[g]] ^= 1;
    }
  }

  // (4) This side's share of the chosen splits. In a group whose parity they fix, the first one
  // is joined to the nearest odd quad by the breadth-first path to it (every side it crosses
  // toggled, a T-join path): the T-join step then has no far search left to make.
  vtkIdType count = 0;
  std::vector<unsigned char> joined(state.size(), 0);
  for (vtkIdType h = 0; h < 3 * n; ++h)
  {
    if (topology.Twin[h] >= 0)
    {
      continue;
    }
    const vtkIdType e = topology.EdgeOf[h];
    if (seamOf[e] < 0 || !chosen[seamOf[e]] || split[e] || topology.GetNumberOfUses(e) != 1)
    {
      continue;
    }
    split[e] = 1;
    ++count;
    vtkIdType f = faces.FaceOf(TriangleOf(h));
    if (!faces.IsQuad(f))
    {
      continue;
    }
    const std::int64_t g = group[f];
    if ((state[g] & 1) == 0 || joined[g] || distance.empty() || distance[f] < 0)
    {
      continue;
    }
    joined[g] = 1;
    while (distance[f] > 0)
    {
      const vtkIdType side = via[f];
      split[topology.EdgeOf[side]] ^= 1;
      f = faces.FaceOf(TriangleOf(topology.Twin[side]));
    }
  }
  return count;
}

//------------------------------------------------------------------------------
LargeVector<unsigned char> SeamPointsMissingElsewhere(
  const SeamEdges& seams, const LargeVector<unsigned char>& has)
{
  const auto list = SeamEdgeList(seams);
  std::vector<std::int64_t> count(seams.Seams->GetNumberOfSeams(), 0);
  for (const auto& es : list)
  {
    count[es.second] += has[es.first];
  }
  seams.Seams->GetCommunicator().AllSum(count);
  LargeVector<unsigned char> missing(has.size(), 0);
  for (const auto& es : list)
  {
    missing[es.first] =
      has[es.first] && count[es.second] < seams.Seams->GetNumberOfSides(es.second);
  }
  return missing;
}

//------------------------------------------------------------------------------
void AssignGlobalPointIds(Communicator& comm, const std::vector<std::int64_t>& keys,
  const LargeVector<vtkIdType>& candidate, const LargeVector<vtkIdType>& inputIds,
  LargeVector<vtkIdType>& globalIds, LargeVector<unsigned char>& owned)
{
  const int rank = comm.GetRank();
  const vtkIdType numberOfPoints = static_cast<vtkIdType>(candidate.size());

  // Every rank's candidates; the keys held by two ranks or more are shared, numbered in key
  // order, and owned by the lowest rank holding them.
  const GatheredKeys gathered(comm, keys, 3);
  const vtkIdType numberOfMine = static_cast<vtkIdType>(keys.size() / 3);
  std::vector<vtkIdType> sharedIndex(numberOfMine, -1);
  std::vector<int> ownerOf(numberOfMine, rank);
  vtkIdType shared = 0;
  gathered.ForEachRun(
    [&](vtkIdType i, vtkIdType j, bool otherRank)
    {
      if (!otherRank)
      {
        return;
      }
      int lowest = gathered.RankOf[gathered.Order[i]];
      for (vtkIdType k = i; k < j; ++k)
      {
        lowest = std::min(lowest, gathered.RankOf[gathered.Order[k]]);
      }
      for (vtkIdType k = i; k < j; ++k)
      {
        if (gathered.RankOf[gathered.Order[k]] == rank)
        {
          sharedIndex[gathered.Order[k] - gathered.First] = shared;
          ownerOf[gathered.Order[k] - gathered.First] = lowest;
        }
      }
      ++shared;
    });

  // Ids above every kept one: the shared points first, then each rank's others in rank order.
  std::int64_t kept = -1;
  for (vtkIdType id : inputIds)
  {
    kept = std::max<std::int64_t>(kept, id);
  }
  std::vector<std::int64_t> mine(2), both, bothCounts;
  mine[0] = kept;
  mine[1] = 0;
  for (vtkIdType p = 0; p < numberOfPoints; ++p)
  {
    const bool sharedPoint = candidate[p] >= 0 && sharedIndex[candidate[p]] >= 0;
    mine[1] += inputIds[p] < 0 && !sharedPoint ? 1 : 0;
  }
  comm.AllGather(mine, both, bothCounts);
  std::int64_t base = 0, next = 0;
  for (int r = 0; r < comm.GetSize(); ++r)
  {
    base = std::max(base, both[2 * r] + 1);
  }
  next = base + shared;
  for (int r = 0; r < rank; ++r)
  {
    next += both[2 * r + 1];
  }
  globalIds.resize(numberOfPoints);
  owned.assign(numberOfPoints, 1);
  for (vtkIdType p = 0; p < numberOfPoints; ++p)
  {
    const vtkIdType c = candidate[p];
    const bool sharedPoint = c >= 0 && sharedIndex[c] >= 0;
    if (sharedPoint)
    {
      owned[p] = ownerOf[c] == rank ? 1 : 0;
    }
    if (inputIds[p] >= 0)
    {
      globalIds[p] = inputIds[p];
    }
    else
    {
      globalIds[p] = sharedPoint ? base + sharedIndex[c] : next++;
    }
  }
}

} // namespace tritoquad
