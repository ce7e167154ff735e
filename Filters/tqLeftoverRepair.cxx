#include "tqLeftoverRepair.h"

#include "tqMemory.h" // AssignLarge, PrepareForWriting, Prefetch

#include "vtkMath.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new> // bad_alloc

namespace tritoquad
{
namespace
{
// Edmonds' search for an augmenting path from one unpaired triangle, over the admissible pairs,
// contracting odd cycles (blossoms) so that every augmenting path within reach is found.
// Blossoms are contracted through a union-find over their bases, so a contraction costs the
// length of its cycle, not the size of the search. The per-triangle state is initialised
// lazily, when the search first touches a triangle, so one search costs only what it visits; it
// gives up after `limit` triangles.
//
// AugmentAll is the same search grown from every unpaired triangle at once (a forest of
// alternating trees, one per root, in one breadth-first queue): where two trees meet, the path
// between their roots is augmented and both trees are dissolved. With regrow, their triangles are
// free for the other trees to grow into, and a phase that runs out of triangles to grow proves
// the matching maximum; without, they stay out of the phase, and only a phase that finds no path
// proves it (Berge's theorem).
//
// Triangle ids are 32-bit (the topology's): the search jumps around the mesh, and half the bytes
// is half the cache misses.
using Id = std::int32_t;

// With this many trees left or fewer, a phase regrows into the trees of the paths it found and
// runs to its end: each path then costs at most a pass of the mesh, where a phase that does not
// regrow (and so finds about one path among so few trees) costs a pass per path. (Measured on
// the half of Gmsh's million-triangle frontal square: 4 phases and 0.145 s, 2 phases and 0.12 s.)
constexpr size_t FewRoots = 8;

// The weight of the distance to the nearest odd cycle in a guided phase's order (see
// GuideTowardsOddCycles): a pair step costs 2, and a step that takes the tree 2 triangles nearer
// an odd cycle costs 2 - 2 * 4, so the tree takes it at once; a step away costs 10. Measured
// with tritoquad_repair, queue entries per triangle of the phases on Gmsh's frontal squares of 1
// and 4 million triangles: weight 1: 0.96 / 0.83; 2: 0.64 / 0.75; 3: 0.57 / 0.68; 4: 0.51 /
// 0.62; 6: 0.43 / 0.56 (breadth-first: 0.63 / 1.76). With 6 the paths are longer (251 pairs in
// the mean at a million triangles, against 237 with 4 and 217 breadth-first: each pair a path
// swaps replaces one the front chose for its quality). From 7 on, a step away would cost more
// than the 16 keys of Later hold.
constexpr std::ptrdiff_t OddCycleWeight = 4;

class AugmentingPathSearch
{
public:
  /// admissible: AdmissibleSides; mate: the pairing to repair, copied into the search's state
  /// and changed with it (MateOf).
  AugmentingPathSearch(const MeshTopology& topology, const LargeVector<unsigned char>& admissible,
    LargeVector<vtkIdType>& mate)
    : Twin(topology.Twin)
    , Out(mate.data())
    , Closed(topology.NumberOfBoundaryEdges == 0 && topology.NumberOfNonManifoldEdges == 0)
  {
    // Only the stamps (0: no search yet), the mates and the admissible neighbours need a value:
    // the rest is set when a search first touches a triangle. Every record is written here, so
    // its pages are mapped in one call first (PrepareForWriting): at a million triangles that
    // takes 0.005-0.007 s, where faulting them in one by one as the loop wrote them took
    // 0.010-0.045 s.
    this->Size = topology.NumberOfTriangles;
    const size_t bytes = this->Size * sizeof(TriangleState);
    // On a cache line of its own each (AllocateLarge's blocks from malloc are aligned to 16
    // bytes only): 64 bytes more.
    this->Storage.reset(static_cast<unsigned char*>(AllocateLarge(bytes + 64)));
    const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(this->Storage.get());
    this->Node = reinterpret_cast<TriangleState*>((start + 63) & ~std::uintptr_t(63));
    PrepareForWriting(this->Node, bytes);
    for (vtkIdType v = 0; v < this->Size; ++v)
    {
      TriangleState& node = this->Node[v];
      node.Stamp = 0;
      node.Walked = 0;
      node.Distance = Unreached;
      node.Mate = static_cast<Id>(mate[v]);
      for (int i = 0; i < 3; ++i)
      {
        node.Neighbour[i] = (admissible[v] >> i) & 1 ? this->Across(3 * v + i) : Id(-1);
      }
      if (mate[v] < 0 && admissible[v] != 0)
      {
        this->Unpaired.push_back(static_cast<Id>(v));
      }
    }
  }

  /// One phase of the search grown from all the roots (unpaired triangles) at once, taking at
  /// most reach triangles from its queue: returns the number of paths applied; finished when the
  /// phase proves the pairing a maximum matching (see above).
  vtkIdType AugmentAll(
    const LargeVector<Id>& roots, size_t reach, bool regrow, bool& finished, Monitor* monitor)
  {
    finished = false;
    this->Regrow = regrow;
    this->StartSearch();
    this->Dead.assign(roots.size(), 0);
    this->WaitHead.assign(roots.size(), -1);
    this->Waiting.clear();
    for (size_t i = 0; i < roots.size(); ++i)
    {
      const Id r = roots[i];
      this->Touch(r);
      this->Node[r].Label = Outer;
      this->Node[r].Root = static_cast<Id>(i);
      this->Queue.push_back(r);
    }
    for (std::vector<Id>& later : this->Later)
    {
      later.clear();
    }
    this->LaterCount = 0;
    size_t key = 0; // (guided: the key of the outer triangles in the queue from head on)
    vtkIdType paths = 0;
    // An augmenting path joins two unpaired triangles: once at most one tree is left, none is
    // left to find (Berge), however far that last tree could still grow.
    size_t alive = roots.size();
    size_t head = 0;
    for (;; ++head)
    {
      if (head == this->Queue.size() && !this->TakeLater(key))
      {
        break;
      }
      if (alive <= 1)
      {
        finished = true;
        return paths;
      }
      if (head >= reach && alive > FewRoots)
      {
        return paths; // spent: the driver starts afresh from the roots left
      }
      // Progress: the second half of the step, by the queue against a few passes of the mesh.
      if ((head & 0xFFFF) == 0 && monitor &&
        !monitor->Continue(0.5 + 0.5 * std::min(1.0, double(head) / (4.0 * this->Size))))
      {
        this->Stopped = true;
        return paths;
      }
      // Ask for what later entries will read (tqMemory.h Prefetch): the trees of a phase spread
      // over the whole mesh, and at 4 million triangles a phase waited for each entry's data.
      // PrefetchDistance entries ahead, the entry's own state; half as far ahead (it has arrived
      // by then, with the entry's neighbours), its neighbours' state; a quarter as far, the
      // state of their mates (the triangles a step makes outer). On Gmsh's frontal square the
      // repair took 0.46 s with the first two, 0.73 s without, at 4 million triangles.
      // (Written here, not in a function of its own: see Prefetch.)
      if (head + PrefetchDistance < this->Queue.size())
      {
        Prefetch(&this->Node[this->Queue[head + PrefetchDistance]]);
      }
      if (head + PrefetchDistance / 2 < this->Queue.size())
      {
        const Id ahead = this->Queue[head + PrefetchDistance / 2];
        for (const Id to : this->Node[ahead].Neighbour)
        {
          if (to >= 0)
          {
            Prefetch(&this->Node[to]);
          }
        }
      }
      if (head + PrefetchDistance / 4 < this->Queue.size())
      {
        const Id ahead = this->Queue[head + PrefetchDistance / 4];
        for (const Id to : this->Node[ahead].Neighbour)
        {
          if (to >= 0 && this->Node[to].Mate >= 0)
          {
            Prefetch(&this->Node[this->Node[to].Mate]);
          }
        }
      }
      ++this->Taken;
      const Id v = this->Queue[head];
      if (this->Node[v].Label != Outer || this->IsDead(this->Node[v].Root))
      {
        continue; // in a tree a path used (or since taken into another tree as inner)
      }
      // The blossom of v (changes only when a cycle through v is contracted).
      Id blossom = this->Find(v);
      for (vtkIdType h = 3 * vtkIdType(v); h < 3 * vtkIdType(v) + 3; ++h)
      {
        const Id to = this->Neighbour(h);
        if (to < 0)
        {
          continue; // not admissible
        }
        if (!this->Regrow && this->InUsedTree(to))
        {
          continue;
        }
        this->Refresh(to);
        if (blossom == this->Find(to))
        {
          continue; // inside one blossom
        }
        if (this->Node[to].Label == Inner)
        {
          if (this->Regrow && this->Node[to].Root != this->Node[v].Root)
          {
            // Inner in another tree: nothing through it now, but if a path uses that tree, `to`
            // is free again and v must look again (when the phase regrows).
            this->Waiting.push_back({ v, this->WaitHead[this->Node[to].Root] });
            this->WaitHead[this->Node[to].Root] = static_cast<Id>(this->Waiting.size() - 1);
          }
          continue;
        }
        if (this->Node[to].Label == Outer && this->Node[to].Root == this->Node[v].Root)
        {
          const Id base = this->LowestCommonAncestor(blossom, this->Find(to));
          this->ContractBlossom(v, to, base);
          this->ContractBlossom(to, v, base);
          blossom = this->Find(v);
          continue;
        }
        if (this->Node[to].Label == Outer)
        {
          // Two trees meet: root(to) ... to - v ... root(v). First the path from to to its
          // root, then, entering to from v, the rest.
          const Id otherRoot = this->Node[to].Root;
          const vtkIdType pairs = this->Node[to].Mate >= 0 ? this->Flip(this->Node[to].Mate) : 0;
          this->Node[to].Parent = v;
          const Id root = this->Node[v].Root;
          this->PathDone(pairs + this->Flip(to));
          this->Dissolve(root);
          this->Dissolve(otherRoot);
          ++paths;
          alive -= 2;
          break;
        }
        this->Node[to].Parent = v;
        if (this->Node[to].Mate < 0)
        {
          const Id root = this->Node[v].Root;
          // An unpaired triangle that is no root (none can be reached: those are the ones proven
          // unpairable, see Exhausted; kept for safety).
          this->PathDone(this->Flip(to));
          this->Dissolve(root);
          ++paths;
          alive -= 1;
          break;
        }
        this->Node[to].Label = Inner;
        this->Node[to].Root = this->Node[v].Root;
        const Id next = this->Node[to].Mate;
        this->Refresh(next);
        this->Node[next].Label = Outer;
        this->Node[next].Root = this->Node[v].Root;
        this->PushGrown(next, v, key);
      }
    }
    // Nothing left to grow: with the used trees' triangles free to grow into, or with no tree
    // used at all, no augmenting path is left (Berge).
    finished = head == this->Queue.size() && (this->Regrow || paths == 0);
    return paths;
  }

