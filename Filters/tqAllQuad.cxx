#include "tqAllQuad.h"

#include "tqPairing.h"

#include "vtkMath.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <new>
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
// Largest cost of one search step (a turn plus a 4-piece end, or a boundary end), and the number
// of buckets the search's queue needs for it.
constexpr vtkIdType MaxStep = 2 + 3 + BoundaryPenalty;
constexpr vtkIdType NumberOfBuckets = MaxStep + 1;
// A split quad's interior point is searched for only when a piece would be worse than this.
constexpr double GoodPieceQuality = 0.3;

// Local point numbering of a quad template: corners 0-3, side midpoints 4-7 (side i runs from
// corner i to corner i+1), and 8 the interior point on the removed diagonal (corners 0-2).
using LocalQuad = std::array<int, 4>;
constexpr int Interior = 8;

class AllQuadBuilder
{
public:
  AllQuadBuilder(const double* points, vtkIdType numberOfPoints, const vtkIdType* tris,
    const MeshTopology& topology, const std::vector<vtkIdType>& mate, const AllQuadOptions& options,
    AllQuadMesh& output, Monitor* monitor)
    : Points(points)
    , NumberOfPoints(numberOfPoints)
    , Tris(tris)
    , Topology(topology)
    , Mate(mate)
    , Options(options)
    , Output(output)
    , Progress(monitor)
  {
  }

  void Run()
  {
    const vtkIdType n = this->Topology.NumberOfTriangles;
    this->Output = AllQuadMesh();
    if (this->Options.Mode != AllQuadMode::KeepTriangles) // otherwise no edge gets a midpoint
    {
      AssignLarge<unsigned char>(this->Split, this->Topology.GetNumberOfEdges(), 0);
      AssignLarge<vtkIdType>(this->Midpoint, this->Topology.GetNumberOfEdges(), -1);
    }
    AssignLarge<unsigned char>(this->Divided, n, 0);
    AssignLarge<unsigned char>(this->Consumed, n, 0);
    AssignLarge<unsigned char>(this->PairSlot, n, 0);
    for (vtkIdType t = 0; t < n; ++t)
    {
      const vtkIdType h = PairHalfEdge(this->Topology, this->Mate, t);
      this->PairSlot[t] = static_cast<unsigned char>(h < 0 ? 0 : h - 3 * t);
    }

    this->MarkDividedTriangles();
    this->MarkForcedSplits();
    if (this->Options.Mode == AllQuadMode::Conforming && !this->ResolveHangingNodes())
    {
      return;
    }
    if (this->Report(0.5))
    {
      this->EmitCells();
      this->MarkHangingNodes();
    }
  }

private:
  // Progress of the whole step (resolution is the first half, the cells the second); false when
  // the caller asked to stop.
  bool Report(double fraction)
  {
    this->Stopped = this->Stopped || (this->Progress && !this->Progress->Continue(fraction));
    return !this->Stopped;
  }

  bool IsQuad(vtkIdType t) const { return this->Mate[t] >= 0; }
  // The half-edge of quad triangle t that borders its mate (the removed diagonal).
  vtkIdType PairEdge(vtkIdType t) const { return 3 * t + this->PairSlot[t]; }
  bool IsUsable(vtkIdType t) const { return !this->Options.Usable || this->Options.Usable[t]; }
  vtkIdType FaceOf(vtkIdType t) const
  {
    const vtkIdType m = this->Mate[t];
    return m < 0 ? t : std::min(t, m);
  }
  const double* P(vtkIdType id) const { return this->Points + 3 * id; }

  // The sides (half-edges) of the face whose representative is t, in the order of its corners.
  int Sides(vtkIdType t, vtkIdType sides[4]) const
  {
    if (!this->IsQuad(t))
    {
      sides[0] = 3 * t;
      sides[1] = 3 * t + 1;
      sides[2] = 3 * t + 2;
      return 3;
    }
    const vtkIdType h = this->PairEdge(t);
    const vtkIdType twin = this->Topology.Twin[h];
    sides[0] = NextHalfEdge(h);
    sides[1] = PrevHalfEdge(h);
    sides[2] = NextHalfEdge(twin);
    sides[3] = PrevHalfEdge(twin);
    return 4;
  }

