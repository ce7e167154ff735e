/**
 * @file tqPointPlacement.h
 * @brief Step 5 (stage 2): where the new points inside a face go.
 *
 * Edge midpoints are the middle of their edge. The point a divided triangle's quads meet at is its
 * incentre (the paper) or its centroid; at a corner of almost 180 degrees (an incentre weight of
 * that corner above 0.48), where the incentre all but flattens that corner's quad, the incentre
 * moved towards the centroid until the weight is 0.48, and the centroid itself where the quad's
 * corner at the interior point would still be within a degree of 180 (a sliver). The interior point
 * of a quad cut into 3 or 4 pieces (tqQuadTemplates.h) lies in one of the pair's two triangles, so
 * on the input surface: the middle of the removed diagonal first, and when a piece would be poor
 * (score below 0.3) the point of a barycentric grid of both triangles whose worst piece is best.
 * Every new point is a weighted sum of the corners of one input triangle (tqGeometry.h's NewPoint).
 */
#ifndef tqPointPlacement_h
#define tqPointPlacement_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqOptions.h"              // for InteriorPoint
#include "tqQuadTemplates.h"        // for LocalQuad

#include "vtkType.h" // for vtkIdType

#include <vector> // for the pieces

namespace tritoquad
{

/// The smallest sine, about the triangle's normal, of the corners the three quads of a divided
/// triangle tri have at the interior point with the given weights (negative: a quad not convex).
TRITOQUADFILTERS_EXPORT double InteriorCornerSine(
  const double* points, const vtkIdType* tri, const double weights[3]);

/// The weights of triangle tri's corners (3 point ids into points, 3 doubles each) for the point
/// its three quads meet at.
TRITOQUADFILTERS_EXPORT void DividedTriangleWeights(
  const double* points, const vtkIdType* tri, InteriorPoint kind, double weights[3]);

/**
 * The interior point of a quad cut into pieces. pos holds the local points' coordinates (corners
 * 0-3 and the split sides' midpoints 4-7; tqQuadTemplates.h), normal the pair's mean normal (any
 * length), cosFeature the cosine of the feature angle. The pieces are scored by FaceScore
 * (tqGeometry.h), which also sees pieces that are not convex about their own normal, turned
 * against the pair or folded. Returns 0 when the point lies in the first triangle (weights of
 * corners 0, 1, 2) or 1 in the second (corners 2, 3, 0); pos[InteriorCorner] is left at an
 * undefined candidate.
 */
TRITOQUADFILTERS_EXPORT int PlaceQuadInterior(const std::vector<LocalQuad>& pieces,
  const double normal[3], double cosFeature, double pos[10][3], double weights[3]);

/// The worst FaceScore of pieces at the local positions pos.
TRITOQUADFILTERS_EXPORT double WorstPieceScore(const std::vector<LocalQuad>& pieces,
  const double normal[3], double cosFeature, const double pos[10][3]);

/**
 * The two diagonal points of FoldFollowingTemplate's pieces: the fractions along the diagonal
 * from corner 0 to corner 2 (first < second) whose worst piece is best, from a grid of
 * 0.05 steps. pos as for PlaceQuadInterior; pos[DiagonalCorner0/2] are left at the best.
 * Returns the worst piece's score there.
 */
TRITOQUADFILTERS_EXPORT double PlaceDiagonalPoints(const std::vector<LocalQuad>& pieces,
  const double normal[3], double cosFeature, double pos[10][3], double fractions[2]);

} // namespace tritoquad

#endif
