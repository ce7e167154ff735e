#include "tqTJoinPaths.h"

#include "tqMemory.h"        // AssignLarge
#include "tqQuadTemplates.h" // HasOddSplitSides

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>

namespace tritoquad
{
namespace
{
// A path that ends on the boundary costs this much more (in added quads): a boundary midpoint
// changes the boundary's discretisation.
constexpr vtkIdType BoundaryPenalty = 2;
// Pairs of odd quads joined by paths cheaper than this are matched cheapest first.
constexpr vtkIdType LocalCost = 8;
// The odd quads left are joined by a search within this cost first, then along quad strips.
constexpr vtkIdType NearCost = 32;
// A strip walk gives up beyond this many times the square root of the number of triangles (some
// three widths of a square mesh): a strip that long winds around the surface (on a torus a strip
// can turn helically and wrap around it many times), and splitting all of it would add far more
// quads than the cheapest path, which the last searches find instead (on a torus of 4 million
// triangles: a walk of 69 thousand quads against a path of 1,300).
constexpr double MaximumWalkPerRootOfTriangles = 2.0;
// The walks that turn once, from one odd quad whose straight walks all find nothing: at most this
// many times the square root of the number of triangles, in quads crossed (a bound: the search
// they spare can number most of the mesh), turning at this many quads of each of its strips,
// spread along it (at every quad, on the benchmark's planar grid of 4 million triangles: 67 split
// quads fewer, stage 2 0.02 s longer).
constexpr double TurnedWalksPerRoot = 256.0;
constexpr vtkIdType TurnsPerStrip = 16;
// The last searches (at any cost) are guided towards their targets (the odd quads and the
// boundary) when at most this many odd quads are left: each guided search first numbers the
// quads by their distance to the targets, out to the start's (MeasureDistances).
constexpr vtkIdType MaximumGuidedTargets = 16;
// Largest cost of one search step (a turn plus a 4-piece end, or a boundary end), and the number
// of buckets the search's queue needs for it (a guided step can add 1 more to the rank).
constexpr vtkIdType MaxStep = 2 + 3 + BoundaryPenalty;
constexpr vtkIdType NumberOfBuckets = MaxStep + 2;

class TJoinPathSearch
{
public:
  TJoinPathSearch(const QuadFaces& faces, std::vector<unsigned char>& split, TJoinResult& result,
    Monitor* monitor, const std::int32_t* seamOf)
    : Faces(faces)
    , Topology(faces.GetTopology())
    , Split(split)
    , Result(result)
    , Report(monitor)
    , SeamOf(seamOf)
  {
  }