  /// The pairing as it stands: the mate of v, -1 for none. (The pairing given to the
  /// constructor changes with it.)
  Id MateOf(vtkIdType v) const { return this->Node[v].Mate; }

  /// The triangles that can be unpaired with an admissible side, in increasing order: those the
  /// pairing given left so, and those a hole was moved to since (GatherHoles). A step that looks
  /// for the triangles still unpaired reads these instead of every triangle's state (a pass of
  /// 32 bytes a triangle: there were five of them in a repair).
  const LargeVector<Id>& Candidates()
  {
    if (!this->UnpairedSorted)
    {
      std::sort(this->Unpaired.begin(), this->Unpaired.end());
      this->Unpaired.erase(
        std::unique(this->Unpaired.begin(), this->Unpaired.end()), this->Unpaired.end());
      this->UnpairedSorted = true;
    }
    return this->Unpaired;
  }

  bool WasStopped() const { return this->Stopped; }

  /**
   * From now on the phases (AugmentAll) take their outer triangles towards the nearest odd
   * cycle first: by depth plus OddCycleWeight times the triangle's distance (in steps across
   * admissible edges) to the nearest triangle with a corner of odd degree, instead of by depth
   * alone (Edmonds' search may take its outer triangles in any order). Seam points
   * (RepairGeometry::SeamPoints) are not counted, nor, where there are seam points, any other
   * boundary point. Returns false, and the order stays
   * breadth-first, where such corners are too common for the distances to tell anything (more
   * than one triangle in 16 has one) or where there are none. See RepairLeftovers for why and
   * what it saves.
   */
  bool GuideTowardsOddCycles()
  {
    const vtkIdType* tris = this->Geometry.Triangles;
    if (!tris)
    {
      return false;
    }
    vtkIdType numberOfPoints = this->Geometry.NumberOfPoints;
    if (numberOfPoints <= 0)
    {
      for (vtkIdType k = 0; k < 3 * this->Size; ++k)
      {
        numberOfPoints = std::max(numberOfPoints, tris[k] + 1);
      }
    }
    // Which points have an odd number of triangles.
    LargeVector<unsigned char> odd;
    AssignLarge<unsigned char>(odd, numberOfPoints, 0);
    for (vtkIdType k = 0; k < 3 * this->Size; ++k)
    {
      odd[tris[k]] ^= 1;
    }
    for (vtkIdType k = 0; k < this->Geometry.NumberOfSeamPoints; ++k)
    {
      odd[this->Geometry.SeamPoints[k]] = 0;
    }
    // On a piece with seams, no boundary point counts: measured on the pieces of Gmsh's
    // million-triangle frontal square (2 ranks), the second half's phase took 1.57 queue entries
    // per triangle with the surface's own boundary counted, and its repair step 0.049 s; without,
    // 0.035 s (the first half's 0.026-0.029 -> 0.024 s). On a whole surface its boundary counts:
    // Gmsh's inner points of odd degree lie in the rows next to it, and the boundary points give
    // the trees a band of distance 0 all along it (the whole square without them: 0.77 entries
    // per triangle against 0.51).
    if (this->Geometry.NumberOfSeamPoints > 0)
    {
      for (vtkIdType h = 0; h < 3 * this->Size; ++h)
      {
        if (this->Twin[h] < 0)
        {
          odd[tris[h]] = 0;
          odd[tris[NextHalfEdge(h)]] = 0;
        }
      }
    }
    // The triangles with an odd corner (distance 0) start a breadth-first pass, one distance
    // after the other (only two at a time are held: a wave's length, not the mesh).
    LargeVector<Id> wave, next;
    const size_t most = static_cast<size_t>(this->Size / 16);
    for (vtkIdType t = 0; t < this->Size; ++t)
    {
      if (odd[tris[3 * t]] | odd[tris[3 * t + 1]] | odd[tris[3 * t + 2]])
      {
        if (wave.size() == most)
        {
          return false;
        }
        wave.push_back(static_cast<Id>(t));
      }
    }
    LargeVector<unsigned char>().swap(odd);
    if (wave.empty())
    {
      return false; // no odd cycle to head for (seams apart, the triangles make two classes)
    }
    for (const Id t : wave)
    {
      this->Node[t].Distance = 0;
    }
    for (std::uint32_t distance = 1; !wave.empty();
         distance = std::min(distance + 1, Unreached - 1), wave.swap(next))
    {
      next.clear();
      const size_t size = wave.size();
      for (size_t i = 0; i < size; ++i)
      {
        // (Read in the order the pass reaches them, far apart: as in AugmentAll.)
        if (i + PrefetchDistance < size)
        {
          Prefetch(&this->Node[wave[i + PrefetchDistance]]);
        }
        if (i + PrefetchDistance / 2 < size)
        {
          for (const Id u : this->Node[wave[i + PrefetchDistance / 2]].Neighbour)
          {
            if (u >= 0)
            {
              Prefetch(&this->Node[u]);
            }
          }
        }
        for (const Id u : this->Node[wave[i]].Neighbour)
        {
          if (u >= 0 && this->Node[u].Distance == Unreached)
          {
            this->Node[u].Distance = distance;
            next.push_back(u);
          }
        }
      }
    }
    this->Guided = true;
    return true;
  }

