#include "tqLocality.h"

#include "tqGeometry.h" // TriangleNormal
#include "tqMemory.h"   // AssignLarge, ReserveLarge, Prefetch

#include "vtkSMPTools.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>

namespace tritoquad
{
namespace
{
// Bits per axis of the locality codes: 2^30 cells in the points' bounding cube, so that on a
// surface of a few million triangles a cell holds a few triangles at most.
constexpr int BitsPerAxis = 10;
constexpr std::uint32_t CellMask = (1u << BitsPerAxis) - 1;
// Digits of the radix sort: three passes of 10 bits.
constexpr int DigitBits = 10;
// The rows of the row order (see LocalityCodes): each spans two cells of the bounds' longest
// side. Measured on Gmsh's frontal squares of 1 and 4 million triangles, conforming, one core:
// 512 rows 0.234 / 0.972 s, 1,024 rows 0.247 / 0.981 s, 256 rows 0.240 / 1.027 s (Morton order
// in the same runs 0.243 / 1.020 s). Thinner rows keep a sweep's neighbours nearer in memory (the
// topology and the scoring gain), thicker ones a front's region in fewer places (the front and
// the repair gain).
constexpr int RowShift = 1;
// The points' cells are kept FineShift bits finer than the codes' cells: the row order orders a
// row's cells along it at that resolution (its codes: 9 bits of row, 16 along, 5 of the shortest
// side, within the radix sort's 30). At the codes' resolution a row cell held about 2 triangles
// at a million triangles but 8 at 4 million, ties left in the input's order, so that a sweep met
// a point's neighbours in an order the steps' comparisons could not predict: on Gmsh's
// 4-million-triangle frontal square the topology's bucket sorts took 7 times their time at a
// million triangles, and the topology 0.152 s, 0.103 s with the finer order. Its conversion, one
// core: quad-dominant 0.929-0.939 -> 0.843-0.858 s, conforming 0.958-0.976 -> 0.870-0.892 s (the
// shuffled copy 0.918-0.926 -> 0.854-0.859 and 0.958-0.962 -> 0.884-0.888 s); at a million
// triangles the shuffled square 0.211-0.217 -> 0.201-0.205 and 0.220-0.223 -> 0.214-0.216 s, the
// frontal one 0.209-0.210 -> 0.214-0.216 and 0.217-0.221 -> 0.223-0.225 s (its front leaves 160
// triangles where 156 before, whose repair takes 0.044 s against 0.032).
constexpr int FineShift = 6;
constexpr std::uint32_t FineTop = CellMask << FineShift;
constexpr int AlongBits = 16;
constexpr int RowCodeShortBits = 3 * DigitBits - (BitsPerAxis - RowShift) - AlongBits;
static_assert(FineTop <= 0xFFFF && FineTop < (1u << AlongBits), "fine cells fit 16 bits");
static_assert(RowCodeShortBits > 0 && RowCodeShortBits <= BitsPerAxis, "row codes fit 30 bits");
// A surface is taken as flat for the row order where at least this share of the sampled
// triangles face the bounds' shortest side within 30 degrees (see FacesShortestSide).
constexpr double FlatShare = 0.9;

// The bits of x (BitsPerAxis of them) spread to every third bit.
constexpr std::uint32_t Spread(std::uint32_t x)
{
  x &= 0x3FF;
  x = (x | (x << 16)) & 0x030000FF;
  x = (x | (x << 8)) & 0x0300F00F;
  x = (x | (x << 4)) & 0x030C30C3;
  x = (x | (x << 2)) & 0x09249249;
  return x;
}

// Spread of every cell coordinate, looked up (4 KiB): the codes of a million triangles and their
// points are 4.5 million spreads.
struct SpreadTable
{
  std::uint32_t Value[1 << BitsPerAxis] = {};
  constexpr SpreadTable()
  {
    for (std::uint32_t x = 0; x < (1u << BitsPerAxis); ++x)
    {
      this->Value[x] = Spread(x);
    }
  }
};
constexpr SpreadTable Spreads;

// Each point's fine cell in the cube around the finite points (BitsPerAxis bits per axis and
// FineShift more: its cell is the fine cell shifted down by FineShift; non-finite coordinates:
// the last cell), so that the triangles' codes read 6 bytes per corner, not 24; and
// the axes from the longest side of the points' bounds to the shortest.
void PointCells(
  const double* points, vtkIdType numberOfPoints, LargeVector<std::uint16_t>& cells, int axes[3])
{
  double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  double hi[3] = { VTK_DOUBLE_MIN, VTK_DOUBLE_MIN, VTK_DOUBLE_MIN };
  for (vtkIdType p = 0; p < numberOfPoints; ++p)
  {
    const double* x = points + 3 * p;
    if (std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]))
    {
      for (int c = 0; c < 3; ++c)
      {
        lo[c] = std::min(lo[c], x[c]);
        hi[c] = std::max(hi[c], x[c]);
      }
    }
  }
  double extent = 0.0, side[3];
  for (int c = 0; c < 3; ++c)
  {
    side[c] = lo[c] <= hi[c] ? hi[c] - lo[c] : 0.0;
    lo[c] = lo[c] <= hi[c] ? lo[c] : 0.0;
    extent = std::max(extent, hi[c] - lo[c]);
    axes[c] = c;
  }
  std::stable_sort(axes, axes + 3, [&side](int a, int b) { return side[a] > side[b]; });
  constexpr double top = FineTop;
  const double scale = extent > 0.0 && std::isfinite(extent) ? top / extent : 0.0;
  ReserveLarge(cells, 3 * numberOfPoints);
  cells.resize(3 * numberOfPoints);
  vtkSMPTools::For(0, numberOfPoints,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType p = begin; p < end; ++p)
      {
        for (int c = 0; c < 3; ++c)
        {
          const double q = (points[3 * p + c] - lo[c]) * scale;
          // NaN compares false both ways: the last cell, like infinities beyond the top.
          cells[3 * p + c] = static_cast<std::uint16_t>(q >= 0.0 ? std::min(q, top)
              : q < 0.0                                          ? 0.0
                                                                 : top);
        }
      }
    });
}

