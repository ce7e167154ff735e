#include "tqPairing.h"

#include "vtkMath.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>

#ifdef TRITOQUAD_HAVE_LEMON
#include <lemon/matching.h>
#include <lemon/smart_graph.h>
#endif

namespace tritoquad
{
namespace
{
// sin(1 degree): a corner must turn by more than this to count as strictly convex.
constexpr double MinimumCornerSine = 0.0174524064372835;

inline void Sub(const double* a, const double* b, double out[3])
{
  out[0] = a[0] - b[0];
  out[1] = a[1] - b[1];
  out[2] = a[2] - b[2];
}

inline const double* Point(const double* points, vtkIdType id)
{
  return points + 3 * id;
}
} // namespace

//------------------------------------------------------------------------------
double TriangleNormal(const double* a, const double* b, const double* c, double normal[3])
{
  double ab[3], ac[3];
  Sub(b, a, ab);
  Sub(c, a, ac);
  vtkMath::Cross(ab, ac, normal);
  const double twiceArea = vtkMath::Normalize(normal);
  return twiceArea;
}

//------------------------------------------------------------------------------
double QuadQuality(
  const double* p0, const double* p1, const double* p2, const double* p3, const double* normal)
{
  const double* p[4] = { p0, p1, p2, p3 };
  const double normalLength = vtkMath::Norm(normal);
  if (!(normalLength > 0.0))
  {
    return -1.0;
  }
  // Sides once: side i runs from corner i to corner i+1.
  double side[4][3], length2[4];
  for (int i = 0; i < 4; ++i)
  {
    Sub(p[(i + 1) % 4], p[i], side[i]);
    length2[i] = vtkMath::Dot(side[i], side[i]);
  }
  // The corner farthest from 90 degrees is the one with the largest |cos|: one asin at the end
  // instead of an acos per corner.
  double largestCosine = 0.0;
  for (int i = 0; i < 4; ++i)
  {
    const int previous = (i + 3) % 4;
    const double lengths = std::sqrt(length2[i] * length2[previous]);
    if (!(lengths > 0.0))
    {
      return -1.0;
    }
    // The corner turns the right way, and by more than one degree, about the normal.
    double cross[3];
    vtkMath::Cross(side[previous], side[i], cross);
    const double sine = vtkMath::Dot(cross, normal) / (lengths * normalLength);
    if (!(sine > MinimumCornerSine))
    {
      return -1.0;
    }
    largestCosine =
      std::max(largestCosine, std::abs(vtkMath::Dot(side[i], side[previous])) / lengths);
  }
  const double worstDeviation = std::asin(std::min(1.0, largestCosine));
  return std::max(0.0, 1.0 - worstDeviation / (vtkMath::Pi() / 2));
}

//------------------------------------------------------------------------------
void QuadCorners(
  const vtkIdType* tris, const MeshTopology& topology, vtkIdType h, vtkIdType corners[4])
{
  const vtkIdType twin = topology.Twin[h];
  corners[0] = HalfEdgeEnd(tris, h);                    // B
  corners[1] = HalfEdgeStart(tris, PrevHalfEdge(h));    // C
  corners[2] = HalfEdgeStart(tris, h);                  // A
  corners[3] = HalfEdgeStart(tris, PrevHalfEdge(twin)); // W
}

//------------------------------------------------------------------------------
void ScoreCandidatePairs(const double* points, const vtkIdType* tris, const MeshTopology& topology,
  const PairingOptions& options, std::vector<float>& quality)
{
  const vtkIdType numberOfHalfEdges = 3 * topology.NumberOfTriangles;
  AssignLarge(quality, numberOfHalfEdges, -1.0f);
  const double cosFeature = std::cos(vtkMath::RadiansFromDegrees(options.FeatureAngle));

  // Each manifold edge is scored once, from its lower half-edge, and written to both.
  vtkSMPTools::For(0, numberOfHalfEdges,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType h = begin; h < end; ++h)
      {
        const vtkIdType twin = topology.Twin[h];
        if (twin < h)
        {
          continue; // boundary, non-manifold, or scored from the twin
        }
        const vtkIdType t = TriangleOf(h);
        const vtkIdType u = TriangleOf(twin);
        if (options.Usable && (!options.Usable[t] || !options.Usable[u]))
        {
          continue;
        }
        if (options.RegionLabels && options.RegionLabels[t] != options.RegionLabels[u])
        {
          continue;
        }
        // Consistent orientation: the neighbour runs the common edge the other way.
        if (HalfEdgeStart(tris, h) != HalfEdgeEnd(tris, twin))
        {
          continue;
        }
        // Crease protection: the normals differ by at most the feature angle.
        double nt[3], nu[3];
        const vtkIdType* tp = tris + 3 * t;
        TriangleNormal(Point(points, tp[0]), Point(points, tp[1]), Point(points, tp[2]), nt);
        const vtkIdType* up = tris + 3 * u;
        TriangleNormal(Point(points, up[0]), Point(points, up[1]), Point(points, up[2]), nu);
        if (vtkMath::Dot(nt, nu) < cosFeature)
        {
          continue;
        }
        // Shape: strictly convex, and good enough.
        vtkIdType c[4];
        QuadCorners(tris, topology, h, c);
        const double mean[3] = { nt[0] + nu[0], nt[1] + nu[1], nt[2] + nu[2] };
        const double eta = QuadQuality(
          Point(points, c[0]), Point(points, c[1]), Point(points, c[2]), Point(points, c[3]), mean);
        if (eta < 0.0 || eta < options.MinimumQuality)
        {
          continue;
        }
        quality[h] = quality[twin] = static_cast<float>(eta);
      }
    });
}