  /**
   * After a phase that proved the matching maximum (AugmentAll set finished): with two trees or
   * more left, every tree is grown as far as it can, and the unpaired triangles a maximum matching
   * must leave on a closed part of the surface are moved next to each other, two by two. There
   * stage 2 can end a T-join path only at another divided triangle, and the two a maximum matching
   * leaves are as far apart as the fronts made them (on Gmsh's 4-million-triangle torus, a path of
   * 1,057 split quads between them). The root of a tree can give its hole to any outer triangle of
   * its tree: swapping the pairs along the tree path from there keeps as many pairs (an alternating
   * path of even length) and every quad a quad. Where an outer triangle of one tree borders another
   * tree, the two holes go to it and to the outer triangle nearest it in the other tree (itself, or
   * the mate of the inner one it borders), so that stage 2 joins the two divided triangles across a
   * quad or two. The contacts across admissible edges are read from the waiting lists of a phase
   * that regrows, in the order of the roots; then, if two trees are left, a pass over the triangles
   * finds the others (across any edge: a crease between two patches of odd size, say) in the
   * order of their ids. A tree in a part of the surface with a boundary is left as it is: its
   * T-join path can end there; a tree that borders none left is not moved.
   */
  void GatherHoles(const LargeVector<Id>& roots, const LargeVector<unsigned char>* open = nullptr)
  {
    // Per root: whether its tree is settled (its hole moved, or left where it is: see below).
    // The trees left and not settled: with fewer than two there is nothing to gather (and a
    // phase that ends once one tree is left has not grown it to its end).
    LargeVector<unsigned char> settled(roots.size(), 0);
    auto treesLeft = [&]()
    {
      size_t left = 0;
      for (size_t r = 0; r < roots.size(); ++r)
      {
        left += !this->IsDead(static_cast<Id>(r)) && !settled[r] ? 1 : 0;
      }
      return left;
    };
    if (treesLeft() < 2)
    {
      return;
    }
    // Whether t is in the tree of a root still unpaired (a tree this phase has not used).
    auto inLiveTree = [this](Id t)
    {
      return this->Node[t].Stamp == this->Search && this->Node[t].Label != Unlabeled &&
        !this->IsDead(this->Node[t].Root);
    };
    // The trees in a part of the surface (connected across manifold edges) that has a boundary
    // or a non-manifold edge are not moved: their T-join paths can end there. (Searched from
    // their roots only when the surface has such edges at all; open: already known, per root.)
    const Id n = static_cast<Id>(this->Size);
    if (!this->Closed)
    {
      settled =
        open ? *open : this->InOpenParts(roots, [this](size_t i) { return !this->IsDead(Id(i)); });
    }
    // The holes of t's tree (t outer in it) and of a tree across one of t's edges.
    auto gatherAt = [&](Id t)
    {
      if (!inLiveTree(t) || this->Node[t].Label != Outer || settled[this->Node[t].Root])
      {
        return;
      }
      for (vtkIdType h = 3 * vtkIdType(t); h < 3 * vtkIdType(t) + 3; ++h)
      {
        const Id w = this->Across(h);
        if (w < 0 || !inLiveTree(w) || this->Node[w].Root == this->Node[t].Root ||
          settled[this->Node[w].Root])
        {
          continue;
        }
        const Id other = this->Node[w].Label == Outer ? w : this->Node[w].Mate;
        settled[this->Node[t].Root] = settled[this->Node[w].Root] = 1;
        this->MoveHole(t);
        this->MoveHole(other);
        return;
      }
    };
    if (this->Regrow)
    {
      // Where two trees left touch across an admissible edge, an outer triangle of one met an
      // inner one of the other and waits on its tree's list: those lists hold these contacts.
      for (size_t r = 0; r < roots.size(); ++r)
      {
        for (Id w = this->IsDead(static_cast<Id>(r)) ? -1 : this->WaitHead[r]; w >= 0;
             w = this->Waiting[w].Next)
        {
          gatherAt(this->Waiting[w].Triangle);
        }
      }
    }
    // The trees that touch across edges no pair may cross (a crease, a region border), or all
    // after a phase that does not regrow: a pass over the triangles, if two trees are left.
    if (treesLeft() >= 2)
    {
      for (Id t = 0; t < n; ++t)
      {
        gatherAt(t);
      }
    }
  }

  /**
   * With gatherHoles, after the phases: the holes left that include triangles proven unpairable
   * (see Exhausted; they were no roots of the phases), gathered as GatherHoles gathers the
   * others. On a closed surface with two holes left, one of them proven unpairable, GatherPair
   * (below); otherwise, or if that finds no contact, every hole's tree grown to its end in one
   * more phase (it finds no path: the pairing is a maximum matching), then GatherHoles; not when
   * fewer than two holes are in closed parts of the surface (GatherHoles moves no other).
   * searchLimit: the bound of the searches that proved them unpairable.
   */
  void GatherUnpairable(const LargeVector<Id>& holes, const LargeVector<Id>& unpairable,
    vtkIdType searchLimit, Monitor* monitor)
  {
    if (holes.size() < 2)
    {
      return;
    }
    auto isUnpairable = [&unpairable](Id t)
    { return std::binary_search(unpairable.begin(), unpairable.end(), t); };
    if (this->Closed && holes.size() == 2 && (isUnpairable(holes[0]) || isUnpairable(holes[1])))
    {
      const bool first = isUnpairable(holes[0]);
      if (this->GatherPair(first ? holes[0] : holes[1], first ? holes[1] : holes[0], searchLimit))
      {
        return;
      }
    }
    LargeVector<unsigned char> open;
    if (!this->Closed)
    {
      open = this->InOpenParts(holes, [](size_t) { return true; });
      if (std::count(open.begin(), open.end(), 0) < 2)
      {
        return;
      }
    }
    bool finished = false;
    this->AugmentAll(holes, size_t(-1), true, finished, monitor);
    if (finished && !this->Stopped)
    {
      this->GatherHoles(holes, this->Closed ? nullptr : &open);
    }
  }

  /// For a RepairReport: since the last call, the queue entries taken, the longest path and the
  /// pairs swapped.
  void TakeFigures(RepairReport::Step& step)
  {
    step.QueueEntries = this->Taken;
    step.LongestPath = this->LongestPath;
    step.PairsSwapped = this->Swapped;
    this->Taken = 0;
    this->LongestPath = 0;
    this->Swapped = 0;
  }

  /// The geometry that guides Augment (see RepairGeometry).
  void SetGeometry(const RepairGeometry& geometry) { this->Geometry = geometry; }

  /// Augment from the unpaired triangle root; true when a path was found and applied. With a
  /// target (and geometry), the outer triangles nearest the target are searched from first,
  /// else the search is breadth-first. When it finds none, Exhausted tells whether it grew its
  /// tree to the end (within the limit).
  bool Augment(Id root, vtkIdType limit, const double* target = nullptr)
  {
    this->StartSearch();
    this->Touch(root);
    this->Node[root].Label = Outer;
    this->Queue.push_back(root);
    this->Guiding = target != nullptr && this->Geometry.Points != nullptr;
    if (this->Guiding)
    {
      this->StartGuiding(root, target);
    }
    const bool found = this->Grow(limit);
    if (this->Guiding)
    {
      this->ClearBuckets();
      this->Guiding = false;
    }
    return found;
  }

  /// Whether the last Augment that found no path grew its tree to the end: then no augmenting
  /// path starts at its root, now or after any other path is swapped (Edmonds: swapping a path
  /// never opens one from a root whose tree was exhausted), and its triangle stays unpaired in
  /// every maximum matching that the repair can still reach.
  bool Exhausted() const { return this->TreeExhausted; }

  /**
   * The alternating tree of the unpaired triangle root grown towards target (as a guided
   * Augment) until `wanted` of candidates (sorted) are outer in it, or it is exhausted or has
   * touched limit triangles: those candidates, in the order the search took them (nearest
   * first). The tree stays for MoveHole until the next search. (Should it find an augmenting
   * path, which a maximum matching has none of, the path is swapped: root is paired then.)
   */
  std::vector<Id> GrowTowards(Id root, const std::vector<vtkIdType>& candidates, size_t wanted,
    vtkIdType limit, const double* target)
  {
    this->Collect = &candidates;
    this->CollectWanted = wanted;
    this->Collected.clear();
    this->Augment(root, limit, target);
    this->Collect = nullptr;
    return this->Collected;
  }

  /// Gives the hole of the last search's tree to v, an outer triangle of it (GrowTowards).
  void GiveHoleTo(Id v) { this->MoveHole(v); }

private:
  // Augment's search, from the outer triangles in the queue (or the buckets, when guiding).
  bool Grow(vtkIdType limit)
  {
    this->TreeExhausted = false;
    for (size_t head = 0; this->Guiding ? this->Pending > 0 : head < this->Queue.size(); ++head)
    {
      ++this->Taken;
      const Id v = this->Guiding ? this->TakeNearest() : this->Queue[head];
      if (this->StopAt && this->BordersStopAt(v))
      {
        return false; // (GatherPair: v is where the holes meet)
      }
      if (this->Collect &&
        std::binary_search(this->Collect->begin(), this->Collect->end(), vtkIdType(v)))
      {
        this->Collected.push_back(v);
        if (this->Collected.size() >= this->CollectWanted)
        {
          return false; // (GrowTowards: enough of the candidates are outer)
        }
      }
      // Each search starts in a part of the mesh no step has read for a while, so most of what
      // it reads misses the caches, and each neighbour's reads wait for the one before (its
      // state, then its mate's state and first point). Asked for first, the neighbours' are under
      // way together (see Prefetch; the speed benchmark's million-triangle grids: the bounded
      // searches 0.028 -> 0.027 s curved, 0.027 -> 0.025 s planar).
      for (const Id to : this->Node[v].Neighbour)
      {
        if (to >= 0)
        {
          Prefetch(&this->Node[to]);
        }
      }
      for (const Id to : this->Node[v].Neighbour)
      {
        const Id m = to >= 0 ? this->Node[to].Mate : -1;
        if (m >= 0)
        {
          Prefetch(&this->Node[m]);
          if (this->Guiding)
          {
            Prefetch(this->Geometry.Triangles + 3 * vtkIdType(m));
          }
        }
      }
      Id blossom = this->Find(v); // (as in AugmentAll)
      for (vtkIdType h = 3 * vtkIdType(v); h < 3 * vtkIdType(v) + 3; ++h)
      {
        const Id to = this->Neighbour(h);
        if (to < 0)
        {
          continue; // not admissible
        }
        this->Touch(to);
        if (this->Node[to].Label == Inner || blossom == this->Find(to))
        {
          continue; // an odd cycle's even side, or inside one blossom: nothing new
        }
        if (this->Node[to].Label == Outer)
        {
          // Two outer triangles joined: an odd cycle, contracted into its base.
          const Id base = this->LowestCommonAncestor(blossom, this->Find(to));
          this->ContractBlossom(v, to, base);
          this->ContractBlossom(to, v, base);
          blossom = this->Find(v);
          continue;
        }
        this->Node[to].Parent = v;
        if (this->Node[to].Mate < 0)
        {
          this->PathDone(this->Flip(to));
          return true;
        }
        // Grow the tree by the pair of `to`: `to` is inner, its mate outer.
        this->Node[to].Label = Inner;
        const Id next = this->Node[to].Mate;
        this->Touch(next);
        this->Node[next].Label = Outer;
        this->PushOuter(next);
      }
      if (this->Touched > limit)
      {
        return false;
      }
    }
    this->TreeExhausted = true;
    return false;
  }

