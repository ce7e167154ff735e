#include "tqCandidatePairs.h"

#include "tqGeometry.h" // QuadQuality, MinimumCornerSine, LaneCross, LaneSelect, LaneArcSineOfRoot
#include "tqMemory.h"   // AssignLarge

#include "vtkMath.h"
#include "vtkSMPTools.h"

#include <cmath>
#include <cstring> // for the lanes' loads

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
// CandidateScore of the candidates j to j + lanes - 1 (V: lanes of doubles, tqGeometry.h), in
// the same operations in the same order (so the same values to the last bit; tested), their
// branches as masks.
template <class V>
inline void ScoreLanes(CandidateBatch& batch, int j, double cosFeature)
{
  const V zero = LaneSplat<V>(0.0), one = LaneSplat<V>(1.0);
  V p[4][3];
  for (int k = 0; k < 4; ++k)
  {
    for (int c = 0; c < 3; ++c)
    {
      std::memcpy(&p[k][c], &batch.Corner[3 * k + c][j], sizeof(V));
    }
  }
  // The feature test (CandidateScore).
  V ab[3], ac[3], ba[3], bw[3], nt[3], nu[3], n[3];
  for (int k = 0; k < 3; ++k)
  {
    ab[k] = p[0][k] - p[2][k];
    ac[k] = p[1][k] - p[2][k];
    ba[k] = -ab[k];
    bw[k] = p[3][k] - p[0][k];
  }
  LaneCross(ab, ac, nt);
  LaneCross(ba, bw, nu);
  const V lt = LaneSqrt(LaneDot(nt, nt));
  const V lu = LaneSqrt(LaneDot(nu, nu));
  V valid = LaneAnd(LaneGreater(lt, zero), LaneGreater(lu, zero));
  valid = LaneAndNot(LaneLess(LaneDot(nt, nu), (LaneSplat<V>(cosFeature) * lt) * lu), valid);
  for (int k = 0; k < 3; ++k)
  {
    n[k] = nt[k] * lu + nu[k] * lt;
  }
  // The shape (QuadQuality): every corner strictly convex about n, and the worst one's turn.
  const V normal2 = LaneDot(n, n);
  valid = LaneAnd(valid, LaneGreater(normal2, zero));
  V side[4][3], length2[4];
  for (int i = 0; i < 4; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      side[i][c] = p[(i + 1) % 4][c] - p[i][c];
    }
    length2[i] = LaneDot(side[i], side[i]);
  }
  const V minimumSine2 = LaneSplat<V>(MinimumCornerSine * MinimumCornerSine);
  V worstDot2 = zero, worstLengths2 = one;
  for (int i = 0; i < 4; ++i)
  {
    const int previous = (i + 3) % 4;
    const V lengths2 = length2[i] * length2[previous];
    V turnAxis[3];
    LaneCross(side[previous], side[i], turnAxis);
    const V turn = LaneDot(turnAxis, n);
    valid = LaneAnd(valid, LaneGreater(lengths2, zero));
    valid = LaneAnd(valid, LaneGreater(turn, zero));
    valid = LaneAnd(valid, LaneGreater(turn * turn, (minimumSine2 * lengths2) * normal2));
    const V d = LaneDot(side[i], side[previous]);
    const V dot2 = d * d;
    const V worse = LaneGreater(dot2 * worstLengths2, worstDot2 * lengths2);
    worstDot2 = LaneSelect(worse, dot2, worstDot2);
    worstLengths2 = LaneSelect(worse, lengths2, worstLengths2);
  }
  // ArcSineOfRoot of min(1, worstDot2 / worstLengths2), and eta.
  const V deviation = LaneArcSineOfRoot(LaneMin(worstDot2 / worstLengths2, one));
  const V eta = LaneMax(one - deviation * LaneSplat<V>(2.0 / vtkMath::Pi()), zero);
  const V score = LaneSelect(valid, eta, LaneSplat<V>(-1.0));
  std::memcpy(&batch.Score[j], &score, sizeof(V));
}

// Scores of every candidate in a batch, lanes of V at once (the last ones padded).
template <class V>
inline void ScoreInLanes(CandidateBatch& batch, double cosFeature)
{
  constexpr int Lanes = static_cast<int>(sizeof(V) / sizeof(double));
  batch.PadTo(Lanes); // (only the last batch of a range is not full)
  for (int j = 0; j < batch.Size; j += Lanes)
  {
    ScoreLanes<V>(batch, j, cosFeature);
  }
}
#endif