//------------------------------------------------------------------------------
vtkIdType PairHalfEdge(
  const MeshTopology& topology, const std::vector<vtkIdType>& mate, vtkIdType t)
{
  const vtkIdType m = mate[t];
  if (m < 0)
  {
    return -1;
  }
  for (vtkIdType h = 3 * t; h < 3 * t + 3; ++h)
  {
    const vtkIdType twin = topology.Twin[h];
    if (twin >= 0 && TriangleOf(twin) == m)
    {
      return h;
    }
  }
  return -1;
}

namespace
{
// The neighbours in the compact form the pairing steps walk: per half-edge the triangle across it
// when joining the two is admissible, -2 - that triangle when it is a manifold neighbour that may
// not be joined, -1 on the boundary. Id is 32-bit below 2^31 triangles: the steps that follow
// jump around the mesh, and half the bytes of the topology's 64-bit twins is half the cache
// misses.
template <typename Id>
void CompactNeighbours(
  const MeshTopology& topology, const std::vector<float>& quality, std::vector<Id>& across)
{
  const vtkIdType numberOfHalfEdges = 3 * topology.NumberOfTriangles;
  ReserveLarge(across, numberOfHalfEdges);
  across.resize(numberOfHalfEdges);
  vtkSMPTools::For(0, numberOfHalfEdges,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType h = begin; h < end; ++h)
      {
        const vtkIdType twin = topology.Twin[h];
        across[h] = static_cast<Id>(
          twin < 0 ? -1 : (quality[h] >= 0.0f ? TriangleOf(twin) : -2 - TriangleOf(twin)));
      }
    });
}

// Mates between the 64-bit form the steps exchange and the compact one they work on.
template <typename To, typename From>
void CopyMates(const std::vector<From>& from, std::vector<To>& to)
{
  to.clear();
  ReserveLarge(to, from.size());
  to.assign(from.begin(), from.end());
}