  // A guided search orders its outer triangles by their distance to the target in half the
  // length of the root's first edge, plus their depth in the tree (the pairs a path to them
  // swaps), in buckets centred on the root's own rank (a bucket queue: a search moves a few
  // buckets at a time, where a binary heap's pops cost a branch misprediction a level; with a
  // heap, the bounded searches on Gmsh's 4-million-triangle frontal square took 0.081 s, with
  // buckets 0.056). A bucket is taken last in, first out. The distance is that of a triangle's
  // first point: one point read a triangle, near enough for an order. The depth keeps the paths
  // short: each pair a path swaps replaces one the front chose for its quality. Without it (by
  // distance alone) the 80 repaired rows of tritoquad_benchmark lost 0.121 of mean eta in all
  // against the breadth-first searches, and the benchmark's curved million-triangle grid 0.6044
  // -> 0.6013 (acceptable quads 72.63% -> 72.01%); with it 0.062 and 0.6037 (72.51%), for
  // about the same work (Gmsh's 4-million-triangle torus: 1.39 queue entries per triangle
  // instead of 1.17; 2.29 breadth-first). With twice the depth, 0.6044 (72.62%), but the
  // searches are nearly breadth-first again (the grid 0.49 entries per triangle, the torus
  // 1.84).
  static constexpr int Buckets = 8192;
  void StartGuiding(Id root, const double* target)
  {
    std::copy(target, target + 3, this->Target);
    const double* a = this->FirstPoint(root);
    const double* b = this->Geometry.Points + 3 * this->Geometry.Triangles[3 * vtkIdType(root) + 1];
    const double edge = std::sqrt(vtkMath::Distance2BetweenPoints(a, b));
    this->BucketScale = edge > 0.0 ? 2.0 / edge : 0.0;
    this->BucketOffset =
      Buckets / 2 - this->BucketScale * std::sqrt(vtkMath::Distance2BetweenPoints(a, this->Target));
    if (this->BucketHead.empty())
    {
      this->BucketHead.assign(Buckets, -1);
    }
    this->Lowest = Buckets;
    this->Highest = 0;
    this->Pending = 0;
    this->CurrentDepth = -1;
    this->PushNearest(root);
  }
  const double* FirstPoint(Id t) const
  {
    return this->Geometry.Points + 3 * this->Geometry.Triangles[3 * vtkIdType(t)];
  }
  void PushNearest(Id t)
  {
    const int depth = this->CurrentDepth + 1;
    const double key = this->BucketOffset +
      this->BucketScale *
        std::sqrt(vtkMath::Distance2BetweenPoints(this->FirstPoint(t), this->Target)) +
      depth;
    const int b = static_cast<int>(std::max(0.0, std::min(double(Buckets - 1), key)));
    this->Entries.push_back({ t, depth, this->BucketHead[b] });
    this->BucketHead[b] = static_cast<Id>(this->Entries.size() - 1);
    ++this->Pending;
    this->Lowest = std::min(this->Lowest, b);
    this->Highest = std::max(this->Highest, b);
  }
  Id TakeNearest()
  {
    while (this->BucketHead[this->Lowest] < 0)
    {
      ++this->Lowest;
    }
    const BucketEntry& e = this->Entries[this->BucketHead[this->Lowest]];
    this->BucketHead[this->Lowest] = e.Next;
    this->CurrentDepth = e.Depth;
    --this->Pending;
    return e.Triangle;
  }
  void ClearBuckets()
  {
    for (int b = this->Lowest; b <= this->Highest && b < Buckets; ++b)
    {
      this->BucketHead[b] = -1;
    }
    this->Entries.clear();
    this->Pending = 0;
  }
  // The holes of the unpairable triangle u and of one other triangle, the only two left on a
  // closed surface, moved next to each other without growing a forest over the surface (which
  // GatherHoles needs: at 4 million triangles a pass of 0.2 s, as long as the search for every
  // path). u's tree is small (its search was exhausted within the bound) and no augmenting path
  // enters it, so the other triangle's tree, searched from first towards u (a guided search),
  // meets it at the first outer triangle that borders it (across any edge) before it takes any
  // triangle of it: the two trees are then apart, and each gives its hole there, as GatherHoles
  // does: the other tree to that outer triangle, u's tree to the one it borders if outer, else
  // to that one's mate. False when u's tree has grown beyond the bound since, or when the search
  // finds no contact within a pass of the mesh: the caller then grows the forest.
  bool GatherPair(Id u, Id other, vtkIdType searchLimit)
  {
    // u's tree: its outer triangles (the queue of its search) and their mates, with their state.
    if (this->Augment(u, searchLimit) || !this->TreeExhausted)
    {
      return false;
    }
    struct Record
    {
      Id Triangle, Parent;
      unsigned char Label;
    };
    LargeVector<Record> tree;
    LargeVector<Id> ids;
    for (const Id q : this->Queue)
    {
      for (const Id t : { q, this->Node[q].Mate })
      {
        if (t >= 0)
        {
          tree.push_back(
            { t, this->Node[t].Parent, static_cast<unsigned char>(this->Node[t].Label) });
          ids.push_back(t);
        }
      }
    }
    std::sort(ids.begin(), ids.end());
    // The other tree, towards u, up to the first outer triangle that borders u's tree.
    double target[3] = { 0.0, 0.0, 0.0 };
    const bool guided = this->Geometry.Points != nullptr;
    if (guided)
    {
      std::copy(this->FirstPoint(u), this->FirstPoint(u) + 3, target);
    }
    this->StopAt = &ids;
    this->Contact = -1;
    const bool paired = this->Augment(other, this->Size, guided ? target : nullptr);
    this->StopAt = nullptr;
    if (paired || this->Contact < 0)
    {
      return paired;
    }
    this->MoveHole(this->Contact);
    // u's tree as it was (the other search did not touch it), and its hole at the contact.
    bool outer = false;
    for (const Record& r : tree)
    {
      this->Node[r.Triangle].Parent = r.Parent;
      outer = outer || (r.Triangle == this->ContactAcross && r.Label == Outer);
    }
    this->MoveHole(outer ? this->ContactAcross : this->Node[this->ContactAcross].Mate);
    return true;
  }
  // For each triangles[i] with include(i): whether its part of the surface (connected across
  // manifold edges) has a boundary or a non-manifold edge (0 for the others). Each part is
  // flooded once, whatever the number of triangles in it.
  template <typename Include>
  LargeVector<unsigned char> InOpenParts(const LargeVector<Id>& triangles, Include include) const
  {
    LargeVector<Id> part(this->Size, -1), stack;
    LargeVector<unsigned char> partIsOpen, open(triangles.size(), 0);
    for (size_t i = 0; i < triangles.size(); ++i)
    {
      if (!include(i))
      {
        continue;
      }
      if (part[triangles[i]] < 0)
      {
        const Id label = static_cast<Id>(partIsOpen.size());
        bool isOpen = false;
        part[triangles[i]] = label;
        stack.assign(1, triangles[i]);
        while (!stack.empty())
        {
          const Id t = stack.back();
          stack.pop_back();
          for (vtkIdType h = 3 * vtkIdType(t); h < 3 * vtkIdType(t) + 3; ++h)
          {
            const Id w = this->Across(h);
            isOpen = isOpen || w < 0;
            if (w >= 0 && part[w] < 0)
            {
              part[w] = label;
              stack.push_back(w);
            }
          }
        }
        partIsOpen.push_back(isOpen);
      }
      open[i] = partIsOpen[part[triangles[i]]];
    }
    return open;
  }
  // Whether v borders a triangle of *StopAt (across any manifold edge): Contact and
  // ContactAcross then say where.
  bool BordersStopAt(Id v)
  {
    for (vtkIdType h = 3 * vtkIdType(v); h < 3 * vtkIdType(v) + 3; ++h)
    {
      const Id w = this->Across(h);
      if (w >= 0 && std::binary_search(this->StopAt->begin(), this->StopAt->end(), w))
      {
        this->Contact = v;
        this->ContactAcross = w;
        return true;
      }
    }
    return false;
  }
  const LargeVector<Id>* StopAt = nullptr;
  Id Contact = -1;
  Id ContactAcross = -1;
  // GrowTowards: the candidates, how many of them to find outer, those found.
  const std::vector<vtkIdType>* Collect = nullptr;
  size_t CollectWanted = 0;
  std::vector<Id> Collected;

