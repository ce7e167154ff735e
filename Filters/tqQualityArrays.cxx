#include "tqQualityArrays.h"

#include "tqCandidatePairs.h" // ScoringLanes
#include "tqGeometry.h"       // FaceScore, the lanes
#include "tqVTKOutput.h"      // AllocateTuples

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArrayRange.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkMath.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPThreadLocalObject.h"
#include "vtkSMPTools.h"
#include "vtkTypeInt64Array.h"

#include <algorithm>
#include <cmath>
#include <cstring> // for the lanes' loads

#if defined(__SSE2__)
#include <emmintrin.h> // x86-64's baseline: two doubles per operation
#endif

// Verdict's measures, the ones vtkMeshQuality computes (it calls these same functions), called on
// the corners directly rather than through a vtkCell per measure: the cell and the copies cost
// several times the measures themselves. Declared here as verdict.h declares them: Debian's
// paraview-dev installs verdict.h without the verdict_config.h it includes. VTK builds verdict in
// the namespace vtkverdict.
namespace vtkverdict
{
double quad_scaled_jacobian(int numberOfNodes, const double coordinates[][3]);
double quad_aspect_ratio(int numberOfNodes, const double coordinates[][3]);
double quad_minimum_angle(int numberOfNodes, const double coordinates[][3]);
double quad_maximum_angle(int numberOfNodes, const double coordinates[][3]);
double tri_scaled_jacobian(int numberOfNodes, const double coordinates[][3]);
double tri_aspect_ratio(int numberOfNodes, const double coordinates[][3]);
double tri_minimum_angle(int numberOfNodes, const double coordinates[][3]);
double tri_maximum_angle(int numberOfNodes, const double coordinates[][3]);
}