  // Give every quad an even number of split sides, the condition for
  // splitting it into quads without hanging nodes. The quads with an odd number are joined in
  // pairs by cheapest paths, or to the boundary; splitting every edge a path crosses fixes the
  // parity of its two ends and leaves the quads in between even (a T-join of the dual graph).
  // First the pairs cheaper than LocalCost are matched, cheapest first (the quads around one
  // divided triangle mostly pair with each other); the rest along quad strips (JoinAlongChords);
  // any left after that search for the cheapest unmatched quad or the boundary one by one.
  bool Run(bool alongStrips, bool farSearches, const std::vector<vtkIdType>* lookAt)
  {
    const vtkIdType n = this->Topology.NumberOfTriangles;
    LargeVector<unsigned char> odd;
    AssignLarge<unsigned char>(odd, n, 0);
    LargeVector<vtkIdType> oddQuads;
    auto look = [&](vtkIdType t)
    {
      if (!odd[t] && this->Faces.IsQuad(t) && this->Faces.FaceOf(t) == t &&
        HasOddSplitSides(this->Faces.SplitMask(t, this->Split)))
      {
        odd[t] = 1;
        oddQuads.push_back(t);
      }
    };
    // The odd quads, in ascending order: among the candidates when given (the neighbours of the
    // divided triangles: looking at every quad took 0.004-0.005 s of a million-triangle grid's
    // conforming conversion, which has 2 divided triangles).
    if (lookAt)
    {
      for (const vtkIdType t : *lookAt)
      {
        look(t);
      }
      std::sort(oddQuads.begin(), oddQuads.end());
    }
    else
    {
      for (vtkIdType t = 0; t < n; ++t)
      {
        look(t);
      }
    }
    AssignLarge<unsigned char>(this->ParentSide, 4 * n, Unsettled);

    // Local pairs, cheapest first.
    struct Candidate
    {
      vtkIdType Cost, A, B;
      bool operator<(const Candidate& o) const
      {
        return std::tie(this->Cost, this->A, this->B) < std::tie(o.Cost, o.A, o.B);
      }
    };
    LargeVector<Candidate> candidates;
    const vtkIdType numberOfOdd = static_cast<vtkIdType>(oddQuads.size());
    LargeVector<vtkIdType> boundaryCost(numberOfOdd, VTK_ID_MAX); // per odd quad, by index
    LargeVector<std::pair<vtkIdType, vtkIdType>> found;
    for (vtkIdType k = 0; k < numberOfOdd; ++k)
    {
      const vtkIdType s = oddQuads[k];
      if ((k & 0x3FF) == 0 && !this->Report(0.5 * k / numberOfOdd))
      {
        return false;
      }
      found.clear();
      this->Search(s, -1, LocalCost, odd, &found, &boundaryCost[k]);
      for (const auto& f : found)
      {
        if (f.second > s)
        {
          candidates.push_back({ f.first, k, f.second });
        }
      }
    }
    auto indexOf = [&oddQuads](vtkIdType q)
    { return std::lower_bound(oddQuads.begin(), oddQuads.end(), q) - oddQuads.begin(); };
    for (Candidate& c : candidates)
    {
      c.B = indexOf(c.B); // odd quads are in ascending order: pairs by index
    }
    std::sort(candidates.begin(), candidates.end());
    for (const Candidate& c : candidates)
    {
      const vtkIdType a = oddQuads[c.A], b = oddQuads[c.B];
      if (!odd[a] || !odd[b])
      {
        continue;
      }
      // Two boundary paths would be cheaper: leave both to the next step.
      if (boundaryCost[c.A] != VTK_ID_MAX && boundaryCost[c.B] != VTK_ID_MAX &&
        c.Cost > boundaryCost[c.A] + boundaryCost[c.B])
      {
        continue;
      }
      const PathEnd end = this->Search(a, b, VTK_ID_MAX, odd, nullptr);
      if (end.Target == b)
      {
        this->TogglePath(end);
        odd[a] = odd[b] = 0;
      }
    }

    // The rest: the cheapest unmatched quad or the boundary, first within NearCost (a search
    // costs the square of its reach), then along quad strips (unless asked not to), then at any
    // cost.
    if (!this->Report(0.5))
    {
      return false;
    }
    // One odd quad left where no path can end on a boundary (a piece of a closed surface, whose
    // boundary is all seams): every search would fail, and the ones along strips cover the
    // strips through it (on each half of Gmsh's million-triangle torus, 0.015 s of stage 2).
    const auto left =
      std::count_if(oddQuads.begin(), oddQuads.end(), [&odd](vtkIdType q) { return odd[q]; });
    if (left == 1 && !this->HasPathEnds())
    {
      alongStrips = false;
      farSearches = false;
    }
    else if (!this->JoinNearest(odd, oddQuads, NearCost, 0.5, 0.7))
    {
      return false;
    }
    if (alongStrips)
    {
      this->JoinAlongChords(odd, oddQuads);
    }
    const bool done = !farSearches || this->JoinNearest(odd, oddQuads, VTK_ID_MAX, 0.7, 1.0);
    for (vtkIdType q : oddQuads)
    {
      this->Result.NumberOfUnresolvedQuads += odd[q];
    }
    LargeVector<unsigned char>().swap(this->ParentSide); // not needed for the cells
    LargeVector<vtkIdType>().swap(this->Settled);
    return done;
  }

private:
  // Paths between the quads that have an odd number of split sides.
  //
  // A path runs through quads, entering each by one side and leaving by another; every side it
  // crosses gets split. What a quad costs is the number of quads it adds: 1 when the path goes
  // straight through (opposite sides: cut in 2), 2 when it turns (3 pieces about an interior
  // point). The search is Dijkstra's over states (quad, entry side), numbered 4 * quad + side,
  // with these costs. Paths cross quads only: a divided triangle's sides are all split already,
  // and non-manifold edges are never split by a path.