// Whether at least FlatShare of 1,024 triangles sampled along the mesh face the axis `shortest`
// within 30 degrees (degenerate and non-finite ones do not count): a surface that is nearly a
// graph over the other two sides, as a planar or gently curved patch is, and a closed surface is
// not.
bool FacesShortestSide(const TriangleMesh& mesh, int shortest)
{
  constexpr vtkIdType Samples = 1024;
  const vtkIdType n = mesh.NumberOfTriangles;
  const vtkIdType samples = std::min(Samples, n);
  vtkIdType facing = 0;
  for (vtkIdType k = 0; k < samples; ++k)
  {
    const vtkIdType* t = mesh.Triangles + 3 * (k * n / samples);
    double normal[3];
    const double twiceArea = TriangleNormal(
      mesh.Points + 3 * t[0], mesh.Points + 3 * t[1], mesh.Points + 3 * t[2], normal);
    // cos 30 degrees squared: 3/4.
    facing += twiceArea > 0.0 && normal[shortest] * normal[shortest] >= 0.75 ? 1 : 0;
  }
  return samples > 0 && facing >= FlatShare * static_cast<double>(samples);
}

// The locality code of each point's cell and of each triangle's centroid (from its corners'
// cells). On a flat surface (FacesShortestSide) row by row across the bounds' two longest sides,
// as a grid is numbered: each row along the second longest side (in fine cells: FineShift) and
// back in the next (so that a row's end is next to the next row's start). A sweep in id order then
// finds every neighbour within about two rows, where the Morton order, a space-filling curve,
// leaves some neighbours in every region far apart (on Gmsh's 4-million-triangle frontal squares
// the topology and the scoring took 4.4 to 4.9 times as long as at a million triangles that way,
// and the conversion 1.016-1.133 s against 0.930-0.984 s row by row; at a million triangles
// 0.227-0.244 against 0.214-0.233 s). On any other surface, the Morton order: row by row, a closed
// surface meets each row in two sheets or more, and the row holds them all (on Gmsh's
// 4-million-triangle torus the conversion took 0.922-1.016 s row by row against 0.903-0.986 s).
void LocalityCodes(const TriangleMesh& mesh, LargeVector<std::uint32_t>& pointCode,
  LargeVector<std::uint32_t>& triangleCode)
{
  LargeVector<std::uint16_t> cells;
  int axes[3];
  PointCells(mesh.Points, mesh.NumberOfPoints, cells, axes);
  const bool rows = FacesShortestSide(mesh, axes[2]);
  // (x, y, z: fine cells in rows, cells otherwise.)
  auto code = [rows, &axes](std::uint32_t x, std::uint32_t y, std::uint32_t z)
  {
    if (rows)
    {
      const std::uint32_t cell[3] = { x, y, z };
      const std::uint32_t row = cell[axes[0]] >> (FineShift + RowShift), along = cell[axes[1]];
      return (((row << AlongBits) | ((row & 1) ? FineTop - along : along)) << RowCodeShortBits) |
        (cell[axes[2]] >> (FineShift + BitsPerAxis - RowCodeShortBits));
    }
    return Spreads.Value[x] | (Spreads.Value[y] << 1) | (Spreads.Value[z] << 2);
  };
  const int shift = rows ? 0 : FineShift;
  ReserveLarge(pointCode, mesh.NumberOfPoints);
  pointCode.resize(mesh.NumberOfPoints);
  vtkSMPTools::For(0, mesh.NumberOfPoints,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType p = begin; p < end; ++p)
      {
        pointCode[p] =
          code(cells[3 * p] >> shift, cells[3 * p + 1] >> shift, cells[3 * p + 2] >> shift);
      }
    });
  const vtkIdType* tris = mesh.Triangles;
  ReserveLarge(triangleCode, mesh.NumberOfTriangles);
  triangleCode.resize(mesh.NumberOfTriangles);
  vtkSMPTools::For(0, mesh.NumberOfTriangles,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType t = begin; t < end; ++t)
      {
        // (The corners' cells are read in the input's order: at 4 million triangles, far apart.)
        if (t + PrefetchDistance < end)
        {
          for (int k = 0; k < 3; ++k)
          {
            Prefetch(&cells[3 * tris[3 * (t + PrefetchDistance) + k]]);
          }
        }
        std::uint32_t centroid[3];
        for (int c = 0; c < 3; ++c)
        {
          centroid[c] = ((std::uint32_t(cells[3 * tris[3 * t] + c]) >> shift) +
                          (cells[3 * tris[3 * t + 1] + c] >> shift) +
                          (cells[3 * tris[3 * t + 2] + c] >> shift)) /
            3;
        }
        triangleCode[t] = code(centroid[0], centroid[1], centroid[2]);
      }
    });
}