  // In AugmentAll: next became outer through the pair of a neighbour of v (key: v's). Guided, a
  // step away from the odd cycles waits in Later, a step towards them is taken now.
  void PushGrown(Id next, Id v, size_t key)
  {
    if (this->Guided)
    {
      const std::ptrdiff_t step = 2 +
        OddCycleWeight *
          (std::ptrdiff_t(this->Node[next].Distance) - std::ptrdiff_t(this->Node[v].Distance));
      if (step > 0)
      {
        this->Later[(key + step) % 16].push_back(next);
        ++this->LaterCount;
        return;
      }
    }
    this->Queue.push_back(next);
  }

  // In AugmentAll, guided: the queue ran out; the outer triangles of the next key that has any
  // go to it. False when none is left.
  bool TakeLater(size_t& key)
  {
    if (this->LaterCount == 0)
    {
      return false;
    }
    do
    {
      ++key;
    } while (this->Later[key % 16].empty());
    std::vector<Id>& later = this->Later[key % 16];
    this->Queue.insert(this->Queue.end(), later.begin(), later.end());
    this->LaterCount -= later.size();
    later.clear();
    return true;
  }

  // A triangle that became outer in Augment: to be searched from.
  void PushOuter(Id v)
  {
    this->Queue.push_back(v);
    if (this->Guiding)
    {
      this->PushNearest(v);
    }
  }

  // The triangle across half-edge h (a manifold edge), else -1.
  Id Across(vtkIdType h) const { return this->Twin[h] < 0 ? Id(-1) : this->Twin[h] / 3; }

  // The triangle across half-edge h when joining the two is admissible, else -1.
  Id Neighbour(vtkIdType h) const { return this->Node[h / 3].Neighbour[h % 3]; }

  enum : unsigned char
  {
    Unlabeled = 0,
    Outer = 1, // even distance from the root along the tree
    Inner = 2  // odd distance
  };

  // A new search (or phase): every triangle's state becomes stale.
  void StartSearch()
  {
    if (++this->Search == StampLimit) // the stamps wrapped around: start afresh
    {
      for (vtkIdType v = 0; v < this->Size; ++v)
      {
        this->Node[v].Stamp = 0;
      }
      this->Search = 1;
    }
    this->Touched = 0;
    this->Queue.clear();
  }

  // In AugmentAll: the trees a path used (root: index in the roots).
  bool IsDead(Id root) const { return this->Dead[root] != 0; }
  void Kill(Id root) { this->Dead[root] = 1; }

  // A path used the tree of root: its triangles are free for the other trees, and the outer
  // triangles that met it as inner look again.
  void Dissolve(Id root)
  {
    this->Kill(root);
    for (Id w = this->WaitHead[root]; w >= 0; w = this->Waiting[w].Next)
    {
      this->Queue.push_back(this->Waiting[w].Triangle);
    }
  }

  // In AugmentAll: whether v is in a tree a path used.
  bool InUsedTree(Id v) const
  {
    return this->Node[v].Stamp == this->Search && this->Node[v].Label != Unlabeled &&
      this->IsDead(this->Node[v].Root);
  }

  // In a phase: a triangle of a tree a path used is free again for the other trees (its pair is
  // unchanged unless it was on the path, and then its new mate is in that tree too).
  void Refresh(Id v)
  {
    if (this->InUsedTree(v))
    {
      this->Clear(v);
    }
    this->Touch(v);
  }

  // A triangle outside every tree.
  void Clear(Id v)
  {
    this->Node[v].Parent = -1;
    this->Node[v].Base = v;
    this->Node[v].Label = Unlabeled;
  }

  // Initialise a triangle's state for this search.
  void Touch(Id v)
  {
    if (this->Node[v].Stamp != this->Search)
    {
      this->Node[v].Stamp = this->Search;
      this->Clear(v);
      ++this->Touched;
    }
  }

  // The base of the blossom holding v (union-find with path halving).
  Id Find(Id v)
  {
    while (this->Node[v].Base != v)
    {
      this->Node[v].Base = this->Node[this->Node[v].Base].Base;
      v = this->Node[v].Base;
    }
    return v;
  }

  // The first base common to the tree paths from the bases a and b to the root: the two paths
  // walked in turn, each base passed flagged (Walked) until one is met again, then the flags
  // cleared (the same walk as with a mark per triangle in an array of its own, and it reads no
  // line the walk does not read anyway).
  Id LowestCommonAncestor(Id a, Id b)
  {
    Id common = -1;
    for (;; std::swap(a, b))
    {
      if (a < 0)
      {
        continue; // this side reached the root: walk the other one
      }
      if (this->Node[a].Walked)
      {
        common = a;
        break;
      }
      this->Node[a].Walked = 1;
      this->Walk.push_back(a);
      a = this->Node[a].Mate < 0 ? -1 : this->Find(this->Node[this->Node[a].Mate].Parent);
    }
    for (const Id w : this->Walk)
    {
      this->Node[w].Walked = 0;
    }
    this->Walk.clear();
    return common;
  }

  // Contract the cycle side from v down to base, entered from `from`: its inner triangles become
  // outer (and are searched from), and every part joins the base's set.
  void ContractBlossom(Id v, Id from, Id base)
  {
    while (this->Find(v) != base)
    {
      this->Node[v].Parent = from;
      from = this->Node[v].Mate;
      if (this->Node[from].Label == Inner)
      {
        this->Node[from].Label = Outer;
        this->PushOuter(from);
      }
      if (this->Find(v) == v)
      {
        this->Node[v].Base = base;
      }
      if (this->Find(from) == from)
      {
        this->Node[from].Base = base;
      }
      v = this->Node[from].Parent;
    }
  }

  // Give the hole of v's tree to v, an outer triangle of it: its mate pairs with its tree parent,
  // and so on up to the root, which is paired then (the swaps of Flip from the mate).
  void MoveHole(Id v)
  {
    const Id m = this->Node[v].Mate;
    if (m >= 0)
    {
      this->Node[v].Mate = -1;
      this->Out[v] = -1;
      this->Unpaired.push_back(v);
      this->UnpairedSorted = false;
      this->Flip(m);
    }
  }

  // A path of that many pairs applied: its figures.
  void PathDone(vtkIdType pairs)
  {
    this->LongestPath = std::max(this->LongestPath, pairs);
    this->Swapped += pairs;
  }

  // Swap the pairs along the path that ends at the unpaired triangle v; returns the pairs made.
  vtkIdType Flip(Id v)
  {
    vtkIdType pairs = 0;
    for (; v >= 0; ++pairs)
    {
      const Id pv = this->Node[v].Parent;
      const Id next = this->Node[pv].Mate;
      this->Node[v].Mate = pv;
      this->Node[pv].Mate = v;
      this->Out[v] = pv;
      this->Out[pv] = v;
      v = next;
    }
    return pairs;
  }

