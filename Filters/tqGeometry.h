/**
 * @file tqGeometry.h
 * @brief The geometry the method's steps share: triangle normals, the quad quality eta, which
 * triangles are usable, and the new points as weighted sums of input points.
 *
 * Quad quality is Gmsh's eta (Remacle et al., "Blossom-Quad: a non-uniform quadrilateral mesh
 * generator using a minimum cost perfect matching algorithm", IJNME 2012):
 *   eta = max(0, 1 - max_i |90deg - angle_i| / 90deg)
 * over the four corner angles; 1 for a rectangle, 0 when a corner reaches 0 or 180 degrees. A quad
 * counts as strictly convex when every corner turns the same way about a given normal by more
 * than 1 degree (the sine of its turn above sin 1deg), so every corner lies between 1 and 179
 * degrees.
 */
#ifndef tqGeometry_h
#define tqGeometry_h

#include "TriToQuadFiltersModule.h" // for the export macro
#include "tqMemory.h"               // for LargeVector
#include "vtkType.h"                // for vtkIdType

#include <algorithm> // for ArcSineOfRoot
#include <cmath>     // for ArcSineOfRoot
#include <cstdint>   // for ArcSineOfRoot
#include <cstring>   // for ArcSineOfRoot
#include <vector>    // for MarkUsableTriangles

#if defined(__SSE2__)
#include <emmintrin.h> // for LaneCross, LaneDot (x86-64's baseline)
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#include <immintrin.h> // for FourLanes (AVX2) and EightLanes (AVX-512)
#endif
#endif