  // Cost of adding side j to an end quad whose split sides are mask (one or three of them).
  static vtkIdType EndCost(int mask, int j)
  {
    if (mask == 1 << ((j + 2) % 4))
    {
      return 1; // opposite its single split side: cut in 2
    }
    return (mask & (mask - 1)) == 0 ? 2 : 3; // adjacent: 3 pieces; a fourth side: 4 pieces
  }

  static vtkIdType ThroughCost(int entry, int exit) { return exit == (entry + 2) % 4 ? 1 : 2; }

  // The steps out of quad f entered by side `entry` (-1: f is where the path starts, and mask its
  // split sides, which are not crossed again): visit(step cost, side half-edge, neighbour quad or
  // -1 for a boundary edge, the side of the neighbour it enters). On a piece of a distributed
  // surface a start may also leave through a split side (the path then takes that midpoint
  // away): there a quad's unsplit sides may all be seams, where no path ends.
  template <typename Visit>
  void ForEachStep(vtkIdType f, int entry, int mask, Visit&& visit) const
  {
    vtkIdType sides[4];
    this->Faces.Sides(f, sides);
    for (int j = 0; j < 4; ++j)
    {
      const bool splitSide = (mask & (1 << j)) != 0;
      if (j == entry || (splitSide && !this->SeamOf))
      {
        continue;
      }
      const vtkIdType step = splitSide ? 2 : (entry < 0 ? EndCost(mask, j) : ThroughCost(entry, j));
      const int uses = this->Topology.GetNumberOfUses(this->Topology.EdgeOf[sides[j]]);
      if (uses == 1 && this->IsSeam(sides[j]))
      {
        continue; // the other piece's side of a seam: no path ends there
      }
      if (uses == 1)
      {
        visit(step, sides[j], vtkIdType(-1), -1);
        continue;
      }
      if (uses != 2)
      {
        continue;
      }
      const vtkIdType other = this->Topology.Twin[sides[j]];
      const vtkIdType g = this->Faces.FaceOf(TriangleOf(other));
      if (this->Faces.IsQuad(g))
      {
        visit(step, sides[j], g, this->Faces.SideIndex(g, other));
      }
    }
  }

  // Per state: the entry side of the state it was reached from, FromStart, or Unsettled.
  static constexpr unsigned char Unsettled = 0xFF;
  static constexpr unsigned char FromStart = 4;

  // Forget the states settled by the last search (each search resets only what it touched).
  void ResetSearch()
  {
    for (vtkIdType state : this->Settled)
    {
      this->ParentSide[state] = Unsettled;
    }
    this->Settled.clear();
    for (auto& bucket : this->Buckets)
    {
      bucket.clear();
    }
  }

  // Settle a state reached from state `parent` (-1: from the start quad); false when it was
  // settled already.
  bool Settle(vtkIdType state, vtkIdType parent)
  {
    if (this->ParentSide[state] != Unsettled)
    {
      return false;
    }
    // The parent state lies across this state's entry side: only its entry side is stored.
    this->ParentSide[state] = static_cast<unsigned char>(parent < 0 ? FromStart : parent % 4);
    this->Settled.push_back(state);
    return true;
  }

  // A queued search entry. State: Item is a state. OddEnd: Item is the half-edge through which
  // the path enters an odd quad. BoundaryEnd: Item is a boundary half-edge. Parent is the state
  // the step was taken from (-1: the start quad).
  enum EntryKind : unsigned char
  {
    State = 0,
    OddEnd = 1,
    BoundaryEnd = 2
  };
  struct QueueEntry
  {
    vtkIdType Item;
    vtkIdType Parent;
    vtkIdType Cost; // of the path so far
    EntryKind Kind;
  };

  // Dial's bucket queue, by rank: the cost, plus in a guided search the estimate of what is left
  // (0 at an end). A step adds 1 to MaxStep + 1 to the rank (the estimate never drops by more
  // than a step costs, nor grows by more than 1), so buckets rank..rank+MaxStep+1 suffice.
  void Push(vtkIdType cost, EntryKind kind, vtkIdType item, vtkIdType parent, vtkIdType estimate)
  {
    this->Buckets[(cost + estimate) % NumberOfBuckets].push_back({ item, parent, cost, kind });
  }

