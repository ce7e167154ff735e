#include "tqGeometry.h"

#include "vtkMath.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>

namespace tritoquad
{
namespace
{
inline void Sub(const double* a, const double* b, double out[3])
{
  out[0] = a[0] - b[0];
  out[1] = a[1] - b[1];
  out[2] = a[2] - b[2];
}
} // namespace

//------------------------------------------------------------------------------
double TriangleNormal(const double* a, const double* b, const double* c, double normal[3])
{
  double ab[3], ac[3];
  Sub(b, a, ab);
  Sub(c, a, ac);
  vtkMath::Cross(ab, ac, normal);
  const double twiceArea = vtkMath::Normalize(normal);
  return twiceArea;
}

//------------------------------------------------------------------------------
double QuadQuality(
  const double* p0, const double* p1, const double* p2, const double* p3, const double* normal)
{
  const double* p[4] = { p0, p1, p2, p3 };
  const double normalLength = vtkMath::Norm(normal);
  if (!(normalLength > 0.0))
  {
    return -1.0;
  }
  // Sides once: side i runs from corner i to corner i+1.
  double side[4][3], length2[4];
  for (int i = 0; i < 4; ++i)
  {
    Sub(p[(i + 1) % 4], p[i], side[i]);
    length2[i] = vtkMath::Dot(side[i], side[i]);
  }
  // The corner farthest from 90 degrees is the one with the largest |cos|: one asin at the end
  // instead of an acos per corner.
  double largestCosine = 0.0;
  for (int i = 0; i < 4; ++i)
  {
    const int previous = (i + 3) % 4;
    const double lengths = std::sqrt(length2[i] * length2[previous]);
    if (!(lengths > 0.0))
    {
      return -1.0;
    }
    // The corner turns the right way, and by more than one degree, about the normal.
    double cross[3];
    vtkMath::Cross(side[previous], side[i], cross);
    const double sine = vtkMath::Dot(cross, normal) / (lengths * normalLength);
    if (!(sine > MinimumCornerSine))
    {
      return -1.0;
    }
    largestCosine =
      std::max(largestCosine, std::abs(vtkMath::Dot(side[i], side[previous])) / lengths);
  }
  const double worstDeviation = std::asin(std::min(1.0, largestCosine));
  return std::max(0.0, 1.0 - worstDeviation / (vtkMath::Pi() / 2));
}

//------------------------------------------------------------------------------
vtkIdType MarkUsableTriangles(const double* points, const vtkIdType* tris,
  vtkIdType numberOfTriangles, std::vector<unsigned char>& usable)
{
  usable.assign(numberOfTriangles, 1);
  vtkSMPTools::For(0, numberOfTriangles,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType t = begin; t < end; ++t)
      {
        const double* p[3] = { &points[3 * tris[3 * t]], &points[3 * tris[3 * t + 1]],
          &points[3 * tris[3 * t + 2]] };
        double longest2 = 0.0;
        bool finite = true;
        for (int i = 0; i < 3; ++i)
        {
          finite =
            finite && std::isfinite(p[i][0]) && std::isfinite(p[i][1]) && std::isfinite(p[i][2]);
          longest2 = std::max(longest2, vtkMath::Distance2BetweenPoints(p[i], p[(i + 1) % 3]));
        }
        double normal[3];
        const double twiceArea = finite ? TriangleNormal(p[0], p[1], p[2], normal) : 0.0;
        usable[t] = finite && twiceArea > 1e-12 * longest2 ? 1 : 0;
      }
    });
  vtkIdType unusable = 0;
  for (unsigned char u : usable)
  {
    unusable += u ? 0 : 1;
  }
  return unusable;
}

//------------------------------------------------------------------------------
void IncenterWeights(const double* a, const double* b, const double* c, double weights[3])
{
  const double* p[3] = { a, b, c };
  double sum = 0.0;
  for (int i = 0; i < 3; ++i)
  {
    weights[i] = std::sqrt(vtkMath::Distance2BetweenPoints(p[(i + 1) % 3], p[(i + 2) % 3]));
    sum += weights[i];
  }
  for (int i = 0; i < 3; ++i)
  {
    weights[i] /= sum;
  }
}

} // namespace tritoquad
