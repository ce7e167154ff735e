/**
 * @file tqMeshTopology.h
 * @brief Step 0 of the method: the edge topology of a triangle list.
 *
 * Edge k of triangle t runs from its corner k to corner (k+1)%3 and is addressed as the half-edge
 * h = 3*t + k. Half-edges that join the same two points form one (unique) edge. An edge with one
 * half-edge is a boundary edge, with two a manifold edge (a candidate for removal when the two
 * run in opposite directions), with three or more a non-manifold edge (never removed).
 *
 * Built in linear time: a counting sort groups the half-edges by the lower point id of their
 * edge (vtkStaticEdgeLocatorTemplate's MergeEdges gives the same grouping, but its comparison sort
 * of 24-byte tuples took 40% of the filter's time on a million triangles).
 */
#ifndef tqMeshTopology_h
#define tqMeshTopology_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "vtkType.h"                // for vtkIdType

#include <cstddef>
#include <vector>

namespace tritoquad
{

struct TRITOQUADFILTERS_EXPORT MeshTopology
{
  vtkIdType NumberOfTriangles = 0;
  vtkIdType NumberOfEdges = 0;
  /// Half-edge -> unique edge id. Edges are numbered in the order of (lower, higher) point id.
  /// Empty when built without edge ids.
  std::vector<vtkIdType> EdgeOf;
  /// Half-edge -> the other half-edge of its edge when the edge is manifold, else -1.
  std::vector<vtkIdType> Twin;
  /// Unique edge -> how many half-edges use it (saturated at 255: non-manifold is 3 or more).
  /// Only counts are kept, not the list of uses: a manifold edge's uses are h and Twin[h], and
  /// the rest of the method never walks a non-manifold edge's uses.
  std::vector<unsigned char> UseCount;

  vtkIdType NumberOfBoundaryEdges = 0;
  vtkIdType NumberOfNonManifoldEdges = 0;
  /// Manifold edges whose two half-edges run the same way (neighbours with opposite orientation).
  vtkIdType NumberOfInconsistentEdges = 0;

  vtkIdType GetNumberOfEdges() const { return this->NumberOfEdges; }
  int GetNumberOfUses(vtkIdType edge) const { return this->UseCount[edge]; }
  bool IsBoundaryHalfEdge(vtkIdType h) const { return this->GetNumberOfUses(this->EdgeOf[h]) == 1; }
};

/// Half-edge helpers.
inline vtkIdType TriangleOf(vtkIdType h)
{
  return h / 3;
}
inline vtkIdType NextHalfEdge(vtkIdType h)
{
  return h - h % 3 + (h + 1) % 3;
}
inline vtkIdType PrevHalfEdge(vtkIdType h)
{
  return h - h % 3 + (h + 2) % 3;
}
/// Start and end point of half-edge h in the flat triangle connectivity tris (3 ids a triangle).
inline vtkIdType HalfEdgeStart(const vtkIdType* tris, vtkIdType h)
{
  return tris[h];
}
inline vtkIdType HalfEdgeEnd(const vtkIdType* tris, vtkIdType h)
{
  return tris[NextHalfEdge(h)];
}

/**
 * Progress and abort for the long steps. A step calls Continue with the fraction of its work done
 * (0..1) every so often; when it returns false the step stops early, leaving a valid partial
 * result (for example fewer pairs), which the caller is expected to discard.
 */
class TRITOQUADFILTERS_EXPORT Monitor
{
public:
  virtual ~Monitor() = default;
  virtual bool Continue(double fraction) = 0;
};

/// Reports on every 16384th item i of n; false when the monitor asks to stop.
inline bool KeepGoing(Monitor* monitor, vtkIdType i, vtkIdType n)
{
  return !monitor || (i & 0x3FFF) != 0 || monitor->Continue(n > 0 ? double(i) / double(n) : 1.0);
}

/**
 * Large arrays: a million-triangle mesh touches hundreds of megabytes of fresh memory, and with
 * 4 KiB pages the page faults alone cost as much as some of the steps. AdviseHugePages asks the
 * kernel to back the range with transparent huge pages (Linux madvise; elsewhere, and below a few
 * megabytes, it does nothing). PrepareForWriting also maps the whole range at once
 * (MADV_POPULATE_WRITE, Linux 5.14 and later; ignored elsewhere): one system call instead of a
 * fault per page, which matters in virtual machines and where huge pages are off. Only for ranges
 * that are about to be written in full (it commits the memory). ReserveLarge and AssignLarge size
 * a vector that way before it is written.
 */
TRITOQUADFILTERS_EXPORT void AdviseHugePages(void* data, std::size_t bytes);
TRITOQUADFILTERS_EXPORT void PrepareForWriting(void* data, std::size_t bytes);
template <typename T>
void ReserveLarge(std::vector<T>& v, std::size_t n)
{
  if (v.capacity() < n)
  {
    std::vector<T> fresh;
    fresh.reserve(n);
    PrepareForWriting(fresh.data(), n * sizeof(T));
    fresh.insert(fresh.end(), v.begin(), v.end());
    v.swap(fresh);
  }
}
template <typename T>
void AssignLarge(std::vector<T>& v, std::size_t n, const T& value)
{
  if (v.capacity() < n)
  {
    std::vector<T>().swap(v);
    v.reserve(n);
    PrepareForWriting(v.data(), n * sizeof(T));
  }
  v.assign(n, value);
}

/**
 * Build the topology of numberOfTriangles triangles given as 3 point ids each. Triangles with a
 * repeated point id must be removed by the caller. Without edge ids (withEdgeIds false) only the
 * twins and the counts are built: all that stage 1 needs (EdgeOf and UseCount stay empty).
 */
TRITOQUADFILTERS_EXPORT void BuildMeshTopology(const vtkIdType* tris, vtkIdType numberOfTriangles,
  MeshTopology& topology, bool withEdgeIds = true);

} // namespace tritoquad

#endif