namespace tritoquad
{
namespace
{
// Verdict's constants (verdict.h).
constexpr double VerdictMinimum = 1.0e-30;
constexpr double VerdictMaximum = 1.0e+30;
constexpr double VerdictPi = 3.1415926535897932384626;

// Clamped to Verdict's range, as its measures return them.
double VerdictClamp(double value)
{
  return value > 0 ? std::min(value, VerdictMaximum) : std::max(value, -VerdictMaximum);
}

// eta as the quality stage scores a face, without the input's normals nor the folds.
double EtaOf(const double p[4][3])
{
  const double* corners[4] = { p[0], p[1], p[2], p[3] };
  const double noReference[3] = { 0.0, 0.0, 0.0 };
  return std::max(0.0, FaceScore(4, corners, noReference, -1.0));
}

// The end of QuadMeasures, from the extreme corner cosines, the centre normal's length, the
// signed corner areas and the side lengths (the two arc cosines, eta, the reflex turn, the
// clamps).
void FinishQuadMeasures(double largestCosine, double smallestCosine, double magnitude,
  const double areas[4], const double length[4], double v[5])
{
  double smallest = std::min(std::acos(largestCosine), 360.0) * 180.0 / VerdictPi;
  double largest = std::max(std::acos(smallestCosine), 0.0) * 180.0 / VerdictPi;
  // eta from the same two angles, as FaceScore rates a face (tqGeometry.h): valid when every
  // corner turns about the normal by a sine above ConvexCornerSine, and then 1 - the largest
  // deviation from 90 degrees / 90 (which is 90 - smallest or largest - 90).
  bool valid = magnitude != 0.0;
  for (int i = 0; i < 4 && valid; ++i)
  {
    valid = areas[i] > ConvexCornerSine * length[i] * length[(i + 3) % 4];
  }
  v[0] = valid ? std::max(0.0, 1.0 - std::max(90.0 - smallest, largest - 90.0) / 90.0) : 0.0;
  if (areas[0] < 0 || areas[1] < 0 || areas[2] < 0 || areas[3] < 0)
  {
    largest = 360 - largest;
  }
  v[3] = VerdictClamp(smallest);
  v[4] = VerdictClamp(largest);
}

} // namespace

//------------------------------------------------------------------------------
// The five quad measures in one pass over the corners: eta (v[0]), then Verdict's scaled
// Jacobian, aspect ratio, minimum and maximum angle (V_QuadMetric.cpp), with its very
// arithmetic, so that the values are those vtkMeshQuality gives; the edges, their lengths, the
// corner normals and the corner angles are computed once for all instead of once per measure
// (eta from the two extreme angles: no trigonometry of its own). A collapsed quad (last two
// corners equal) is measured by Verdict as the triangle it is.

void QuadMeasures(const double p[4][3], double v[5])
{
  if (p[3][0] == p[2][0] && p[3][1] == p[2][1] && p[3][2] == p[2][2])
  {
    v[0] = EtaOf(p);
    v[1] = vtkverdict::quad_scaled_jacobian(4, p);
    v[2] = vtkverdict::quad_aspect_ratio(4, p);
    v[3] = vtkverdict::quad_minimum_angle(4, p);
    v[4] = vtkverdict::quad_maximum_angle(4, p);
    return;
  }
  auto cross = [](const double a[3], const double b[3], double c[3])
  {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
  };
  auto dot = [](const double a[3], const double b[3])
  { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  double edges[4][3], length[4];
  for (int i = 0; i < 4; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      edges[i][c] = p[(i + 1) % 4][c] - p[i][c];
    }
    length[i] = std::sqrt(dot(edges[i], edges[i]));
  }
  // Signed corner areas: the corner normals (edge before x edge after) along the unit normal at
  // the centre (the cross product of the principal axes).
  double normals[4][3], axes[2][3], centre[3];
  for (int i = 0; i < 4; ++i)
  {
    cross(edges[(i + 3) % 4], edges[i], normals[i]);
  }
  for (int c = 0; c < 3; ++c)
  {
    axes[0][c] = edges[0][c] - edges[2][c];
    axes[1][c] = edges[1][c] - edges[3][c];
  }
  cross(axes[0], axes[1], centre);
  const double magnitude = std::sqrt(dot(centre, centre));
  if (magnitude != 0)
  {
    for (double& x : centre)
    {
      x = x / magnitude;
    }
  }
  double areas[4];
  for (int i = 0; i < 4; ++i)
  {
    areas[i] = dot(centre, normals[i]);
  }
  const bool zeroSide = length[0] < VerdictMinimum || length[1] < VerdictMinimum ||
    length[2] < VerdictMinimum || length[3] < VerdictMinimum;
  // Scaled Jacobian: the smallest signed corner area over its two sides.
  if (zeroSide)
  {
    v[1] = 0.0;
  }
  else
  {
    double jacobian = VerdictMaximum;
    for (int i = 0; i < 4; ++i)
    {
      jacobian = std::min(jacobian, areas[i] / (length[i] * length[(i + 3) % 4]));
    }
    v[1] = VerdictClamp(jacobian);
  }
  // Aspect ratio: the longest side times the perimeter over twice the sum of the two triangle
  // areas (Heron's generalisation).
  {
    const double longest = std::max(std::max(length[0], length[1]), std::max(length[2], length[3]));
    double ab[3], cd[3];
    cross(edges[0], edges[1], ab);
    cross(edges[2], edges[3], cd);
    const double denominator = std::sqrt(dot(ab, ab)) + std::sqrt(dot(cd, cd));
    v[2] = denominator < VerdictMinimum
      ? VerdictMaximum
      : VerdictClamp(.5 * longest * (length[0] + length[1] + length[2] + length[3]) / denominator);
  }
  // The corner angles (a reflex corner, with a negative signed area, turns the largest one).
  if (length[0] <= VerdictMinimum || length[1] <= VerdictMinimum || length[2] <= VerdictMinimum ||
    length[3] <= VerdictMinimum)
  {
    v[3] = 360.0;
    v[4] = 0.0;
    v[0] = EtaOf(p);
    return;
  }
  // acos decreases: the smallest angle is that of the largest cosine, the largest that of the
  // smallest (two arc cosines, not four, for the same values).
  double largestCosine = -VerdictMaximum, smallestCosine = VerdictMaximum;
  for (int i = 0; i < 4; ++i)
  {
    const int j = (i + 1) % 4;
    const double cosine = -dot(edges[i], edges[j]) / (length[i] * length[j]);
    largestCosine = std::max(largestCosine, cosine);
    smallestCosine = std::min(smallestCosine, cosine);
  }
  FinishQuadMeasures(largestCosine, smallestCosine, magnitude, areas, length, v);
}

namespace
{

// Quads measured together: the arithmetic of QuadMeasures up to its two arc cosines, on two quads
// at a time (SSE2, the x86-64 baseline), four (AVX2) or eight (AVX-512), in its very operations
// and order (the same values; the arc cosines, eta and the clamps stay one quad at a time). One by
// one, each quad waited for its chain of roots and divisions (7 and 9 of them).
constexpr int QuadBatchSize = 16;
struct alignas(16) QuadBatch : CornerLanes<QuadBatchSize>
{
  vtkIdType Cell[QuadBatchSize];
};

#if defined(__SSE2__)
// The measures of quads j to j + lanes - 1 of the batch into values (5 arrays per cell; V: lanes
// of doubles, tqGeometry.h).
template <class V>
inline void MeasureLanes(const QuadBatch& batch, int j, double* const values[5])
{
  constexpr int Lanes = static_cast<int>(sizeof(V) / sizeof(double));
  V p[4][3], edges[4][3], length[4];
  for (int k = 0; k < 4; ++k)
  {
    for (int c = 0; c < 3; ++c)
    {
      std::memcpy(&p[k][c], &batch.Corner[3 * k + c][j], sizeof(V));
    }
  }
  for (int i = 0; i < 4; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      edges[i][c] = p[(i + 1) % 4][c] - p[i][c];
    }
    length[i] = LaneSqrt(LaneDot(edges[i], edges[i]));
  }
  V normals[4][3], axes[2][3], centre[3];
  for (int i = 0; i < 4; ++i)
  {
    LaneCross(edges[(i + 3) % 4], edges[i], normals[i]);
  }
  for (int c = 0; c < 3; ++c)
  {
    axes[0][c] = edges[0][c] - edges[2][c];
    axes[1][c] = edges[1][c] - edges[3][c];
  }
  LaneCross(axes[0], axes[1], centre);
  const V magnitude = LaneSqrt(LaneDot(centre, centre));
  for (V& x : centre)
  {
    x = x / magnitude;
  }
  V areas[4];
  V jacobian = LaneSplat<V>(VerdictMaximum);
  for (int i = 0; i < 4; ++i)
  {
    areas[i] = LaneDot(centre, normals[i]);
    jacobian = LaneMin(areas[i] / (length[i] * length[(i + 3) % 4]), jacobian);
  }
  const V longest = LaneMax(LaneMax(length[3], length[2]), LaneMax(length[1], length[0]));
  V ab[3], cd[3];
  LaneCross(edges[0], edges[1], ab);
  LaneCross(edges[2], edges[3], cd);
  const V denominator = LaneSqrt(LaneDot(ab, ab)) + LaneSqrt(LaneDot(cd, cd));
  const V perimeter = ((length[0] + length[1]) + length[2]) + length[3];
  const V ratio = ((LaneSplat<V>(.5) * longest) * perimeter) / denominator;
  V largestCosine = LaneSplat<V>(-VerdictMaximum), smallestCosine = LaneSplat<V>(VerdictMaximum);
  for (int i = 0; i < 4; ++i)
  {
    const int k = (i + 1) % 4;
    const V cosine = -LaneDot(edges[i], edges[k]) / (length[i] * length[k]);
    largestCosine = LaneMax(cosine, largestCosine);
    smallestCosine = LaneMin(cosine, smallestCosine);
  }
  // Each quad's end, one at a time; the quads that QuadMeasures treats apart (a side of length
  // 0 or below Verdict's minimum, which a collapsed quad has, a flat centre normal, a non-finite
  // corner) by QuadMeasures.
  alignas(64) double lane[14][Lanes];
  const V stored[14] = { length[0], length[1], length[2], length[3], areas[0], areas[1], areas[2],
    areas[3], magnitude, jacobian, denominator, ratio, largestCosine, smallestCosine };
  for (int r = 0; r < 14; ++r)
  {
    std::memcpy(lane[r], &stored[r], sizeof(V));
  }
  for (int l = 0; l < Lanes && j + l < batch.Size; ++l)
  {
    const vtkIdType cell = batch.Cell[j + l];
    double v[5];
    const double sides[4] = { lane[0][l], lane[1][l], lane[2][l], lane[3][l] };
    const double areas[4] = { lane[4][l], lane[5][l], lane[6][l], lane[7][l] };
    const bool plain = sides[0] > VerdictMinimum && sides[1] > VerdictMinimum &&
      sides[2] > VerdictMinimum && sides[3] > VerdictMinimum && lane[8][l] > 0.0;
    if (plain)
    {
      v[1] = VerdictClamp(lane[9][l]);
      v[2] = lane[10][l] < VerdictMinimum ? VerdictMaximum : VerdictClamp(lane[11][l]);
      FinishQuadMeasures(lane[12][l], lane[13][l], lane[8][l], areas, sides, v);
    }
    else
    {
      double x[4][3];
      batch.Get(j + l, x);
      QuadMeasures(x, v);
    }
    for (int k = 0; k < 5; ++k)
    {
      values[k][cell] = v[k];
    }
  }
}

// The measures of every quad of the batch, lanes of V at once (the last ones padded).
template <class V>
inline void MeasureInLanes(QuadBatch& batch, double* const values[5])
{
  constexpr int Lanes = static_cast<int>(sizeof(V) / sizeof(double));
  batch.PadTo(Lanes); // (the last batch of a range: its last quad repeated, measured once)
  for (int j = 0; j < batch.Size; j += Lanes)
  {
    MeasureLanes<V>(batch, j, values);
  }
  batch.Size = 0;
}
#endif

// ... and one by one, where there are no lanes.
inline void MeasureOneByOne(QuadBatch& batch, double* const values[5])
{
  for (int j = 0; j < batch.Size; ++j)
  {
    double x[4][3], v[5];
    batch.Get(j, x);
    QuadMeasures(x, v);
    for (int k = 0; k < 5; ++k)
    {
      values[k][batch.Cell[j]] = v[k];
    }
  }
  batch.Size = 0;
}

// The measures of one cell from its corners (3 or 4; other cells keep NaN): eta on quads, then
// Verdict's scaled Jacobian, aspect ratio, minimum and maximum angle.
void MeasureCell(const double p[4][3], vtkIdType size, double v[5])
{
  if (size == 4)
  {
    QuadMeasures(p, v);
  }
  else if (size == 3)
  {
    v[1] = vtkverdict::tri_scaled_jacobian(3, p);
    v[2] = vtkverdict::tri_aspect_ratio(3, p);
    v[3] = vtkverdict::tri_minimum_angle(3, p);
    v[4] = vtkverdict::tri_maximum_angle(3, p);
  }
}

// The coordinates in memory, when the array is one of VTK's arrays of structures.
const double* RawCoordinates(vtkDoubleArray* array)
{
  return array->GetPointer(0);
}
const float* RawCoordinates(vtkFloatArray* array)
{
  return array->GetPointer(0);
}
const double* RawCoordinates(vtkDataArray*)
{
  return nullptr;
}

// What the measures of a range of cells read and write (see Measure).
template <typename PointArray>
struct MeasureJob
{
  vtkIdType PolyBase;
  vtkCellArray* Polys;
  const vtkIdType* Offsets;      // (the connectivity stored in vtkIdType; else null)
  const vtkIdType* Connectivity; // (the same)
  PointArray* Points;
  double* Values[5];
  vtkSMPThreadLocalObject<vtkIdList>* LocalIds;
};

// The measures of the cells begin to end, their quads in batches measured by measureBatch.
template <typename PointArray, typename MeasureBatch>
void MeasureRange(
  const MeasureJob<PointArray>& job, vtkIdType begin, vtkIdType end, MeasureBatch measureBatch)
{
  const auto points = vtk::DataArrayTupleRange<3>(job.Points);
  const auto* raw = RawCoordinates(job.Points);
  const vtkIdType* offsets = job.Offsets;
  const vtkIdType* connectivity = job.Connectivity;
  double* const* values = job.Values;
  const double nan = vtkMath::Nan();
  vtkIdList* idList = job.LocalIds->Local();
  QuadBatch batch;
  for (vtkIdType c = begin; c < end; ++c)
  {
    double v[5] = { nan, nan, nan, nan, nan };
    vtkIdType size = 0;
    const vtkIdType* ids = nullptr;
    if (c >= job.PolyBase && offsets)
    {
      ids = connectivity + offsets[c - job.PolyBase];
      size = offsets[c - job.PolyBase + 1] - offsets[c - job.PolyBase];
#if defined(__GNUC__)
      // The output's cells are in the input's order, whose corners are anywhere in the
      // points: ask for those of a cell a few ahead.
      constexpr vtkIdType Ahead = 8;
      if (raw && c + Ahead < end)
      {
        const vtkIdType* next = connectivity + offsets[c - job.PolyBase + Ahead];
        const vtkIdType nextSize =
          offsets[c - job.PolyBase + Ahead + 1] - offsets[c - job.PolyBase + Ahead];
        for (vtkIdType i = 0; i < nextSize && i < 4; ++i)
        {
          __builtin_prefetch(raw + 3 * next[i]);
        }
      }
#endif
    }
    else if (c >= job.PolyBase)
    {
      job.Polys->GetCellAtId(c - job.PolyBase, idList);
      ids = idList->GetPointer(0);
      size = idList->GetNumberOfIds();
    }
    if (size == 3 || size == 4)
    {
      double p[4][3];
      for (vtkIdType i = 0; i < size; ++i)
      {
        const auto x = points[ids[i]];
        p[i][0] = x[0];
        p[i][1] = x[1];
        p[i][2] = x[2];
      }
      // A quad waits in the batch (which measures the ones QuadMeasures treats apart, a
      // collapsed one among them, by QuadMeasures).
      if (size == 4)
      {
        for (int k = 0; k < 4; ++k)
        {
          batch.Set(batch.Size, k, p[k]);
        }
        batch.Cell[batch.Size++] = c;
        if (batch.Size == QuadBatchSize)
        {
          measureBatch(batch, values);
        }
        continue;
      }
      MeasureCell(p, size, v);
    }
    for (int k = 0; k < 5; ++k)
    {
      values[k][c] = v[k];
    }
  }
  if (batch.Size > 0)
  {
    measureBatch(batch, values);
  }
}

// The measures of a range, in lanes of V or one by one (RunInLanes): four quads at once where the
// processor has AVX2, eight where it has AVX-512, chosen at run time for the whole range as the
// candidates' scores (tqCandidatePairs.cxx), to the same values.
template <typename PointArray>
struct MeasureRangeKernel
{
  const MeasureJob<PointArray>& Job;
  vtkIdType Begin, End;
#if defined(__SSE2__)
  template <class V>
  void InLanes() const
  {
    MeasureRange(this->Job, this->Begin, this->End, MeasureInLanes<V>);
  }
#endif
  void OneByOne() const
  {
    MeasureRange(this->Job, this->Begin, this->End, MeasureOneByOne);
  }
};

// The five measures of every cell, one pass per cell over its corners (read straight from the
// connectivity when it is stored in vtkIdType, through a vtkIdList per thread otherwise), in
// lanes of `lanes` quads (ScoringLanes).
template <typename PointArray>
void Measure(vtkPolyData* output, PointArray* pointArray, vtkDoubleArray* arrays[5], int lanes)
{
  const vtkIdType n = output->GetNumberOfCells();
  vtkSMPThreadLocalObject<vtkIdList> localIds;
  MeasureJob<PointArray> job{ output->GetNumberOfVerts() + output->GetNumberOfLines(),
    output->GetPolys(), nullptr, nullptr, pointArray, {}, &localIds };
  if (job.Polys->IsStorage64Bit() && sizeof(vtkIdType) == 8)
  {
    job.Offsets = reinterpret_cast<const vtkIdType*>(job.Polys->GetOffsetsArray64()->GetPointer(0));
    job.Connectivity =
      reinterpret_cast<const vtkIdType*>(job.Polys->GetConnectivityArray64()->GetPointer(0));
  }
  for (int k = 0; k < 5; ++k)
  {
    job.Values[k] = arrays[k]->GetPointer(0);
  }
  vtkSMPTools::For(0, n,
    [&](vtkIdType begin, vtkIdType end) {
      RunInLanes(lanes, MeasureRangeKernel<PointArray>{ job, begin, end });
    });
}
} // namespace