// The elements in the order of their codes, ties in input order (a stable least-significant-
// digit radix sort). Each element is sorted as one 64-bit word, its code above its index, so that
// every pass reads its input in order and only its writes are spread (over the 2^DigitBits
// digits). Sorting the indices alone read each code through the order of the pass before, one
// read far away per element: on Gmsh's shuffled 4-million-triangle frontal square the triangles'
// sort took 0.038 s that way, 0.028-0.030 s this way (at a million, 0.006 s either way).
void SortByCode(const LargeVector<std::uint32_t>& code, LargeVector<std::int32_t>& order)
{
  const vtkIdType n = static_cast<vtkIdType>(code.size());
  constexpr int Passes = (3 * BitsPerAxis + DigitBits - 1) / DigitBits;
  constexpr std::uint64_t DigitMask = (std::uint64_t(1) << DigitBits) - 1;
  LargeVector<std::uint64_t> word, next;
  ReserveLarge(word, n);
  word.resize(n);
  ReserveLarge(next, n);
  next.resize(n);
  // The words and, in the same pass, how many of them have each digit in each pass.
  std::vector<vtkIdType> start(Passes << DigitBits, 0);
  for (vtkIdType t = 0; t < n; ++t)
  {
    const std::uint64_t w = (std::uint64_t(code[t]) << 32) | std::uint64_t(t);
    word[t] = w;
    for (int pass = 0; pass < Passes; ++pass)
    {
      ++start[(pass << DigitBits) + ((w >> (32 + pass * DigitBits)) & DigitMask)];
    }
  }
  for (int pass = 0; pass < Passes; ++pass)
  {
    vtkIdType* first = start.data() + (pass << DigitBits);
    vtkIdType sum = 0;
    for (vtkIdType d = 0; d <= vtkIdType(DigitMask); ++d)
    {
      const vtkIdType count = first[d];
      first[d] = sum;
      sum += count;
    }
    const int shift = 32 + pass * DigitBits;
    for (vtkIdType i = 0; i < n; ++i)
    {
      const std::uint64_t w = word[i];
      next[first[(w >> shift) & DigitMask]++] = w;
    }
    word.swap(next);
  }
  LargeVector<std::uint64_t>().swap(next);
  ReserveLarge(order, n);
  order.resize(n);
  for (vtkIdType t = 0; t < n; ++t)
  {
    order[t] = static_cast<std::int32_t>(word[t] & 0xFFFFFFFFu);
  }
}
} // namespace

