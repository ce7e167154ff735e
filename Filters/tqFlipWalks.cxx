#include "tqFlipWalks.h"

#include "tqGeometry.h" // FaceScore, QuadQuality, TriangleNormal

#include "vtkMath.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>

namespace tritoquad
{
namespace
{
// The second pass's walks may be this many times longer, its searches 4 times more so.
constexpr int LongerWalks = 4;
// What a hop (across a triangle's edge) to the nearest other isolated triangle adds to a
// position's priority (A*): a step costs at least 1 and moves the triangle by about a quad, two
// hops, so 0.5 would be about right; half of it keeps the search near the cheapest walk (with
// more, a jittered grid's last two isolated triangles of 368 missed each other), and still halves
// its work on scattered meshes.
constexpr double HopWeight = 0.25;

// One position of the moving triangle: its corners (in the surface's orientation), which mesh
// half-edge lies along each of its sides on the walked region's outline (-1 for a side inside the
// region: a diagonal the walk made), and the step that brought it there.
struct Position
{
  vtkIdType Lone[3];
  std::int32_t Side[3]; // side k runs Lone[k] -> Lone[k + 1]
  vtkIdType Quad[4];    // the quad the step made (unset at the start)
  vtkIdType Entered;    // a triangle of the quad the step entered (-1 at the start)
  std::int32_t Parent;  // the previous position (-1 at the start)
  int Depth;
  // The worst eta of the quads the walk replaced so far (the pass's cap if none).
  double Replaced;
};

// The join that ends a walk: the quad of the moving triangle and the isolated target.
struct Join
{
  std::int32_t From;
  vtkIdType Target;
  vtkIdType Quad[4];
};

// A walk found by a search: its cost, its target, the triangles of the quads it passes (one per
// step) and the quads it makes (4 corners each, the join last).
struct Walk
{
  double Cost = std::numeric_limits<double>::infinity();
  vtkIdType Start = -1, Target = -1;
  std::vector<vtkIdType> Entered;
  std::vector<vtkIdType> Quads;
};

struct TripleHash
{
  size_t operator()(const std::array<vtkIdType, 3>& k) const
  {
    std::uint64_t h = static_cast<std::uint64_t>(k[0]) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(k[1]) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(k[2]) + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    return static_cast<size_t>(h);
  }
};

// The cheapest cost found so far for each position of the moving triangle (by its sorted
// corners): an open-addressing table, emptied for each search through the slots it used.
class CostTable
{
public:
  using Key = std::array<vtkIdType, 3>;
  /// The cost of key, infinity when it has none.
  double Get(const Key& key) const
  {
    for (size_t i = this->Home(key);; i = (i + 1) & this->Mask)
    {
      if (!this->Slots[i].Used)
      {
        return std::numeric_limits<double>::infinity();
      }
      if (this->Slots[i].K == key)
      {
        return this->Slots[i].Cost;
      }
    }
  }
  /// The cost of key, to be written (infinity when new).
  double& operator[](const Key& key)
  {
    if (2 * (this->Used.size() + 1) > this->Slots.size())
    {
      this->Grow();
    }
    size_t i = this->Home(key);
    for (; this->Slots[i].Used; i = (i + 1) & this->Mask)
    {
      if (this->Slots[i].K == key)
      {
        return this->Slots[i].Cost;
      }
    }
    this->Slots[i] = Slot{ key, std::numeric_limits<double>::infinity(), true };
    this->Used.push_back(i);
    return this->Slots[i].Cost;
  }
  void Clear()
  {
    for (size_t i : this->Used)
    {
      this->Slots[i].Used = false;
    }
    this->Used.clear();
  }

private:
  struct Slot
  {
    Key K;
    double Cost;
    bool Used;
  };
  size_t Home(const Key& key) const { return TripleHash()(key) & this->Mask; }
  void Grow()
  {
    std::vector<Slot> old;
    old.swap(this->Slots);
    this->Slots.assign(std::max<size_t>(1024, 2 * old.size()), Slot{ {}, 0.0, false });
    this->Mask = this->Slots.size() - 1;
    std::vector<size_t> used;
    used.swap(this->Used);
    for (size_t i : used)
    {
      (*this)[old[i].K] = old[i].Cost;
    }
  }
  std::vector<Slot> Slots;
  std::vector<size_t> Used;
  size_t Mask = 0;
};

std::array<vtkIdType, 3> SortedKey(const vtkIdType c[3])
{
  std::array<vtkIdType, 3> k = { c[0], c[1], c[2] };
  std::sort(k.begin(), k.end());
  return k;
}

// Per triangle, one of the two nearest isolated triangles (by hops across the mesh's edges, two
// different triangles), so that a search from one of them can tell the way to another.
struct NearestIsolated
{
  std::int32_t Triangle = -1;
  std::int32_t Hops = std::numeric_limits<std::int32_t>::max();
};

// Breadth-first across the triangles' edges (the twins, as the walks keep them) from every
// isolated triangle at once, up to maximumHops: for each triangle reached, the two nearest
// different isolated triangles and their hops (each triangle enters the queue at most twice).
// nearest is reset only where the previous call reached, so a round costs what it reaches.
void FindNearestIsolated(const MeshTopology& topology, const std::vector<vtkIdType>& isolated,
  std::int32_t maximumHops, std::vector<NearestIsolated>& nearest,
  std::vector<std::pair<std::int32_t, std::int32_t>>& queue)
{
  for (const auto& entry : queue)
  {
    nearest[2 * entry.first] = nearest[2 * entry.first + 1] = NearestIsolated();
  }
  queue.clear(); // (triangle, isolated triangle)
  auto reach = [&](vtkIdType u, std::int32_t t, std::int32_t hops)
  {
    NearestIsolated* n = nearest.data() + 2 * u;
    if (n[0].Triangle == t || n[1].Triangle >= 0)
    {
      return;
    }
    n[n[0].Triangle < 0 ? 0 : 1] = NearestIsolated{ t, hops };
    queue.emplace_back(static_cast<std::int32_t>(u), t);
  };
  for (vtkIdType t : isolated)
  {
    reach(t, static_cast<std::int32_t>(t), 0);
  }
  for (size_t k = 0; k < queue.size(); ++k)
  {
    const std::int32_t u = queue[k].first, t = queue[k].second;
    const NearestIsolated* n = nearest.data() + 2 * u;
    const std::int32_t hops = (n[0].Triangle == t ? n[0].Hops : n[1].Hops) + 1;
    if (hops > maximumHops)
    {
      continue;
    }
    for (int i = 0; i < 3; ++i)
    {
      const std::int32_t g = topology.Twin[3 * u + i];
      if (g >= 0)
      {
        reach(TriangleOf(g), t, hops);
      }
    }
  }
}

// The searches: read the mesh, never change it.
class Walker
{
public:
  Walker(const double* points, const std::vector<vtkIdType>& tris, const MeshTopology& topology,
    const std::vector<unsigned char>& wall, const std::vector<NearestIsolated>& nearest,
    const LargeVector<vtkIdType>& mate, const FlipWalkOptions& options, double cap)
    : Points(points)
    , Tris(tris)
    , Topology(topology)
    , Wall(wall)
    , Nearest(nearest)
    , Mate(mate)
    , Options(options)
    , CosFeature(std::cos(vtkMath::RadiansFromDegrees(options.FeatureAngle)))
    , Cap(cap)
  {
  }

