#include "tqPointPlacement.h"

#include "tqGeometry.h" // FaceScore, IncenterWeights, MinimumCornerSine, TriangleNormal

#include "vtkMath.h" // Cross, Dot, Norm

#include <algorithm>

namespace tritoquad
{
namespace
{
// A split quad's interior point is searched for only when a piece would be worse than this.
constexpr double GoodPieceQuality = 0.3;
// A divided triangle's interior point gives no corner more weight than this (see below).
constexpr double MaximumInteriorWeight = 0.48;
} // namespace

//------------------------------------------------------------------------------
double InteriorCornerSine(const double* points, const vtkIdType* tri, const double weights[3])
{
  const double* p[3] = { points + 3 * tri[0], points + 3 * tri[1], points + 3 * tri[2] };
  double normal[3], x[3], m[3][3];
  TriangleNormal(p[0], p[1], p[2], normal);
  for (int k = 0; k < 3; ++k)
  {
    x[k] = weights[0] * p[0][k] + weights[1] * p[1][k] + weights[2] * p[2][k];
    for (int i = 0; i < 3; ++i)
    {
      m[i][k] = 0.5 * (p[i][k] + p[(i + 1) % 3][k]);
    }
  }
  // The quad at corner i is (corner i, m[i], x, m[i-1]); its corner at x turns from m[i] to
  // m[i-1].
  double smallest = 1.0;
  for (int i = 0; i < 3; ++i)
  {
    double a[3], b[3], c[3];
    for (int k = 0; k < 3; ++k)
    {
      a[k] = m[i][k] - x[k];
      b[k] = m[(i + 2) % 3][k] - x[k];
    }
    vtkMath::Cross(a, b, c);
    const double lengths = vtkMath::Norm(a) * vtkMath::Norm(b);
    smallest = std::min(smallest, lengths > 0.0 ? vtkMath::Dot(c, normal) / lengths : -1.0);
  }
  return smallest;
}

//------------------------------------------------------------------------------
void DividedTriangleWeights(
  const double* points, const vtkIdType* tri, InteriorPoint kind, double weights[3])
{
  weights[0] = weights[1] = weights[2] = 1.0 / 3.0;
  if (kind != InteriorPoint::Incenter)
  {
    return;
  }
  // The quad at corner i turns at the interior point only if the point's weight of corner i is
  // below 1/2 (it lies beyond the line through the midpoints of corner i's sides). The
  // incentre's weights are the opposite sides over the perimeter: below 1/2 always, but close
  // to it at a corner of almost 180 degrees, where that quad is all but degenerate. There the
  // point moves towards the centroid (weights 1/3) until every weight is at most
  // MaximumInteriorWeight.
  double incentre[3];
  IncenterWeights(points + 3 * tri[0], points + 3 * tri[1], points + 3 * tri[2], incentre);
  const double largest = std::max(incentre[0], std::max(incentre[1], incentre[2]));
  const double toCentroid = largest > MaximumInteriorWeight
    ? (largest - MaximumInteriorWeight) / (largest - 1.0 / 3.0)
    : 0.0;
  for (int i = 0; i < 3; ++i)
  {
    weights[i] = (1.0 - toCentroid) * incentre[i] + toCentroid / 3.0;
  }
  // A sliver (a corner of a fraction of a degree) can still leave that quad's corner at the
  // interior point within a degree of 180, which rounding to single precision can flip: there
  // the centroid, which keeps six times the distance from the midlines, is taken when it turns
  // more sharply.
  const double incentreTurn = InteriorCornerSine(points, tri, weights);
  if (incentreTurn < MinimumCornerSine)
  {
    const double centroid[3] = { 1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0 };
    if (InteriorCornerSine(points, tri, centroid) > incentreTurn)
    {
      std::copy(centroid, centroid + 3, weights);
    }
  }
}

//------------------------------------------------------------------------------
int PlaceQuadInterior(const std::vector<LocalQuad>& pieces, const double normal[3],
  double cosFeature, double pos[10][3], double weights[3])
{
  // Candidate = weights of corners (0, 1, 2) (first triangle) or (2, 3, 0) (second).
  auto evaluate = [&](int triangle, const double w[3])
  {
    const int c[3] = { triangle == 0 ? 0 : 2, triangle == 0 ? 1 : 3, triangle == 0 ? 2 : 0 };
    for (int k = 0; k < 3; ++k)
    {
      pos[InteriorCorner][k] = w[0] * pos[c[0]][k] + w[1] * pos[c[1]][k] + w[2] * pos[c[2]][k];
    }
    return WorstPieceScore(pieces, normal, cosFeature, pos);
  };
  int bestTriangle = 0;
  double best[3] = { 0.5, 0.0, 0.5 };
  double bestQuality = evaluate(0, best);
  if (bestQuality < GoodPieceQuality)
  {
    for (int triangle = 0; triangle < 2; ++triangle)
    {
      for (int i = 1; i < 10; ++i)
      {
        for (int j = 0; i + j < 10; ++j)
        {
          const double w[3] = { 0.1 * i, 0.1 * j, 1.0 - 0.1 * (i + j) };
          const double q = evaluate(triangle, w);
          if (q > bestQuality + 1e-12)
          {
            bestQuality = q;
            bestTriangle = triangle;
            std::copy(w, w + 3, best);
          }
        }
      }
    }
  }
  std::copy(best, best + 3, weights);
  return bestTriangle;
}

//------------------------------------------------------------------------------
double WorstPieceScore(const std::vector<LocalQuad>& pieces, const double normal[3],
  double cosFeature, const double pos[10][3])
{
  double worst = 1.0;
  for (const LocalQuad& q : pieces)
  {
    const double* corners[4] = { pos[q[0]], pos[q[1]], pos[q[2]], pos[q[3]] };
    worst = std::min(worst, FaceScore(4, corners, normal, cosFeature));
  }
  return worst;
}

//------------------------------------------------------------------------------
double PlaceDiagonalPoints(const std::vector<LocalQuad>& pieces, const double normal[3],
  double cosFeature, double pos[10][3], double fractions[2])
{
  double best = -1e300;
  fractions[0] = 1.0 / 3.0;
  fractions[1] = 2.0 / 3.0;
  for (int i = 1; i < 20; ++i)
  {
    for (int j = i + 1; j < 20; ++j)
    {
      const double f[2] = { 0.05 * i, 0.05 * j };
      for (int p = 0; p < 2; ++p)
      {
        for (int k = 0; k < 3; ++k)
        {
          pos[DiagonalCorner0 + p][k] = (1.0 - f[p]) * pos[0][k] + f[p] * pos[2][k];
        }
      }
      const double worst = WorstPieceScore(pieces, normal, cosFeature, pos);
      if (worst > best + 1e-12)
      {
        best = worst;
        fractions[0] = f[0];
        fractions[1] = f[1];
      }
    }
  }
  for (int p = 0; p < 2; ++p)
  {
    for (int k = 0; k < 3; ++k)
    {
      pos[DiagonalCorner0 + p][k] = (1.0 - fractions[p]) * pos[0][k] + fractions[p] * pos[2][k];
    }
  }
  return best;
}

} // namespace tritoquad