  // Step 1: the triangles stage 1 left isolated are the ones divided (unless stage 2 is off).
  void MarkDividedTriangles()
  {
    if (this->Options.Mode == AllQuadMode::KeepTriangles)
    {
      return;
    }
    for (vtkIdType t = 0; t < this->Topology.NumberOfTriangles; ++t)
    {
      if (!this->IsQuad(t) && this->IsUsable(t))
      {
        this->Divided[t] = 1;
        ++this->Output.NumberOfDividedTriangles;
      }
    }
  }

  // Step 2: the edges that must get a midpoint: those of divided triangles, and in
  // subdivide-everything mode those of every quad too.
  void MarkForcedSplits()
  {
    const bool all = this->Options.Mode == AllQuadMode::SubdivideAll;
    for (vtkIdType t = 0; t < this->Topology.NumberOfTriangles; ++t)
    {
      if (this->Divided[t] || (all && this->IsQuad(t) && this->FaceOf(t) == t))
      {
        vtkIdType sides[4];
        const int count = this->Sides(t, sides);
        for (int i = 0; i < count; ++i)
        {
          this->Split[this->Topology.EdgeOf[sides[i]]] = 1;
        }
      }
    }
  }

  // --- Step 3 (conforming mode): paths between the quads that have an odd number of split sides.
  //
  // A path runs through quads, entering each by one side and leaving by another; every side it
  // crosses gets split. What a quad costs is the number of quads it adds: 1 when the path goes
  // straight through (opposite sides: cut in 2), 2 when it turns (3 pieces about an interior
  // point). The search is Dijkstra's over states (quad, entry side), numbered 4 * quad + side,
  // with these costs. Paths cross quads only: a divided triangle's sides are all split already,
  // and non-manifold edges are never split by a path.

  // Bit i set: side i of quad f gets a midpoint.
  int SplitMask(vtkIdType f) const
  {
    vtkIdType sides[4];
    this->Sides(f, sides);
    int mask = 0;
    for (int i = 0; i < 4; ++i)
    {
      mask |= this->Split[this->Topology.EdgeOf[sides[i]]] << i;
    }
    return mask;
  }

  // An odd number of split sides: the quad cannot be split into quads without a hanging node.
  static bool IsOdd(int mask)
  {
    return ((mask & 1) ^ ((mask >> 1) & 1) ^ ((mask >> 2) & 1) ^ ((mask >> 3) & 1)) != 0;
  }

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

  // Which side of quad g the half-edge h (of one of g's two triangles) is.
  int SideIndex(vtkIdType g, vtkIdType h) const
  {
    const vtkIdType pair = this->PairEdge(g);
    if (TriangleOf(h) == g)
    {
      return h == NextHalfEdge(pair) ? 0 : 1;
    }
    return h == NextHalfEdge(this->Topology.Twin[pair]) ? 2 : 3;
  }

  // The steps out of quad f entered by side `entry` (-1: f is where the path starts, and mask its
  // split sides, which are not crossed again): visit(step cost, side half-edge, neighbour quad or
  // -1 for a boundary edge, the side of the neighbour it enters).
  template <typename Visit>
  void ForEachStep(vtkIdType f, int entry, int mask, Visit&& visit) const
  {
    vtkIdType sides[4];
    this->Sides(f, sides);
    for (int j = 0; j < 4; ++j)
    {
      if (j == entry || (mask & (1 << j)))
      {
        continue;
      }
      const vtkIdType step = entry < 0 ? EndCost(mask, j) : ThroughCost(entry, j);
      const int uses = this->Topology.GetNumberOfUses(this->Topology.EdgeOf[sides[j]]);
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
      const vtkIdType g = this->FaceOf(TriangleOf(other));
      if (this->IsQuad(g))
      {
        visit(step, sides[j], g, this->SideIndex(g, other));
      }
    }
  }