  /// A cheap walk from the isolated triangle start to another one (the cheapest the estimate
  /// leads to), or false.
  bool Find(vtkIdType start, Walk& walk);

private:
  const double* X(vtkIdType p) const { return this->Points + 3 * p; }
  void Normal(const vtkIdType c[3], double n[3]) const
  {
    TriangleNormal(this->X(c[0]), this->X(c[1]), this->X(c[2]), n);
  }
  /// Whether triangle t is in the region walked up to position p (the start and the quads
  /// entered on the way). The region's triangles are also in a 64-bit signature (one bit each,
  /// by a hash), so that most triangles outside it are told without walking back.
  static std::uint64_t Bit(vtkIdType t)
  {
    return std::uint64_t(1) << ((static_cast<std::uint64_t>(t) * 0x9E3779B97F4A7C15ull) >> 58);
  }
  bool InRegion(std::int32_t p, vtkIdType t) const
  {
    if (!(this->Region[p].Signature & Bit(t)))
    {
      return false;
    }
    for (; p >= 0; p = this->Region[p].Parent)
    {
      if (t == this->Region[p].U || t == this->Region[p].V)
      {
        return true;
      }
    }
    return t == this->Start;
  }
  /// The score of quad q: FaceScore about reference (eta, or negative when turned against
  /// reference or folded), and -1 unless every corner turns by more than 1 degree (strictly
  /// convex, as an admissible pair must be) about the normal of the pass (below).
  double QuadScore(const vtkIdType q[4], const double reference[3]) const
  {
    const double* x[4] = { this->X(q[0]), this->X(q[1]), this->X(q[2]), this->X(q[3]) };
    const double score = FaceScore(4, x, reference, this->CosFeature);
    if (score < 0.0)
    {
      return score;
    }
    double normal[3];
    if (this->Cap > 0.0)
    {
      // First pass: about the quad's own normal (the cross product of its diagonals), which
      // keeps its scaled Jacobian clear of 0 where it is not flat.
      double d0[3], d1[3];
      for (int c = 0; c < 3; ++c)
      {
        d0[c] = x[2][c] - x[0][c];
        d1[c] = x[3][c] - x[1][c];
      }
      vtkMath::Cross(d0, d1, normal);
    }
    else
    {
      // Second pass: as for an admissible pair, about the mean of the unit normals of its two
      // triangles (cut along the diagonal Apply cuts it along, the shorter), which lets walks
      // along a curved boundary through (quads with three boundary corners).
      const int o =
        vtkMath::Distance2BetweenPoints(x[0], x[2]) <= vtkMath::Distance2BetweenPoints(x[1], x[3])
        ? 0
        : 1;
      double n1[3], n2[3];
      TriangleNormal(x[o], x[o + 1], x[o + 2], n1);
      TriangleNormal(x[o], x[o + 2], x[(o + 3) % 4], n2);
      for (int c = 0; c < 3; ++c)
      {
        normal[c] = n1[c] + n2[c];
      }
    }
    return QuadQuality(x[0], x[1], x[2], x[3], normal) < 0.0 ? -1.0 : score;
  }
  /// The least eta a quad the walk makes may have, when the worst quad it replaced has eta
  /// replaced: that, up to WalkMinimumQuality, and never below the user's minimum or a corner
  /// within 1 degree of 0 or 180 (eta 1/90).
  double Floor(double replaced) const
  {
    return std::max(
      std::max(this->Options.MinimumQuality, 1.0 / 90.0 + 1e-9), std::min(this->Cap, replaced));
  }
  /// Queue a position (or a join) reached at cost, ordered by cost plus the estimate of what is
  /// left (A*): the hops from the moving triangle to the nearest other isolated triangle.
  void Push(double cost, double estimate, std::int32_t index, bool join)
  {
    this->Queue.push(Entry{ cost + HopWeight * estimate, cost, this->Sequence++, index, join });
  }
  double Estimate(const std::int32_t side[3]) const
  {
    // The triangles along the moving triangle's outline sides stand for where it is.
    std::int32_t hops = std::numeric_limits<std::int32_t>::max();
    for (int i = 0; i < 3; ++i)
    {
      if (side[i] >= 0)
      {
        const NearestIsolated* n = this->Nearest.data() + 2 * TriangleOf(side[i]);
        hops = std::min(hops, n[0].Triangle != this->Start ? n[0].Hops : n[1].Hops);
      }
    }
    return hops == std::numeric_limits<std::int32_t>::max() ? 1e9 : static_cast<double>(hops);
  }
  void Expand(std::int32_t p, double cost);