//------------------------------------------------------------------------------
namespace
{
// (0: no test's threshold.)
std::atomic<vtkIdType> TestingThreshold(0);
}

vtkIdType GetRenumberingThreshold(bool piece)
{
  const vtkIdType testing = TestingThreshold.load();
  return testing > 0 ? testing
    : piece          ? MinimumPieceTrianglesToRenumber
                     : MinimumTrianglesToRenumber;
}

RenumberingThresholdForTesting::RenumberingThresholdForTesting(vtkIdType triangles)
  : Before(TestingThreshold.exchange(triangles))
{
}

RenumberingThresholdForTesting::~RenumberingThresholdForTesting()
{
  TestingThreshold.store(this->Before);
}

//------------------------------------------------------------------------------
bool IsNumberedLocally(const TriangleMesh& mesh)
{
  constexpr vtkIdType Window = 64, Samples = 257;
  const vtkIdType windows = mesh.NumberOfTriangles / Window;
  if (windows == 0)
  {
    return true;
  }
  LargeVector<vtkIdType> spans;
  for (vtkIdType k = 0; k < Samples && k < windows; ++k)
  {
    const vtkIdType* first =
      mesh.Triangles + 3 * Window * (k * windows / std::min(Samples, windows));
    const auto range = std::minmax_element(first, first + 3 * Window);
    spans.push_back(*range.second - *range.first);
  }
  std::nth_element(spans.begin(), spans.begin() + spans.size() / 2, spans.end());
  const double limit = std::max(4096.0, 4.0 * std::sqrt(static_cast<double>(mesh.NumberOfPoints)));
  return spans[spans.size() / 2] <= limit;
}

//------------------------------------------------------------------------------
void LocalMesh::ReleaseMesh()
{
  LargeVector<vtkIdType>().swap(this->Triangles);
  LargeVector<double>().swap(this->Points);
  LargeVector<double>().swap(this->RegionLabels);
  LargeVector<unsigned char>().swap(this->PinnedPoints);
  this->Mesh = TriangleMesh();
}

