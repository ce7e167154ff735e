/**
 * @file tqAllQuad.h
 * @brief Step 5 of the method (stage 2): from the quad-dominant pairing to the output cells.
 *
 * The paper divides every isolated triangle into 3 quads by joining an interior point (its
 * incentre) to the midpoints of its edges. A midpoint on an edge shared with a quad is a hanging
 * node of that quad. The steps: (a) the isolated usable triangles are divided; (b) the edges that
 * must get a midpoint are marked (the divided triangles', and in SubdivideAll mode every quad's);
 * (c) in Conforming mode, more edges are split so that no hanging node is left (tqTJoinPaths.h);
 * (d) every face is output: a quad whole or cut by its template (tqQuadTemplates.h), a divided
 * triangle as 3 quads, a kept triangle as it is, with the new points placed by
 * tqPointPlacement.h; (e) the midpoints some face was output without are marked as hanging nodes.
 * On a piece of a distributed surface, (b), (c) and (e) agree with the other pieces along the
 * seams (tqSeams.h).
 * What each AllQuadMode does: tqOptions.h.
 */
#ifndef tqAllQuad_h
#define tqAllQuad_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqGeometry.h"             // for NewPoint
#include "tqMemory.h"               // for IdBuffer, LargeVector
#include "tqMeshTopology.h"         // for MeshTopology
#include "tqMonitor.h"              // for Monitor
#include "tqOptions.h"              // for AllQuadMode, InteriorPoint, CellOrigin
#include "tqSeams.h"                // for SeamEdges

#include <vector> // for the per-cell and per-point arrays

namespace tritoquad
{

struct AllQuadOptions
{
  AllQuadMode Mode = AllQuadMode::Conforming;
  InteriorPoint Interior = InteriorPoint::Incenter;
  /// Pieces of a cut quad must not be folded beyond this angle (degrees; tqPointPlacement.h).
  double FeatureAngle = 30.0;
  /// Optional per-triangle flags: triangles with a zero flag are kept as they are.
  const unsigned char* Usable = nullptr;
  /// Conforming mode: lay the far T-join paths along quad strips (fast where divided triangles
  /// are many), or give each its cheapest path (better where they are few: FlipWalks).
  bool PathsAlongStrips = true;
  /// A piece of a distributed surface: the seams its sides must agree on with the other pieces
  /// (tqSeams.h). Building is then collective (unless the mode is KeepTriangles).
  SeamEdges Seams;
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
  /// pair or -1, and what it is (CellOrigin).
  LargeVector<vtkIdType> Parent;
  LargeVector<vtkIdType> Partner;
  LargeVector<unsigned char> Origin;

  vtkIdType NumberOfDividedTriangles = 0;
  vtkIdType NumberOfSplitQuads = 0;
  vtkIdType NumberOfHangingNodes = 0;
  vtkIdType NumberOfBoundaryPoints = 0;  ///< new points put on boundary edges
  vtkIdType NumberOfUnresolvedQuads = 0; ///< conforming mode: quads left with a hanging node
  vtkIdType NumberOfStripPaths = 0;      ///< conforming mode: paths laid along quad strips
  vtkIdType NumberOfSeamSplits = 0; ///< distributed conforming mode: seam edges split for parity
  /// The lower triangle of each pair that no template could cut into valid pieces (a piece not
  /// convex, turned or folded beyond the feature angle: tqPointPlacement.h). The driver undoes
  /// these pairs and builds stage 2 again, so that their triangles are divided instead.
  std::vector<vtkIdType> InvalidPairs;

  vtkIdType GetNumberOfCells() const { return static_cast<vtkIdType>(this->Parent.size()); }
};

/**
 * Build the output cells and new points from the pairing mate (mate[t] = paired triangle or -1).
 * points holds 3 doubles for each of the numberOfPoints input points, tris 3 point ids per
 * triangle; topology must have edge ids unless the mode is KeepTriangles. New point ids start at
 * numberOfPoints. Output cells are in the order of their face's lowest triangle id.
 */
TRITOQUADFILTERS_EXPORT void BuildAllQuadMesh(const double* points, vtkIdType numberOfPoints,
  const vtkIdType* tris, const MeshTopology& topology, const LargeVector<vtkIdType>& mate,
  const AllQuadOptions& options, AllQuadMesh& output, Monitor* monitor = nullptr);

} // namespace tritoquad

#endif
