/**
 * @file tqAllQuad.h
 * @brief Stage 2 of the method: from the quad-dominant pairing to the output cells.
 *
 * The paper divides every isolated triangle into 3 quads by joining an interior point (its
 * incentre) to the midpoints of its edges. A midpoint on an edge shared with a quad is a hanging
 * node of that quad. The modes:
 *
 * - KeepTriangles: stage 2 off, the isolated triangles are output as triangles (quad-dominant).
 * - Conforming (default): the paper's division, and every hanging node resolved. The set of split
 *   edges is completed so that every quad has an even number of split sides, which is the
 *   condition for splitting it into quads without new hanging nodes: the quads with an odd number
 *   of split sides are joined in pairs, or to the boundary (a boundary edge then gets its
 *   midpoint, on the edge itself: the boundary's geometry is unchanged), by cheapest paths of
 *   quads (Dijkstra's over (quad, entry side), a turn costing more than going straight): nearby
 *   pairs first, cheapest first; then each one left to the cheapest partner within a bounded
 *   cost; the far ones left after that along their quad strips (straight through opposite sides,
 *   a walk that costs only its length); and any still left at any cost. The
 *   edges crossed by the path are split too (a T-join in the dual graph). A quad with two opposite
 *   split sides becomes 2 quads, with two adjacent split sides 3 quads around a point on its
 *   removed diagonal, with four split sides 4 quads. Every new point is on the input surface.
 * - HangingNodes: the paper exactly; neighbours untouched, the hanging midpoints marked.
 * - SubdivideAll: every quad into 4 and every isolated triangle into 3 (Gmsh's full-quad mode):
 *   always conforming, about four times the elements.
 */
#ifndef tqAllQuad_h
#define tqAllQuad_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqMeshTopology.h"         // for MeshTopology

#include <algorithm>
#include <vector>

namespace tritoquad
{

enum class AllQuadMode
{
  KeepTriangles = 0,
  Conforming = 1,
  HangingNodes = 2,
  SubdivideAll = 3
};

enum class InteriorPoint
{
  Incenter = 0,
  Centroid = 1
};

/// What an output cell is, stored in the filter's TriToQuadOrigin cell array.
enum CellOrigin : unsigned char
{
  PassedThrough = 0,   ///< a non-triangle input cell, unchanged
  KeptTriangle = 1,    ///< an input triangle output as it is
  JoinedPair = 2,      ///< two input triangles joined across their common edge
  DividedTriangle = 3, ///< one of the 3 quads of a divided isolated triangle
  SplitQuad = 4        ///< a piece of a joined pair split to resolve hanging nodes (or subdivided)
};

/// A new point as a weighted sum of 1 to 3 input points.
struct NewPoint
{
  vtkIdType Ids[3];
  double Weights[3];
  int NumberOfIds;
};

struct AllQuadOptions
{
  AllQuadMode Mode = AllQuadMode::Conforming;
  InteriorPoint Interior = InteriorPoint::Incenter;
  /// Optional per-triangle flags: triangles with a zero flag are kept as they are.
  const unsigned char* Usable = nullptr;
};

/**
 * A growable array of ids in memory from malloc, so that the filter can hand it over to a VTK
 * array without a copy (vtkAOSDataArrayTemplate::SetArray with VTK_DATA_ARRAY_FREE): on a
 * million-cell output that copy, and the fresh pages it needs, cost as much as building it.
 */
class TRITOQUADFILTERS_EXPORT IdBuffer
{
public:
  IdBuffer() = default;
  IdBuffer(const IdBuffer&) = delete;
  IdBuffer& operator=(const IdBuffer&) = delete;
  IdBuffer(IdBuffer&& other) noexcept;
  IdBuffer& operator=(IdBuffer&& other) noexcept;
  ~IdBuffer();

  /// Room for capacity ids, mapped at once (PrepareForWriting): for a buffer about to be filled
  /// to that size. Growing by push_back or append only advises the new room for huge pages.
  void reserve(size_t capacity) { this->Grow(capacity, true); }
  void push_back(vtkIdType id)
  {
    if (this->Size == this->Capacity)
    {
      this->Grow(this->Capacity < 16 ? 16 : 2 * this->Capacity, false);
    }
    this->Data[this->Size++] = id;
  }
  void append(const vtkIdType* ids, size_t count)
  {
    if (this->Size + count > this->Capacity)
    {
      this->Grow(std::max(this->Size + count, 2 * this->Capacity), false);
    }
    std::copy(ids, ids + count, this->Data + this->Size);
    this->Size += count;
  }
  size_t size() const { return this->Size; }
  bool empty() const { return this->Size == 0; }
  vtkIdType& operator[](size_t i) { return this->Data[i]; }
  vtkIdType operator[](size_t i) const { return this->Data[i]; }
  const vtkIdType* begin() const { return this->Data; }
  const vtkIdType* end() const { return this->Data + this->Size; }
  /// Gives the memory up (the caller frees it with free()); the buffer is empty afterwards.
  vtkIdType* release();

private:
  // Reallocate for capacity ids; filling: the new room is about to be written in full.
  void Grow(size_t capacity, bool filling);

  vtkIdType* Data = nullptr;
  size_t Size = 0;
  size_t Capacity = 0;
};

struct AllQuadMesh
{
  AllQuadMesh() { this->Offsets.push_back(0); }

  /// New points, numbered after the input points in this order.
  std::vector<NewPoint> NewPoints;
  /// Per new point: 1 when it is a hanging node of some output face.
  std::vector<unsigned char> Hanging;
  /// Output cells (3 or 4 point ids each) as offsets and connectivity.
  IdBuffer Offsets;
  IdBuffer Connectivity;
  /// Per output cell: its parent triangle (the lower id of a pair), the other triangle of its
  /// pair or -1, and what it is.
  std::vector<vtkIdType> Parent;
  std::vector<vtkIdType> Partner;
  std::vector<unsigned char> Origin;

  vtkIdType NumberOfDividedTriangles = 0;
  vtkIdType NumberOfSplitQuads = 0;
  vtkIdType NumberOfHangingNodes = 0;
  vtkIdType NumberOfBoundaryPoints = 0;  ///< new points put on boundary edges
  vtkIdType NumberOfUnresolvedQuads = 0; ///< conforming mode: quads left with a hanging node
  vtkIdType NumberOfStripPaths = 0;      ///< conforming mode: paths laid along quad strips

  vtkIdType GetNumberOfCells() const { return static_cast<vtkIdType>(this->Parent.size()); }
};

/**
 * Build the output cells and new points from the pairing mate (mate[t] = paired triangle or -1).
 * points holds 3 doubles for each of the numberOfPoints input points, tris 3 point ids per
 * triangle. New point ids start at numberOfPoints. Output cells are in the order of their face's
 * lowest triangle id.
 */
TRITOQUADFILTERS_EXPORT void BuildAllQuadMesh(const double* points, vtkIdType numberOfPoints,
  const vtkIdType* tris, const MeshTopology& topology, const std::vector<vtkIdType>& mate,
  const AllQuadOptions& options, AllQuadMesh& output, Monitor* monitor = nullptr);

} // namespace tritoquad

#endif
