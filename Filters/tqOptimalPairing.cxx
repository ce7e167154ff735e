#include "tqOptimalPairing.h"

#include "tqMemory.h" // AssignLarge

#include <cmath>
#include <cstdint>

#ifdef TRITOQUAD_HAVE_LEMON
#include <lemon/matching.h>
#include <lemon/smart_graph.h>
#endif

namespace tritoquad
{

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
bool PairOptimal(const MeshTopology& topology, const LargeVector<float>& quality,
  LargeVector<vtkIdType>& mate, Monitor* monitor)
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
