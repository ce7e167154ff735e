#include "tqLeftoverRepair.h"

#include "tqMemory.h"    // AssignLarge, AdviseHugePages
#include "tqPairGraph.h" // CompactNeighbours, CopyMates

#include <algorithm>
#include <cstdint>
#include <memory>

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
// between their roots is augmented and both trees are dissolved, their triangles free for the
// other trees to grow into. A phase finds a set of disjoint augmenting paths; a phase that finds
// none proves the matching maximum (Berge's theorem).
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
    this->Root.reset(new Id[n]);
    AdviseHugePages(this->Parent.get(), n * sizeof(Id));
    AdviseHugePages(this->Base.get(), n * sizeof(Id));
    AdviseHugePages(this->OnRootPath.get(), n * sizeof(std::uint32_t));
  }

  /// One phase from all the roots (unpaired triangles) at once; returns the number of paths
  /// applied.
  vtkIdType AugmentAll(const std::vector<Id>& roots, vtkIdType limit)
  {
    this->StartSearch();
    for (const Id r : roots)
    {
      this->Touch(r);
      this->Label[r] = Outer;
      this->Root[r] = r;
      this->Queue.push_back(r);
    }
    vtkIdType paths = 0;
    for (size_t head = 0; head < this->Queue.size(); ++head)
    {
      if (static_cast<vtkIdType>(head) > limit)
      {
        break; // the phase's reach is spent (a triangle freed by a used tree may be queued again)
      }
      const Id v = this->Queue[head];
      if (this->Label[v] != Outer || this->IsDead(this->Root[v]))
      {
        continue; // in a tree a path used (or since taken into another tree as inner)
      }
      for (vtkIdType h = 3 * vtkIdType(v); h < 3 * vtkIdType(v) + 3; ++h)
      {
        if (this->IsDead(this->Root[v]))
        {
          break; // v's tree was used by a path
        }
        const Id to = this->Across[h];
        if (to < 0)
        {
          continue; // not admissible
        }
        this->Refresh(to);
        if (this->Label[to] == Inner || this->Find(v) == this->Find(to))
        {
          continue;
        }
        if (this->Label[to] == Outer && this->Root[to] == this->Root[v])
        {
          const Id base = this->LowestCommonAncestor(this->Find(v), this->Find(to));
          this->ContractBlossom(v, to, base);
          this->ContractBlossom(to, v, base);
          continue;
        }
        if (this->Label[to] == Outer)
        {
          // Two trees meet: root(to) ... to - v ... root(v). First the path from to to its
          // root, then, entering to from v, the rest.
          const Id otherRoot = this->Root[to];
          if (this->Mate[to] >= 0)
          {
            this->Flip(this->Mate[to]);
          }
          this->Parent[to] = v;
          const Id root = this->Root[v];
          this->Flip(to);
          this->Kill(root);
          this->Kill(otherRoot);
          ++paths;
          break;
        }
        this->Parent[to] = v;
        if (this->Mate[to] < 0)
        {
          const Id root = this->Root[v];
          this->Flip(to); // an unpaired triangle that is no root (none here, kept for safety)
          this->Kill(root);
          ++paths;
          break;
        }
        this->Label[to] = Inner;
        this->Root[to] = this->Root[v];
        const Id next = this->Mate[to];
        this->Refresh(next);
        this->Label[next] = Outer;
        this->Root[next] = this->Root[v];
        this->Queue.push_back(next);
      }
    }
    return paths;
  }

  /// Augment from the unpaired triangle root; true when a path was found and applied.
  bool Augment(Id root, vtkIdType limit)
  {
    this->StartSearch();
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

  // A new search (or phase): every triangle's state becomes stale.
  void StartSearch()
  {
    if (++this->Search == 0) // the stamps wrapped around: start afresh
    {
      std::fill(this->Stamp.begin(), this->Stamp.end(), 0);
      std::fill(this->DeadStamp.begin(), this->DeadStamp.end(), 0);
      this->Search = 1;
    }
    this->Touched = 0;
    this->Queue.clear();
  }

  // Trees of a phase that a path used: their root's stamp is the phase's.
  bool IsDead(Id root) const
  {
    return !this->DeadStamp.empty() && this->DeadStamp[root] == this->Search;
  }
  void Kill(Id root)
  {
    if (this->DeadStamp.empty())
    {
      this->DeadStamp.assign(this->Stamp.size(), 0);
    }
    this->DeadStamp[root] = this->Search;
  }

  // In a phase: a triangle of a tree a path used is free again for the other trees (its pair is
  // unchanged unless it was on the path, and then its new mate is in that tree too).
  void Refresh(Id v)
  {
    if (this->Stamp[v] == this->Search && this->Label[v] != Unlabeled &&
      this->IsDead(this->Root[v]))
    {
      this->Clear(v);
    }
    this->Touch(v);
  }

  // A triangle outside every tree.
  void Clear(Id v)
  {
    this->Parent[v] = -1;
    this->Base[v] = v;
    this->Label[v] = Unlabeled;
    this->OnRootPath[v] = 0;
  }

  // Initialise a triangle's state for this search.
  void Touch(Id v)
  {
    if (this->Stamp[v] != this->Search)
    {
      this->Stamp[v] = this->Search;
      this->Clear(v);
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
  // Per triangle, in a phase: the root of its tree; per root: the phase that used its tree.
  std::unique_ptr<Id[]> Root;
  std::vector<std::uint32_t> DeadStamp;
  std::vector<Id> Queue;
};

//------------------------------------------------------------------------------
template <typename Id>
vtkIdType Repair(const MeshTopology& topology, const std::vector<float>& quality,
  std::vector<vtkIdType>& mateOut, vtkIdType searchLimit, bool longPaths, Monitor* monitor)
{
  std::vector<Id> across, mate;
  CompactNeighbours(topology, quality, across);
  CopyMates(mateOut, mate);
  AugmentingPathSearch<Id> search(topology, across, mate);
  vtkIdType paths = 0;
  const vtkIdType n = topology.NumberOfTriangles;
  // Whether triangle s has an admissible neighbour at all.
  auto canPair = [&across](vtkIdType s)
  { return across[3 * s] >= 0 || across[3 * s + 1] >= 0 || across[3 * s + 2] >= 0; };
  // First a search from each unpaired triangle in turn, within the bound (most paths are short).
  bool stopped = false;
  for (vtkIdType s = 0; s < n && !stopped; ++s)
  {
    stopped = !KeepGoing(monitor, s, 2 * n);
    if (!stopped && mate[s] < 0 && canPair(s) && search.Augment(static_cast<Id>(s), searchLimit))
    {
      ++paths;
    }
  }
  // Then the long paths: phases from all the unpaired triangles at once, each taking at most 16
  // bounds a root and 4 per triangle of the mesh from its queue, while a phase pairs a tenth of
  // its roots or more (the phases' yield falls fast, and each costs up to a few passes over the
  // mesh); a phase finding none proves the pairing a maximum matching.
  std::vector<Id> roots;
  for (int phase = 0; longPaths && !stopped; ++phase)
  {
    stopped = monitor && !monitor->Continue(1.0 - 0.5 / (phase + 1));
    roots.clear();
    for (vtkIdType s = 0; s < n && !stopped; ++s)
    {
      if (mate[s] < 0 && canPair(s))
      {
        roots.push_back(static_cast<Id>(s));
      }
    }
    if (stopped || roots.size() < 2)
    {
      break;
    }
    const vtkIdType perRoot = searchLimit > VTK_ID_MAX / 16 ? VTK_ID_MAX : 16 * searchLimit;
    const vtkIdType count = static_cast<vtkIdType>(roots.size());
    const vtkIdType reach =
      std::min(4 * n, perRoot > VTK_ID_MAX / count ? VTK_ID_MAX : perRoot * count);
    const vtkIdType found = search.AugmentAll(roots, reach);
    paths += found;
    if (20 * found < static_cast<vtkIdType>(roots.size()))
    {
      break;
    }
  }
  CopyMates(mate, mateOut);
  return paths;
}
} // namespace

//------------------------------------------------------------------------------
vtkIdType RepairLeftovers(const MeshTopology& topology, const std::vector<float>& quality,
  std::vector<vtkIdType>& mate, vtkIdType searchLimit, bool longPaths, Monitor* monitor)
{
  return FitsInt32(topology)
    ? Repair<std::int32_t>(topology, quality, mate, searchLimit, longPaths, monitor)
    : Repair<vtkIdType>(topology, quality, mate, searchLimit, longPaths, monitor);
}

} // namespace tritoquad