  // Guided searches (A*). The last odd quads can lie far apart, and the search for the cheapest
  // partner covers a ball that can wrap around the surface: on a torus of 4 million triangles, 6
  // of its 16 million states for one path of cost 1,069 (and on a surface with a boundary, a ball
  // out to the boundary's nearest edge). A guided search
  // first numbers the quads by their distance in quads to the nearest target, breadth-first from
  // the targets until the start is reached (D away) and every quad up to D is numbered (a
  // quarter of the states, each cheaper), the others counting as D + 1; then it ranks each state
  // by its cost plus that distance. Every step costs at least 1 and moves at most one quad
  // nearer, so the distance never overestimates what is left and drops by at most the step's
  // cost: the search still finds a cheapest path, but settles only the states that can lie on
  // one (0.27 million there). A start that the numbering does not reach has no path.
  bool MeasureDistances(
    vtkIdType s, const LargeVector<unsigned char>& odd, const LargeVector<vtkIdType>& oddQuads)
  {
    if (this->Distance.empty())
    {
      AssignLarge<std::int32_t>(this->Distance, this->Topology.NumberOfTriangles, -1);
    }
    LargeVector<std::int32_t>& queue = this->DistanceQueue;
    for (std::int32_t q : queue) // forget the last numbering
    {
      this->Distance[q] = -1;
    }
    queue.clear();
    for (vtkIdType q : oddQuads)
    {
      if (odd[q])
      {
        this->Distance[q] = 0;
        queue.push_back(static_cast<std::int32_t>(q));
      }
    }
    // The boundary is a target too: its quads start at 0 (an estimate that only lowers the
    // others, so still a lower bound, though a seam or non-manifold edge is no end).
    if (this->Topology.NumberOfBoundaryEdges > 0 || this->Topology.NumberOfNonManifoldEdges > 0)
    {
      if (!this->HaveBoundaryQuads)
      {
        this->FindBoundaryQuads();
      }
      for (std::int32_t q : this->BoundaryQuads)
      {
        if (this->Distance[q] < 0)
        {
          this->Distance[q] = 0;
          queue.push_back(q);
        }
      }
    }
    for (size_t next = 0; next < queue.size(); ++next)
    {
      const vtkIdType f = queue[next];
      if (this->Distance[s] >= 0 && this->Distance[f] >= this->Distance[s])
      {
        break; // every quad up to the start's distance is numbered
      }
      vtkIdType sides[4];
      this->Faces.Sides(f, sides);
      for (const vtkIdType side : sides)
      {
        if (this->Topology.Twin[side] < 0) // a boundary or non-manifold edge
        {
          continue;
        }
        const vtkIdType g = this->Faces.QuadAcross(side);
        if (this->Faces.IsQuad(g) && this->Distance[g] < 0)
        {
          this->Distance[g] = this->Distance[f] + 1;
          queue.push_back(static_cast<std::int32_t>(g));
        }
      }
    }
    this->Horizon = this->Distance[s] + 1;
    return this->Distance[s] >= 0;
  }

  // The quads with a side on the boundary (or on a non-manifold edge), for MeasureDistances.
  void FindBoundaryQuads()
  {
    for (vtkIdType t = 0; t < this->Topology.NumberOfTriangles; ++t)
    {
      if (this->Faces.IsQuad(t) && this->Faces.FaceOf(t) == t)
      {
        vtkIdType sides[4];
        this->Faces.Sides(t, sides);
        if (std::any_of(
              sides, sides + 4, [this](vtkIdType side) { return this->Topology.Twin[side] < 0; }))
        {
          this->BoundaryQuads.push_back(static_cast<std::int32_t>(t));
        }
      }
    }
    this->HaveBoundaryQuads = true;
  }

  // What a guided search estimates is left from quad g (0 when it is not guided).
  vtkIdType Estimate(vtkIdType g) const
  {
    if (!this->Guided)
    {
      return 0;
    }
    return this->Distance[g] >= 0 ? this->Distance[g] : this->Horizon;
  }

  struct PathEnd
  {
    vtkIdType Cost = VTK_ID_MAX;
    vtkIdType Target = -1;    // the odd quad reached, or -1 for the boundary
    vtkIdType LastEdge = -1;  // the edge entering Target, or the boundary edge
    vtkIdType LastState = -1; // the state the last edge was crossed from (-1: from s itself)
  };

