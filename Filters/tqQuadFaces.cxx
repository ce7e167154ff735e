#include "tqQuadFaces.h"

#include "tqMemory.h" // AssignLarge

#include "vtkSMPTools.h"

#include <cstdint>

namespace tritoquad
{

//------------------------------------------------------------------------------
QuadFaces::QuadFaces(const MeshTopology& topology, const LargeVector<vtkIdType>& mate)
  : Topology(topology)
  , Mate(mate)
{
  // Per triangle, which of its sides' twins is a half-edge of its mate (PairHalfEdge), found
  // without a branch: which side it is varies from one triangle to the next, and branching on it
  // mispredicted about once a triangle (on the speed benchmark's million-triangle grid 0.007 s,
  // now 0.0055 s).
  const vtkIdType n = topology.NumberOfTriangles;
  AssignLarge<unsigned char>(this->PairSlot, n, 0);
  vtkSMPTools::For(0, n,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType t = begin; t < end; ++t)
      {
        // (A side's twin is a half-edge of the mate when it is 0 to 2 past the mate's first.)
        const vtkIdType first = 3 * mate[t];
        auto matesSide = [&](int i)
        { return static_cast<std::uint64_t>(topology.Twin[3 * t + i] - first) < 3; };
        const unsigned char slot = matesSide(1) ? 1 : matesSide(2) ? 2 : 0;
        this->PairSlot[t] = mate[t] < 0 ? 0 : slot;
      }
    });
}

} // namespace tritoquad
