#include "tqPointPlacement.h"

#include "tqGeometry.h" // IncenterWeights, QuadQuality

#include <algorithm>

namespace tritoquad
{
namespace
{
// A split quad's interior point is searched for only when a piece would be worse than this.
constexpr double GoodPieceQuality = 0.3;
} // namespace

//------------------------------------------------------------------------------
void DividedTriangleWeights(
  const double* points, const vtkIdType* tri, InteriorPoint kind, double weights[3])
{
  if (kind == InteriorPoint::Incenter)
  {
    IncenterWeights(points + 3 * tri[0], points + 3 * tri[1], points + 3 * tri[2], weights);
  }
  else
  {
    weights[0] = weights[1] = weights[2] = 1.0 / 3.0;
  }
}

//------------------------------------------------------------------------------
int PlaceQuadInterior(
  const std::vector<LocalQuad>& pieces, const double normal[3], double pos[9][3], double weights[3])
{
  // Candidate = weights of corners (0, 1, 2) (first triangle) or (2, 3, 0) (second).
  auto evaluate = [&](int triangle, const double w[3])
  {
    const int c[3] = { triangle == 0 ? 0 : 2, triangle == 0 ? 1 : 3, triangle == 0 ? 2 : 0 };
    for (int k = 0; k < 3; ++k)
    {
      pos[InteriorCorner][k] = w[0] * pos[c[0]][k] + w[1] * pos[c[1]][k] + w[2] * pos[c[2]][k];
    }
    double worst = 1.0;
    for (const LocalQuad& q : pieces)
    {
      worst = std::min(worst, QuadQuality(pos[q[0]], pos[q[1]], pos[q[2]], pos[q[3]], normal));
    }
    return worst;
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

} // namespace tritoquad