  // Search from odd quad s. Ends: the quad `target` (when >= 0), else any quad with odd[] set,
  // or a boundary edge (at BoundaryPenalty extra). With maxCost, stops beyond that cost; with
  // collect, records the cheapest end at every odd quad instead of stopping.
  PathEnd Search(vtkIdType s, vtkIdType target, vtkIdType maxCost,
    const LargeVector<unsigned char>& odd, LargeVector<std::pair<vtkIdType, vtkIdType>>* collect,
    vtkIdType* boundaryCost = nullptr)
  {
    this->ResetSearch();
    PathEnd best;
    if (boundaryCost)
    {
      *boundaryCost = VTK_ID_MAX;
    }
    auto expand = [&](vtkIdType f, int entry, vtkIdType cost, vtkIdType state, int mask)
    {
      this->ForEachStep(f, entry, mask,
        [&](vtkIdType step, vtkIdType side, vtkIdType g, int i)
        {
          if (g < 0)
          {
            this->Push(cost + step + BoundaryPenalty, BoundaryEnd, side, state, 0);
            return;
          }
          if (g == s)
          {
            return;
          }
          if (g == target || (target < 0 && odd[g]))
          {
            this->Push(cost + step + EndCost(this->Faces.SplitMask(g, this->Split), i), OddEnd,
              side, state, 0);
          }
          if (target < 0 || g != target)
          {
            this->Push(cost + step, State, 4 * g + i, state, this->Estimate(g));
          }
        });
    };
    const vtkIdType startRank = this->Estimate(s);
    expand(s, -1, 0, -1, this->Faces.SplitMask(s, this->Split));
    const size_t numberOfFound = collect ? collect->size() : 0;
    for (vtkIdType rank = startRank, idle = 0; idle < NumberOfBuckets; ++rank)
    {
      LargeVector<QueueEntry>& bucket = this->Buckets[rank % NumberOfBuckets];
      idle = bucket.empty() ? idle + 1 : 0;
      if (rank > maxCost || rank >= best.Cost)
      {
        break;
      }
      // Entries of this rank may be appended while it is read (a guided step may keep the
      // rank); the loop reads by index.
      for (size_t next = 0; next < bucket.size() && rank < best.Cost; ++next)
      {
        const QueueEntry top = bucket[next];
        const vtkIdType cost = top.Cost;
        if (top.Kind == BoundaryEnd)
        {
          if (boundaryCost && *boundaryCost == VTK_ID_MAX)
          {
            *boundaryCost = cost;
          }
          if (!collect && target < 0)
          {
            best = { cost, -1, this->Topology.EdgeOf[top.Item], top.Parent };
          }
        }
        else if (top.Kind == OddEnd)
        {
          const vtkIdType g = this->Faces.QuadAcross(top.Item);
          if (collect)
          {
            collect->emplace_back(cost, g);
          }
          else
          {
            best = { cost, g, this->Topology.EdgeOf[top.Item], top.Parent };
          }
        }
        else if (this->Settle(top.Item, top.Parent))
        {
          expand(top.Item / 4, static_cast<int>(top.Item % 4), cost, top.Item, 0);
        }
      }
      bucket.clear();
    }
    if (collect)
    {
      // Keep the cheapest end at each odd quad (ends are found in order of cost).
      std::stable_sort(collect->begin() + numberOfFound, collect->end(),
        [](const std::pair<vtkIdType, vtkIdType>& a, const std::pair<vtkIdType, vtkIdType>& b)
        { return a.second < b.second; });
      collect->erase(
        std::unique(collect->begin() + numberOfFound, collect->end(),
          [](const std::pair<vtkIdType, vtkIdType>& a, const std::pair<vtkIdType, vtkIdType>& b)
          { return a.second == b.second; }),
        collect->end());
    }
    return best;
  }

  // Split the edges a path crossed to reach `state` from its start (walking the parent sides).
  void TogglePathTo(vtkIdType state)
  {
    while (state >= 0)
    {
      vtkIdType sides[4];
      this->Faces.Sides(state / 4, sides);
      const vtkIdType entry = sides[state % 4];
      this->Split[this->Topology.EdgeOf[entry]] ^= 1;
      const int parentSide = this->ParentSide[state];
      state = parentSide == FromStart ? -1 : 4 * this->Faces.QuadAcross(entry) + parentSide;
    }
  }