// ... and one by one, where there are no lanes.
inline void ScoreOneByOne(CandidateBatch& batch, double cosFeature)
{
  for (int j = 0; j < batch.Size; ++j)
  {
    double x[4][3];
    batch.Get(j, x);
    const double* const corners[4] = { x[0], x[1], x[2], x[3] };
    batch.Score[j] = CandidateScore(corners, cosFeature);
  }
}

// What the scoring of a range of triangles reads and writes.
struct CandidateJob
{
  const double* Points;
  const vtkIdType* Triangles;
  const MeshTopology& Topology;
  const PairingOptions& Options;
  double CosFeature;
  LargeVector<float>& Quality;
};

// Each manifold edge of the triangles [begin, end) is scored once, from its lower half-edge, and
// written to both: its corners are gathered into a batch, and each full batch scored at once
// (scoreBatch). The half-edges are taken triangle by triangle, so that a triangle's corners are
// read once for its three edges and a half-edge's place in its triangle is a constant, not a
// remainder.
template <class ScoreBatch>
inline void ScoreRange(
  const CandidateJob& job, vtkIdType begin, vtkIdType end, ScoreBatch&& scoreBatch)
{
  constexpr int Next[3] = { 1, 2, 0 }, Previous[3] = { 2, 0, 1 };
  const double* points = job.Points;
  const vtkIdType* tris = job.Triangles;
  const MeshTopology& topology = job.Topology;
  const PairingOptions& options = job.Options;
  CandidateBatch batch;
  auto flush = [&]()
  {
    scoreBatch(batch, job.CosFeature);
    for (int j = 0; j < batch.Size; ++j)
    {
      const double eta = batch.Score[j];
      if (eta >= 0.0 && eta >= options.MinimumQuality)
      {
        const vtkIdType h = batch.HalfEdge[j];
        job.Quality[h] = job.Quality[topology.Twin[h]] = static_cast<float>(eta);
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
}

// The scoring of a range, in lanes of V or one by one (RunInLanes). On the 1M frontal square the
// candidates took 0.053 s in SSE2's two lanes, 0.046 s in AVX2's four and 0.042 s in AVX-512's
// eight: the same values, without FMA, whose fused roundings would change them.
struct ScoreRangeKernel
{
  const CandidateJob& Job;
  vtkIdType Begin, End;
#if defined(__SSE2__)
  template <class V>
  void InLanes() const
  {
    ScoreRange(this->Job, this->Begin, this->End, ScoreInLanes<V>);
  }
#endif
  void OneByOne() const
  {
    ScoreRange(this->Job, this->Begin, this->End, ScoreOneByOne);
  }
};
} // namespace

//------------------------------------------------------------------------------
int ScoringLanes(int maximum)
{
  const int limit = maximum > 0 ? maximum : 8;
#if defined(TRITOQUAD_HAVE_FOUR_LANES)
  // (libgcc's checks include the system's support of the wider registers.)
  static const bool avx512 = (__builtin_cpu_init(), __builtin_cpu_supports("avx512f"));
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (limit >= 8 && avx512)
  {
    return 8;
  }
  if (limit >= 4 && avx2)
  {
    return 4;
  }
#endif
#if defined(__SSE2__)
  if (limit >= 2)
  {
    return 2;
  }
#endif
  return 1;
}

//------------------------------------------------------------------------------
void ScoreCandidatePairs(const double* points, const vtkIdType* tris, const MeshTopology& topology,
  const PairingOptions& options, LargeVector<float>& quality)
{
  const vtkIdType numberOfHalfEdges = 3 * topology.NumberOfTriangles;
  AssignLarge(quality, numberOfHalfEdges, -1.0f);
  const double cosFeature = std::cos(vtkMath::RadiansFromDegrees(options.FeatureAngle));

  const CandidateJob job{ points, tris, topology, options, cosFeature, quality };
  const int lanes = ScoringLanes(options.MaximumLanes);
  vtkSMPTools::For(0, topology.NumberOfTriangles,
    [&](vtkIdType begin, vtkIdType end) {
      RunInLanes(lanes, ScoreRangeKernel{ job, begin, end });
    });
}

} // namespace tritoquad
