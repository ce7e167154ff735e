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
  const double normal2 = vtkMath::Dot(normal, normal);
  if (!(normal2 > 0.0))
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
  // Every candidate pair of the mesh comes through here, so the corners are compared in squares,
  // without a root or a division per corner: the corner farthest from 90 degrees is the one with
  // the largest cos^2 (dot^2 / lengths2, compared by cross-multiplying), whose ArcSineOfRoot is its
  // deviation.
  const double minimumSine2 = MinimumCornerSine * MinimumCornerSine;
  double worstDot2 = 0.0;
  double worstLengths2 = 1.0;
  for (int i = 0; i < 4; ++i)
  {
    const int previous = (i + 3) % 4;
    const double lengths2 = length2[i] * length2[previous];
    if (!(lengths2 > 0.0))
    {
      return -1.0;
    }
    // The corner turns the right way, and by more than one degree, about the normal:
    // turn / (|sides| |normal|) > sin 1deg, squared with its sign checked.
    double cross[3];
    vtkMath::Cross(side[previous], side[i], cross);
    const double turn = vtkMath::Dot(cross, normal);
    if (!(turn > 0.0) || !(turn * turn > minimumSine2 * lengths2 * normal2))
    {
      return -1.0;
    }
    const double dot = vtkMath::Dot(side[i], side[previous]);
    if (dot * dot * worstLengths2 > worstDot2 * lengths2)
    {
      worstDot2 = dot * dot;
      worstLengths2 = lengths2;
    }
  }
  const double worstDeviation = ArcSineOfRoot(std::min(1.0, worstDot2 / worstLengths2));
  return std::max(0.0, 1.0 - worstDeviation * (2.0 / vtkMath::Pi()));
}

//------------------------------------------------------------------------------
vtkIdType MarkUsableTriangles(const double* points, const vtkIdType* tris,
  vtkIdType numberOfTriangles, LargeVector<unsigned char>& usable)
{
  AssignLarge<unsigned char>(usable, numberOfTriangles, 1);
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
        // Twice the area, squared (the cross product's, without a root or a normalisation).
        double ab[3], ac[3], cross[3];
        Sub(p[1], p[0], ab);
        Sub(p[2], p[0], ac);
        vtkMath::Cross(ab, ac, cross);
        const double twiceArea2 = vtkMath::Dot(cross, cross);
        usable[t] = finite && twiceArea2 > 1e-24 * longest2 * longest2 ? 1 : 0;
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

//------------------------------------------------------------------------------
double ClosestPointWeights(
  const double* a, const double* b, const double* c, const double* x, double weights[3])
{
  // By the region of the triangle's plane x projects into (C. Ericson, "Real-Time Collision
  // Detection", 5.1.5): a corner, a side, or the inside.
  double ab[3], ac[3], ax[3], bx[3], cx[3];
  Sub(b, a, ab);
  Sub(c, a, ac);
  Sub(x, a, ax);
  Sub(x, b, bx);
  Sub(x, c, cx);
  const double d1 = vtkMath::Dot(ab, ax), d2 = vtkMath::Dot(ac, ax);
  const double d3 = vtkMath::Dot(ab, bx), d4 = vtkMath::Dot(ac, bx);
  const double d5 = vtkMath::Dot(ab, cx), d6 = vtkMath::Dot(ac, cx);
  const double va = d3 * d6 - d5 * d4, vb = d5 * d2 - d1 * d6, vc = d1 * d4 - d3 * d2;
  // Each region's weights directly (not one as 1 minus the others), so that none is below 0.
  double* w = weights;
  w[0] = 1.0, w[1] = w[2] = 0.0;
  if (d1 <= 0.0 && d2 <= 0.0)
  {
    // corner a (and a degenerate triangle whose regions are empty)
  }
  else if (d3 >= 0.0 && d4 <= d3)
  {
    w[0] = 0.0, w[1] = 1.0; // corner b
  }
  else if (d6 >= 0.0 && d5 <= d6)
  {
    w[0] = 0.0, w[2] = 1.0; // corner c
  }
  else if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
  {
    w[1] = d1 / (d1 - d3); // side ab
    w[0] = 1.0 - w[1];
  }
  else if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
  {
    w[2] = d2 / (d2 - d6); // side ac
    w[0] = 1.0 - w[2];
  }
  else if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
  {
    w[2] = (d4 - d3) / ((d4 - d3) + (d5 - d6)); // side bc
    w[1] = 1.0 - w[2];
    w[0] = 0.0;
  }
  else if (va + vb + vc > 0.0)
  {
    const double sum = va + vb + vc; // the inside: va, vb, vc > 0
    w[0] = va / sum;
    w[1] = vb / sum;
    w[2] = vc / sum;
  }
  double d2sum = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    const double y = w[0] * a[k] + w[1] * b[k] + w[2] * c[k] - x[k];
    d2sum += y * y;
  }
  return d2sum;
}

