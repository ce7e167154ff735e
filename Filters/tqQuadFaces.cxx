#include "tqQuadFaces.h"

#include "tqMemory.h"    // AssignLarge
#include "tqPairGraph.h" // PairHalfEdge

namespace tritoquad
{

//------------------------------------------------------------------------------
QuadFaces::QuadFaces(const MeshTopology& topology, const LargeVector<vtkIdType>& mate)
  : Topology(topology)
  , Mate(mate)
{
  const vtkIdType n = topology.NumberOfTriangles;
  AssignLarge<unsigned char>(this->PairSlot, n, 0);
  for (vtkIdType t = 0; t < n; ++t)
  {
    const vtkIdType h = PairHalfEdge(topology, mate, t);
    this->PairSlot[t] = static_cast<unsigned char>(h < 0 ? 0 : h - 3 * t);
  }
}

} // namespace tritoquad