  // Split the edges of a path found by the last search.
  void TogglePath(const PathEnd& end)
  {
    this->Split[end.LastEdge] ^= 1;
    this->TogglePathTo(end.LastState);
  }

  // A strip walk's end: from odd quad Start out through its side Side, Steps quads crossed after
  // it (turning once, at the TurnAt-th of them, out through the side Turn places after its entry
  // side, when TurnAt >= 0), to the boundary (Target -1) or odd quad Target.
  struct Chord
  {
    vtkIdType Cost, Start;
    int Side;
    vtkIdType Steps;
    vtkIdType Target;
    vtkIdType TurnAt;
    int Turn;
    bool operator<(const Chord& o) const
    {
      return std::tie(this->Cost, this->Start, this->Side, this->TurnAt, this->Turn) <
        std::tie(o.Cost, o.Start, o.Side, o.TurnAt, o.Turn);
    }
  };

  // One walk from odd quad s (split sides mask) out through its side j: straight ahead through
  // quads (in by one side, out by the opposite one: the quad strip or "chord" of that side), or
  // with one turn at the turnAt-th quad (a turn costs 2, as in the searches), until the boundary
  // or another odd quad; at most maxSteps quads, each taken from budget. True with the end in
  // chord; false when it hits a triangle, a non-manifold edge or a seam, closes on itself, or
  // runs out. In length: the quads it crossed.
  bool Walk(const LargeVector<unsigned char>& odd, vtkIdType s, int mask, int j, vtkIdType turnAt,
    int turn, vtkIdType maxSteps, vtkIdType maxCost, vtkIdType& budget, Chord& chord,
    vtkIdType& length)
  {
    this->ResetSearch(); // the states of one walk, to see it close on itself
    vtkIdType sides[4];
    this->Faces.Sides(s, sides);
    vtkIdType cost = EndCost(mask, j);
    vtkIdType side = sides[j];
    length = 0;
    for (vtkIdType steps = 0; budget > 0 && steps <= maxSteps && cost < maxCost; ++steps, --budget)
    {
      const int uses = this->Topology.GetNumberOfUses(this->Topology.EdgeOf[side]);
      if (uses == 1 && this->IsSeam(side))
      {
        return false;
      }
      if (uses == 1)
      {
        chord = { cost + BoundaryPenalty, s, j, steps, -1, turnAt, turn };
        return true;
      }
      const vtkIdType g = uses == 2 ? this->Faces.QuadAcross(side) : -1;
      if (g < 0 || !this->Faces.IsQuad(g) || g == s)
      {
        return false; // a triangle or a non-manifold edge ahead, or back at the start
      }
      const int i = this->Faces.SideIndex(g, this->Topology.Twin[side]);
      if (odd[g])
      {
        chord = { cost + EndCost(this->Faces.SplitMask(g, this->Split), i), s, j, steps, g, turnAt,
          turn };
        return true;
      }
      if (!this->Settle(4 * g + i, -1))
      {
        return false; // the strip closes on itself
      }
      length = steps + 1;
      cost += steps == turnAt ? 2 : 1;
      side = this->Faces.SideAfter(g, i, steps == turnAt ? turn : 2);
    }
    return false;
  }

  // Split every side the walk of c crossed.
  void ApplyChord(const Chord& c)
  {
    vtkIdType sides[4];
    this->Faces.Sides(c.Start, sides);
    vtkIdType side = sides[c.Side];
    for (vtkIdType steps = 0;; ++steps)
    {
      this->Split[this->Topology.EdgeOf[side]] ^= 1;
      if (steps == c.Steps)
      {
        break;
      }
      const vtkIdType g = this->Faces.QuadAcross(side);
      side = this->Faces.SideAfter(
        g, this->Faces.SideIndex(g, this->Topology.Twin[side]), steps == c.TurnAt ? c.Turn : 2);
    }
  }