//------------------------------------------------------------------------------
double FaceScore(int count, const double* const x[4], const double reference[3], double cosFeature)
{
  // The sides once (side i from corner i to corner i+1) with their squared lengths, and each
  // corner's cross product (previous side x next side), which also gives the two ways of cutting
  // a quad into triangles.
  double side[4][3], length2[4], corner[4][3];
  for (int i = 0; i < count; ++i)
  {
    Sub(x[(i + 1) % count], x[i], side[i]);
    length2[i] = vtkMath::Dot(side[i], side[i]);
    if (length2[i] == 0.0)
    {
      return -2.0;
    }
  }
  for (int i = 0; i < count; ++i)
  {
    vtkMath::Cross(side[(i + count - 1) % count], side[i], corner[i]);
  }
  // The face's own normal (Newell's; for a quad, the cross product of its diagonals), about
  // which its corners must all turn the same way.
  double normal[3];
  if (count == 4)
  {
    double d0[3], d1[3];
    Sub(x[2], x[0], d0);
    Sub(x[3], x[1], d1);
    vtkMath::Cross(d0, d1, normal);
  }
  else
  {
    std::copy(corner[0], corner[0] + 3, normal);
  }
  const double normal2 = vtkMath::Dot(normal, normal);
  if (normal2 == 0.0)
  {
    return -2.0;
  }
  // Validity first, without square roots: facing its input triangles, every corner turning by a
  // sine above ConvexCornerSine, and for a quad a diagonal along which it is folded no more than
  // the feature angle (cos >= cosFeature). The size of a violation is computed only when there
  // is one.
  bool valid = vtkMath::Dot(normal, reference) > 0.0 || vtkMath::Dot(reference, reference) == 0.0;
  double largestCosine2 = 0.0; // quads: |90 - angle| = asin |cos angle|
  double worst = 0.0;          // triangles: the largest deviation from 60 degrees
  for (int i = 0; i < count && valid; ++i)
  {
    const int previous = (i + count - 1) % count;
    const double lengths2 = length2[i] * length2[previous];
    const double turn = vtkMath::Dot(corner[i], normal);
    valid = turn > 0.0 && turn * turn > ConvexCornerSine * ConvexCornerSine * normal2 * lengths2;
    // The corner's sides run from it to the next corner and to the previous one.
    const double dot = -vtkMath::Dot(side[i], side[previous]);
    if (count == 4)
    {
      largestCosine2 = std::max(largestCosine2, dot * dot / lengths2);
    }
    else
    {
      const double cosine = std::max(-1.0, std::min(1.0, dot / std::sqrt(lengths2)));
      worst = std::max(worst, std::abs(std::acos(cosine) * 180.0 / vtkMath::Pi() - 60.0));
    }
  }
  if (valid && count == 4)
  {
    // Cut along 0-2, the triangles are corners 1 and 3; along 1-3, corners 0 and 2.
    bool flat = false;
    for (int d = 0; d < 2 && !flat; ++d)
    {
      const double dot = vtkMath::Dot(corner[d], corner[d + 2]);
      const double product =
        vtkMath::Dot(corner[d], corner[d]) * vtkMath::Dot(corner[d + 2], corner[d + 2]);
      flat = cosFeature <= 0.0 ? dot >= cosFeature * std::sqrt(product)
                               : dot > 0.0 && dot * dot >= cosFeature * cosFeature * product;
    }
    valid = flat;
  }
  if (valid)
  {
    if (count == 4)
    {
      worst = std::asin(std::min(1.0, std::sqrt(largestCosine2))) * 180.0 / vtkMath::Pi();
    }
    return std::max(0.0, 1.0 - worst / (count == 4 ? 90.0 : 60.0));
  }
  // Invalid: minus the largest violation (so that less invalid scores higher).
  const double nl = std::sqrt(normal2);
  double violation = 0.0;
  const double rl = std::sqrt(vtkMath::Dot(reference, reference));
  if (rl > 0.0)
  {
    const double facing = vtkMath::Dot(normal, reference) / (nl * rl);
    violation = facing > 0.0 ? 0.0 : 1.0 - facing; // turned against its input triangles
  }
  for (int i = 0; i < count; ++i)
  {
    const int previous = (i + count - 1) % count;
    const double sine =
      vtkMath::Dot(corner[i], normal) / (nl * std::sqrt(length2[i] * length2[previous]));
    violation = std::max(violation, ConvexCornerSine - sine);
  }
  if (count == 4)
  {
    // Folded: both ways of cutting it into two triangles give normals more than the feature
    // angle apart (the pairing's rule for the removed diagonal, applied to both diagonals).
    double flattest = -1.0;
    for (int d = 0; d < 2; ++d)
    {
      const double* n1 = corner[d];
      const double* n2 = corner[d + 2];
      const double l = std::sqrt(vtkMath::Dot(n1, n1) * vtkMath::Dot(n2, n2));
      flattest = std::max(flattest, l > 0.0 ? vtkMath::Dot(n1, n2) / l : -1.0);
    }
    violation = std::max(violation, cosFeature - flattest);
  }
  return -std::max(violation, 1e-300);
}

} // namespace tritoquad
