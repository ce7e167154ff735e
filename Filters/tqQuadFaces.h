/**
 * @file tqQuadFaces.h
 * @brief Step 5 (stage 2): the faces of the quad-dominant mesh that stage 1 made: its quads and its
 * triangles.
 *
 * Stage 2 walks faces, not triangles: a face is a quad (a pair of triangles) or an unpaired
 * triangle, represented by its lowest triangle id. A quad's sides are, in the order of its
 * corners (tqMeshTopology.h's QuadCorners), the two sides of its first triangle after the removed
 * diagonal and then the two of its mate. Reads no coordinate.
 */
#ifndef tqQuadFaces_h
#define tqQuadFaces_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqMemory.h"               // for LargeVector
#include "tqMeshTopology.h"         // for MeshTopology and the half-edge helpers

#include <algorithm> // for std::min
#include <cstdint>   // for PairEdge
#include <vector>    // for the mates

namespace tritoquad
{

class TRITOQUADFILTERS_EXPORT QuadFaces
{
public:
  /// mate: the pairing (mate[t] = paired triangle or -1); both must outlive the faces.
  QuadFaces(const MeshTopology& topology, const LargeVector<vtkIdType>& mate);

  const MeshTopology& GetTopology() const { return this->Topology; }
  vtkIdType GetNumberOfTriangles() const { return this->Topology.NumberOfTriangles; }
  vtkIdType MateOf(vtkIdType t) const { return this->Mate[t]; }

  bool IsQuad(vtkIdType t) const { return this->Mate[t] >= 0; }
  /// The half-edge of quad triangle t that borders its mate (the removed diagonal): the side of t
  /// whose twin is a half-edge of the mate, 0 to 2 past the mate's first, found without a branch
  /// (which side it is varies from one triangle to the next, and a branch on it mispredicted
  /// about once a triangle). Found when asked, from the twins that the caller reads next anyway:
  /// a slot per triangle, filled beforehand, cost stage 2 a pass over the mates and the twins
  /// (0.004 s on the speed benchmark's million-triangle grid).
  vtkIdType PairEdge(vtkIdType t) const
  {
    const vtkIdType first = 3 * this->Mate[t];
    const std::int32_t* twins = this->Topology.Twin.data() + 3 * t;
    auto matesSide = [&](int i) { return static_cast<std::uint64_t>(twins[i] - first) < 3; };
    return 3 * t + (matesSide(1) ? 1 : matesSide(2) ? 2 : 0);
  }
  /// The face triangle t belongs to, by its representative (the lower id of a pair).
  vtkIdType FaceOf(vtkIdType t) const
  {
    const vtkIdType m = this->Mate[t];
    return m < 0 ? t : std::min(t, m);
  }

  /// The sides (half-edges) of the face whose representative is t, in the order of its corners;
  /// returns their number (3 or 4).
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

  /// Which side of quad g the half-edge h (of one of g's two triangles) is.
  int SideIndex(vtkIdType g, vtkIdType h) const
  {
    const vtkIdType pair = this->PairEdge(g);
    if (TriangleOf(h) == g)
    {
      return h == NextHalfEdge(pair) ? 0 : 1;
    }
    return h == NextHalfEdge(this->Topology.Twin[pair]) ? 2 : 3;
  }

  /// The face across the manifold half-edge h.
  vtkIdType QuadAcross(vtkIdType h) const
  {
    return this->FaceOf(TriangleOf(this->Topology.Twin[h]));
  }

  /// The quad across half-edge h (by its lower triangle), or -1 where there is none: h has no
  /// twin, or the triangle across is unpaired. (The triangle across has a mate exactly when it is
  /// in a quad, so only its mate is read.)
  vtkIdType QuadFaceAcross(vtkIdType h) const
  {
    const vtkIdType twin = this->Topology.Twin[h];
    const vtkIdType t = twin < 0 ? 0 : TriangleOf(twin), m = twin < 0 ? -1 : this->Mate[t];
    return m < 0 ? -1 : std::min(t, m);
  }

  /// The side half-edge of quad g `turn` places on from its side i: 2, the opposite side (where a
  /// straight path through g leaves it), 1 or 3, one beside it (where a path turns).
  vtkIdType SideAfter(vtkIdType g, int i, int turn) const
  {
    vtkIdType sides[4];
    this->Sides(g, sides);
    return sides[(i + turn) % 4];
  }

  /// Bit i set: side i of quad f is split (split: one flag per edge).
  int SplitMask(vtkIdType f, const std::vector<unsigned char>& split) const
  {
    vtkIdType sides[4];
    this->Sides(f, sides);
    int mask = 0;
    for (int i = 0; i < 4; ++i)
    {
      mask |= split[this->Topology.EdgeOf[sides[i]]] << i;
    }
    return mask;
  }

private:
  const MeshTopology& Topology;
  const LargeVector<vtkIdType>& Mate;
};

} // namespace tritoquad

#endif
