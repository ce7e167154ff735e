/**
 * @file tqLocality.h
 * @brief Around the steps: the mesh renumbered so that neighbours are near in memory, and the
 * result numbered back as the input is.
 *
 * The steps walk the mesh from triangle to neighbour (the front, the repair, stage 2) and read
 * the corners of each triangle they score. In the numbering a mesher or a scanner writes, the
 * neighbours of a triangle are anywhere in the arrays, and on a mesh of a million triangles most
 * of those reads miss the caches: on Gmsh's frontal-Delaunay meshes the topology and the scoring
 * took 3 to 4 times as long as on a mesh numbered row by row, and the front's ties, broken by
 * triangle id, left four times as many isolated triangles. So the driver converts a copy whose
 * triangles are in a locality order of their centroids (on a flat surface row by row, as a grid
 * is numbered; otherwise a space-filling curve, the Morton order) and whose points are in the
 * same order (their own cells), then maps the result back: output cells, point ids and parent
 * triangles are as they would be for the input's numbering (tqConvert.h), and the result does not
 * depend on how the input was numbered, up to triangles in the same cell of the order. Only for
 * meshes large enough to gain from it (MinimumTrianglesToRenumber) and not numbered locally already
 * (IsNumberedLocally).
 */
#ifndef tqLocality_h
#define tqLocality_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqConvert.h"              // for TriangleMesh, QuadMesh
#include "tqMemory.h"               // for LargeVector

#include <cstdint> // for the 32-bit maps
#include <vector>  // for the renumbered arrays and the maps

namespace tritoquad
{

/// The renumbered copy of a mesh and the way back.
struct LocalMesh
{
  /// The copy as the steps take it (points into the arrays below).
  TriangleMesh Mesh;
  LargeVector<vtkIdType> Triangles;
  LargeVector<double> Points;
  LargeVector<double> RegionLabels;
  LargeVector<unsigned char> PinnedPoints;
  /// Per triangle and per point of the copy: its index in the input (32 bits: see
  /// CanRenumber).
  LargeVector<std::int32_t> InputTriangle;
  LargeVector<std::int32_t> InputPoint;

  /// The copy's arrays, not the maps (the steps are done with them).
  void ReleaseMesh();
};

/**
 * Whether the steps gain from a renumbered copy: meshes of this many triangles and more. Below,
 * the steps' arrays are near enough in the caches that the copy costs about as much time as it
 * saves, and it costs 40 to 55 bytes per triangle of memory while the steps run. Measured on
 * Gmsh's frontal squares (Gmsh's numbering, and shuffled) and tori, conforming, Sequential
 * (tritoquad_speed, best of 7; renumbered against not):
 * - 100 thousand triangles: 0.024-0.031 s against 0.025-0.030 s (the shuffled square gains 10%,
 *   the torus loses 20%), and a peak of 143 bytes per triangle against 100;
 * - 200 thousand: 0.050-0.055 s against 0.043-0.050 s; 130-142 bytes against 86-87;
 * - 400 thousand: 0.108-0.117 s against 0.094-0.122 s (only the shuffled square gains, 4%);
 *   128-135 bytes against 80-81;
 * - 600 thousand: 0.144-0.171 s against 0.154-0.264 s: from there on the copy pays, and at a
 *   million triangles the conversion takes 0.24 s against 0.34-0.44 s.
 */
constexpr vtkIdType MinimumTrianglesToRenumber = vtkIdType(1) << 19;

/**
 * The same for a piece of a distributed conversion. Its ranks run side by side and share the
 * caches and the memory of their machine, so that the copy pays from smaller pieces on: Gmsh's
 * million-triangle frontal square on 2 ranks of this 2-core machine (pieces of about 500 thousand
 * triangles) took 0.147 s renumbered, 0.198-0.210 s not.
 */
constexpr vtkIdType MinimumPieceTrianglesToRenumber = 32768;

/// The threshold that Options::Renumbering::Auto uses: MinimumTrianglesToRenumber (for a piece
/// of a distributed conversion MinimumPieceTrianglesToRenumber), unless a
/// RenumberingThresholdForTesting is in scope.
TRITOQUADFILTERS_EXPORT vtkIdType GetRenumberingThreshold(bool piece = false);

/**
 * For the tests of the filter's renumbered path on meshes smaller than MinimumTrianglesToRenumber:
 * while one lives, Auto renumbers meshes of `triangles` and more (numbered locally or not, as
 * always; pieces of a distributed conversion too). Set it before a conversion starts, not while
 * one runs.
 */
class TRITOQUADFILTERS_EXPORT RenumberingThresholdForTesting
{
public:
  explicit RenumberingThresholdForTesting(vtkIdType triangles);
  ~RenumberingThresholdForTesting();
  RenumberingThresholdForTesting(const RenumberingThresholdForTesting&) = delete;
  RenumberingThresholdForTesting& operator=(const RenumberingThresholdForTesting&) = delete;

private:
  vtkIdType Before;
};

/**
 * Whether mesh is numbered locally already (a grid numbered row by row): windows of 64
 * consecutive triangles, sampled along the mesh, use points whose ids span at most
 * max(4096, 4 sqrt(points)) in the median. Gmsh's frontal meshes span nearly all the points.
 * There the copy would only cost (measured on the benchmark's grid: 0.08 s and 14 bytes per
 * triangle more at a million triangles, for no gain).
 */
TRITOQUADFILTERS_EXPORT bool IsNumberedLocally(const TriangleMesh& mesh);

/// Whether mesh can be renumbered: its point ids fit 32 bits (its triangle ids do, see
/// MaximumNumberOfTriangles).
inline bool CanRenumber(const TriangleMesh& mesh)
{
  return mesh.NumberOfPoints < VTK_INT_MAX && mesh.NumberOfTriangles < VTK_INT_MAX;
}

/**
 * The copy of mesh in locality order: triangles by the cell of their centroid (2^10 cells per
 * axis in the cube of the points' bounds; ties in input order), points by their own cell (ties in
 * input order). Where nine in ten of the triangles sampled face the bounds' shortest side within
 * 30 degrees (a flat surface), the cells go row by row: 512 rows across the longest side, each
 * along the second longest side (at 64 times the cells' resolution, where ties are rare) and back
 * in the next, the shortest side last; on any other surface in Morton order.
 */
TRITOQUADFILTERS_EXPORT void RenumberForLocality(const TriangleMesh& mesh, LocalMesh& local);

/**
 * The result of converting local.Mesh, numbered as for the input: triangle and point ids mapped
 * back, each cell's parent the lower input id of its pair, cells re-ordered face by face by that
 * parent. Call ReleaseMesh before, to make room.
 */
TRITOQUADFILTERS_EXPORT void RestoreInputNumbering(const LocalMesh& local, QuadMesh& result);

/**
 * New points numbered in the order the output cells first use them (the output's documented
 * order whatever the steps' numbering; unused new points, if any, last in their order).
 */
TRITOQUADFILTERS_EXPORT void NumberNewPointsByFirstUse(vtkIdType numberOfPoints, QuadMesh& result);

} // namespace tritoquad

#endif