// The paper's advancing front on compact ids (see PairByAdvancingFront).
template <typename Id>
void AdvancingFront(const MeshTopology& topology, const std::vector<float>& quality,
  std::vector<vtkIdType>& mateOut, Monitor* monitor)
{
  const vtkIdType n = topology.NumberOfTriangles;
  std::vector<Id> across, mate;
  CompactNeighbours(topology, quality, across);
  AssignLarge<Id>(mate, n, -1);
  std::vector<Id> front, joined;
  std::vector<Id> byDegree[3];              // front triangles with 1, 2, 3 free neighbours
  std::vector<unsigned char> inFront(n, 0); // set while a triangle is on the next front

  // Unpaired admissible neighbours of t.
  auto freeDegree = [&](Id t)
  {
    int degree = 0;
    for (vtkIdType h = 3 * vtkIdType(t); h < 3 * vtkIdType(t) + 3; ++h)
    {
      degree += across[h] >= 0 && mate[across[h]] < 0 ? 1 : 0;
    }
    return degree;
  };
  // The unpaired admissible neighbour of t with the best quality (ties: the lower id), or -1.
  auto bestFreeNeighbour = [&](Id t)
  {
    vtkIdType best = -1;
    for (vtkIdType h = 3 * vtkIdType(t); h < 3 * vtkIdType(t) + 3; ++h)
    {
      if (across[h] < 0 || mate[across[h]] >= 0)
      {
        continue;
      }
      if (best < 0 || quality[h] > quality[best] ||
        (quality[h] == quality[best] && across[h] < across[best]))
      {
        best = h;
      }
    }
    return best < 0 ? Id(-1) : across[best];
  };

  // Initial front: the triangles on the boundary (and on non-manifold edges).
  for (vtkIdType t = 0; t < n; ++t)
  {
    if (across[3 * t] == -1 || across[3 * t + 1] == -1 || across[3 * t + 2] == -1)
    {
      front.push_back(static_cast<Id>(t));
    }
  }

  vtkIdType seedCursor = 0;
  vtkIdType paired = 0;
  for (;;)
  {
    if (monitor && !monitor->Continue(n > 0 ? double(paired) / double(n) : 1.0))
    {
      break; // asked to stop: the pairs so far
    }
    // A closed component, or a region no front reaches: seed it deterministically.
    if (front.empty())
    {
      while (seedCursor < n && (mate[seedCursor] >= 0 || freeDegree(Id(seedCursor)) == 0))
      {
        ++seedCursor;
      }
      if (seedCursor == n)
      {
        break;
      }
      front.push_back(static_cast<Id>(seedCursor));
    }

    // Triangles with the fewest remaining options are paired first: they are the ones a
    // neighbour's choice would isolate. Ties go in front order (a counting sort: linear).
    for (auto& bucket : byDegree)
    {
      bucket.clear();
    }
    for (const Id t : front)
    {
      const int degree = mate[t] < 0 ? freeDegree(t) : 0;
      if (degree > 0)
      {
        byDegree[degree - 1].push_back(t);
      }
    }

    // Pair each front triangle with its best unpaired neighbour: the common edge is deleted.
    joined.clear();
    for (const auto& bucket : byDegree)
    {
      for (const Id t : bucket)
      {
        if (mate[t] >= 0)
        {
          continue;
        }
        const Id u = bestFreeNeighbour(t);
        if (u >= 0)
        {
          mate[t] = u;
          mate[u] = t;
          joined.push_back(t);
          joined.push_back(u);
          paired += 2;
        }
      }
    }

    // The next front: unpaired triangles across the outer edges of the new quads.
    front.clear();
    for (const Id q : joined)
    {
      for (vtkIdType h = 3 * vtkIdType(q); h < 3 * vtkIdType(q) + 3; ++h)
      {
        const Id a = across[h];
        if (a == -1)
        {
          continue;
        }
        const Id v = a >= 0 ? a : Id(-2 - a);
        if (mate[v] < 0 && !inFront[v])
        {
          inFront[v] = 1;
          front.push_back(v);
        }
      }
    }
    for (const Id v : front)
    {
      inFront[v] = 0;
    }
  }
  CopyMates(mate, mateOut);
}

// Whether the mesh's triangle ids fit the compact 32-bit form.
bool FitsInt32(const MeshTopology& topology)
{
  return topology.NumberOfTriangles < VTK_INT_MAX - 2;
}
} // namespace

//------------------------------------------------------------------------------
void PairByAdvancingFront(const MeshTopology& topology, const std::vector<float>& quality,
  std::vector<vtkIdType>& mate, Monitor* monitor)
{
  if (FitsInt32(topology))
  {
    AdvancingFront<std::int32_t>(topology, quality, mate, monitor);
  }
  else
  {
    AdvancingFront<vtkIdType>(topology, quality, mate, monitor);
  }
}

