#include "tqCandidatePairs.h"

#include "tqGeometry.h" // QuadQuality, MinimumCornerSine, LaneCross, LaneSelect, LaneArcSineOfRoot
#include "tqMemory.h"   // AssignLarge

#include "vtkMath.h"
#include "vtkSMPTools.h"

#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h> // x86-64's baseline: two doubles per operation
#endif

namespace tritoquad
{

//------------------------------------------------------------------------------
double CandidateScore(const double* const corners[4], double cosFeature)
{
  const double* const* c = corners;
  // Crease protection: the normals differ by at most the feature angle. Unnormalised (cross
  // products of A's and B's sides) and compared through their lengths.
  double ab[3], ac[3], ba[3], bw[3], nt[3], nu[3];
  for (int k = 0; k < 3; ++k)
  {
    ab[k] = c[0][k] - c[2][k];
    ac[k] = c[1][k] - c[2][k];
    ba[k] = -ab[k];
    bw[k] = c[3][k] - c[0][k];
  }
  vtkMath::Cross(ab, ac, nt);
  vtkMath::Cross(ba, bw, nu);
  const double lt = vtkMath::Norm(nt);
  const double lu = vtkMath::Norm(nu);
  if (!(lt > 0.0 && lu > 0.0) || vtkMath::Dot(nt, nu) < cosFeature * lt * lu)
  {
    return -1.0;
  }
  // Shape: strictly convex about the mean of the unit normals (here scaled by lt lu).
  const double mean[3] = { nt[0] * lu + nu[0] * lt, nt[1] * lu + nu[1] * lt,
    nt[2] * lu + nu[2] * lt };
  return QuadQuality(c[0], c[1], c[2], c[3], mean);
}

namespace
{
// Candidates scored together: every manifold edge of the mesh is scored, and one at a time the
// scoring is a chain of dependent operations with a root and a division at its end; gathered,
// two candidates go through each operation at once, with no branch (on this machine's 1M grid:
// 0.061 s for its 1.5 million candidates one by one, 0.035 s two by two).
constexpr int BatchSize = 32;
struct alignas(16) CandidateBatch : CornerLanes<BatchSize>
{
  // (Corner k: B, C, A, W, as QuadCorners.)
  alignas(16) double Score[BatchSize];
  vtkIdType HalfEdge[BatchSize];
};

#if defined(__SSE2__)
// CandidateScore of candidates j and j + 1, in the same operations in the same order (so the same
// values to the last bit; tested), their branches as masks.
void ScoreTwo(CandidateBatch& batch, int j, double cosFeature)
{
  const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0);
  __m128d p[4][3];
  for (int k = 0; k < 4; ++k)
  {
    for (int c = 0; c < 3; ++c)
    {
      p[k][c] = _mm_load_pd(&batch.Corner[3 * k + c][j]);
    }
  }
  // The feature test (CandidateScore).
  __m128d ab[3], ac[3], ba[3], bw[3], nt[3], nu[3], n[3];
  for (int k = 0; k < 3; ++k)
  {
    ab[k] = _mm_sub_pd(p[0][k], p[2][k]);
    ac[k] = _mm_sub_pd(p[1][k], p[2][k]);
    ba[k] = _mm_xor_pd(ab[k], _mm_set1_pd(-0.0)); // -ab, as CandidateScore
    bw[k] = _mm_sub_pd(p[3][k], p[0][k]);
  }
  LaneCross(ab, ac, nt);
  LaneCross(ba, bw, nu);
  const __m128d lt = _mm_sqrt_pd(LaneDot(nt, nt));
  const __m128d lu = _mm_sqrt_pd(LaneDot(nu, nu));
  __m128d valid = _mm_and_pd(_mm_cmpgt_pd(lt, zero), _mm_cmpgt_pd(lu, zero));
  valid = _mm_andnot_pd(
    _mm_cmplt_pd(LaneDot(nt, nu), _mm_mul_pd(_mm_mul_pd(_mm_set1_pd(cosFeature), lt), lu)), valid);
  for (int k = 0; k < 3; ++k)
  {
    n[k] = _mm_add_pd(_mm_mul_pd(nt[k], lu), _mm_mul_pd(nu[k], lt));
  }
  // The shape (QuadQuality): every corner strictly convex about n, and the worst one's turn.
  const __m128d normal2 = LaneDot(n, n);
  valid = _mm_and_pd(valid, _mm_cmpgt_pd(normal2, zero));
  __m128d side[4][3], length2[4];
  for (int i = 0; i < 4; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      side[i][c] = _mm_sub_pd(p[(i + 1) % 4][c], p[i][c]);
    }
    length2[i] = LaneDot(side[i], side[i]);
  }
  const __m128d minimumSine2 = _mm_set1_pd(MinimumCornerSine * MinimumCornerSine);
  __m128d worstDot2 = zero, worstLengths2 = one;
  for (int i = 0; i < 4; ++i)
  {
    const int previous = (i + 3) % 4;
    const __m128d lengths2 = _mm_mul_pd(length2[i], length2[previous]);
    __m128d turnAxis[3];
    LaneCross(side[previous], side[i], turnAxis);
    const __m128d turn = LaneDot(turnAxis, n);
    valid = _mm_and_pd(valid, _mm_cmpgt_pd(lengths2, zero));
    valid = _mm_and_pd(valid, _mm_cmpgt_pd(turn, zero));
    valid = _mm_and_pd(valid,
      _mm_cmpgt_pd(
        _mm_mul_pd(turn, turn), _mm_mul_pd(_mm_mul_pd(minimumSine2, lengths2), normal2)));
    const __m128d d = LaneDot(side[i], side[previous]);
    const __m128d dot2 = _mm_mul_pd(d, d);
    const __m128d worse =
      _mm_cmpgt_pd(_mm_mul_pd(dot2, worstLengths2), _mm_mul_pd(worstDot2, lengths2));
    worstDot2 = LaneSelect(worse, dot2, worstDot2);
    worstLengths2 = LaneSelect(worse, lengths2, worstLengths2);
  }
  // ArcSineOfRoot of min(1, worstDot2 / worstLengths2), and eta.
  const __m128d deviation =
    LaneArcSineOfRoot(_mm_min_pd(_mm_div_pd(worstDot2, worstLengths2), one));
  const __m128d eta =
    _mm_max_pd(_mm_sub_pd(one, _mm_mul_pd(deviation, _mm_set1_pd(2.0 / vtkMath::Pi()))), zero);
  _mm_store_pd(&batch.Score[j], LaneSelect(valid, eta, _mm_set1_pd(-1.0)));
}
#endif