//------------------------------------------------------------------------------
void RenumberForLocality(const TriangleMesh& mesh, LocalMesh& local)
{
  const vtkIdType n = mesh.NumberOfTriangles;
  const vtkIdType numberOfPoints = mesh.NumberOfPoints;
  const vtkIdType* tris = mesh.Triangles;
  // Triangles and points in locality order.
  {
    LargeVector<std::uint32_t> pointCode, triangleCode;
    LocalityCodes(mesh, pointCode, triangleCode);
    SortByCode(triangleCode, local.InputTriangle);
    SortByCode(pointCode, local.InputPoint);
  }
  // The copy: triangles (with their corners renumbered), coordinates and the per-element inputs
  // in the new order.
  LargeVector<std::int32_t> rank;
  ReserveLarge(rank, numberOfPoints);
  rank.resize(numberOfPoints);
  vtkSMPTools::For(0, numberOfPoints,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType p = begin; p < end; ++p)
      {
        rank[local.InputPoint[p]] = static_cast<std::int32_t>(p);
      }
    });
  ReserveLarge(local.Triangles, 3 * n);
  local.Triangles.resize(3 * n);
  vtkSMPTools::For(0, n,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType t = begin; t < end; ++t)
      {
        // Both reads are through the permutation: the input triangle two steps ahead, then the
        // ranks of the corners of the one a step ahead.
        if (t + 2 * PrefetchDistance < end)
        {
          Prefetch(tris + 3 * local.InputTriangle[t + 2 * PrefetchDistance]);
        }
        if (t + PrefetchDistance < end)
        {
          const vtkIdType* ahead = tris + 3 * local.InputTriangle[t + PrefetchDistance];
          for (int j = 0; j < 3; ++j)
          {
            Prefetch(&rank[ahead[j]]);
          }
        }
        const vtkIdType* corners = tris + 3 * local.InputTriangle[t];
        for (int j = 0; j < 3; ++j)
        {
          local.Triangles[3 * t + j] = rank[corners[j]];
        }
      }
    });
  // The coordinates are read in the input's order and written to their ranks: spread writes
  // cost less than spread reads here (on Gmsh's shuffled 4-million-triangle frontal square
  // 0.015 s, gathered through InputPoint 0.022 s). For the triangles it makes no difference
  // (0.049 s against 0.050-0.055) and would need the inverse of InputTriangle.
  ReserveLarge(local.Points, 3 * numberOfPoints);
  local.Points.resize(3 * numberOfPoints);
  double* coordinates = local.Points.data();
  vtkSMPTools::For(0, numberOfPoints,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType p = begin; p < end; ++p)
      {
        std::copy_n(mesh.Points + 3 * p, 3, coordinates + 3 * vtkIdType(rank[p]));
      }
    });
  LargeVector<std::int32_t>().swap(rank);
  if (mesh.RegionLabels)
  {
    local.RegionLabels.resize(n);
    for (vtkIdType t = 0; t < n; ++t)
    {
      local.RegionLabels[t] = mesh.RegionLabels[local.InputTriangle[t]];
    }
  }
  if (mesh.PinnedPoints)
  {
    local.PinnedPoints.resize(numberOfPoints);
    for (vtkIdType p = 0; p < numberOfPoints; ++p)
    {
      local.PinnedPoints[p] = mesh.PinnedPoints[local.InputPoint[p]];
    }
  }
  local.Mesh.Points = local.Points.data();
  local.Mesh.NumberOfPoints = numberOfPoints;
  local.Mesh.Triangles = local.Triangles.data();
  local.Mesh.NumberOfTriangles = n;
  local.Mesh.RegionLabels = mesh.RegionLabels ? local.RegionLabels.data() : nullptr;
  local.Mesh.PinnedPoints = mesh.PinnedPoints ? local.PinnedPoints.data() : nullptr;
}

