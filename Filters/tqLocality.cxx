#include "tqLocality.h"

#include "tqMemory.h" // AssignLarge, ReserveLarge, Prefetch

#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace tritoquad
{
namespace
{
// Bits per axis of the Morton code: 2^30 cells in the points' bounding cube, so that on a surface
// of a few million triangles a cell holds a few triangles at most.
constexpr int BitsPerAxis = 10;
// Digits of the radix sort: three passes of 10 bits.
constexpr int DigitBits = 10;

// The bits of x (BitsPerAxis of them) spread to every third bit.
std::uint32_t Spread(std::uint32_t x)
{
  x &= 0x3FF;
  x = (x | (x << 16)) & 0x030000FF;
  x = (x | (x << 8)) & 0x0300F00F;
  x = (x | (x << 4)) & 0x030C30C3;
  x = (x | (x << 2)) & 0x09249249;
  return x;
}

// Each point's cell in the cube around the finite points (BitsPerAxis bits per axis; non-finite
// coordinates: the last cell), so that the triangles' codes read 6 bytes per corner, not 24.
void PointCells(const double* points, vtkIdType numberOfPoints, LargeVector<std::uint16_t>& cells)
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
  double extent = 0.0;
  for (int c = 0; c < 3; ++c)
  {
    lo[c] = lo[c] <= hi[c] ? lo[c] : 0.0;
    extent = std::max(extent, hi[c] - lo[c]);
  }
  constexpr double top = (1 << BitsPerAxis) - 1;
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

// The Morton code of each point's cell and of each triangle's centroid (from its corners' cells).
void MortonCodes(const TriangleMesh& mesh, LargeVector<std::uint32_t>& pointCode,
  LargeVector<std::uint32_t>& triangleCode)
{
  LargeVector<std::uint16_t> cells;
  PointCells(mesh.Points, mesh.NumberOfPoints, cells);
  auto code = [](std::uint32_t x, std::uint32_t y, std::uint32_t z)
  { return Spread(x) | (Spread(y) << 1) | (Spread(z) << 2); };
  ReserveLarge(pointCode, mesh.NumberOfPoints);
  pointCode.resize(mesh.NumberOfPoints);
  vtkSMPTools::For(0, mesh.NumberOfPoints,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType p = begin; p < end; ++p)
      {
        pointCode[p] = code(cells[3 * p], cells[3 * p + 1], cells[3 * p + 2]);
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
          centroid[c] = (std::uint32_t(cells[3 * tris[3 * t] + c]) +
                          cells[3 * tris[3 * t + 1] + c] + cells[3 * tris[3 * t + 2] + c]) /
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
  // Triangles and points along the curve.
  {
    LargeVector<std::uint32_t> pointCode, triangleCode;
    MortonCodes(mesh, pointCode, triangleCode);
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
  // the maps in the steps' order, which is near in memory); per parent, its face.
  const vtkIdType numberOfCells = result.GetNumberOfCells();
  LargeVector<vtkIdType> faceFirstCell, faceOfParent;
  ReserveLarge(faceFirstCell, numberOfCells + 1);
  AssignLarge<vtkIdType>(faceOfParent, n, -1);
  for (vtkIdType c = 0, previous = -1; c < numberOfCells; ++c)
  {
    if (c + PrefetchDistance < numberOfCells) // (written in the input's order: far apart)
    {
      Prefetch(&faceOfParent[inputTriangle[result.Parent[c + PrefetchDistance]]]);
    }
    const vtkIdType face = result.Parent[c];
    vtkIdType parent = inputTriangle[face];
    vtkIdType partner = result.Partner[c] < 0 ? -1 : inputTriangle[result.Partner[c]];
    if (partner >= 0 && partner < parent)
    {
      std::swap(parent, partner);
    }
    if (face != previous)
    {
      faceOfParent[parent] = static_cast<vtkIdType>(faceFirstCell.size());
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
  // Where each face goes: faces in the order of their parents (one read per face).
  LargeVector<vtkIdType> faceTo(numberOfFaces);
  IdBuffer offsets;
  offsets.reserve(numberOfCells + 1);
  offsets.push_back(0);
  for (vtkIdType parent = 0, cell = 0; parent < n; ++parent)
  {
    // (The faces are read in their parents' order: far apart. Two steps ahead where a face
    // starts, a step ahead its cells' offsets.)
    const vtkIdType farAhead =
      parent + 2 * PrefetchDistance < n ? faceOfParent[parent + 2 * PrefetchDistance] : -1;
    if (farAhead >= 0)
    {
      Prefetch(&faceFirstCell[farAhead]);
    }
    const vtkIdType ahead =
      parent + PrefetchDistance < n ? faceOfParent[parent + PrefetchDistance] : -1;
    if (ahead >= 0)
    {
      Prefetch(&faceTo[ahead]);
      Prefetch(&result.Offsets[faceFirstCell[ahead]]);
    }
    const vtkIdType f = faceOfParent[parent];
    if (f < 0)
    {
      continue;
    }
    faceTo[f] = cell;
    for (vtkIdType c = faceFirstCell[f]; c < faceFirstCell[f + 1]; ++c, ++cell)
    {
      offsets.push_back(offsets[cell] + result.Offsets[c + 1] - result.Offsets[c]);
    }
  }
  LargeVector<vtkIdType>().swap(faceOfParent);
  // The cells written there, read in the steps' order (writes far apart cost less than reads).
  const size_t numberOfCorners = result.Connectivity.size();
  IdBuffer connectivity;
  connectivity.reserve(numberOfCorners);
  for (size_t k = 0; k < numberOfCorners; ++k)
  {
    connectivity.push_back(0); // sized (the buffer has no resize)
  }
  LargeVector<vtkIdType> parents(numberOfCells), partners(numberOfCells);
  LargeVector<unsigned char> origins(numberOfCells);
  vtkSMPTools::For(0, numberOfFaces,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType f = begin; f < end; ++f)
      {
        // (Written in the parents' order: far apart. Two steps ahead the offsets, a step ahead
        // where the cells go.)
        if (f + 2 * PrefetchDistance < end)
        {
          Prefetch(&offsets[faceTo[f + 2 * PrefetchDistance]]);
        }
        if (f + PrefetchDistance < end)
        {
          const vtkIdType ahead = faceTo[f + PrefetchDistance];
          Prefetch(&connectivity[offsets[ahead]]);
          Prefetch(&parents[ahead]);
          Prefetch(&partners[ahead]);
          Prefetch(&origins[ahead]);
        }
        vtkIdType to = faceTo[f];
        for (vtkIdType c = faceFirstCell[f]; c < faceFirstCell[f + 1]; ++c, ++to)
        {
          std::copy(result.Connectivity.begin() + result.Offsets[c],
            result.Connectivity.begin() + result.Offsets[c + 1], &connectivity[offsets[to]]);
          parents[to] = result.Parent[c];
          partners[to] = result.Partner[c];
          origins[to] = result.Origin[c];
        }
      }
    });
  result.Offsets = std::move(offsets);
  result.Connectivity = std::move(connectivity);
  result.Parent.swap(parents);
  result.Partner.swap(partners);
  result.Origin.swap(origins);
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