namespace
{
void Join(std::vector<vtkIdType>& mate, vtkIdType t, vtkIdType u)
{
  mate[t] = u;
  mate[u] = t;
}
} // namespace

//------------------------------------------------------------------------------
void PairGreedy(const MeshTopology& topology, const std::vector<float>& quality,
  std::vector<vtkIdType>& mate, Monitor* monitor)
{
  const vtkIdType n = topology.NumberOfTriangles;
  AssignLarge<vtkIdType>(mate, n, -1);
  std::vector<vtkIdType> candidates;
  for (vtkIdType h = 0; h < 3 * n; ++h)
  {
    if (quality[h] >= 0.0f && h < topology.Twin[h])
    {
      candidates.push_back(h);
    }
  }
  vtkSMPTools::Sort(candidates.begin(), candidates.end(),
    [&](vtkIdType a, vtkIdType b)
    { return quality[a] > quality[b] || (quality[a] == quality[b] && a < b); });
  const vtkIdType count = static_cast<vtkIdType>(candidates.size());
  for (vtkIdType i = 0; i < count; ++i)
  {
    if (!KeepGoing(monitor, i, count))
    {
      return;
    }
    const vtkIdType h = candidates[i];
    const vtkIdType t = TriangleOf(h);
    const vtkIdType u = TriangleOf(topology.Twin[h]);
    if (mate[t] < 0 && mate[u] < 0)
    {
      Join(mate, t, u);
    }
  }
}

namespace
{
// Edmonds' search for an augmenting path from one unpaired triangle, over the admissible pairs,
// contracting odd cycles (blossoms) so that every augmenting path within reach is found.
// Blossoms are contracted through a union-find over their bases, so a contraction costs the
// length of its cycle, not the size of the search. The per-triangle state is initialised
// lazily, when the search first touches a triangle, so one search costs only what it visits; it
// gives up after `limit` triangles.
template <typename Id>
class AugmentingPathSearch
{
public:
  /// across: CompactNeighbours; mate: compact ids, updated in place.
  AugmentingPathSearch(
    const MeshTopology& topology, const std::vector<Id>& across, std::vector<Id>& mate)
    : Across(across)
    , Mate(mate)
  {
    // Only the stamps need a value: the rest is set when a search first touches a triangle
    // (left uninitialised, the pages no search reaches are never even mapped).
    const vtkIdType n = topology.NumberOfTriangles;
    AssignLarge<std::uint32_t>(this->Stamp, n, 0);
    this->Parent.reset(new Id[n]);
    this->Base.reset(new Id[n]);
    this->Label.reset(new unsigned char[n]);
    this->OnRootPath.reset(new std::uint32_t[n]);
    AdviseHugePages(this->Parent.get(), n * sizeof(Id));
    AdviseHugePages(this->Base.get(), n * sizeof(Id));
    AdviseHugePages(this->OnRootPath.get(), n * sizeof(std::uint32_t));
  }

  /// Augment from the unpaired triangle root; true when a path was found and applied.
  bool Augment(Id root, vtkIdType limit)
  {
    if (++this->Search == 0) // the stamps wrapped around: start afresh
    {
      std::fill(this->Stamp.begin(), this->Stamp.end(), 0);
      this->Search = 1;
    }
    this->Touched = 0;
    this->Queue.clear();
    this->Touch(root);
    this->Label[root] = Outer;
    this->Queue.push_back(root);
    for (size_t head = 0; head < this->Queue.size(); ++head)
    {
      const Id v = this->Queue[head];
      for (vtkIdType h = 3 * vtkIdType(v); h < 3 * vtkIdType(v) + 3; ++h)
      {
        const Id to = this->Across[h];
        if (to < 0)
        {
          continue; // not admissible
        }
        this->Touch(to);
        if (this->Label[to] == Inner || this->Find(v) == this->Find(to))
        {
          continue; // an odd cycle's even side, or inside one blossom: nothing new
        }
        if (this->Label[to] == Outer)
        {
          // Two outer triangles joined: an odd cycle, contracted into its base.
          const Id base = this->LowestCommonAncestor(this->Find(v), this->Find(to));
          this->ContractBlossom(v, to, base);
          this->ContractBlossom(to, v, base);
          continue;
        }
        this->Parent[to] = v;
        if (this->Mate[to] < 0)
        {
          this->Flip(to);
          return true;
        }
        // Grow the tree by the pair of `to`: `to` is inner, its mate outer.
        this->Label[to] = Inner;
        const Id next = this->Mate[to];
        this->Touch(next);
        this->Label[next] = Outer;
        this->Queue.push_back(next);
      }
      if (this->Touched > limit)
      {
        return false;
      }
    }
    return false;
  }

private:
  enum : unsigned char
  {
    Unlabeled = 0,
    Outer = 1, // even distance from the root along the tree
    Inner = 2  // odd distance
  };