//------------------------------------------------------------------------------
void RestoreInputNumbering(const LocalMesh& local, QuadMesh& result)
{
  const LargeVector<std::int32_t>& inputTriangle = local.InputTriangle;
  const LargeVector<std::int32_t>& inputPoint = local.InputPoint;
  const vtkIdType n = static_cast<vtkIdType>(inputTriangle.size());
  const vtkIdType numberOfPoints = static_cast<vtkIdType>(inputPoint.size());
  auto pointOf = [&](vtkIdType id) { return id < numberOfPoints ? inputPoint[id] : id; };
  auto placeOf = [&](NewPoint& p)
  {
    for (int j = 0; j < p.NumberOfIds; ++j)
    {
      p.Ids[j] = inputPoint[p.Ids[j]];
    }
    if (p.Triangle >= 0)
    {
      p.Triangle = inputTriangle[p.Triangle];
    }
  };
  // New points and moved input points refer to input points and triangles.
  for (NewPoint& p : result.NewPoints)
  {
    placeOf(p);
  }
  for (MovedPoint& moved : result.MovedInputPoints)
  {
    moved.Id = inputPoint[moved.Id];
    placeOf(moved.Place);
  }
  std::sort(result.MovedInputPoints.begin(), result.MovedInputPoints.end(),
    [](const MovedPoint& a, const MovedPoint& b) { return a.Id < b.Id; });
  result.InvalidPairs.clear(); // the driver's, used up
  if (!result.WalkSource.empty())
  {
    std::vector<vtkIdType> source(n, -1);
    for (vtkIdType s = 0; s < n; ++s)
    {
      if (result.WalkSource[s] >= 0)
      {
        source[inputTriangle[s]] = inputTriangle[result.WalkSource[s]];
      }
    }
    result.WalkSource.swap(source);
  }

  // The faces (each a run of consecutive cells with the same parent) in the steps' order: each
  // cell's parent becomes the lower input id of its pair and its corners input point ids (reading
  // the maps in the steps' order, which is near in memory).
  const vtkIdType numberOfCells = result.GetNumberOfCells();
  LargeVector<vtkIdType> faceFirstCell;
  ReserveLarge(faceFirstCell, numberOfCells + 1);
  for (vtkIdType c = 0, previous = -1; c < numberOfCells; ++c)
  {
    const vtkIdType face = result.Parent[c];
    vtkIdType parent = inputTriangle[face];
    vtkIdType partner = result.Partner[c] < 0 ? -1 : inputTriangle[result.Partner[c]];
    if (partner >= 0 && partner < parent)
    {
      std::swap(parent, partner);
    }
    if (face != previous)
    {
      faceFirstCell.push_back(c);
      previous = face;
    }
    result.Parent[c] = parent;
    result.Partner[c] = partner;
    for (vtkIdType k = result.Offsets[c]; k < result.Offsets[c + 1]; ++k)
    {
      result.Connectivity[k] = pointOf(result.Connectivity[k]);
    }
  }
  const vtkIdType numberOfFaces = static_cast<vtkIdType>(faceFirstCell.size());
  faceFirstCell.push_back(numberOfCells);

  // The faces in the order of their parents (their first cell's), ties in the steps' order. The
  // parents of a shuffled input are in no order along the steps' faces, so moving each face
  // straight to its place reads or writes far apart for every face (on Gmsh's shuffled
  // 4-million-triangle frontal square 0.11 s, 5.6 times the million-triangle square's). Instead,
  // in two passes that each read and write in order or within a few hundred kilobytes: first
  // each face's cells are appended to the bucket of its parent (BucketShift bits of parents a
  // bucket: the buckets' ends stay in the caches), then each bucket, whose cells go to one range
  // of the output, is sorted there by its parents (the renumbering step on that square: 0.31 ->
  // 0.25 s; at a million triangles 0.060 -> 0.057 s).
  constexpr int BucketShift = 12;
  const vtkIdType numberOfBuckets = (n >> BucketShift) + 1;
  // A face's record: its number of cells, then per cell its parent, partner, number of corners
  // with its origin above, and corners.
  auto faceParent = [&](vtkIdType f) { return result.Parent[faceFirstCell[f]]; };
  std::vector<vtkIdType> bucketWord(numberOfBuckets + 1, 0), bucketCell(numberOfBuckets + 1, 0),
    bucketCorner(numberOfBuckets + 1, 0);
  for (vtkIdType f = 0; f < numberOfFaces; ++f)
  {
    const vtkIdType b = faceParent(f) >> BucketShift;
    const vtkIdType cells = faceFirstCell[f + 1] - faceFirstCell[f];
    const vtkIdType corners =
      result.Offsets[faceFirstCell[f + 1]] - result.Offsets[faceFirstCell[f]];
    bucketWord[b + 1] += 1 + 3 * cells + corners;
    bucketCell[b + 1] += cells;
    bucketCorner[b + 1] += corners;
  }
  for (vtkIdType b = 0; b < numberOfBuckets; ++b)
  {
    bucketWord[b + 1] += bucketWord[b];
    bucketCell[b + 1] += bucketCell[b];
    bucketCorner[b + 1] += bucketCorner[b];
  }
  IdBuffer records; // (every word is written below: no values first)
  records.resize_for_writing(bucketWord[numberOfBuckets]);
  // (The corners of the cell whose part of a record starts at w.)
  auto cornersAt = [&records](vtkIdType w) { return records[w + 2] & 0xFFFFFFFF; };
  {
    std::vector<vtkIdType> end(bucketWord.begin(), bucketWord.end() - 1);
    for (vtkIdType f = 0; f < numberOfFaces; ++f)
    {
      vtkIdType& w = end[faceParent(f) >> BucketShift];
      records[w++] = faceFirstCell[f + 1] - faceFirstCell[f];
      for (vtkIdType c = faceFirstCell[f]; c < faceFirstCell[f + 1]; ++c)
      {
        const vtkIdType begin = result.Offsets[c], count = result.Offsets[c + 1] - begin;
        records[w++] = result.Parent[c];
        records[w++] = result.Partner[c];
        records[w++] = count | (vtkIdType(result.Origin[c]) << 32);
        std::copy_n(&result.Connectivity[begin], count, &records[w]);
        w += count;
      }
    }
  }
  LargeVector<vtkIdType>().swap(faceFirstCell);
  // (The steps' arrays are done with: room for the output.)
  result.Offsets = IdBuffer();
  result.Connectivity = IdBuffer();
  LargeVector<vtkIdType>().swap(result.Parent);
  LargeVector<vtkIdType>().swap(result.Partner);
  LargeVector<unsigned char>().swap(result.Origin);
  IdBuffer offsets, connectivity;
  offsets.resize_for_writing(numberOfCells + 1);
  connectivity.resize_for_writing(bucketCorner[numberOfBuckets]);
  AssignLarge<vtkIdType>(result.Parent, numberOfCells, 0);
  AssignLarge<vtkIdType>(result.Partner, numberOfCells, 0);
  AssignLarge<unsigned char>(result.Origin, numberOfCells, 0);
  vtkSMPTools::For(0, numberOfBuckets,
    [&](vtkIdType first, vtkIdType last)
    {
      std::vector<vtkIdType> start, order;
      for (vtkIdType b = first; b < last; ++b)
      {
        // The bucket's faces by parent (a counting sort over its parents), then their cells
        // written in that order from the bucket's first cell and corner on.
        const vtkIdType base = b << BucketShift;
        start.assign((vtkIdType(1) << BucketShift) + 1, 0);
        auto next = [&](vtkIdType w)
        {
          for (vtkIdType cells = records[w++]; cells > 0; --cells)
          {
            w += 3 + cornersAt(w);
          }
          return w;
        };
        for (vtkIdType w = bucketWord[b]; w < bucketWord[b + 1]; w = next(w))
        {
          ++start[records[w + 1] - base + 1];
        }
        for (size_t k = 0; k + 1 < start.size(); ++k)
        {
          start[k + 1] += start[k];
        }
        order.resize(start.back());
        for (vtkIdType w = bucketWord[b]; w < bucketWord[b + 1]; w = next(w))
        {
          order[start[records[w + 1] - base]++] = w;
        }
        vtkIdType cell = bucketCell[b], corner = bucketCorner[b];
        for (const vtkIdType face : order)
        {
          vtkIdType w = face;
          for (vtkIdType cells = records[w++]; cells > 0; --cells, ++cell)
          {
            const vtkIdType count = cornersAt(w);
            offsets[cell] = corner;
            result.Parent[cell] = records[w];
            result.Partner[cell] = records[w + 1];
            result.Origin[cell] = static_cast<unsigned char>(records[w + 2] >> 32);
            std::copy_n(&records[w + 3], count, &connectivity[corner]);
            corner += count;
            w += 3 + count;
          }
        }
      }
    });
  offsets[numberOfCells] = bucketCorner[numberOfBuckets];
  result.Offsets = std::move(offsets);
  result.Connectivity = std::move(connectivity);
}