  struct Entry
  {
    double Priority, Cost;
    std::int64_t Sequence; // ties in the order pushed: the search is deterministic
    std::int32_t Index;
    bool Join;
    bool operator>(const Entry& o) const
    {
      return this->Priority > o.Priority ||
        (this->Priority == o.Priority && this->Sequence > o.Sequence);
    }
  };

  const double* Points;
  const std::vector<vtkIdType>& Tris;
  const MeshTopology& Topology;
  const std::vector<unsigned char>& Wall;      // per half-edge: no walk crosses it
  const std::vector<NearestIsolated>& Nearest; // per triangle, the two nearest isolated ones
  const LargeVector<vtkIdType>& Mate;
  const FlipWalkOptions& Options;
  const double CosFeature;
  const double Cap; // the quality a walk's quads need not exceed (see Floor)

  vtkIdType Start = -1;
  std::vector<Position> Positions;
  // Per position, compactly, what InRegion walks back over: the previous position, the quad
  // entered (U, V; -1 at the start) and the signature of the region so far.
  struct Step
  {
    std::int32_t Parent;
    std::int32_t U, V;
    std::uint64_t Signature;
  };
  std::vector<Step> Region;
  std::vector<Join> Joins;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> Queue;
  std::int64_t Sequence = 0;
  CostTable Best;
};

//------------------------------------------------------------------------------
bool Walker::Find(vtkIdType start, Walk& walk)
{
  this->Start = start;
  this->Positions.clear();
  this->Region.clear();
  this->Joins.clear();
  this->Queue = decltype(this->Queue)();
  this->Best.Clear();
  Position first;
  std::copy_n(this->Tris.data() + 3 * start, 3, first.Lone);
  for (int k = 0; k < 3; ++k)
  {
    first.Side[k] = static_cast<std::int32_t>(3 * start + k);
  }
  first.Entered = -1;
  first.Parent = -1;
  first.Depth = 0;
  first.Replaced = this->Cap;
  this->Positions.push_back(first);
  this->Region.push_back(Step{ -1, -1, -1, Bit(start) });
  this->Best[SortedKey(first.Lone)] = 0.0;
  this->Push(0.0, this->Estimate(first.Side), 0, false);
  int settled = 0;
  while (!this->Queue.empty())
  {
    const Entry e = this->Queue.top();
    this->Queue.pop();
    if (e.Join)
    {
      // The cheapest walk: read it back from the join to the start.
      const Join& join = this->Joins[e.Index];
      walk.Cost = e.Cost;
      walk.Start = start;
      walk.Target = join.Target;
      walk.Entered.clear();
      walk.Quads.assign(join.Quad, join.Quad + 4);
      for (std::int32_t p = join.From; this->Positions[p].Parent >= 0;
           p = this->Positions[p].Parent)
      {
        walk.Entered.push_back(this->Positions[p].Entered);
        walk.Quads.insert(walk.Quads.begin(), this->Positions[p].Quad, this->Positions[p].Quad + 4);
      }
      std::reverse(walk.Entered.begin(), walk.Entered.end());
      return true;
    }
    if (this->Best.Get(SortedKey(this->Positions[e.Index].Lone)) < e.Cost)
    {
      continue; // reached more cheaply since
    }
    if (++settled > this->Options.SearchLimit)
    {
      break;
    }
    this->Expand(e.Index, e.Cost);
  }
  return false;
}

//------------------------------------------------------------------------------
void Walker::Expand(std::int32_t p, double cost)
{
  const Position here = this->Positions[p];
  double lone[3];
  this->Normal(here.Lone, lone);
  for (int j = 0; j < 3; ++j)
  {
    // Across side j = a -> b of the moving triangle a b c: a triangle u of the mesh outside the
    // walked region, joinable across that side (no wall between them).
    const std::int32_t h = here.Side[j];
    if (h < 0)
    {
      continue;
    }
    const std::int32_t g = this->Topology.Twin[h];
    const vtkIdType a = here.Lone[j], b = here.Lone[(j + 1) % 3], c = here.Lone[(j + 2) % 3];
    if (g < 0 || HalfEdgeStart(this->Tris.data(), g) != b || HalfEdgeEnd(this->Tris.data(), g) != a)
    {
      continue; // boundary, non-manifold or inconsistent
    }
    const vtkIdType u = TriangleOf(g);
    if (this->Wall[h] || this->InRegion(p, u))
    {
      continue; // a crease, a region border, an unusable triangle, or back into the region
    }
    double nu[3];
    const vtkIdType d = this->Tris[PrevHalfEdge(g)]; // u = b a d
    const vtkIdType cu[3] = { b, a, d };
    this->Normal(cu, nu);
    const vtkIdType v = this->Mate[u];
    if (v < 0)
    {
      // Another isolated triangle: the walk can end with the quad a d b c.
      const double reference[3] = { lone[0] + nu[0], lone[1] + nu[1], lone[2] + nu[2] };
      const vtkIdType quad[4] = { a, d, b, c };
      const double eta = this->QuadScore(quad, reference);
      if (eta >= this->Floor(here.Replaced))
      {
        this->Joins.push_back(Join{ p, u, { a, d, b, c } });
        this->Push(
          cost + 2.0 * (1.0 - eta), 0.0, static_cast<std::int32_t>(this->Joins.size() - 1), true);
      }
      continue;
    }
    if (here.Depth >= this->Options.MaximumSteps)
    {
      continue;
    }
    // The quad u v: the pentagon a q1 q2 b c, with the mesh half-edges along its sides.
    const vtkIdType* t = this->Tris.data();
    vtkIdType q1, q2;
    std::int32_t s[5];
    const std::int32_t gn = static_cast<std::int32_t>(NextHalfEdge(g));
    const std::int32_t gp = static_cast<std::int32_t>(PrevHalfEdge(g));
    if (this->Topology.Twin[gn] >= 0 && TriangleOf(this->Topology.Twin[gn]) == v)
    {
      // The diagonal a -> d: v = d a e, the pentagon a e d b c.
      const std::int32_t dv = this->Topology.Twin[gn];
      q1 = t[PrevHalfEdge(dv)];
      q2 = d;
      s[0] = static_cast<std::int32_t>(NextHalfEdge(dv));
      s[1] = static_cast<std::int32_t>(PrevHalfEdge(dv));
      s[2] = gp;
    }
    else if (this->Topology.Twin[gp] >= 0 && TriangleOf(this->Topology.Twin[gp]) == v)
    {
      // The diagonal d -> b: v = b d e, the pentagon a d e b c.
      const std::int32_t dv = this->Topology.Twin[gp];
      q1 = d;
      q2 = t[PrevHalfEdge(dv)];
      s[0] = gn;
      s[1] = static_cast<std::int32_t>(NextHalfEdge(dv));
      s[2] = static_cast<std::int32_t>(PrevHalfEdge(dv));
    }
    else
    {
      continue; // u and v joined across the side a -> b itself: cannot be
    }
    if (c == q1 || c == q2)
    {
      continue; // the moving triangle touches the quad along two sides
    }
    s[3] = here.Side[(j + 1) % 3];
    s[4] = here.Side[(j + 2) % 3];
    const vtkIdType pentagon[5] = { a, q1, q2, b, c };
    double nv[3];
    const vtkIdType cv[3] = { t[3 * v], t[3 * v + 1], t[3 * v + 2] };
    this->Normal(cv, nv);
    double reference[3] = { lone[0] + nu[0] + nv[0], lone[1] + nu[1] + nv[1],
      lone[2] + nu[2] + nv[2] };
    vtkMath::Normalize(reference);
    // The quad entered, b a q1 q2: the walk's quads must be about as good as those it replaces.
    const vtkIdType entered[4] = { b, a, q1, q2 };
    const double replaced =
      this->Cap > 0.0 ? std::min(here.Replaced, this->QuadScore(entered, reference)) : 0.0;
    const double floor = this->Floor(replaced);
    // The ears at the pentagon's corners 0..3 (the one at corner 4 is the moving triangle as it
    // is): each is a new position, the rest of the pentagon the quad the step makes.
    for (int k = 0; k < 4; ++k)
    {
      Position next;
      next.Lone[0] = pentagon[(k + 4) % 5];
      next.Lone[1] = pentagon[k];
      next.Lone[2] = pentagon[(k + 1) % 5];
      next.Side[0] = s[(k + 4) % 5];
      next.Side[1] = s[k];
      next.Side[2] = -1;
      // An ear with no side to go on from is a dead end (both sides on the region's outline
      // where no triangle is across), and one reached more cheaply already (a step costs at
      // least 1) a detour: neither is scored.
      auto across = [&](std::int32_t side) { return side >= 0 && this->Topology.Twin[side] >= 0; };
      if (!across(next.Side[0]) && !across(next.Side[1]))
      {
        continue;
      }
      const auto key = SortedKey(next.Lone);
      if (this->Best.Get(key) <= cost + 1.0)
      {
        continue;
      }
      for (int i = 0; i < 4; ++i)
      {
        next.Quad[i] = pentagon[(k + 1 + i) % 5];
      }
      double ear[3];
      if (TriangleNormal(
            this->X(next.Lone[0]), this->X(next.Lone[1]), this->X(next.Lone[2]), ear) <= 0.0 ||
        vtkMath::Dot(ear, reference) < this->CosFeature)
      {
        continue;
      }
      const double eta = this->QuadScore(next.Quad, reference);
      if (eta < floor)
      {
        continue;
      }
      const double reached = cost + 1.0 + 2.0 * (1.0 - eta);
      double& best = this->Best[key];
      if (best <= reached)
      {
        continue;
      }
      best = reached;
      next.Entered = u;
      next.Parent = p;
      next.Depth = here.Depth + 1;
      next.Replaced = replaced;
      this->Positions.push_back(next);
      this->Region.push_back(Step{ p, static_cast<std::int32_t>(u), static_cast<std::int32_t>(v),
        this->Region[p].Signature | Bit(u) | Bit(v) });
      this->Push(reached, this->Estimate(next.Side),
        static_cast<std::int32_t>(this->Positions.size() - 1), false);
    }
  }
}

// The triangle whose plane projection of x has the largest smallest barycentric weight.
vtkIdType Under(const double* points, const vtkIdType* tris, const std::vector<vtkIdType>& slots,
  const double x[3])
{
  vtkIdType best = slots[0];
  double bestWeight = -std::numeric_limits<double>::infinity();
  for (vtkIdType t : slots)
  {
    const double* a = points + 3 * tris[3 * t];
    const double* b = points + 3 * tris[3 * t + 1];
    const double* c = points + 3 * tris[3 * t + 2];
    double n[3];
    TriangleNormal(a, b, c, n);
    double w[3];
    const double* corners[3] = { a, b, c };
    double total = 0.0;
    for (int i = 0; i < 3; ++i)
    {
      // Twice the area of x with the side opposite corner i, along n.
      const double* p = corners[(i + 1) % 3];
      const double* q = corners[(i + 2) % 3];
      double e[3] = { q[0] - p[0], q[1] - p[1], q[2] - p[2] };
      double f[3] = { x[0] - p[0], x[1] - p[1], x[2] - p[2] };
      double cross[3];
      vtkMath::Cross(e, f, cross);
      w[i] = vtkMath::Dot(cross, n);
      total += w[i];
    }
    if (total <= 0.0)
    {
      continue;
    }
    const double smallest = std::min(w[0], std::min(w[1], w[2])) / total;
    if (smallest > bestWeight)
    {
      bestWeight = smallest;
      best = t;
    }
  }
  return best;
}

// Re-divide the walked region: the slots of its triangles (start, the quads' pairs, target)
// take the walk's quads, two triangles each (cut along the shorter diagonal); the twins inside
// the region are made anew and those on its outline keep their outside halves. False (nothing
// changed) when the new triangles do not fit the outline.
bool Apply(const double* points, std::vector<vtkIdType>& tris, MeshTopology& topology,
  std::vector<unsigned char>& wall, LargeVector<vtkIdType>& mate, const Walk& walk,
  std::vector<vtkIdType>& source, std::vector<vtkIdType>& slots)
{
  slots.clear();
  slots.push_back(walk.Start);
  for (vtkIdType u : walk.Entered)
  {
    slots.push_back(u);
    slots.push_back(mate[u]);
  }
  slots.push_back(walk.Target);
  std::vector<vtkIdType> sorted(slots);
  std::sort(sorted.begin(), sorted.end());
  auto inRegion = [&](vtkIdType t) { return std::binary_search(sorted.begin(), sorted.end(), t); };
  // The outline: each half-edge of the region whose twin is outside (or none), by its ends.
  using Key = std::pair<vtkIdType, vtkIdType>;
  std::vector<std::pair<Key, std::int32_t>> outline;
  for (vtkIdType t : slots)
  {
    for (int k = 0; k < 3; ++k)
    {
      const vtkIdType h = 3 * t + k;
      const std::int32_t g = topology.Twin[h];
      if (g < 0 || !inRegion(TriangleOf(g)))
      {
        outline.emplace_back(Key(tris[h], tris[NextHalfEdge(h)]), static_cast<std::int32_t>(h));
      }
    }
  }
  std::sort(outline.begin(), outline.end());
  // The new triangles, and the input triangle under each quad's centroid.
  const size_t faces = walk.Quads.size() / 4;
  std::vector<vtkIdType> corners(6 * faces);
  std::vector<vtkIdType> under(faces);
  for (size_t f = 0; f < faces; ++f)
  {
    const vtkIdType* q = walk.Quads.data() + 4 * f;
    auto distance2 = [&](vtkIdType i, vtkIdType j)
    { return vtkMath::Distance2BetweenPoints(points + 3 * i, points + 3 * j); };
    const int o = distance2(q[0], q[2]) <= distance2(q[1], q[3]) ? 0 : 1;
    const vtkIdType first[3] = { q[o], q[o + 1], q[o + 2] };
    const vtkIdType second[3] = { q[o], q[o + 2], q[(o + 3) % 4] };
    std::copy_n(first, 3, corners.data() + 6 * f);
    std::copy_n(second, 3, corners.data() + 6 * f + 3);
    double centroid[3] = { 0.0, 0.0, 0.0 };
    for (int i = 0; i < 4; ++i)
    {
      for (int c = 0; c < 3; ++c)
      {
        centroid[c] += 0.25 * points[3 * q[i] + c];
      }
    }
    const vtkIdType t = Under(points, tris.data(), slots, centroid);
    under[f] = source[t] >= 0 ? source[t] : t;
  }
  // Their twins and walls: inside the region each other and none, on the outline the outline
  // half-edge's (its outside twin, and whether it was a wall).
  std::vector<std::pair<Key, std::int32_t>> inner;
  std::vector<std::int32_t> twin(corners.size(), -2);
  std::vector<unsigned char> newWall(corners.size(), 0);
  size_t usedOutline = 0;
  for (size_t i = 0; i < corners.size(); ++i)
  {
    const vtkIdType from = corners[i], to = corners[i - i % 3 + (i + 1) % 3];
    const auto o = std::lower_bound(outline.begin(), outline.end(),
      std::make_pair(Key(from, to), std::numeric_limits<std::int32_t>::min()));
    if (o != outline.end() && o->first == Key(from, to))
    {
      twin[i] = topology.Twin[o->second];
      newWall[i] = wall[o->second];
      ++usedOutline;
    }
    else
    {
      inner.emplace_back(Key(from, to), static_cast<std::int32_t>(i));
    }
  }
  std::sort(inner.begin(), inner.end());
  for (const auto& e : inner)
  {
    const auto o = std::lower_bound(inner.begin(), inner.end(),
      std::make_pair(Key(e.first.second, e.first.first), std::numeric_limits<std::int32_t>::min()));
    if (o == inner.end() || o->first != Key(e.first.second, e.first.first))
    {
      return false;
    }
    twin[e.second] = -3 - o->second; // a new half-edge, by its index among the new ones
  }
  if (usedOutline != outline.size())
  {
    return false;
  }
  // Commit: triangles into the slots, twins, mates, sources.
  auto halfEdgeOf = [&](size_t i) { return 3 * slots[i / 3] + static_cast<vtkIdType>(i % 3); };
  for (size_t i = 0; i < corners.size(); ++i)
  {
    tris[halfEdgeOf(i)] = corners[i];
    wall[halfEdgeOf(i)] = newWall[i];
  }
  for (size_t i = 0; i < corners.size(); ++i)
  {
    const vtkIdType h = halfEdgeOf(i);
    if (twin[i] <= -3)
    {
      topology.Twin[h] = static_cast<std::int32_t>(halfEdgeOf(static_cast<size_t>(-3 - twin[i])));
    }
    else
    {
      topology.Twin[h] = twin[i];
      if (twin[i] >= 0)
      {
        topology.Twin[twin[i]] = static_cast<std::int32_t>(h);
      }
    }
  }
  for (size_t f = 0; f < faces; ++f)
  {
    const vtkIdType s0 = slots[2 * f], s1 = slots[2 * f + 1];
    mate[s0] = s1;
    mate[s1] = s0;
    source[s0] = source[s1] = under[f];
  }
  return true;
}
// The walls, from the input: a half-edge no walk may cross (as no pair may be joined across it
// whatever its shape): boundary, non-manifold or inconsistent, a crease, a region border, an
// unusable triangle on either side. Walks keep them up to date (Apply), so that a walk never
// leaves the part of the surface its start is in.
void MarkWalls(const double* points, const vtkIdType* t3, const MeshTopology& topology,
  const FlipWalkOptions& options, std::vector<unsigned char>& wall)
{
  const vtkIdType n = topology.NumberOfTriangles;
  wall.assign(3 * n, 1);
  const double cosFeature = std::cos(vtkMath::RadiansFromDegrees(options.FeatureAngle));
  auto usable = [&](vtkIdType t) { return !options.Usable || options.Usable[t]; };
  vtkSMPTools::For(0, n,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType t = begin; t < end; ++t)
      {
        double nt[3];
        TriangleNormal(
          points + 3 * t3[3 * t], points + 3 * t3[3 * t + 1], points + 3 * t3[3 * t + 2], nt);
        for (int k = 0; k < 3; ++k)
        {
          const vtkIdType h = 3 * t + k;
          const std::int32_t g = topology.Twin[h];
          if (g < 0 || t3[g] != t3[NextHalfEdge(h)] || t3[NextHalfEdge(g)] != t3[h])
          {
            continue;
          }
          const vtkIdType u = TriangleOf(g);
          double nu[3];
          TriangleNormal(
            points + 3 * t3[3 * u], points + 3 * t3[3 * u + 1], points + 3 * t3[3 * u + 2], nu);
          wall[h] = !usable(t) || !usable(u) ||
            (options.RegionLabels && options.RegionLabels[t] != options.RegionLabels[u]) ||
            vtkMath::Dot(nt, nu) < cosFeature;
        }
      }
    });
}
} // namespace