namespace tritoquad
{

/// sin(1 degree): a quad corner must turn by more than this to count as strictly convex.
constexpr double MinimumCornerSine = 0.0174524064372835;

/// A corner of a valid face (FaceScore) turns by more than this (its sine about the face's
/// normal): strictly convex, however sharp; the score (eta) is what rates sharp corners.
constexpr double ConvexCornerSine = 1e-9;

/// The coefficients of ArcSineOfRoot's f (the magnitudes: the terms of b2 and b3 in z are
/// subtracted), shared with LaneArcSineOfRoot.
constexpr double ArcSineOfRootTerms[17] = { 1.0, 0.16666666666666666, 0.07500000003069862,
  0.04464285332099664, 0.03038213490899237, 0.022366957259968553, 0.017441713424829634,
  0.012940751028600582, 0.019843034677124324, 0.03868131355491648, 0.2153860102649252,
  0.6411609448781315, 1.4825757684418803, 2.37779862915196, 2.60563741274949, 1.729163385165592,
  0.5485291097146792 };

/**
 * asin(sqrt(q)) for q in [0, 1]: the angle whose sine squared is q, which is how a quad corner's
 * deviation from 90 degrees comes (its cosine squared), as std::asin(std::sqrt(q)) to a relative
 * 1.3e-15 for angles up to 89 degrees (so that a quality stored as a float is the same float).
 * Every candidate pair's eta needs one, and the roots and std::asin ended a chain of long
 * operations that each pair waited for. With z = q up to 1/2, asin(sqrt(z)) = sqrt(z) f(z);
 * above, pi/2 less the same of z = 1 - q. f(z) = 1 + z/6 + z^2 p(z), with p of degree 14 fitted
 * by least squares (relative to asin) on 40,000 Chebyshev nodes of [0, 1/2]; evaluated by
 * Estrin's scheme, and the root beside it rather than before it; no branch.
 */
inline double ArcSineOfRoot(double q)
{
  // Both sides are computed and one is picked through bit masks: the compilers made the choice a
  // branch, which the mesh's angles mispredict.
  auto pick = [](bool first, double a, double b)
  {
    std::uint64_t ia, ib;
    std::memcpy(&ia, &a, sizeof(a));
    std::memcpy(&ib, &b, sizeof(b));
    const std::uint64_t mask = ~std::uint64_t(0) * first;
    const std::uint64_t bits = (ia & mask) | (ib & ~mask);
    double picked;
    std::memcpy(&picked, &bits, sizeof(picked));
    return picked;
  };
  const bool low = q <= 0.5;
  const double z = pick(low, q, 1.0 - q);
  const double root = std::sqrt(std::max(0.0, z));
  const double z2 = z * z;
  const double z4 = z2 * z2;
  const double z8 = z4 * z4;
  const double* t = ArcSineOfRootTerms;
  const double b0 = (t[0] + t[1] * z) + z2 * (t[2] + t[3] * z);
  const double b1 = (t[4] + t[5] * z) + z2 * (t[6] + t[7] * z);
  const double b2 = (t[8] - t[9] * z) + z2 * (t[10] - t[11] * z);
  const double b3 = (t[12] - t[13] * z) + z2 * (t[14] - t[15] * z);
  const double f = (b0 + z4 * b1) + z8 * ((b2 + z4 * b3) + z8 * t[16]);
  const double a = root * f;
  return pick(low, a, 1.5707963267948966 - a);
}

/**
 * Quads gathered to be measured two at a time (SSE2, tqCandidatePairs and tqQualityArrays):
 * coordinate c of corner k of quad j in Corner[3 k + c][j], so that one load takes a coordinate
 * of two quads.
 */
template <int N>
struct alignas(16) CornerLanes
{
  alignas(16) double Corner[12][N];
  int Size = 0;
  /// Corner k of quad j.
  void Set(int j, int k, const double x[3])
  {
    for (int c = 0; c < 3; ++c)
    {
      this->Corner[3 * k + c][j] = x[c];
    }
  }
  /// The corners of quad j.
  void Get(int j, double x[4][3]) const
  {
    for (int k = 0; k < 4; ++k)
    {
      for (int c = 0; c < 3; ++c)
      {
        x[k][c] = this->Corner[3 * k + c][j];
      }
    }
  }
  /// Room for lanes of `lanes` quads (N a multiple of it): the last quad repeated up to the next
  /// multiple of lanes (beyond Size, uncounted).
  void PadTo(int lanes)
  {
    for (int j = this->Size; j % lanes != 0; ++j)
    {
      for (int k = 0; k < 12; ++k)
      {
        this->Corner[k][j] = this->Corner[k][this->Size - 1];
      }
    }
  }
};

#if defined(__SSE2__)
/**
 * Lanes of doubles as the compilers' vector types (GCC and Clang, whose __m128d is one of two
 * lanes, with SSE2's own instructions below; four and eight lanes for GCC's AVX2 and AVX-512
 * code, tqCandidatePairs.cxx), for the code that measures several quads at once: each operation
 * on every lane in the operations and order of the one-by-one code, so the same values to the last
 * bit. A mask has every bit of a lane set or none, as SSE2's comparisons give.
 */
template <size_t Bytes>
struct LaneBitsOf;
template <>
struct LaneBitsOf<32>
{
  using Type = std::int64_t __attribute__((vector_size(32)));
};
template <>
struct LaneBitsOf<64>
{
  using Type = std::int64_t __attribute__((vector_size(64)));
};
template <class V>
struct LaneBits : LaneBitsOf<sizeof(V)>
{
};
template <class V>
inline V LaneSplat(double x)
{
  V v;
  for (size_t i = 0; i < sizeof(V) / sizeof(double); ++i)
  {
    v[i] = x;
  }
  return v;
}
template <class V>
inline V LaneGreater(V a, V b)
{
  return reinterpret_cast<V>(a > b);
}
template <class V>
inline V LaneLessEqual(V a, V b)
{
  return reinterpret_cast<V>(a <= b);
}
template <class V>
inline V LaneLess(V a, V b)
{
  return reinterpret_cast<V>(a < b);
}
/// Per lane, a and b; (not a) and b.
template <class V>
inline V LaneAnd(V a, V b)
{
  using B = typename LaneBits<V>::Type;
  return reinterpret_cast<V>(reinterpret_cast<B>(a) & reinterpret_cast<B>(b));
}
template <class V>
inline V LaneAndNot(V a, V b)
{
  using B = typename LaneBits<V>::Type;
  return reinterpret_cast<V>(~reinterpret_cast<B>(a) & reinterpret_cast<B>(b));
}
/// Per lane, a where mask is set, else b.
template <class V>
inline V LaneSelect(V mask, V a, V b)
{
  using B = typename LaneBits<V>::Type;
  const B m = reinterpret_cast<B>(mask);
  return reinterpret_cast<V>((m & reinterpret_cast<B>(a)) | (~m & reinterpret_cast<B>(b)));
}
/// As SSE2's min and max: a where it is less (greater) than b, else b (NaN included).
template <class V>
inline V LaneMin(V a, V b)
{
  return LaneSelect(LaneLess(a, b), a, b);
}
template <class V>
inline V LaneMax(V a, V b)
{
  return LaneSelect(LaneGreater(a, b), a, b);
}
/// Two lanes (SSE2, every x86-64): the operations above as its own instructions, which keep the
/// masks in the floating-point domain (the generic forms were 6 ms slower on a million-triangle
/// mesh's candidates).
template <>
inline __m128d LaneSplat<__m128d>(double x)
{
  return _mm_set1_pd(x);
}
inline __m128d LaneGreater(__m128d a, __m128d b)
{
  return _mm_cmpgt_pd(a, b);
}
inline __m128d LaneLessEqual(__m128d a, __m128d b)
{
  return _mm_cmple_pd(a, b);
}
inline __m128d LaneLess(__m128d a, __m128d b)
{
  return _mm_cmplt_pd(a, b);
}
inline __m128d LaneAnd(__m128d a, __m128d b)
{
  return _mm_and_pd(a, b);
}
inline __m128d LaneAndNot(__m128d a, __m128d b)
{
  return _mm_andnot_pd(a, b);
}
inline __m128d LaneSelect(__m128d mask, __m128d a, __m128d b)
{
  return _mm_or_pd(_mm_and_pd(mask, a), _mm_andnot_pd(mask, b));
}
inline __m128d LaneMin(__m128d a, __m128d b)
{
  return _mm_min_pd(a, b);
}
inline __m128d LaneMax(__m128d a, __m128d b)
{
  return _mm_max_pd(a, b);
}
inline __m128d LaneSqrt(__m128d x)
{
  return _mm_sqrt_pd(x);
}
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
/// Four lanes, for code compiled for AVX2 (target attribute) and run where the processor has it.
/// GCC only: Clang refuses the generic lane functions' wide arguments outside functions compiled
/// for the wider instruction set, even where they are inlined into one (Clang builds score in
/// SSE2's two lanes).
#define TRITOQUAD_HAVE_FOUR_LANES
using FourLanes = double __attribute__((vector_size(32)));
__attribute__((target("avx2"))) inline FourLanes LaneSqrt(FourLanes x)
{
  return _mm256_sqrt_pd(x);
}
/// Eight, for AVX-512.
using EightLanes = double __attribute__((vector_size(64)));
__attribute__((target("avx512f"))) inline EightLanes LaneSqrt(EightLanes x)
{
  return _mm512_sqrt_pd(x);
}
#endif
/// vtkMath::Cross and vtkMath::Dot on lanes, in their operations and order.
template <class V>
inline void LaneCross(const V a[3], const V b[3], V out[3])
{
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}
template <class V>
inline V LaneDot(const V a[3], const V b[3])
{
  return (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2];
}
/// ArcSineOfRoot on lanes, in its operations and order (the same values), its pick as a mask.
template <class V>
inline V LaneArcSineOfRoot(V q)
{
  const V one = LaneSplat<V>(1.0);
  const V low = LaneLessEqual(q, LaneSplat<V>(0.5));
  const V z = LaneSelect(low, q, one - q);
  const V root = LaneSqrt(LaneMax(z, LaneSplat<V>(0.0)));
  const V z2 = z * z;
  const V z4 = z2 * z2;
  const V z8 = z4 * z4;
  const double* t = ArcSineOfRootTerms;
  auto plus = [&z](double a, double b) { return LaneSplat<V>(a) + LaneSplat<V>(b) * z; };
  auto minus = [&z](double a, double b) { return LaneSplat<V>(a) - LaneSplat<V>(b) * z; };
  const V b0 = plus(t[0], t[1]) + z2 * plus(t[2], t[3]);
  const V b1 = plus(t[4], t[5]) + z2 * plus(t[6], t[7]);
  const V b2 = minus(t[8], t[9]) + z2 * minus(t[10], t[11]);
  const V b3 = minus(t[12], t[13]) + z2 * minus(t[14], t[15]);
  const V f = (b0 + z4 * b1) + z8 * ((b2 + z4 * b3) + z8 * LaneSplat<V>(t[16]));
  const V a = root * f;
  return LaneSelect(low, a, LaneSplat<V>(1.5707963267948966) - a);
}
#endif

#if defined(TRITOQUAD_HAVE_FOUR_LANES)
/// RunInLanes's wide widths, each in a function compiled for its instruction set, into which the
/// kernel's work is inlined whole (flatten), so that it runs in the wide registers.
template <class Kernel>
__attribute__((target("avx2"), flatten)) void RunInFourLanes(const Kernel& kernel)
{
  kernel.template InLanes<FourLanes>();
}
template <class Kernel>
__attribute__((target("avx512f"), flatten)) void RunInEightLanes(const Kernel& kernel)
{
  kernel.template InLanes<EightLanes>();
}
#endif

/**
 * Runs a kernel `lanes` at a time (8, 4, 2 or 1, as ScoringLanes chose for the processor):
 * kernel.InLanes<V>() with V the lanes of doubles of that width (AVX-512, AVX2, SSE2), or
 * kernel.OneByOne(). The kernel defines InLanes only where __SSE2__ is defined. Widths this build
 * has no lanes for run one by one.
 */
template <class Kernel>
void RunInLanes(int lanes, const Kernel& kernel)
{
#if defined(TRITOQUAD_HAVE_FOUR_LANES)
  if (lanes == 8)
  {
    RunInEightLanes(kernel);
    return;
  }
  if (lanes == 4)
  {
    RunInFourLanes(kernel);
    return;
  }
#endif
#if defined(__SSE2__)
  if (lanes == 2)
  {
    kernel.template InLanes<__m128d>();
    return;
  }
#endif
  (void)lanes;
  kernel.OneByOne();
}

/// Unit normal of triangle a b c; returns twice its area.
TRITOQUADFILTERS_EXPORT double TriangleNormal(
  const double* a, const double* b, const double* c, double normal[3]);

/// Gmsh's eta quality of the quad p0 p1 p2 p3 (each 3 doubles), or -1 when the quad is not
/// strictly convex with respect to the direction normal (any length but 0).
TRITOQUADFILTERS_EXPORT double QuadQuality(
  const double* p0, const double* p1, const double* p2, const double* p3, const double* normal);

/**
 * The score of a face of count (3 or 4) corners x, the measure of stage 2's point placement and
 * stage 3's moves: eta when the face is valid (for a triangle the same with 60-degree ideal
 * angles), else minus its violation, so that less invalid scores higher. Invalid: a corner not
 * strictly convex (a sine above 1e-9) about the face's own (Newell) normal, the face turned against
 * reference (the normal of the input triangles it came from, any length; zero: not checked), or,
 * for a quad, folded: both ways of cutting it into two triangles give normals more than the feature
 * angle apart (cosFeature: its cosine).
 */
TRITOQUADFILTERS_EXPORT double FaceScore(
  int count, const double* const x[4], const double reference[3], double cosFeature);

/**
 * Step 0 of the method: a triangle is usable (may be joined or divided) when its corners are
 * finite and its area is not negligible: twice its area above 1e-12 times its longest side
 * squared. usable gets one flag per triangle; returns the number of unusable ones. Parallel with
 * vtkSMPTools.
 */
TRITOQUADFILTERS_EXPORT vtkIdType MarkUsableTriangles(const double* points, const vtkIdType* tris,
  vtkIdType numberOfTriangles, LargeVector<unsigned char>& usable);

/// A new point as a weighted sum of 1 to 3 input points (the weights sum to 1). Triangle is an
/// input triangle that has those points as corners (for a midpoint: a triangle with that edge),
/// so that the point lies on the input surface there; -1 when none is known.
struct NewPoint
{
  vtkIdType Ids[3];
  double Weights[3];
  int NumberOfIds;
  vtkIdType Triangle = -1;
};

/// The coordinates of a new point, from the input points (3 doubles each).
inline void EvaluatePoint(const NewPoint& p, const double* points, double x[3])
{
  x[0] = x[1] = x[2] = 0.0;
  for (int j = 0; j < p.NumberOfIds; ++j)
  {
    for (int c = 0; c < 3; ++c)
    {
      x[c] += p.Weights[j] * points[3 * p.Ids[j] + c];
    }
  }
}

/// The point of triangle a b c closest to x, as barycentric weights (each in 0..1, summing to 1);
/// returns its squared distance to x.
TRITOQUADFILTERS_EXPORT double ClosestPointWeights(
  const double* a, const double* b, const double* c, const double* x, double weights[3]);

/// Barycentric weights of the incentre of triangle a b c: each corner weighs the length of the
/// side opposite it.
TRITOQUADFILTERS_EXPORT void IncenterWeights(
  const double* a, const double* b, const double* c, double weights[3]);

} // namespace tritoquad

#endif