//------------------------------------------------------------------------------
void AddQualityArrays(vtkPolyData* output, int maximumLanes)
{
  const int lanes = ScoringLanes(maximumLanes);
  const vtkIdType n = output->GetNumberOfCells();
  const char* names[5] = { "QuadQuality", "ScaledJacobian", "AspectRatio", "MinimumAngle",
    "MaximumAngle" };
  vtkNew<vtkDoubleArray> arrays[5];
  vtkDoubleArray* raw[5];
  for (int k = 0; k < 5; ++k)
  {
    arrays[k]->SetName(names[k]);
    // Mapped at once, in huge pages (tqVTKOutput.h AllocateTuples): in a fresh process the five
    // arrays' 40 bytes per cell, faulted in page by page, made the quality arrays of Gmsh's
    // million-triangle torus take 0.087 s instead of 0.05; mapped at once in 4 KiB pages, 0.071.
    AllocateTuples(arrays[k], n);
    raw[k] = arrays[k];
  }
  // The corners straight from the connectivity and the typed coordinates.
  vtkDataArray* coordinates = output->GetPoints()->GetData();
  if (auto* d = vtkDoubleArray::FastDownCast(coordinates))
  {
    Measure(output, d, raw, lanes);
  }
  else if (auto* f = vtkFloatArray::FastDownCast(coordinates))
  {
    Measure(output, f, raw, lanes);
  }
  else
  {
    Measure(output, coordinates, raw, lanes);
  }
  double etaMin = VTK_DOUBLE_MAX, etaSum = 0.0, jacobianMin = VTK_DOUBLE_MAX;
  vtkIdType quads = 0, acceptable = 0;
  for (vtkIdType c = 0; c < n; ++c)
  {
    const double eta = arrays[0]->GetValue(c);
    if (std::isnan(eta))
    {
      continue;
    }
    ++quads;
    etaMin = std::min(etaMin, eta);
    etaSum += eta;
    jacobianMin = std::min(jacobianMin, arrays[1]->GetValue(c));
    acceptable += (arrays[1]->GetValue(c) >= 0.3 && arrays[3]->GetValue(c) >= 45.0 &&
                    arrays[4]->GetValue(c) <= 135.0)
      ? 1
      : 0;
  }
  for (auto& array : arrays)
  {
    output->GetCellData()->AddArray(array);
  }
  auto addDouble = [&](const char* name, double value)
  {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->InsertNextValue(value);
    output->GetFieldData()->AddArray(a);
  };
  addDouble("QuadQualityMinimum", quads ? etaMin : vtkMath::Nan());
  addDouble("QuadQualityMean", quads ? etaSum / quads : vtkMath::Nan());
  addDouble("ScaledJacobianMinimum", quads ? jacobianMin : vtkMath::Nan());
  vtkNew<vtkIdTypeArray> a;
  a->SetName("AcceptableQuads");
  a->InsertNextValue(acceptable);
  output->GetFieldData()->AddArray(a);
}

} // namespace tritoquad