  // The side half-edge through which a straight path leaves quad g entered by its side i.
  vtkIdType OppositeSide(vtkIdType g, int i) const
  {
    vtkIdType sides[4];
    this->Sides(g, sides);
    return sides[(i + 2) % 4];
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
  // the step was taken from (-1: the start quad), Owner the start (for the joint search).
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
    std::int32_t Owner;
    EntryKind Kind;
  };

  // Dial's bucket queue: every step costs at most MaxStep, so buckets cost..cost+MaxStep suffice.
  void Push(vtkIdType cost, EntryKind kind, vtkIdType item, vtkIdType parent, std::int32_t owner)
  {
    this->Buckets[cost % NumberOfBuckets].push_back({ item, parent, owner, kind });
  }

  // The quad a path enters through half-edge h.
  vtkIdType QuadAcross(vtkIdType h) const
  {
    return this->FaceOf(TriangleOf(this->Topology.Twin[h]));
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
    const std::vector<unsigned char>& odd, std::vector<std::pair<vtkIdType, vtkIdType>>* collect,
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
            this->Push(cost + step + EndCost(this->SplitMask(g), i), OddEnd, side, state, 0);
          }
          if (target < 0 || g != target)
          {
            this->Push(cost + step, State, 4 * g + i, state, 0);
          }
        });
    };
    expand(s, -1, 0, -1, this->SplitMask(s));
    const size_t numberOfFound = collect ? collect->size() : 0;
    for (vtkIdType cost = 0, idle = 0; idle < NumberOfBuckets; ++cost)
    {
      std::vector<QueueEntry>& bucket = this->Buckets[cost % NumberOfBuckets];
      idle = bucket.empty() ? idle + 1 : 0;
      if (cost > maxCost || cost >= best.Cost)
      {
        break;
      }
      // Entries of this cost may be appended while it is read (steps cost at least 1, so they
      // go to later buckets; the loop still reads by index).
      for (size_t next = 0; next < bucket.size() && cost < best.Cost; ++next)
      {
        const QueueEntry top = bucket[next];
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
          const vtkIdType g = this->QuadAcross(top.Item);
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
      this->Sides(state / 4, sides);
      const vtkIdType entry = sides[state % 4];
      this->Split[this->Topology.EdgeOf[entry]] ^= 1;
      const int parentSide = this->ParentSide[state];
      state = parentSide == FromStart ? -1 : 4 * this->QuadAcross(entry) + parentSide;
    }
  }

  // Split the edges of a path found by the last search.
  void TogglePath(const PathEnd& end)
  {
    this->Split[end.LastEdge] ^= 1;
    this->TogglePathTo(end.LastState);
  }

  // Step 3b: the odd quads the local pairs left are mostly far apart, and a search for the
  // nearest partner would cover an area growing with the square of that distance. Instead each
  // walks straight ahead through quads (in by one side, out by the opposite one: the quad strip
  // or "chord" of that side) from each of its free sides, until the boundary or another odd quad
  // (cost: its length, the cheapest a path of that many quads can be). Such walks cost their
  // length only. Their ends are matched cheapest first, and the walks are repeated while that
  // pairs some (a quad made even no longer stops a walk). Walks that hit a triangle or a
  // non-manifold edge, or close on themselves, find nothing; the odd quads left after that are
  // the next step's.
  void JoinAlongChords(std::vector<unsigned char>& odd, const std::vector<vtkIdType>& oddQuads)
  {
    struct Chord
    {
      vtkIdType Cost, Start;
      int Side;
      vtkIdType Steps;  // quads crossed after the start
      vtkIdType Target; // the odd quad reached, or -1 for the boundary
      bool operator<(const Chord& o) const
      {
        return std::tie(this->Cost, this->Start, this->Side) < std::tie(o.Cost, o.Start, o.Side);
      }
    };
    // All walks together visit at most a few times the number of states.
    vtkIdType budget = 4 * this->Topology.NumberOfTriangles;
    std::vector<Chord> chords;
    for (bool progress = true; progress && budget > 0;)
    {
      chords.clear();
      for (vtkIdType s : oddQuads)
      {
        if (!odd[s])
        {
          continue;
        }
        const int mask = this->SplitMask(s);
        vtkIdType sides[4];
        this->Sides(s, sides);
        for (int j = 0; j < 4 && budget > 0; ++j)
        {
          if (mask & (1 << j))
          {
            continue;
          }
          this->ResetSearch(); // the states of one walk, to see it close on itself
          vtkIdType cost = EndCost(mask, j);
          vtkIdType side = sides[j];
          for (vtkIdType steps = 0; budget > 0; ++steps, --budget)
          {
            const int uses = this->Topology.GetNumberOfUses(this->Topology.EdgeOf[side]);
            if (uses == 1)
            {
              chords.push_back({ cost + BoundaryPenalty, s, j, steps, -1 });
              break;
            }
            const vtkIdType g = uses == 2 ? this->QuadAcross(side) : -1;
            if (g < 0 || !this->IsQuad(g) || g == s)
            {
              break; // a triangle or a non-manifold edge ahead, or back at the start
            }
            const int i = this->SideIndex(g, this->Topology.Twin[side]);
            if (odd[g])
            {
              chords.push_back({ cost + EndCost(this->SplitMask(g), i), s, j, steps, g });
              break;
            }
            if (!this->Settle(4 * g + i, -1))
            {
              break; // the strip closes on itself
            }
            cost += 1;
            side = this->OppositeSide(g, i);
          }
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
        // Split the strip: every side the walk crossed.
        vtkIdType sides[4];
        this->Sides(c.Start, sides);
        vtkIdType side = sides[c.Side];
        for (vtkIdType steps = 0;; ++steps)
        {
          this->Split[this->Topology.EdgeOf[side]] ^= 1;
          if (steps == c.Steps)
          {
            break;
          }
          const vtkIdType g = this->QuadAcross(side);
          side = this->OppositeSide(g, this->SideIndex(g, this->Topology.Twin[side]));
        }
        odd[c.Start] = 0;
        if (c.Target >= 0)
        {
          odd[c.Target] = 0;
        }
        ++this->Output.NumberOfStripPaths;
        progress = true;
      }
    }
  }

  // Step 3 (conforming mode): give every quad an even number of split sides, the condition for
  // splitting it into quads without hanging nodes. The quads with an odd number are joined in
  // pairs by cheapest paths, or to the boundary; splitting every edge a path crosses fixes the
  // parity of its two ends and leaves the quads in between even (a T-join of the dual graph).
  // First the pairs cheaper than LocalCost are matched, cheapest first (the quads around one
  // divided triangle mostly pair with each other); the rest along quad strips (step 3b);
  // any left after that search for the cheapest unmatched quad or the boundary one by one.
  bool ResolveHangingNodes()
  {
    const vtkIdType n = this->Topology.NumberOfTriangles;
    std::vector<unsigned char> odd(n, 0);
    std::vector<vtkIdType> oddQuads;
    for (vtkIdType t = 0; t < n; ++t)
    {
      if (this->IsQuad(t) && this->FaceOf(t) == t && IsOdd(this->SplitMask(t)))
      {
        odd[t] = 1;
        oddQuads.push_back(t);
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
    std::vector<Candidate> candidates;
    const vtkIdType numberOfOdd = static_cast<vtkIdType>(oddQuads.size());
    std::vector<vtkIdType> boundaryCost(numberOfOdd, VTK_ID_MAX); // per odd quad, by index
    std::vector<std::pair<vtkIdType, vtkIdType>> found;
    for (vtkIdType k = 0; k < numberOfOdd; ++k)
    {
      const vtkIdType s = oddQuads[k];
      if ((k & 0x3FF) == 0 && !this->Report(0.25 * k / numberOfOdd))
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
    // costs the square of its reach), then along quad strips, then at any cost.
    if (!this->Report(0.25))
    {
      return false;
    }
    if (!this->JoinNearest(odd, oddQuads, NearCost, 0.25, 0.35))
    {
      return false;
    }
    this->JoinAlongChords(odd, oddQuads);
    const bool done = this->JoinNearest(odd, oddQuads, VTK_ID_MAX, 0.35, 0.5);
    std::vector<unsigned char>().swap(this->ParentSide); // not needed for the cells
    std::vector<vtkIdType>().swap(this->Settled);
    return done;
  }

  // Each odd quad left, in turn, joined to the cheapest odd quad or boundary edge within maxCost;
  // those without one stay odd (with no limit: counted as unresolved).
  bool JoinNearest(std::vector<unsigned char>& odd, const std::vector<vtkIdType>& oddQuads,
    vtkIdType maxCost, double fromProgress, double toProgress)
  {
    const vtkIdType numberOfOdd = static_cast<vtkIdType>(oddQuads.size());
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
      const PathEnd end = this->Search(s, -1, maxCost, odd, nullptr);
      if (end.Cost == VTK_ID_MAX)
      {
        odd[s] = 1;
        this->Output.NumberOfUnresolvedQuads += maxCost == VTK_ID_MAX ? 1 : 0;
        continue;
      }
      this->TogglePath(end);
      if (end.Target >= 0)
      {
        odd[end.Target] = 0;
      }
    }
    return true;
  }

  vtkIdType AddPoint(int count, const vtkIdType* ids, const double* weights)
  {
    NewPoint p;
    p.NumberOfIds = count;
    for (int i = 0; i < 3; ++i)
    {
      p.Ids[i] = i < count ? ids[i] : -1;
      p.Weights[i] = i < count ? weights[i] : 0.0;
    }
    this->Output.NewPoints.push_back(p);
    return this->NumberOfPoints + static_cast<vtkIdType>(this->Output.NewPoints.size()) - 1;
  }

  vtkIdType GetMidpoint(vtkIdType h)
  {
    const vtkIdType e = this->Topology.EdgeOf[h];
    if (this->Midpoint[e] < 0)
    {
      const vtkIdType ids[2] = { HalfEdgeStart(this->Tris, h), HalfEdgeEnd(this->Tris, h) };
      const double weights[2] = { 0.5, 0.5 };
      this->Midpoint[e] = this->AddPoint(2, ids, weights);
      if (this->Topology.GetNumberOfUses(e) == 1)
      {
        ++this->Output.NumberOfBoundaryPoints;
      }
    }
    return this->Midpoint[e];
  }

  void AddCell(
    int count, const vtkIdType* ids, vtkIdType parent, vtkIdType partner, CellOrigin origin)
  {
    this->Output.Connectivity.append(ids, count);
    this->Output.Offsets.push_back(static_cast<vtkIdType>(this->Output.Connectivity.size()));
    this->Output.Parent.push_back(parent);
    this->Output.Partner.push_back(partner);
    this->Output.Origin.push_back(origin);
  }

  // The paper's division: interior point (incentre or centroid) joined to the edge midpoints.
  void EmitDividedTriangle(vtkIdType t)
  {
    const vtkIdType* c = this->Tris + 3 * t;
    double weights[3];
    if (this->Options.Interior == InteriorPoint::Incenter)
    {
      // The incentre weighs each corner by the length of the side opposite it.
      double sum = 0.0;
      for (int i = 0; i < 3; ++i)
      {
        weights[i] = std::sqrt(
          vtkMath::Distance2BetweenPoints(this->P(c[(i + 1) % 3]), this->P(c[(i + 2) % 3])));
        sum += weights[i];
      }
      for (double& w : weights)
      {
        w /= sum;
      }
    }
    else
    {
      weights[0] = weights[1] = weights[2] = 1.0 / 3.0;
    }
    const vtkIdType interior = this->AddPoint(3, c, weights);
    const vtkIdType m[3] = { this->GetMidpoint(3 * t), this->GetMidpoint(3 * t + 1),
      this->GetMidpoint(3 * t + 2) };
    for (int i = 0; i < 3; ++i)
    {
      const vtkIdType quad[4] = { c[i], m[i], interior, m[(i + 2) % 3] };
      this->AddCell(4, quad, t, -1, DividedTriangle);
    }
    this->Consumed[t] = 1;
  }

  // The template for a quad with the split sides in mask (bit i: side i).
  static std::vector<LocalQuad> QuadTemplate(int mask)
  {
    for (int r = 0; r < 4; ++r)
    {
      const int a = r, b = (r + 1) % 4, c = (r + 2) % 4, d = (r + 3) % 4;
      if (mask == ((1 << a) | (1 << c)) && r < 2)
      {
        // Two opposite sides: cut across.
        return { { a, 4 + a, 4 + c, d }, { 4 + a, b, c, 4 + c } };
      }
      if (mask == ((1 << a) | (1 << b)))
      {
        // Two adjacent sides around corner b: three quads about the interior point.
        return { { 4 + a, b, 4 + b, Interior }, { a, 4 + a, Interior, d },
          { Interior, 4 + b, c, d } };
      }
    }
    // All four sides: four quads about the interior point.
    return { { 0, 4, Interior, 7 }, { 1, 5, Interior, 4 }, { 2, 6, Interior, 5 },
      { 3, 7, Interior, 6 } };
  }

  // The interior point of a split quad. Any point of the pair's two triangles lies on the input
  // surface: try the middle of the removed diagonal first, and when a piece would be poor, search
  // points of both triangles (barycentric grid) for the one whose worst piece is best.
  vtkIdType AddQuadInterior(vtkIdType t, vtkIdType u, const vtkIdType corners[4],
    const std::vector<LocalQuad>& pieces, double pos[9][3])
  {
    double nt[3], nu[3];
    const vtkIdType* tp = this->Tris + 3 * t;
    const vtkIdType* up = this->Tris + 3 * u;
    TriangleNormal(this->P(tp[0]), this->P(tp[1]), this->P(tp[2]), nt);
    TriangleNormal(this->P(up[0]), this->P(up[1]), this->P(up[2]), nu);
    const double normal[3] = { nt[0] + nu[0], nt[1] + nu[1], nt[2] + nu[2] };
    // Candidate = weights of corners (0, 1, 2) (first triangle) or (2, 3, 0) (second).
    auto evaluate = [&](int triangle, const double w[3])
    {
      const int c[3] = { triangle == 0 ? 0 : 2, triangle == 0 ? 1 : 3, triangle == 0 ? 2 : 0 };
      for (int k = 0; k < 3; ++k)
      {
        pos[Interior][k] = w[0] * pos[c[0]][k] + w[1] * pos[c[1]][k] + w[2] * pos[c[2]][k];
      }
      double worst = 1.0;
      for (const LocalQuad& q : pieces)
      {
        worst = std::min(worst, QuadQuality(pos[q[0]], pos[q[1]], pos[q[2]], pos[q[3]], normal));
      }
      return worst;
    };
    int bestTriangle = 0;
    double best[3] = { 0.5, 0.0, 0.5 };
    double bestQuality = evaluate(0, best);
    if (bestQuality < GoodPieceQuality)
    {
      for (int triangle = 0; triangle < 2; ++triangle)
      {
        for (int i = 1; i < 10; ++i)
        {
          for (int j = 0; i + j < 10; ++j)
          {
            const double w[3] = { 0.1 * i, 0.1 * j, 1.0 - 0.1 * (i + j) };
            const double q = evaluate(triangle, w);
            if (q > bestQuality + 1e-12)
            {
              bestQuality = q;
              bestTriangle = triangle;
              std::copy(w, w + 3, best);
            }
          }
        }
      }
    }
    const vtkIdType ids[3] = { corners[bestTriangle == 0 ? 0 : 2],
      corners[bestTriangle == 0 ? 1 : 3], corners[bestTriangle == 0 ? 2 : 0] };
    return this->AddPoint(3, ids, best);
  }

  void EmitQuad(vtkIdType t)
  {
    const vtkIdType u = this->Mate[t];
    const vtkIdType h = this->PairEdge(t);
    vtkIdType corners[4], sides[4];
    QuadCorners(this->Tris, this->Topology, h, corners);
    this->Sides(t, sides);
    const int mask = this->CutSides(t);
    if (mask == 0)
    {
      this->AddCell(4, corners, t, u, JoinedPair);
      return;
    }

    const std::vector<LocalQuad> pieces = QuadTemplate(mask);
    vtkIdType ids[9];
    double pos[9][3];
    for (int i = 0; i < 4; ++i)
    {
      ids[i] = corners[i];
      std::copy(this->P(corners[i]), this->P(corners[i]) + 3, pos[i]);
      ids[4 + i] = -1;
      if (mask & (1 << i))
      {
        ids[4 + i] = this->GetMidpoint(sides[i]);
        for (int k = 0; k < 3; ++k)
        {
          pos[4 + i][k] = 0.5 * (pos[i][k] + this->P(corners[(i + 1) % 4])[k]);
        }
      }
    }
    if (pieces.size() > 2)
    {
      ids[Interior] = this->AddQuadInterior(t, u, corners, pieces, pos);
    }
    for (const LocalQuad& q : pieces)
    {
      const vtkIdType quad[4] = { ids[q[0]], ids[q[1]], ids[q[2]], ids[q[3]] };
      this->AddCell(4, quad, t, u, SplitQuad);
    }
    this->Consumed[t] = 1;
    ++this->Output.NumberOfSplitQuads;
  }

  // The split sides quad t is cut along, or 0 when it is output whole: no split side, stage 2
  // off, hanging nodes kept (that mode), or an odd number that could not be resolved.
  int CutSides(vtkIdType t) const
  {
    const int mask = this->Split.empty() ? 0 : this->SplitMask(t);
    return IsOdd(mask) || this->Options.Mode == AllQuadMode::HangingNodes ? 0 : mask;
  }

  // The number of quads quad t becomes (the sizes of QuadTemplate's templates).
  vtkIdType PiecesOf(vtkIdType t) const
  {
    const int mask = this->CutSides(t);
    return mask == 0 ? 1 : (mask == 15 ? 4 : (mask == 5 || mask == 10 ? 2 : 3));
  }

  // Step 4: the output cells, face by face in the order of their lowest triangle id.
  void EmitCells()
  {
    const vtkIdType n = this->Topology.NumberOfTriangles;
    // Count first, so that the output arrays are allocated once, at their size.
    vtkIdType cells = 0, corners = 0;
    for (vtkIdType t = 0; t < n; ++t)
    {
      if (this->FaceOf(t) == t)
      {
        const vtkIdType pieces = this->IsQuad(t) ? this->PiecesOf(t) : (this->Divided[t] ? 3 : 1);
        cells += pieces;
        corners += this->IsQuad(t) || this->Divided[t] ? 4 * pieces : 3;
      }
    }
    this->Output.Offsets.reserve(cells + 1);
    this->Output.Connectivity.reserve(corners);
    ReserveLarge(this->Output.Parent, cells);
    ReserveLarge(this->Output.Partner, cells);
    ReserveLarge(this->Output.Origin, cells);
    for (vtkIdType t = 0; t < n; ++t)
    {
      if ((t & 0x3FFF) == 0 && !this->Report(0.5 + 0.5 * t / n))
      {
        return;
      }
      if (this->FaceOf(t) != t)
      {
        continue;
      }
      if (this->IsQuad(t))
      {
        this->EmitQuad(t);
      }
      else if (this->Divided[t])
      {
        this->EmitDividedTriangle(t);
      }
      else
      {
        this->AddCell(3, this->Tris + 3 * t, t, -1, KeptTriangle);
      }
    }
  }

  // Step 5: a midpoint is a hanging node when a face on its edge was output without it.
  void MarkHangingNodes()
  {
    this->Output.Hanging.assign(this->Output.NewPoints.size(), 0);
    if (this->Output.NewPoints.empty())
    {
      return;
    }
    const vtkIdType numberOfHalfEdges = 3 * this->Topology.NumberOfTriangles;
    for (vtkIdType h = 0; h < numberOfHalfEdges; ++h)
    {
      const vtkIdType midpoint = this->Midpoint[this->Topology.EdgeOf[h]];
      if (midpoint >= 0 && !this->Consumed[this->FaceOf(TriangleOf(h))])
      {
        unsigned char& hanging = this->Output.Hanging[midpoint - this->NumberOfPoints];
        this->Output.NumberOfHangingNodes += hanging ? 0 : 1;
        hanging = 1;
      }
    }
  }

  const double* Points;
  vtkIdType NumberOfPoints;
  const vtkIdType* Tris;
  const MeshTopology& Topology;
  const std::vector<vtkIdType>& Mate;
  const AllQuadOptions& Options;
  AllQuadMesh& Output;
  Monitor* Progress;
  bool Stopped = false;

  std::vector<unsigned char> Split;    // per edge: gets a midpoint
  std::vector<vtkIdType> Midpoint;     // per edge: its midpoint's id, or -1
  std::vector<unsigned char> Divided;  // per triangle: an isolated triangle being divided
  std::vector<unsigned char> Consumed; // per face: output with its split sides' midpoints
  std::vector<unsigned char> PairSlot; // per triangle: which of its edges borders its mate
  // Path search state, reused by every search: per state the entry side of its parent state
  // (Unsettled when no search since the last reset reached it), the states to reset, the queue.
  std::vector<unsigned char> ParentSide;
  std::vector<vtkIdType> Settled;
  std::vector<QueueEntry> Buckets[NumberOfBuckets];
};
} // namespace

//------------------------------------------------------------------------------
IdBuffer::IdBuffer(IdBuffer&& other) noexcept
  : Data(other.Data)
  , Size(other.Size)
  , Capacity(other.Capacity)
{
  other.Data = nullptr;
  other.Size = other.Capacity = 0;
}

IdBuffer& IdBuffer::operator=(IdBuffer&& other) noexcept
{
  if (this != &other)
  {
    std::free(this->Data);
    this->Data = other.Data;
    this->Size = other.Size;
    this->Capacity = other.Capacity;
    other.Data = nullptr;
    other.Size = other.Capacity = 0;
  }
  return *this;
}

IdBuffer::~IdBuffer()
{
  std::free(this->Data);
}

void IdBuffer::Grow(size_t capacity, bool filling)
{
  if (capacity <= this->Capacity)
  {
    return;
  }
  void* grown = std::realloc(this->Data, capacity * sizeof(vtkIdType));
  if (!grown)
  {
    throw std::bad_alloc();
  }
  this->Data = static_cast<vtkIdType*>(grown);
  // Only room that will be written is mapped now: a doubling's spare half may never be.
  vtkIdType* room = this->Data + this->Size;
  const size_t bytes = (capacity - this->Size) * sizeof(vtkIdType);
  if (filling)
  {
    PrepareForWriting(room, bytes);
  }
  else
  {
    AdviseHugePages(room, bytes);
  }
  this->Capacity = capacity;
}

vtkIdType* IdBuffer::release()
{
  vtkIdType* data = this->Data;
  this->Data = nullptr;
  this->Size = this->Capacity = 0;
  return data;
}

//------------------------------------------------------------------------------
void BuildAllQuadMesh(const double* points, vtkIdType numberOfPoints, const vtkIdType* tris,
  const MeshTopology& topology, const std::vector<vtkIdType>& mate, const AllQuadOptions& options,
  AllQuadMesh& output, Monitor* monitor)
{
  AllQuadBuilder(points, numberOfPoints, tris, topology, mate, options, output, monitor).Run();
}

} // namespace tritoquad