  // Initialise a triangle's state for this search.
  void Touch(Id v)
  {
    if (this->Stamp[v] != this->Search)
    {
      this->Stamp[v] = this->Search;
      this->Parent[v] = -1;
      this->Base[v] = v;
      this->Label[v] = Unlabeled;
      this->OnRootPath[v] = 0;
      ++this->Touched;
    }
  }

  // The base of the blossom holding v (union-find with path halving).
  Id Find(Id v)
  {
    while (this->Base[v] != v)
    {
      this->Base[v] = this->Base[this->Base[v]];
      v = this->Base[v];
    }
    return v;
  }

  // The first base common to the tree paths from the bases a and b to the root.
  Id LowestCommonAncestor(Id a, Id b)
  {
    if (++this->Mark == 0) // wrapped around: clear the marks of this search's triangles
    {
      for (const Id v : this->Queue)
      {
        this->OnRootPath[v] = 0;
      }
      this->Mark = 1;
    }
    for (;; std::swap(a, b))
    {
      if (a < 0)
      {
        continue; // this side reached the root: walk the other one
      }
      if (this->OnRootPath[a] == this->Mark)
      {
        return a;
      }
      this->OnRootPath[a] = this->Mark;
      a = this->Mate[a] < 0 ? -1 : this->Find(this->Parent[this->Mate[a]]);
    }
  }

  // Contract the cycle side from v down to base, entered from `from`: its inner triangles become
  // outer (and are searched from), and every part joins the base's set.
  void ContractBlossom(Id v, Id from, Id base)
  {
    while (this->Find(v) != base)
    {
      this->Parent[v] = from;
      from = this->Mate[v];
      if (this->Label[from] == Inner)
      {
        this->Label[from] = Outer;
        this->Queue.push_back(from);
      }
      if (this->Find(v) == v)
      {
        this->Base[v] = base;
      }
      if (this->Find(from) == from)
      {
        this->Base[from] = base;
      }
      v = this->Parent[from];
    }
  }

  // Swap the pairs along the path that ends at the unpaired triangle v.
  void Flip(Id v)
  {
    while (v >= 0)
    {
      const Id pv = this->Parent[v];
      const Id next = this->Mate[pv];
      this->Mate[v] = pv;
      this->Mate[pv] = v;
      v = next;
    }
  }

  const std::vector<Id>& Across;
  std::vector<Id>& Mate;
  std::uint32_t Search = 0;
  std::uint32_t Mark = 0;
  vtkIdType Touched = 0;
  // Per triangle: the last search that touched it, its tree parent, its blossom set, its label,
  // and the last common-ancestor walk that passed it.
  std::vector<std::uint32_t> Stamp;
  std::unique_ptr<Id[]> Parent, Base;
  std::unique_ptr<unsigned char[]> Label;
  std::unique_ptr<std::uint32_t[]> OnRootPath;
  std::vector<Id> Queue;
};

//------------------------------------------------------------------------------
template <typename Id>
vtkIdType Repair(const MeshTopology& topology, const std::vector<float>& quality,
  std::vector<vtkIdType>& mateOut, vtkIdType searchLimit, Monitor* monitor)
{
  std::vector<Id> across, mate;
  CompactNeighbours(topology, quality, across);
  CopyMates(mateOut, mate);
  AugmentingPathSearch<Id> search(topology, across, mate);
  vtkIdType paths = 0;
  const vtkIdType n = topology.NumberOfTriangles;
  for (vtkIdType s = 0; s < n; ++s)
  {
    if (!KeepGoing(monitor, s, n))
    {
      break;
    }
    if (mate[s] < 0 && (across[3 * s] >= 0 || across[3 * s + 1] >= 0 || across[3 * s + 2] >= 0) &&
      search.Augment(static_cast<Id>(s), searchLimit))
    {
      ++paths;
    }
  }
  CopyMates(mate, mateOut);
  return paths;
}
} // namespace