// CandidateScore of every candidate in the batch.
void ScoreBatch(CandidateBatch& batch, double cosFeature)
{
#if defined(__SSE2__)
  batch.PadToEven(); // (only the last batch of a range is odd)
  for (int j = 0; j < batch.Size; j += 2)
  {
    ScoreTwo(batch, j, cosFeature);
  }
#else
  for (int j = 0; j < batch.Size; ++j)
  {
    double x[4][3];
    batch.Get(j, x);
    const double* const corners[4] = { x[0], x[1], x[2], x[3] };
    batch.Score[j] = CandidateScore(corners, cosFeature);
  }
#endif
}
} // namespace

//------------------------------------------------------------------------------
void ScoreCandidatePairs(const double* points, const vtkIdType* tris, const MeshTopology& topology,
  const PairingOptions& options, LargeVector<float>& quality)
{
  const vtkIdType numberOfHalfEdges = 3 * topology.NumberOfTriangles;
  AssignLarge(quality, numberOfHalfEdges, -1.0f);
  const double cosFeature = std::cos(vtkMath::RadiansFromDegrees(options.FeatureAngle));

  // Each manifold edge is scored once, from its lower half-edge, and written to both: its
  // corners are gathered into a batch, and each full batch scored at once. The half-edges are
  // taken triangle by triangle, so that a triangle's corners are read once for its three edges
  // and a half-edge's place in its triangle is a constant, not a remainder.
  constexpr int Next[3] = { 1, 2, 0 }, Previous[3] = { 2, 0, 1 };
  vtkSMPTools::For(0, topology.NumberOfTriangles,
    [&](vtkIdType begin, vtkIdType end)
    {
      CandidateBatch batch;
      auto flush = [&]()
      {
        ScoreBatch(batch, cosFeature);
        for (int j = 0; j < batch.Size; ++j)
        {
          const double eta = batch.Score[j];
          if (eta >= 0.0 && eta >= options.MinimumQuality)
          {
            const vtkIdType h = batch.HalfEdge[j];
            quality[h] = quality[topology.Twin[h]] = static_cast<float>(eta);
          }
        }
        batch.Size = 0;
      };
      for (vtkIdType t = begin; t < end; ++t)
      {
        if (options.Usable && !options.Usable[t])
        {
          continue;
        }
        const vtkIdType* corners = tris + 3 * t;
        const double* x[3] = { points + 3 * corners[0], points + 3 * corners[1],
          points + 3 * corners[2] };
        for (int i = 0; i < 3; ++i)
        {
          const vtkIdType h = 3 * t + i;
          const vtkIdType twin = topology.Twin[h];
          if (twin < h)
          {
            continue; // boundary, non-manifold, or scored from the twin
          }
          const vtkIdType u = TriangleOf(twin);
          const int j = static_cast<int>(twin - 3 * u);
          if (options.Usable && !options.Usable[u])
          {
            continue;
          }
          if (options.RegionLabels && options.RegionLabels[t] != options.RegionLabels[u])
          {
            continue;
          }
          // Consistent orientation: the neighbour runs the common edge the other way.
          const vtkIdType* other = tris + 3 * u;
          if (corners[i] != other[Next[j]])
          {
            continue;
          }
          // The quad's corners (QuadCorners): B, C, A of triangle t (its half-edge h runs from A
          // to B) and W of u.
          batch.Set(batch.Size, 0, x[Next[i]]);
          batch.Set(batch.Size, 1, x[Previous[i]]);
          batch.Set(batch.Size, 2, x[i]);
          batch.Set(batch.Size, 3, points + 3 * other[Previous[j]]);
          batch.HalfEdge[batch.Size++] = h;
          if (batch.Size == BatchSize)
          {
            flush();
          }
        }
      }
      flush();
    });
}

} // namespace tritoquad