//------------------------------------------------------------------------------
void NumberNewPointsByFirstUse(vtkIdType numberOfPoints, QuadMesh& result)
{
  const vtkIdType count = static_cast<vtkIdType>(result.NewPoints.size());
  if (count == 0)
  {
    return;
  }
  LargeVector<vtkIdType> rank(count, -1);
  LargeVector<vtkIdType> byRank;
  byRank.reserve(count);
  const size_t corners = result.Connectivity.size();
  for (size_t k = 0; k < corners; ++k)
  {
    const vtkIdType id = result.Connectivity[k];
    if (id >= numberOfPoints)
    {
      vtkIdType& r = rank[id - numberOfPoints];
      if (r < 0)
      {
        r = static_cast<vtkIdType>(byRank.size());
        byRank.push_back(id - numberOfPoints);
      }
      result.Connectivity[k] = numberOfPoints + r;
    }
  }
  for (vtkIdType k = 0; k < count; ++k)
  {
    if (rank[k] < 0)
    {
      rank[k] = static_cast<vtkIdType>(byRank.size());
      byRank.push_back(k);
    }
  }
  std::vector<NewPoint> points(count);
  std::vector<unsigned char> hanging(result.Hanging.empty() ? 0 : count);
  for (vtkIdType r = 0; r < count; ++r)
  {
    points[r] = result.NewPoints[byRank[r]];
    if (!hanging.empty())
    {
      hanging[r] = result.Hanging[byRank[r]];
    }
  }
  result.NewPoints.swap(points);
  result.Hanging.swap(hanging);
}

} // namespace tritoquad