  // The strip walks: the odd quads the local pairs left are mostly far apart, and a search for the
  // nearest partner would cover an area growing with the square of that distance. Instead each
  // walks straight ahead from each of its free sides, until the boundary or another odd quad
  // (cost: its length, the cheapest a path of that many quads can be). Such walks cost their
  // length only. Their ends are matched cheapest first, and the walks are repeated while that
  // pairs some (a quad made even no longer stops a walk). Walks that hit a triangle or a
  // non-manifold edge, or close on themselves, find nothing. An odd quad whose straight walks all
  // find nothing then tries walks that turn once, at quads spread along its own strips (a strip
  // of a quad-dominant mesh can close on itself: on the benchmark's planar grid of 4 million
  // triangles, the last odd quad's two strips were one loop of 116 quads, and the search that
  // joined it to the boundary numbered most of the mesh first, 0.12 s of stage 2's 0.24; with the
  // turned walks stage 2 took 0.12-0.13 s, for 225 more split quads than the cheapest path gave:
  // 7,756 against 7,531, of 2 million cells). The odd quads left after that are the next step's.
  void JoinAlongChords(LargeVector<unsigned char>& odd, const LargeVector<vtkIdType>& oddQuads)
  {
    // All walks together visit at most a few times the number of states, each at most maxSteps.
    vtkIdType budget = 4 * this->Topology.NumberOfTriangles;
    const double root = std::sqrt(double(this->Topology.NumberOfTriangles));
    const vtkIdType maxSteps = static_cast<vtkIdType>(MaximumWalkPerRootOfTriangles * root);
    LargeVector<Chord> chords;
    for (bool turning : { false, true })
    {
      for (bool progress = true; progress && budget > 0;)
      {
        chords.clear();
        for (vtkIdType s : oddQuads)
        {
          if (odd[s])
          {
            this->WalksFrom(odd, s, turning, maxSteps, root, budget, chords);
          }
        }
        std::sort(chords.begin(), chords.end());
        progress = false;
        for (const Chord& c : chords)
        {
          if (!odd[c.Start] || (c.Target >= 0 && !odd[c.Target]))
          {
            continue;
          }
          this->ApplyChord(c);
          odd[c.Start] = 0;
          if (c.Target >= 0)
          {
            odd[c.Target] = 0;
          }
          ++this->Result.NumberOfStripPaths;
          progress = true;
        }
      }
    }
  }

  // The walks from odd quad s into chords: straight from each free side, or (turning) the
  // cheapest walk that turns once, when no straight one ends, within TurnedWalksPerRoot * root
  // quads of budget.
  void WalksFrom(const LargeVector<unsigned char>& odd, vtkIdType s, bool turning,
    vtkIdType maxSteps, double root, vtkIdType& budget, LargeVector<Chord>& chords)
  {
    const int mask = this->Faces.SplitMask(s, this->Split);
    Chord chord;
    vtkIdType lengths[4] = { 0, 0, 0, 0 };
    bool straight = false;
    for (int j = 0; j < 4 && budget > 0; ++j)
    {
      if (!(mask & (1 << j)) &&
        this->Walk(odd, s, mask, j, -1, 2, maxSteps, VTK_ID_MAX, budget, chord, lengths[j]))
      {
        straight = true;
        chords.push_back(chord);
      }
    }
    if (!turning || straight)
    {
      return;
    }
    // Turning at the t-th quad of a strip costs at least t + 2 more than its start: the turns
    // are tried nearest first, at TurnsPerStrip quads of each strip spread along it, until none
    // can beat the best found; a walk gives up once it costs as much as that best.
    vtkIdType own = std::min(budget, static_cast<vtkIdType>(TurnedWalksPerRoot * root));
    budget -= own;
    bool found = false;
    Chord best;
    const vtkIdType longest = *std::max_element(lengths, lengths + 4);
    for (vtkIdType t = 0; t < longest && own > 0 && (!found || best.Cost > t + 2); ++t)
    {
      for (int j = 0; j < 4; ++j)
      {
        const vtkIdType every = std::max<vtkIdType>(1, lengths[j] / TurnsPerStrip);
        if ((mask & (1 << j)) || t >= lengths[j] || t % every != 0)
        {
          continue;
        }
        for (const int turn : { 1, 3 })
        {
          vtkIdType ignored;
          if (this->Walk(odd, s, mask, j, t, turn, maxSteps, found ? best.Cost : VTK_ID_MAX, own,
                chord, ignored) &&
            (!found || chord < best))
          {
            best = chord;
            found = true;
          }
        }
      }
    }
    budget += own;
    if (found)
    {
      chords.push_back(best);
    }
  }

