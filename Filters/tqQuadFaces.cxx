#include "tqQuadFaces.h"

namespace tritoquad
{

//------------------------------------------------------------------------------
QuadFaces::QuadFaces(const MeshTopology& topology, const LargeVector<vtkIdType>& mate)
  : Topology(topology)
  , Mate(mate)
{
}

} // namespace tritoquad