  // Guided searches (Augment with a target): the geometry, the target, the buckets of outer
  // triangles to search from, and the lowest and highest bucket used and the entries left.
  RepairGeometry Geometry;
  bool Guiding = false;
  double Target[3] = { 0.0, 0.0, 0.0 };
  double BucketScale = 0.0;
  double BucketOffset = 0.0;
  // The buckets: each a list, last in first out, of entries (its first entry, -1 for none).
  struct BucketEntry
  {
    Id Triangle;
    int Depth;
    Id Next;
  };
  LargeVector<Id> BucketHead;
  LargeVector<BucketEntry> Entries;
  int CurrentDepth = -1; // of the outer triangle searched from
  int Lowest = 0;
  int Highest = 0;
  size_t Pending = 0;
  bool TreeExhausted = false;
  const LargeVector<std::int32_t>& Twin;
  // The pairing given, changed with the searches' (see MateOf), and the triangles that can be
  // unpaired (see Candidates).
  vtkIdType* Out;
  LargeVector<Id> Unpaired;
  bool UnpairedSorted = true;
  // Whether the surface has neither boundary nor non-manifold edges (see GatherHoles).
  const bool Closed;
  std::uint32_t Search = 0;
  vtkIdType Touched = 0;
  // The figures of a RepairReport (see TakeFigures).
  size_t Taken = 0;
  vtkIdType LongestPath = 0;
  vtkIdType Swapped = 0;
  // Per triangle, 32 bytes (two to a cache line), together so that a step reads one line per
  // triangle it looks at: the last search that touched it, its label in that search, whether the
  // common-ancestor walk under way passed it; its tree parent, its blossom set, in AugmentAll the
  // root of its tree (by index in the roots); its mate; the triangles it may pair with (across
  // its sides, -1 where joining is not admissible). (With the stamps and the mates in arrays of
  // their own, a step waited for three lines per triangle: the repair took 20-25% longer on
  // Gmsh's 4-million-triangle meshes. With the neighbours read from the topology's twins and the
  // admissible sides, 24 bytes a triangle, a step read three lines: on Gmsh's 4-million-triangle
  // frontal square the conversion's repair step took 0.42-0.44 s, now 0.36-0.38.)
  struct TriangleState
  {
    std::uint32_t Stamp : 17;
    std::uint32_t Label : 2;
    std::uint32_t Walked : 1;
    std::uint32_t Distance : 12; // to an odd cycle (GuideTowardsOddCycles), else Unreached
    Id Parent, Base, Root;
    Id Mate;
    Id Neighbour[3];
  };
  // (A search per unpaired triangle: 131,072 of them before the stamps wrap around and every
  // triangle's stamp is reset once.)
  static constexpr std::uint32_t StampLimit = 1u << 17;
  static constexpr std::uint32_t Unreached = (1u << 12) - 1;
  // In AugmentAll with the guidance: the outer triangles to search from later (see
  // GuideTowardsOddCycles), by key modulo their number, and how many they hold.
  std::vector<Id> Later[16];
  size_t LaterCount = 0;
  bool Guided = false;
  LargeVector<Id> Walk;
  struct FreeState
  {
    void operator()(unsigned char* p) const { FreeLarge(p); }
  };
  vtkIdType Size = 0;
  std::unique_ptr<unsigned char[], FreeState> Storage;
  TriangleState* Node = nullptr; // in Storage
  // In AugmentAll, per root: whether a path used its tree; the roots' triangles.
  LargeVector<unsigned char> Dead;
  LargeVector<Id> Roots;
  LargeVector<Id> Queue;
  // In AugmentAll: whether the other trees grow into the triangles of the trees a path used, and
  // whether the monitor asked to stop.
  bool Regrow = true;
  bool Stopped = false;
  // Per root, in AugmentAll: a list of the outer triangles of other trees that met its tree's
  // inner triangles (WaitHead: the root's first entry in Waiting, -1 for none).
  struct Wait
  {
    Id Triangle;
    Id Next;
  };
  LargeVector<Id> WaitHead;
  LargeVector<Wait> Waiting;
};

// The triangles the front left unpaired, in a grid of cubic cells over their centroids, for the
// nearest of them still unpaired to another one (the target of a guided search). The cells are
// sized for about one triangle each on a surface that spans the bounding box's two largest sides,
// and kept sorted by cell (a search looks up the cells it needs by bisection).
class NearestUnpaired
{
public:
  NearestUnpaired(const RepairGeometry& geometry, const LargeVector<Id>& triangles)
    : Geometry(geometry)
  {
    this->Entries.resize(triangles.size());
    double lo[3] = { 0.0, 0.0, 0.0 }, hi[3] = { 0.0, 0.0, 0.0 };
    for (size_t i = 0; i < triangles.size(); ++i)
    {
      Entry& e = this->Entries[i];
      e.Triangle = triangles[i];
      this->Centroid(e.Triangle, e.Centroid);
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = i == 0 ? e.Centroid[k] : std::min(lo[k], e.Centroid[k]);
        hi[k] = i == 0 ? e.Centroid[k] : std::max(hi[k], e.Centroid[k]);
      }
    }
    double sides[3] = { hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2] };
    std::sort(sides, sides + 3);
    const double count = std::max<double>(1.0, triangles.size());
    this->Cell = std::max(
      { std::sqrt(sides[2] * sides[1] / count), sides[2] / count, sides[2] / (MaxCells - 1) });
    if (!(this->Cell > 0.0))
    {
      this->Cell = 1.0; // all at one place
    }
    for (int k = 0; k < 3; ++k)
    {
      this->Low[k] = lo[k];
      this->Cells[k] = this->CellOf(hi[k], k) + 1;
    }
    for (Entry& e : this->Entries)
    {
      int c[3];
      for (int k = 0; k < 3; ++k)
      {
        c[k] = this->CellOf(e.Centroid[k], k);
      }
      e.Key = Key(c);
    }
    std::sort(this->Entries.begin(), this->Entries.end(),
      [](const Entry& a, const Entry& b) { return a.Key < b.Key; });
    // Each occupied cell's first entry, in an open-addressing table (a lookup visits up to 729
    // cells, most of them empty: a binary search over the entries for each took 0.004 s of the
    // 2,816 lookups on the speed benchmark's curved million-triangle grid).
    size_t slots = 16;
    while (slots < 2 * this->Entries.size())
    {
      slots *= 2;
    }
    this->Slots.assign(slots, { -1, 0 });
    for (size_t i = 0; i < this->Entries.size(); ++i)
    {
      if (i == 0 || this->Entries[i].Key != this->Entries[i - 1].Key)
      {
        size_t h = this->SlotOf(this->Entries[i].Key);
        while (this->Slots[h].first >= 0)
        {
          h = (h + 1) & (slots - 1);
        }
        this->Slots[h] = { this->Entries[i].Key, static_cast<Id>(i) };
      }
    }
  }

  /// The centroid of the triangle nearest to s among those for which unpaired(t) holds (s
  /// excluded) into target, looked for within MaxRings rings of cells around s; false when
  /// there is none there.
  template <typename Unpaired>
  bool Nearest(Id s, Unpaired unpaired, double target[3]) const
  {
    double centre[3];
    this->Centroid(s, centre);
    int c[3];
    for (int k = 0; k < 3; ++k)
    {
      c[k] = std::max(0, std::min(this->Cells[k] - 1, this->CellOf(centre[k], k)));
    }
    double best = -1.0;
    const int rings =
      std::min(MaxRings, std::max({ this->Cells[0], this->Cells[1], this->Cells[2] }));
    // Rings of cells around s's: after ring r, every triangle not seen is farther than r cells.
    for (int r = 0; r <= rings && (best < 0.0 || r * this->Cell < std::sqrt(best)); ++r)
    {
      int d[3], cell[3];
      for (d[0] = -r; d[0] <= r; ++d[0])
      {
        for (d[1] = -r; d[1] <= r; ++d[1])
        {
          for (d[2] = -r; d[2] <= r; ++d[2])
          {
            bool inside = true;
            for (int k = 0; k < 3; ++k)
            {
              cell[k] = c[k] + d[k];
              inside = inside && cell[k] >= 0 && cell[k] < this->Cells[k];
            }
            if (!inside || std::max({ std::abs(d[0]), std::abs(d[1]), std::abs(d[2]) }) != r)
            {
              continue; // outside the grid, or in an inner ring
            }
            const std::int64_t key = Key(cell);
            size_t h = this->SlotOf(key);
            while (this->Slots[h].first >= 0 && this->Slots[h].first != key)
            {
              h = (h + 1) & (this->Slots.size() - 1);
            }
            if (this->Slots[h].first < 0)
            {
              continue; // no unpaired triangle in that cell
            }
            for (auto e = this->Entries.begin() + this->Slots[h].second;
                 e != this->Entries.end() && e->Key == key; ++e)
            {
              const double dd = vtkMath::Distance2BetweenPoints(e->Centroid, centre);
              if ((best < 0.0 || dd < best) && e->Triangle != s && unpaired(e->Triangle))
              {
                best = dd;
                std::copy(e->Centroid, e->Centroid + 3, target);
              }
            }
          }
        }
      }
    }
    return best >= 0.0;
  }

private:
  static constexpr int MaxCells = 1 << 20; // per axis: 20 bits of the key each
  // The rings of cells a lookup visits at most (9 x 9 x 9 cells, some 4 spacings of the
  // unpaired triangles around s): ring r costs (2r + 1)^3 cell visits, and a target farther
  // than that is beyond what a guided search reaches within GuidedSearchLimit anyway (its search
  // is then breadth-first). Without the cap, a lookup on a closed surface with 22 thousand
  // unpaired triangles (150 cells a side) whose near ones are all paired could visit some 10^8
  // cells (counted, not measured). With it, on the benchmark meshes the lookups change only on
  // the grids (their repair 0.09 -> 0.12 queue entries per triangle at a million triangles).
  static constexpr int MaxRings = 4;
  struct Entry
  {
    std::int64_t Key;
    Id Triangle;
    double Centroid[3];
  };
  static std::int64_t Key(const int c[3])
  {
    return (std::int64_t(c[0]) << 40) | (std::int64_t(c[1]) << 20) | std::int64_t(c[2]);
  }
  // The cell of coordinate x along axis k, clamped to the grid (0 for a NaN).
  int CellOf(double x, int k) const
  {
    const double cell = (x - this->Low[k]) / this->Cell;
    return cell >= 0.0 ? (cell < MaxCells - 1 ? static_cast<int>(cell) : MaxCells - 1) : 0;
  }
  void Centroid(Id t, double c[3]) const
  {
    const vtkIdType* p = this->Geometry.Triangles + 3 * vtkIdType(t);
    for (int k = 0; k < 3; ++k)
    {
      c[k] = (this->Geometry.Points[3 * p[0] + k] + this->Geometry.Points[3 * p[1] + k] +
               this->Geometry.Points[3 * p[2] + k]) /
        3.0;
    }
  }
  // The slot of a cell's key in Slots (a multiplicative hash of its bits).
  size_t SlotOf(std::int64_t key) const
  {
    return static_cast<size_t>((static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ull) >> 32) &
      (this->Slots.size() - 1);
  }
  const RepairGeometry Geometry;
  LargeVector<Entry> Entries;
  std::vector<std::pair<std::int64_t, Id>> Slots; // (cell key or -1, its first entry)
  double Low[3] = { 0.0, 0.0, 0.0 };
  double Cell = 1.0;
  int Cells[3] = { 1, 1, 1 };
};