//------------------------------------------------------------------------------
bool WalkIsolatedTriangles(const double* points, const vtkIdType* input,
  std::vector<vtkIdType>& tris, MeshTopology& topology, LargeVector<vtkIdType>& mate,
  const FlipWalkOptions& options, std::vector<vtkIdType>& source, FlipWalkReport& report,
  Monitor* monitor)
{
  report = FlipWalkReport();
  const vtkIdType n = static_cast<vtkIdType>(mate.size());
  auto isolated = [&](vtkIdType t)
  { return mate[t] < 0 && (!options.Usable || options.Usable[t]); };
  std::vector<vtkIdType> pending;
  for (vtkIdType t = 0; t < n; ++t)
  {
    if (isolated(t))
    {
      pending.push_back(t);
    }
  }
  report.IsolatedBefore = static_cast<vtkIdType>(pending.size());
  source.clear();
  tris.clear();
  if (pending.size() < 2)
  {
    return true; // nothing to join (the frontal meshes' usual case): no work, no memory
  }
  // The triangles the walks re-divide, and the isolated ones they may join (none becomes
  // isolated on the way: a walk pairs every slot it re-divides).
  tris.assign(input, input + 3 * n);
  source.assign(n, -1);
  const std::vector<vtkIdType> isolatedBefore(pending);
  // The walls, from the input: see MarkWalls.
  std::vector<unsigned char> wall;
  MarkWalls(points, tris.data(), topology, options, wall);
  std::vector<vtkIdType> isolatedNow;
  std::vector<NearestIsolated> nearest(2 * n);
  std::vector<std::pair<std::int32_t, std::int32_t>> reached;
  ProgressReport progress(monitor);
  double done = 0.0; // the progress reported, which never goes back
  std::vector<Walk> walks;
  std::vector<unsigned char> touched(n, 0);
  std::vector<vtkIdType> slots, again, order;
  // Two passes: first walks whose quads are no worse than those they replace (up to
  // WalkMinimumQuality), then, for the triangles still isolated, any walk of valid quads (strictly
  // convex, within the feature angle), which the conforming division would do worse than.
  std::vector<vtkIdType> failed;
  for (int pass = 0; pass < 2; ++pass)
  {
    const double cap = pass == 0 ? WalkMinimumQuality : 0.0;
    FlipWalkOptions limits = options;
    if (pass == 1)
    {
      limits.MaximumSteps *= LongerWalks;
      limits.SearchLimit *= 4 * LongerWalks;
      pending.clear();
      for (vtkIdType t : failed)
      {
        if (isolated(t))
        {
          pending.push_back(t);
        }
      }
      failed.clear();
    }
    while (!pending.empty())
    {
      // Where the isolated triangles are, for the searches' estimates.
      isolatedNow.clear();
      for (vtkIdType t : isolatedBefore)
      {
        if (isolated(t))
        {
          isolatedNow.push_back(t);
        }
      }
      FindNearestIsolated(topology, isolatedNow, 2 * limits.MaximumSteps + 8, nearest, reached);
      // Each pending triangle's cheapest walk, searched in parallel on the unchanged mesh.
      walks.assign(pending.size(), Walk());
      vtkSMPTools::For(0, static_cast<vtkIdType>(pending.size()),
        [&](vtkIdType begin, vtkIdType end)
        {
          Walker walker(points, tris, topology, wall, nearest, mate, limits, cap);
          for (vtkIdType i = begin; i < end; ++i)
          {
            walker.Find(pending[i], walks[i]);
          }
        });
      // Cheapest first; a walk through a region a cheaper one changed searches again.
      order.clear();
      for (size_t i = 0; i < walks.size(); ++i)
      {
        if (walks[i].Start >= 0)
        {
          order.push_back(static_cast<vtkIdType>(i));
        }
        else
        {
          failed.push_back(pending[i]);
        }
      }
      std::sort(order.begin(), order.end(),
        [&](vtkIdType i, vtkIdType j)
        {
          return walks[i].Cost < walks[j].Cost ||
            (walks[i].Cost == walks[j].Cost && walks[i].Start < walks[j].Start);
        });
      again.clear();
      vtkIdType applied = 0;
      std::vector<vtkIdType> changed;
      for (vtkIdType i : order)
      {
        const Walk& walk = walks[i];
        if (!isolated(walk.Start))
        {
          continue; // the target of a cheaper walk
        }
        bool free = isolated(walk.Target) && !touched[walk.Start] && !touched[walk.Target];
        for (size_t k = 0; free && k < walk.Entered.size(); ++k)
        {
          free = !touched[walk.Entered[k]] && !touched[mate[walk.Entered[k]]];
        }
        if (!free || !Apply(points, tris, topology, wall, mate, walk, source, slots))
        {
          if (free)
          {
            failed.push_back(walk.Start); // does not fit its region's outline
            continue;
          }
          again.push_back(walk.Start);
          continue;
        }
        for (vtkIdType t : slots)
        {
          touched[t] = 1;
          changed.push_back(t);
        }
        ++applied;
        ++report.Walks;
      }
      for (vtkIdType t : changed)
      {
        touched[t] = 0;
      }
      // Progress: the first pass to 0.8, the second the rest, each by the walks left to find.
      const double left =
        double(again.size()) / double(std::max<vtkIdType>(1, report.IsolatedBefore));
      done = std::max(done, pass == 0 ? 0.8 * (1.0 - left) : 1.0 - 0.2 * left);
      if (!progress(done))
      {
        return false;
      }
      if (applied == 0)
      {
        failed.insert(failed.end(), again.begin(), again.end());
        break;
      }
      pending.swap(again);
    }
  }
  return true;
}