//------------------------------------------------------------------------------
vtkIdType RepairLeftovers(const MeshTopology& topology, const std::vector<float>& quality,
  std::vector<vtkIdType>& mate, vtkIdType searchLimit, Monitor* monitor)
{
  return FitsInt32(topology) ? Repair<std::int32_t>(topology, quality, mate, searchLimit, monitor)
                             : Repair<vtkIdType>(topology, quality, mate, searchLimit, monitor);
}

//------------------------------------------------------------------------------
bool HaveOptimalPairing()
{
#ifdef TRITOQUAD_HAVE_LEMON
  return true;
#else
  return false;
#endif
}

//------------------------------------------------------------------------------
bool PairOptimal(const MeshTopology& topology, const std::vector<float>& quality,
  std::vector<vtkIdType>& mate, Monitor* monitor)
{
#ifdef TRITOQUAD_HAVE_LEMON
  const vtkIdType n = topology.NumberOfTriangles;
  AssignLarge<vtkIdType>(mate, n, -1);
  std::vector<vtkIdType> local(n, -1); // triangle -> node of its component's graph
  std::vector<vtkIdType> members;
  vtkIdType done = 0;
  for (vtkIdType seed = 0; seed < n; ++seed)
  {
    if (local[seed] >= 0)
    {
      continue;
    }
    // The component of seed in the admissible-pair graph, by breadth-first search.
    members.assign(1, seed);
    local[seed] = 0;
    for (size_t head = 0; head < members.size(); ++head)
    {
      const vtkIdType t = members[head];
      for (vtkIdType h = 3 * t; h < 3 * t + 3; ++h)
      {
        if (quality[h] >= 0.0f)
        {
          const vtkIdType u = TriangleOf(topology.Twin[h]);
          if (local[u] < 0)
          {
            local[u] = static_cast<vtkIdType>(members.size());
            members.push_back(u);
          }
        }
      }
    }
    done += static_cast<vtkIdType>(members.size());
    if (members.size() < 2)
    {
      continue;
    }
    // Maximum-weight matching with weights that put cardinality first, quality second.
    using Graph = lemon::SmartGraph;
    Graph graph;
    graph.reserveNode(static_cast<int>(members.size()));
    std::vector<Graph::Node> nodes;
    nodes.reserve(members.size());
    for (size_t i = 0; i < members.size(); ++i)
    {
      nodes.push_back(graph.addNode());
    }
    Graph::EdgeMap<std::int64_t> weight(graph);
    const std::int64_t scale = 1000000;
    const std::int64_t first = (static_cast<std::int64_t>(members.size()) / 2 + 1) * scale;
    for (vtkIdType t : members)
    {
      for (vtkIdType h = 3 * t; h < 3 * t + 3; ++h)
      {
        if (quality[h] >= 0.0f && h < topology.Twin[h])
        {
          const Graph::Edge edge =
            graph.addEdge(nodes[local[t]], nodes[local[TriangleOf(topology.Twin[h])]]);
          weight[edge] = first + static_cast<std::int64_t>(std::lround(scale * quality[h]));
        }
      }
    }
    lemon::MaxWeightedMatching<Graph, Graph::EdgeMap<std::int64_t>> matching(graph, weight);
    matching.run();
    for (size_t i = 0; i < members.size(); ++i)
    {
      const Graph::Node other = matching.mate(nodes[i]);
      if (other != lemon::INVALID)
      {
        mate[members[i]] = members[graph.id(other)];
      }
    }
    if (monitor && !monitor->Continue(static_cast<double>(done) / static_cast<double>(n)))
    {
      return false;
    }
  }
  return true;
#else
  (void)topology;
  (void)quality;
  (void)mate;
  (void)monitor;
  return false;
#endif
}

} // namespace tritoquad
