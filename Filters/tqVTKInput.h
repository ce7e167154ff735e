/**
 * @file tqVTKInput.h
 * @brief The VTK face, input side: a vtkPolyData (or an unstructured grid's surface cells) as the
 * plain arrays the method takes (tqConvert.h's TriangleMesh).
 *
 * The triangles are its 3-point polygons and the triangles of its strips (a mesh of triangles
 * only, with 64-bit connectivity and nothing to merge or drop, is used in place, without a copy);
 * triangles with a repeated point id are dropped (counted); the other polygons are listed to be
 * passed through. Coordinates are doubles: used in place when they are, converted otherwise.
 */
#ifndef tqVTKInput_h
#define tqVTKInput_h

#include "tqConvert.h" // for TriangleMesh
#include "tqMemory.h"  // for LargeVector

#include "vtkSmartPointer.h" // for SurfaceCells
#include "vtkType.h"         // for vtkIdType

#include <string>
#include <vector> // for the triangles and coordinates

class vtkDataArray;
class vtkPolyData;
class vtkUnstructuredGrid;

namespace tritoquad
{

/// The triangles of the input, with the input cell each came from.
struct InputTriangles
{
  LargeVector<vtkIdType> Own; // 3 point ids per triangle, when not in place
  const vtkIdType* InPlace = nullptr;
  vtkIdType InPlaceCount = 0;
  vtkIdType CellBase = 0;            // in place: triangle t is input cell CellBase + t
  LargeVector<vtkIdType> CellMap;    // otherwise: input cell id per triangle
  LargeVector<vtkIdType> OtherPolys; // input cell ids of non-triangle polygons, passed through
  vtkIdType NumberOfDropped = 0;     // triangles with a repeated point id
  vtkIdType NumberOfStrips = 0;
  const vtkIdType* MergeMap = nullptr; // point -> the point it is merged with, or null

  const vtkIdType* Tris() const { return this->InPlace ? this->InPlace : this->Own.data(); }
  vtkIdType Size() const
  {
    return this->InPlace ? this->InPlaceCount : static_cast<vtkIdType>(this->CellMap.size());
  }
  vtkIdType CellOf(vtkIdType t) const
  {
    return this->InPlace ? this->CellBase + t : this->CellMap[t];
  }
  void Add(vtkIdType a, vtkIdType b, vtkIdType c, vtkIdType cellId);
};

/// The input as the method takes it; Mesh() points into this and the input.
struct VTKInput
{
  InputTriangles Triangles;
  std::vector<vtkIdType> MergeMap;
  LargeVector<double> ConvertedPoints;
  const double* Points = nullptr;
  vtkIdType NumberOfPoints = 0;
  LargeVector<double> RegionLabels;
  /// Per point, 1 when a vertex, line or passed-through polygon uses it (empty when none does).
  LargeVector<unsigned char> PinnedPoints;

  TriangleMesh Mesh() const;
};

/**
 * Collect the triangles and coordinates of input. mergeTolerance >= 0: merge coincident points
 * within that distance first (MergePoints); regions (optional): a cell array whose first component
 * labels the triangles.
 */
void CollectInput(
  vtkPolyData* input, double mergeTolerance, vtkDataArray* regions, VTKInput& collected);

/// The surface cells of an unstructured grid as polydata (with their cell data, in polydata's
/// cell order: vertices, lines, polygons, strips); other cells are counted in skipped.
vtkSmartPointer<vtkPolyData> SurfaceCells(vtkUnstructuredGrid* grid, vtkIdType& skipped);

/// What CheckPointIds finds in the cells' point ids.
struct PointIdReport
{
  /// Cells with a point id below 0 or beyond the last point (a writer's or a reader's error).
  vtkIdType CellsWithInvalidIds = 0;
  /// Points used by no cell (they are kept, unchanged); not counted when some id is invalid.
  vtkIdType UnusedPoints = 0;
};

/**
 * One pass over the point ids of input's cells, in order: nothing may read through an id outside
 * the points, so an input with any is not converted; the cells are counted only when some id is
 * out of range.
 */
PointIdReport CheckPointIds(vtkPolyData* input);

/**
 * input without its point and cell data arrays that hold fewer tuples than it has points or cells
 * (an inconsistent input, whose arrays would come out empty): a shallow copy without them when
 * there are any (their names, with their counts, in dropped), else input itself.
 */
vtkSmartPointer<vtkPolyData> WithoutShortArrays(vtkPolyData* input, std::string& dropped);

/// Merge map of the input points within tol (absolute); deterministic (point order).
std::vector<vtkIdType> MergeMapOf(vtkPolyData* input, double tol);

/// Coordinates from doubles (3 per point) into a VTK array of any real type.
void CopyPoints(const double* from, vtkIdType count, vtkDataArray* to);

} // namespace tritoquad

#endif