// The triangles a guided search may touch before the breadth-first search takes over. A guided
// search that has not found a path by then has likely missed its way: it heads for the nearest
// unpaired triangle, and where that one cannot be reached (every path to it is blocked) it
// wanders along what blocks it and ends, if at all, at the end of a long path, whose swaps spoil
// the short paths of the triangles after it and replace good pairs (by distance alone, with
// 4,096 and no breadth-first search after, a mean of 213 pairs swapped on Gmsh's
// 4-million-triangle torus, against 21 breadth-first). Measured with tritoquad_repair, repair
// time with 512 / 1,024 / 2,048 / 4,096: on that torus 0.38 / 0.32 / 0.26 / 0.26 s (breadth-first
// only 0.51 s), on the million-triangle torus 0.024 / 0.006 / 0.006 / 0.006 s, on the grids and
// the frontal squares within 10% of each other from 1,024 up; but from 2,048 up the repaired rows
// of tritoquad_benchmark lose 0.081 of mean eta in all against the breadth-first searches, with
// 1,024 0.062 (the Greedy strategy's hemisphere_uniform 0.017 and 0.013 of it).
constexpr vtkIdType GuidedSearchLimit = 1024;

// The bounded searches stop once this many have run and more than three in four of them ran
// out of their bound without a path or a whole tree (when the forest follows). Measured with
// tritoquad_repair on Gmsh's frontal squares, repair time: a million triangles 0.046 -> 0.040 s
// (45 searches instead of 103, the same 11 paths), 4 million 0.208 -> 0.184 s (32 instead of
// 319, 1 path instead of 9; the forest's queue entries 0.62 -> 0.63 per triangle). Elsewhere
// nearly every search finds its path (the grids, the tori) or grows its whole tree.
constexpr size_t SpentSearches = 32;

// The bound of the end-game searches (see Repair): a guided search between the few triangles the
// bounded searches leave goes mostly straight from one to the other, and within this many
// triangles finds paths far longer than the bounded searches reach.
constexpr vtkIdType EndgameSearchLimit = 65536;
// The end game runs where the bounded searches leave at most this many triangles that can still
// be paired (the speed benchmark's grids leave 2 to 4 at a million triangles, 8 and 10 at 4
// million, Gmsh's 100-thousand-triangle frontal square 16 and torus 2), or more on a large mesh
// as long as their searches' bounds add up to at most a pass of the mesh (EndgameRootsFor), what
// a phase of the forest costs: Gmsh's 4-million-triangle torus leaves 31, and its end game finds
// the 15 paths the forest's phase found, in about 0.003 s against the phase's 0.073 s
// (tritoquad_repair: the repair 0.103 -> 0.035 s, the same 2 triangles left). The frontal
// squares leave 92 and more from a million triangles on, where every end-game search that failed
// would cost its bound.
constexpr size_t EndgameRoots = 16;
size_t EndgameRootsFor(vtkIdType numberOfTriangles)
{
  return std::max(EndgameRoots, static_cast<size_t>(numberOfTriangles / EndgameSearchLimit));
}

// Queue entries of the repair's first phase, per triangle of the mesh (measured on Gmsh's frontal
// squares: a million triangles need 1.2 in one phase; at 4 million, one phase took 11 passes of
// the mesh and 12 s, phases after the first 1.5 passes 5.5 s).
constexpr double FirstPhaseReach = 1.5;

