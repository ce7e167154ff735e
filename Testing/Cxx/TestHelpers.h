// Helpers shared by the C++ tests: sample meshes, and checks of real properties of outputs
// (conformity, hanging nodes, orientation, area, boundary, points on the input surface).
#ifndef TestHelpers_h
#define TestHelpers_h

#include "tqConvert.h" // for TriangleMesh
#include "vtkCommand.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkTriangleToQuadFilter.h"

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace tqtest
{
// --- meshes
vtkSmartPointer<vtkPolyData> ReadData(const std::string& name);
/// Delaunay triangulation of numberOfPoints random points in the unit square (fixed seed).
vtkSmartPointer<vtkPolyData> PlanarDelaunay(int numberOfPoints, int seed);
/// About `triangles` triangles on a jittered (m+1) x (m+1) grid of the unit square, each cell
/// split along its shorter diagonal (a Delaunay-like mesh, points and cells in row order; fixed
/// seed); curved: lifted onto a smooth bump (z = 0.15 sin 3x cos 2y).
vtkSmartPointer<vtkPolyData> JitteredGrid(vtkIdType triangles, bool curved);
/// Rows of equilateral triangles (columns x rows points, every other row shifted by half an
/// edge), as a frontal mesher lays them in a rectangle: every inner vertex has 6 triangles. Then
/// `flips` edges within 3 edge lengths of the left and right (zigzag) sides, picked at random
/// (fixed seed) and no two in one triangle, are flipped: the vertices of odd degree a mesher
/// leaves where its layers meet the sides.
vtkSmartPointer<vtkPolyData> EquilateralRows(int columns, int rows, int flips, int seed);
/// A mesh from explicit points (x, y, z triples) and triangles.
vtkSmartPointer<vtkPolyData> MakeMesh(
  const std::vector<double>& xyz, const std::vector<std::vector<vtkIdType>>& cells);
/// A triangulated cube ([-1,1]^3, each face an n x n grid of triangle pairs with alternating
/// diagonals) and a capped cylinder; both have sharp 90-degree creases.
vtkSmartPointer<vtkPolyData> TriangulatedCube(int n);
vtkSmartPointer<vtkPolyData> TriangulatedCylinder(int resolution);
/// Delaunay triangulation of numberOfPoints points: about 2 sqrt(n) on the unit circle, the rest
/// scattered inside (fixed seed); curved: lifted onto the unit hemisphere (z = sqrt(1 - r^2)), a
/// strongly curved mesh when the points are few.
vtkSmartPointer<vtkPolyData> ScatteredDisk(int numberOfPoints, int seed, bool curved);
/// The polygons of mesh with their points and cells in a random order (fixed seed), as a mesher or
/// a scanner may number them.
vtkSmartPointer<vtkPolyData> Shuffled(vtkPolyData* mesh, int seed);
/// A CAD-like closed part as an STL exporter triangulates it: a cylinder (radius 1, height 1)
/// with `resolution` facets, its side one band of tall slivers, a fillet of three thin bands to
/// the top (two of its rings are creases above 30 degrees), the top cap as rings of different
/// resolutions joined by slivers, the bottom cap fanned from one rim point.
vtkSmartPointer<vtkPolyData> SliveredCadPart(int resolution);

// --- running the filter
/// A ProgressEvent observer: records every value, and aborts the filter once a value reaches
/// AbortAt (when it is not negative).
struct ProgressRecorder : public vtkCommand
{
  static ProgressRecorder* New() { return new ProgressRecorder; }
  void Execute(vtkObject* caller, unsigned long, void* data) override;
  std::vector<double> Values;
  double AbortAt = -1;
};
vtkSmartPointer<vtkPolyData> Convert(
  vtkPolyData* input, const std::function<void(vtkTriangleToQuadFilter*)>& configure = nullptr);

// --- properties
struct CellCounts
{
  vtkIdType Triangles = 0, Quads = 0, Other = 0;
};
CellCounts CountCells(vtkPolyData* mesh);
/// Number of edges used by more than two faces, and of two-face edges whose faces run them the
/// same way (inconsistent orientation).
struct EdgeReport
{
  vtkIdType Boundary = 0, Interior = 0, OverUsed = 0, SameDirection = 0;
};
EdgeReport CheckEdges(vtkPolyData* mesh);
/// Points that lie strictly inside some face's edge (geometric T-junctions), relative tolerance.
std::set<vtkIdType> HangingNodes(vtkPolyData* mesh, double relativeTolerance = 1e-9);
/// What keeps mesh from being a conforming all-quad mesh (no quad, a cell that is not a quad, an
/// edge used by more than two faces or twice the same way, a hanging node), or empty.
std::string ConformingQuadsDefect(vtkPolyData* mesh);
/// Every edge of the mesh's polygons (lower, higher point id) with one value per use: +1 when the
/// face runs it from the lower id, -1 otherwise.
std::map<std::pair<vtkIdType, vtkIdType>, std::vector<int>> EdgeUses(vtkPolyData* mesh);
/// Newell's normal (twice the vector area) of the polygon f of mesh.
void Newell(vtkPolyData* mesh, const std::vector<vtkIdType>& f, double n[3]);
/// Sum of face areas (quads as two triangles over their 0-2 diagonal).
double SurfaceArea(vtkPolyData* mesh);
/// Largest distance from a point of `mesh` used by a cell to the surface of `input`, and from a
/// boundary point of `mesh` to the boundary edges of `input`.
double MaxDistanceToSurface(vtkPolyData* mesh, vtkPolyData* input);
double MaxBoundaryDistance(vtkPolyData* mesh, vtkPolyData* input);
double Diagonal(vtkPolyData* mesh);
/// Faces whose normal points against the normal of their parent input triangle.
vtkIdType CountFlippedFaces(vtkPolyData* output, vtkPolyData* input);
/// A quad's shape from the definitions: eta from the acos of each corner (0 unless convex),
/// convex when every corner turns positively about the Newell normal, and the fold: the smaller,
/// over the two diagonals, of the angle between the normals of the two triangles it cuts
/// (degrees).
struct QuadShape
{
  double Eta = 0.0;
  double Fold = 0.0;
  bool Convex = false;
};
QuadShape Shape(vtkPolyData* mesh, vtkIdType cell);
/// vtkMeshQuality's scaled Jacobian of every cell (quads; other cells as vtkMeshQuality gives).
std::vector<double> ScaledJacobians(vtkPolyData* mesh);
/// Smallest scaled Jacobian (vtkMeshQuality) over the quads, and their mean.
void ScaledJacobian(vtkPolyData* mesh, double& minimum, double& mean);
/// Smallest and mean Gmsh eta over the quads (-1 where a quad is not strictly convex).
void QuadEta(vtkPolyData* mesh, double& minimum, double& mean);
/// Quads with a corner of 180 degrees or more, or three collinear corners (a corner whose turn
/// about the quad's Newell normal has a sine at or below 1e-9), or a repeated point.
vtkIdType CountDegenerateQuads(vtkPolyData* mesh);
/// The admissible pairs of a pure triangle mesh (as (lower, higher) cell ids, sorted), computed
/// from the definition without the filter's code: a manifold edge run both ways, normals within
/// featureAngle, every corner of the quad turning the same way about the pair's mean normal by
/// more than 1 degree, and eta (by acos of each corner) at least minimumQuality.
std::vector<std::pair<vtkIdType, vtkIdType>> AdmissiblePairs(
  vtkPolyData* triangles, double featureAngle, double minimumQuality);
/// Size of a maximum-cardinality matching (Boost.Graph, Edmonds) of AdmissiblePairs.
vtkIdType MaximumMatchingSize(vtkPolyData* triangles, double featureAngle, double minimumQuality);
/// A pure triangle mesh as the core steps take it: 3 point ids per triangle, 3 doubles per point.
struct CoreMesh
{
  std::vector<vtkIdType> Tris;
  std::vector<double> Coords;
  vtkIdType NumberOfTriangles = 0;
  /// The driver's view of it (points into this).
  tritoquad::TriangleMesh Mesh() const
  {
    tritoquad::TriangleMesh mesh;
    mesh.Points = this->Coords.data();
    mesh.NumberOfPoints = static_cast<vtkIdType>(this->Coords.size() / 3);
    mesh.Triangles = this->Tris.data();
    mesh.NumberOfTriangles = this->NumberOfTriangles;
    return mesh;
  }
};
CoreMesh ToCore(vtkPolyData* triangles);
vtkIdType FieldValue(vtkPolyData* mesh, const char* name);
}

#endif