  // Each odd quad left, in turn, joined to the cheapest odd quad or boundary edge within maxCost;
  // those without one stay odd (with no limit: counted as unresolved).
  bool JoinNearest(LargeVector<unsigned char>& odd, const LargeVector<vtkIdType>& oddQuads,
    vtkIdType maxCost, double fromProgress, double toProgress)
  {
    const vtkIdType numberOfOdd = static_cast<vtkIdType>(oddQuads.size());
    vtkIdType left = 0;
    for (vtkIdType q : oddQuads)
    {
      left += odd[q];
    }
    const bool guided = maxCost == VTK_ID_MAX && left <= MaximumGuidedTargets;
    for (vtkIdType k = 0; k < numberOfOdd; ++k)
    {
      const vtkIdType s = oddQuads[k];
      if ((k & 0x3FF) == 0 &&
        !this->Report(fromProgress + (toProgress - fromProgress) * k / numberOfOdd))
      {
        return false;
      }
      if (!odd[s])
      {
        continue;
      }
      odd[s] = 0; // not a target of its own search
      // (A guided search whose numbering does not reach s has no path: it is not run.)
      this->Guided = guided && this->MeasureDistances(s, odd, oddQuads);
      this->Result.NumberOfGuidedSearches += guided ? 1 : 0;
      const PathEnd end =
        guided && !this->Guided ? PathEnd() : this->Search(s, -1, maxCost, odd, nullptr);
      this->Guided = false;
      if (end.Cost == VTK_ID_MAX)
      {
        odd[s] = 1; // (another search may still end on it)
        continue;
      }
      this->TogglePath(end);
      if (end.Target >= 0)
      {
        odd[end.Target] = 0;
      }
    }
    LargeVector<std::int32_t>().swap(this->Distance); // the next searches are not guided
    LargeVector<std::int32_t>().swap(this->DistanceQueue);
    return true;
  }

  // Whether the surface has an edge a path can end on: a boundary edge that is no seam.
  bool HasPathEnds() const
  {
    for (vtkIdType e = 0; e < this->Topology.GetNumberOfEdges(); ++e)
    {
      if (this->Topology.GetNumberOfUses(e) == 1 && !(this->SeamOf && this->SeamOf[e] >= 0))
      {
        return true;
      }
    }
    return false;
  }

  bool IsSeam(vtkIdType h) const
  {
    return this->SeamOf && this->SeamOf[this->Topology.EdgeOf[h]] >= 0;
  }

  const QuadFaces& Faces;
  const MeshTopology& Topology;
  std::vector<unsigned char>& Split; // per edge: gets a midpoint
  TJoinResult& Result;
  ProgressReport Report;
  const std::int32_t* SeamOf; // per edge: a seam with another piece (>= 0), or null
  // Search state, reused by every search: per state the entry side of its parent state
  // (Unsettled when no search since the last reset reached it), the states to reset, the queue.
  LargeVector<unsigned char> ParentSide;
  LargeVector<vtkIdType> Settled;
  LargeVector<QueueEntry> Buckets[NumberOfBuckets];
  // Guided searches: whether the search is, per triangle its quad's distance in quads to the
  // nearest target (-1: beyond the horizon, or not a quad), the quads numbered, and the estimate
  // beyond them.
  bool Guided = false;
  LargeVector<std::int32_t> Distance;
  LargeVector<std::int32_t> DistanceQueue;
  vtkIdType Horizon = 0;
  // The quads on the boundary, found once (FindBoundaryQuads).
  LargeVector<std::int32_t> BoundaryQuads;
  bool HaveBoundaryQuads = false;
};
} // namespace

//------------------------------------------------------------------------------
bool MakeSplitSidesEven(const QuadFaces& faces, std::vector<unsigned char>& split,
  TJoinResult& result, Monitor* monitor, bool alongStrips, const std::int32_t* seamOf,
  bool farSearches, const std::vector<vtkIdType>* candidates)
{
  result = TJoinResult();
  return TJoinPathSearch(faces, split, result, monitor, seamOf)
    .Run(alongStrips, farSearches, candidates);
}

} // namespace tritoquad
