#include "tqGreedyPairing.h"

#include "tqMemory.h" // AssignLarge

#include "vtkSMPTools.h"

namespace tritoquad
{

//------------------------------------------------------------------------------
void PairGreedy(const MeshTopology& topology, const LargeVector<float>& quality,
  LargeVector<vtkIdType>& mate, Monitor* monitor)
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
      mate[t] = u;
      mate[u] = t;
    }
  }
}

} // namespace tritoquad