//------------------------------------------------------------------------------
void PlaceOnInputTriangles(const double* points, const vtkIdType* input,
  const MeshTopology& inputTopology, const vtkIdType* walked, const std::vector<vtkIdType>& source,
  std::vector<NewPoint>& newPoints)
{
  const vtkIdType n = inputTopology.NumberOfTriangles;
  // (corner, input triangle) pairs, sorted: of the re-divided slots only, or of every triangle.
  auto indexByCorner = [&](bool everyTriangle)
  {
    std::vector<std::pair<vtkIdType, vtkIdType>> corners;
    for (vtkIdType s = 0; s < n; ++s)
    {
      for (int j = 0; (everyTriangle || source[s] >= 0) && j < 3; ++j)
      {
        corners.emplace_back(input[3 * s + j], s);
      }
    }
    std::sort(corners.begin(), corners.end());
    return corners;
  };
  // The input triangles of the re-divided slots, by corner.
  const std::vector<std::pair<vtkIdType, vtkIdType>> byCorner = indexByCorner(false);
  // Every input triangle by corner, for the midpoints of input edges that no re-divided triangle
  // has (made when first needed: on meshes whose walks keep to their region, never).
  std::vector<std::pair<vtkIdType, vtkIdType>> allByCorner;
  auto around = [](const std::vector<std::pair<vtkIdType, vtkIdType>>& corners, vtkIdType p,
                  std::vector<vtkIdType>& out)
  {
    auto it = std::lower_bound(corners.begin(), corners.end(), std::make_pair(p, vtkIdType(-1)));
    for (; it != corners.end() && it->first == p; ++it)
    {
      out.push_back(it->second);
    }
  };
  // An input triangle of corners that has the edge (a, b), or -1.
  auto withEdge = [&](const std::vector<std::pair<vtkIdType, vtkIdType>>& corners, vtkIdType a,
                    vtkIdType b, std::vector<vtkIdType>& scratch)
  {
    scratch.clear();
    around(corners, a, scratch);
    const auto edge = std::find_if(scratch.begin(), scratch.end(),
      [&](vtkIdType u)
      {
        const vtkIdType* c = input + 3 * u;
        return c[0] == b || c[1] == b || c[2] == b;
      });
    return edge != scratch.end() ? *edge : vtkIdType(-1);
  };
  std::vector<vtkIdType> candidates;
  for (NewPoint& np : newPoints)
  {
    const vtkIdType s = np.Triangle;
    if (s < 0 || source[s] < 0)
    {
      continue; // placed in a slot that holds its input triangle: on it already
    }
    if (np.NumberOfIds == 2)
    {
      // The midpoint of an input edge: stored on an input triangle of that edge, a re-divided
      // one, else any (an input whose triangles repeat or overlap: the edge of a walk's border
      // that only triangles outside the walk have). Moved onto another triangle it would leave
      // the edge, and the seam between the faces on its two sides.
      vtkIdType u = withEdge(byCorner, np.Ids[0], np.Ids[1], candidates);
      if (u < 0)
      {
        if (allByCorner.empty())
        {
          allByCorner = indexByCorner(true);
        }
        u = withEdge(allByCorner, np.Ids[0], np.Ids[1], candidates);
      }
      if (u >= 0)
      {
        np.Triangle = u;
        continue;
      }
    }
    candidates.clear();
    // The input triangles around: at the corners of the re-divided triangle, and next to those.
    for (int j = 0; j < 3; ++j)
    {
      around(byCorner, walked[3 * s + j], candidates);
    }
    const size_t atCorners = candidates.size();
    for (size_t k = 0; k < atCorners; ++k)
    {
      for (vtkIdType h = 3 * candidates[k]; h < 3 * candidates[k] + 3; ++h)
      {
        const vtkIdType twin = inputTopology.Twin[h];
        if (twin >= 0 && source[TriangleOf(twin)] >= 0)
        {
          candidates.push_back(TriangleOf(twin));
        }
      }
    }
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    double x[3];
    EvaluatePoint(np, points, x);
    double nearest = VTK_DOUBLE_MAX;
    for (vtkIdType u : candidates)
    {
      const vtkIdType* c = input + 3 * u;
      double weights[3];
      const double d2 =
        ClosestPointWeights(points + 3 * c[0], points + 3 * c[1], points + 3 * c[2], x, weights);
      if (d2 < nearest)
      {
        nearest = d2;
        np.NumberOfIds = 3;
        np.Triangle = u;
        for (int j = 0; j < 3; ++j)
        {
          np.Ids[j] = c[j];
          np.Weights[j] = weights[j];
        }
      }
    }
  }
}

} // namespace tritoquad
