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

} // namespace tritoquad