//------------------------------------------------------------------------------
vtkIdType Repair(const MeshTopology& topology, const LargeVector<unsigned char>& admissible,
  LargeVector<vtkIdType>& mateOut, vtkIdType searchLimit, bool longPaths, Monitor* monitor,
  RepairReport* report, bool gatherHoles, const RepairGeometry& geometry)
{
  auto start = std::chrono::steady_clock::now();
  // A step's figures, when asked for.
  auto record = [&](RepairReport::Step& step, size_t roots, bool regrow, vtkIdType paths)
  {
    const auto now = std::chrono::steady_clock::now();
    step.Roots = roots;
    step.Regrow = regrow;
    step.Paths = paths;
    step.Seconds = std::chrono::duration<double>(now - start).count();
    start = now;
  };
  AugmentingPathSearch search(topology, admissible, mateOut);
  vtkIdType paths = 0;
  const vtkIdType n = topology.NumberOfTriangles;
  // Whether triangle s is unpaired and has an admissible neighbour: one the repair starts from.
  auto leftToRepair = [&admissible, &search](vtkIdType s)
  { return search.MateOf(s) < 0 && admissible[s] != 0; };
  // First a search from each unpaired triangle in turn, within the bound (most paths are short),
  // guided towards the nearest other unpaired triangle when the geometry is given.
  std::unique_ptr<NearestUnpaired> nearest;
  if (geometry.Points && geometry.Triangles)
  {
    nearest.reset(new NearestUnpaired(geometry, search.Candidates()));
    search.SetGeometry(geometry);
  }
  auto isUnpaired = [&search](Id t) { return search.MateOf(t) < 0; };
  bool stopped = false;
  size_t searches = 0;
  size_t spent = 0;
  // The unpaired triangles whose search grew its whole tree (in increasing order): no path will
  // ever pair them (see Exhausted).
  LargeVector<Id> unpairable;
  // (A copy: the holes the phases move below join the candidates.) Progress and the monitor are
  // asked once every 256 triangles.
  const LargeVector<Id> candidates = search.Candidates();
  const vtkIdType ticks = static_cast<vtkIdType>(candidates.size()) << 6;
  for (size_t k = 0; k < candidates.size() && !stopped; ++k)
  {
    const Id s = candidates[k];
    stopped = !KeepGoing(monitor, static_cast<vtkIdType>(k) << 6, 2 * ticks);
    if (!stopped && leftToRepair(s))
    {
      ++searches;
      double target[3];
      const bool guided = nearest && nearest->Nearest(s, isUnpaired, target);
      // A guided search that has missed its way gives up early; the breadth-first one follows.
      const vtkIdType guidedLimit = std::min(searchLimit, GuidedSearchLimit);
      bool found = guided && search.Augment(s, guidedLimit, target);
      if (!found && (!guided || (guidedLimit < searchLimit && !search.Exhausted())))
      {
        found = search.Augment(s, searchLimit);
      }
      paths += found ? 1 : 0;
      if (!found && search.Exhausted())
      {
        unpairable.push_back(s);
      }
      // Where most searches run out of their bound (the paths are longer: Gmsh's frontal
      // squares), the rest are left to the forest, which finds the same paths: a search that
      // runs out changes nothing and costs its bound (see SpentSearches).
      spent += !found && !search.Exhausted();
      if (longPaths && searches >= SpentSearches && 4 * spent > 3 * searches)
      {
        break;
      }
    }
  }
  // The end game: where the bounded searches leave few triangles (EndgameRootsFor; the
  // speed benchmark's grids, 2 to 4 of the front's 5,600 at a million triangles), each of them is
  // searched from towards another one of them (the nearest still unpaired), guided, within
  // EndgameSearchLimit triangles: their paths are too long for the bounded searches, and the forest
  // grows breadth-first from every root at once, a pass over much of the mesh per path (on the
  // curved million-triangle grid the last path, 450 pairs, took the forest 0.15 queue entries
  // per triangle and 0.0105 of the conversion's 0.047 s of repair). The forest follows for what
  // is left, and proves the matching maximum as before.
  // (A root of the end game or the forest: unpaired, pairable, not proven unpairable.)
  auto isRoot = [&](Id t)
  { return leftToRepair(t) && !std::binary_search(unpairable.begin(), unpairable.end(), t); };
  LargeVector<Id> few;
  const size_t endgameRoots = EndgameRootsFor(n);
  if (longPaths && nearest && !stopped)
  {
    for (size_t k = 0; k < candidates.size() && few.size() <= endgameRoots; ++k)
    {
      if (isRoot(candidates[k]))
      {
        few.push_back(candidates[k]);
      }
    }
  }
  if (few.size() >= 2 && few.size() <= endgameRoots)
  {
    // (A triangle's place: its first point, as the guided searches take it.)
    auto firstPoint = [&geometry](Id t)
    { return geometry.Points + 3 * geometry.Triangles[3 * vtkIdType(t)]; };
    for (size_t i = 0; i < few.size(); ++i)
    {
      if (!isRoot(few[i]))
      {
        continue; // paired by a path found before
      }
      const double* from = firstPoint(few[i]);
      const double* target = nullptr;
      double best = 0.0;
      for (size_t j = 0; j < few.size(); ++j)
      {
        const double* to = firstPoint(few[j]);
        const double d = vtkMath::Distance2BetweenPoints(from, to);
        if (j != i && isRoot(few[j]) && (!target || d < best))
        {
          target = to;
          best = d;
        }
      }
      if (!target)
      {
        break; // the last one
      }
      ++searches;
      if (search.Augment(few[i], std::min(n, EndgameSearchLimit), target))
      {
        ++paths;
      }
      else if (search.Exhausted())
      {
        unpairable.insert(std::lower_bound(unpairable.begin(), unpairable.end(), few[i]), few[i]);
      }
    }
  }
  if (report)
  {
    *report = RepairReport();
    search.TakeFigures(report->Bounded);
    record(report->Bounded, searches, false, paths);
    report->Unpairable = unpairable.size();
  }
  // Then the long paths: the search grown from all the triangles still unpaired at once. In the
  // first phase the trees grow into those of the paths found; if that has not ended within
  // FirstPhaseReach passes of the mesh (on a large mesh the last trees, grown over most of it,
  // would regrow over what each path frees), phases follow in which they do not (as
  // Hopcroft-Karp's: a phase costs at most a pass), until a phase finds no path; once FewRoots
  // trees are left, the phase regrows again and runs to its end. A phase also ends when at most
  // one tree is left. Either way the pairing is then a maximum matching.
  // The triangles the bounded searches proved unpairable are no roots: a path needs two ends that
  // can be paired, so the last tree that could be paired ends the search at once instead of
  // growing over the whole surface to prove what is already known. (On Gmsh's
  // 4-million-triangle torus one of the two triangles a maximum matching leaves has a tree of
  // 3 triangles, but the other one's tree grows over the whole torus: 3.7 of the phase's 5.4
  // million queue entries came after its last path.) Their holes are gathered after the phases
  // (GatherUnpairable).
  if (longPaths && !stopped)
  {
    LargeVector<Id> roots;
    for (const Id s : candidates)
    {
      if (isRoot(s))
      {
        roots.push_back(s);
      }
    }
    // Many trees far apart: guided towards odd cycles (see GuideTowardsOddCycles).
    if (nearest && geometry.GuidePhases && roots.size() > FewRoots &&
      search.GuideTowardsOddCycles() && report)
    {
      report->Guided = true;
    }
    for (bool finished = false, first = true; !finished && roots.size() >= 2 && !stopped;
         first = false)
    {
      const bool regrow = first || roots.size() <= FewRoots;
      const size_t reach = regrow ? static_cast<size_t>(FirstPhaseReach * n) : size_t(-1);
      const vtkIdType found = search.AugmentAll(roots, reach, regrow, finished, monitor);
      paths += found;
      stopped = search.WasStopped();
      if (gatherHoles && finished && !stopped)
      {
        search.GatherHoles(roots);
      }
      if (report)
      {
        report->Phases.emplace_back();
        search.TakeFigures(report->Phases.back());
        record(report->Phases.back(), roots.size(), regrow, found);
      }
      roots.erase(
        std::remove_if(roots.begin(), roots.end(), [&](Id r) { return search.MateOf(r) >= 0; }),
        roots.end());
    }
    // The holes of the triangles proven unpairable, gathered with the others.
    if (gatherHoles && !stopped && !unpairable.empty())
    {
      LargeVector<Id> holes;
      for (const Id s : search.Candidates()) // with the holes the phases moved
      {
        if (leftToRepair(s))
        {
          holes.push_back(s);
        }
      }
      search.GatherUnpairable(holes, unpairable, searchLimit, monitor);
      stopped = search.WasStopped();
      if (report && holes.size() >= 2)
      {
        report->Phases.emplace_back();
        search.TakeFigures(report->Phases.back());
        record(report->Phases.back(), holes.size(), true, 0);
        report->Phases.back().Gathering = true;
      }
    }
  }
  return paths; // (mateOut changed with the searches' pairing)
}
} // namespace

//------------------------------------------------------------------------------
void AdmissibleSides(const MeshTopology& topology, const LargeVector<float>& quality,
  LargeVector<unsigned char>& sides)
{
  const vtkIdType n = topology.NumberOfTriangles;
  AssignLarge<unsigned char>(sides, n, 0);
  vtkSMPTools::For(0, n,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType t = begin; t < end; ++t)
      {
        int bits = 0;
        for (int i = 0; i < 3; ++i)
        {
          bits |= (topology.Twin[3 * t + i] >= 0 && quality[3 * t + i] >= 0.0f) << i;
        }
        sides[t] = static_cast<unsigned char>(bits);
      }
    });
}

//------------------------------------------------------------------------------
vtkIdType RepairLeftovers(const MeshTopology& topology,
  const LargeVector<unsigned char>& admissible, LargeVector<vtkIdType>& mate, vtkIdType searchLimit,
  bool longPaths, Monitor* monitor, RepairReport* report, bool gatherHoles,
  const RepairGeometry& geometry)
{
  return Repair(
    topology, admissible, mate, searchLimit, longPaths, monitor, report, gatherHoles, geometry);
}

//------------------------------------------------------------------------------
struct HoleMover::Internals
{
  Internals(const MeshTopology& topology, const LargeVector<unsigned char>& admissible,
    LargeVector<vtkIdType>& mate)
    : Search(topology, admissible, mate)
  {
  }
  AugmentingPathSearch Search;
};

HoleMover::HoleMover(const MeshTopology& topology, const LargeVector<unsigned char>& admissible,
  LargeVector<vtkIdType>& mate, const RepairGeometry& geometry)
  : State(new Internals(topology, admissible, mate))
{
  this->State->Search.SetGeometry(geometry);
}

HoleMover::~HoleMover() = default;

std::vector<vtkIdType> HoleMover::Grow(vtkIdType hole, const std::vector<vtkIdType>& candidates,
  const double target[3], std::size_t wanted, vtkIdType limit)
{
  this->Hole = hole;
  const std::vector<Id> outer =
    this->State->Search.GrowTowards(static_cast<Id>(hole), candidates, wanted, limit, target);
  this->Outer.assign(outer.begin(), outer.end());
  return this->Outer;
}

bool HoleMover::Exhausted() const
{
  return this->State->Search.Exhausted();
}

bool HoleMover::GiveHoleTo(vtkIdType v)
{
  if (this->Hole < 0 || this->State->Search.MateOf(this->Hole) >= 0 ||
    std::find(this->Outer.begin(), this->Outer.end(), v) == this->Outer.end())
  {
    return false;
  }
  this->State->Search.GiveHoleTo(static_cast<Id>(v));
  this->Hole = v;
  return true;
}

//------------------------------------------------------------------------------
vtkIdType RepairLeftovers(const MeshTopology& topology, const LargeVector<float>& quality,
  LargeVector<vtkIdType>& mate, vtkIdType searchLimit, bool longPaths, Monitor* monitor,
  RepairReport* report, bool gatherHoles, const RepairGeometry& geometry)
{
  LargeVector<unsigned char> admissible;
  AdmissibleSides(topology, quality, admissible);
  return Repair(
    topology, admissible, mate, searchLimit, longPaths, monitor, report, gatherHoles, geometry);
}

} // namespace tritoquad
