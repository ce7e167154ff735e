#include "tqAdvancingFront.h"

#include "tqMemory.h" // ReserveLarge, Prefetch

#include <cstdint>

namespace tritoquad
{
namespace
{
// The paper's advancing front on 32-bit mates (see PairByAdvancingFront; the topology's ids are
// 32-bit too).
using Id = std::int32_t;

void AdvancingFront(const MeshTopology& topology, const LargeVector<float>& quality,
  LargeVector<vtkIdType>& mateOut, Monitor* monitor)
{
  const vtkIdType n = topology.NumberOfTriangles;
  // Per triangle, one word: its mate once paired (>= 0); while unpaired, -1 - (its number of
  // unpaired admissible neighbours, 0..3, + 4 while it is on the next front). The front asks for
  // all three of a triangle and of its neighbours at once, and a wave crosses the rows of the
  // numbering: in three arrays, each triangle it reached cost three cache misses instead of one.
  constexpr Id OnNextFront = 4;
  LargeVector<Id> mate;
  ReserveLarge(mate, n);
  auto freeDegree = [&](Id t) { return int((-1 - mate[t]) & (OnNextFront - 1)); };
  auto inFront = [&](Id t) { return ((-1 - mate[t]) & OnNextFront) != 0; };
  // The neighbour across half-edge h: the triangle when joining the two is admissible, -2 - the
  // triangle when it is a manifold neighbour that may not be joined, -1 on the boundary (read
  // from the twins and the qualities: a copy of the mesh's size would cost more than it saves).
  auto across = [&](vtkIdType h) -> Id
  {
    const vtkIdType twin = topology.Twin[h];
    return static_cast<Id>(twin < 0 ? -1 : (quality[h] >= 0.0f ? twin / 3 : -2 - twin / 3));
  };
  LargeVector<Id> front, next, forced;
  LargeVector<Id> byDegree[3]; // front triangles with 1, 2, 3 free neighbours

  // Unpaired admissible neighbours of each unpaired triangle, kept as pairs are made (join): the
  // front asks for it several times per triangle (its order, Karp and Sipser's forced moves), and
  // counting it each time read the neighbours' neighbours. The same pass gathers the initial
  // front: the triangles on the boundary (and on non-manifold edges).
  for (vtkIdType t = 0; t < n; ++t)
  {
    int degree = 0;
    bool boundary = false;
    for (vtkIdType h = 3 * t; h < 3 * t + 3; ++h)
    {
      const Id a = across(h);
      degree += a >= 0 ? 1 : 0;
      boundary = boundary || a == -1;
    }
    mate.push_back(Id(-1 - degree));
    if (boundary)
    {
      front.push_back(static_cast<Id>(t));
    }
  }
  // t is paired: its unpaired neighbours have one option less, and those across any manifold
  // edge of it (admissible or not) are on the next front. (Taken here, as each pair is made,
  // rather than from the wave's new quads after it: the same triangles in the same order, since
  // a triangle unpaired at the end of the wave was unpaired when its neighbour was paired;
  // those paired later in the wave are passed over by the next one. Reading the new quads'
  // neighbours again cost the front a second visit of each.)
  auto takeOption = [&](Id t)
  {
    for (vtkIdType h = 3 * vtkIdType(t); h < 3 * vtkIdType(t) + 3; ++h)
    {
      const Id a = across(h);
      if (a == -1)
      {
        continue;
      }
      const Id v = a >= 0 ? a : Id(-2 - a);
      if (mate[v] < 0)
      {
        mate[v] += a >= 0 ? 1 : 0; // one admissible neighbour less
        if (!inFront(v))
        {
          mate[v] -= OnNextFront;
          next.push_back(v);
        }
      }
    }
  };
  // The unpaired admissible neighbour of t with the best quality (ties: the lower id), or -1.
  auto bestFreeNeighbour = [&](Id t)
  {
    vtkIdType best = -1;
    for (vtkIdType h = 3 * vtkIdType(t); h < 3 * vtkIdType(t) + 3; ++h)
    {
      const Id a = across(h);
      if (a < 0 || mate[a] >= 0)
      {
        continue;
      }
      if (best < 0 || quality[h] > quality[best] ||
        (quality[h] == quality[best] && a < across(best)))
      {
        best = h;
      }
    }
    return best < 0 ? Id(-1) : across(best);
  };

  vtkIdType seedCursor = 0;
  vtkIdType paired = 0;
  // Joins t and u; a neighbour of theirs that is left with one unpaired admissible neighbour is
  // joined with it at once (Karp and Sipser's forced move): waiting until the front reaches it
  // would let another triangle take that neighbour and leave it isolated. Isolated triangles are
  // what the repair must pair along long paths, so on Gmsh's frontal squares this leaves 4 times
  // fewer to it (114 instead of 548 at a million triangles) at the same mean pair quality.
  auto join = [&](Id t, Id u)
  {
    auto pushForced = [&](Id q)
    {
      for (vtkIdType h = 3 * vtkIdType(q); h < 3 * vtkIdType(q) + 3; ++h)
      {
        const Id a = across(h);
        if (a >= 0 && mate[a] < 0 && freeDegree(a) == 1)
        {
          forced.push_back(a);
        }
      }
    };
    forced.clear();
    for (;;)
    {
      mate[t] = u;
      mate[u] = t;
      takeOption(t);
      takeOption(u);
      paired += 2;
      pushForced(t);
      pushForced(u);
      // The next forced triangle still unpaired with its one neighbour still free.
      u = -1;
      while (u < 0 && !forced.empty())
      {
        t = forced.back();
        forced.pop_back();
        u = mate[t] < 0 ? bestFreeNeighbour(t) : Id(-1);
      }
      if (u < 0)
      {
        return;
      }
    }
  };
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
    // (Here and in the pairing below, each front triangle's data is asked for PrefetchDistance
    // triangles ahead: a wave crosses the rows of a grid's numbering and the runs of the
    // renumbering, and waited for its triangles one after the other. On the speed benchmark's
    // grids the front took 0.048-0.051 s at a million triangles and 0.211-0.216 s at 4 million,
    // with the data asked for ahead 0.042-0.044 and 0.183-0.189 s; on Gmsh's 4-million-triangle
    // frontal square 0.116-0.123 s, then 0.110-0.112, 0.026-0.027 s at a million either way.)
    for (auto& bucket : byDegree)
    {
      bucket.clear();
    }
    for (size_t k = 0; k < front.size(); ++k)
    {
      if (k + PrefetchDistance < front.size())
      {
        const Id ahead = front[k + PrefetchDistance];
        Prefetch(&mate[ahead]);
        Prefetch(&topology.Twin[3 * vtkIdType(ahead)]);
        Prefetch(&quality[3 * vtkIdType(ahead)]);
      }
      const Id t = front[k];
      const int degree = mate[t] < 0 ? freeDegree(t) : 0;
      if (degree > 0)
      {
        byDegree[degree - 1].push_back(t);
      }
    }

    // Pair each front triangle with its best unpaired neighbour: the common edge is deleted.
    for (const auto& bucket : byDegree)
    {
      for (size_t k = 0; k < bucket.size(); ++k)
      {
        if (k + PrefetchDistance < bucket.size())
        {
          const Id ahead = bucket[k + PrefetchDistance];
          Prefetch(&mate[ahead]);
          Prefetch(&topology.Twin[3 * vtkIdType(ahead)]);
          Prefetch(&quality[3 * vtkIdType(ahead)]);
        }
        const Id t = bucket[k];
        if (mate[t] >= 0)
        {
          continue;
        }
        const Id u = bestFreeNeighbour(t);
        if (u >= 0)
        {
          join(t, u);
        }
      }
    }

    // The next front: unpaired triangles across the outer edges of the new quads (gathered as
    // the pairs were made: takeOption).
    front.swap(next);
    next.clear();
    for (const Id v : front)
    {
      mate[v] += mate[v] < 0 ? OnNextFront : 0; // (a triangle paired since has its mate there)
    }
  }
  // The mates, -1 for the unpaired.
  mateOut.clear();
  ReserveLarge(mateOut, n);
  for (vtkIdType t = 0; t < n; ++t)
  {
    mateOut.push_back(mate[t] < 0 ? -1 : mate[t]);
  }
}

} // namespace

//------------------------------------------------------------------------------
void PairByAdvancingFront(const MeshTopology& topology, const LargeVector<float>& quality,
  LargeVector<vtkIdType>& mate, Monitor* monitor)
{
  AdvancingFront(topology, quality, mate, monitor);
}

} // namespace tritoquad
