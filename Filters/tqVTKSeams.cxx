#include "tqVTKSeams.h"

#include "tqMemory.h"    // LargeVector
#include "tqVTKOutput.h" // AllocateTuples

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDataSetAttributes.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkIntArray.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPTools.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <array>
#include <map>
#include <utility>

namespace tritoquad
{

//------------------------------------------------------------------------------
int VTKCommunicator::GetRank() const
{
  return this->Controller->GetLocalProcessId();
}

//------------------------------------------------------------------------------
int VTKCommunicator::GetSize() const
{
  return this->Controller->GetNumberOfProcesses();
}

//------------------------------------------------------------------------------
void VTKCommunicator::AllGather(const std::vector<std::int64_t>& mine,
  std::vector<std::int64_t>& all, std::vector<std::int64_t>& counts)
{
  const int size = this->GetSize();
  const vtkIdType length = static_cast<vtkIdType>(mine.size());
  std::vector<vtkIdType> lengths(size), offsets(size);
  this->Controller->AllGather(&length, lengths.data(), 1);
  vtkIdType total = 0;
  counts.resize(size);
  for (int r = 0; r < size; ++r)
  {
    offsets[r] = total;
    total += lengths[r];
    counts[r] = lengths[r];
  }
  all.resize(total);
  // (A dummy element keeps the buffers valid when every rank gives nothing.)
  std::vector<long long> send(mine.begin(), mine.end()), receive(std::max<vtkIdType>(total, 1));
  send.push_back(0);
  this->Controller->AllGatherV(send.data(), receive.data(), length, lengths.data(), offsets.data());
  std::copy(receive.begin(), receive.begin() + total, all.begin());
}

//------------------------------------------------------------------------------
void VTKCommunicator::AllSum(std::vector<std::int64_t>& values)
{
  std::vector<long long> send(values.begin(), values.end()), sum(values.size() + 1, 0);
  send.push_back(0);
  this->Controller->AllReduce(
    send.data(), sum.data(), static_cast<vtkIdType>(values.size()), vtkCommunicator::SUM_OP);
  std::copy(sum.begin(), sum.begin() + values.size(), values.begin());
}

//------------------------------------------------------------------------------
vtkSmartPointer<vtkPolyData> WithoutGhostCells(vtkPolyData* input, LargeVector<vtkIdType>& kept)
{
  kept.clear();
  vtkUnsignedCharArray* ghosts = input->GetCellGhostArray();
  const unsigned char other =
    vtkDataSetAttributes::DUPLICATECELL | vtkDataSetAttributes::HIDDENCELL;
  bool any = false;
  for (vtkIdType c = 0; ghosts && c < ghosts->GetNumberOfValues() && !any; ++c)
  {
    any = (ghosts->GetValue(c) & other) != 0;
  }
  if (!any)
  {
    return input;
  }
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    if ((ghosts->GetValue(c) & other) == 0)
    {
      ids->InsertNextId(c);
      kept.push_back(c);
    }
  }
  vtkNew<vtkPolyData> piece;
  vtkNew<vtkPoints> points;
  points->SetDataType(input->GetPoints() ? input->GetPoints()->GetDataType() : VTK_FLOAT);
  piece->SetPoints(points);
  piece->AllocateCopy(input);
  piece->GetPointData()->CopyAllocate(input->GetPointData());
  piece->GetCellData()->CopyAllocate(input->GetCellData());
  piece->CopyCells(input, ids);
  piece->GetCellData()->RemoveArray(vtkDataSetAttributes::GhostArrayName());
  piece->GetPointData()->RemoveArray(vtkDataSetAttributes::GhostArrayName());
  return piece;
}

//------------------------------------------------------------------------------
namespace
{
// visit(cell id, size, point ids) for each cell of cells (one of a polydata's four cell arrays,
// whose first cell has id firstCellId), straight from its offsets and connectivity.
template <typename Visit>
void ForEachCell(vtkCellArray* cells, vtkIdType firstCellId, Visit&& visit)
{
  std::vector<vtkIdType> ids;
  auto walk = [&](auto* offsets, auto* connectivity)
  {
    const auto* offset = offsets->GetPointer(0);
    const auto* point = connectivity->GetPointer(0);
    const vtkIdType n = std::max<vtkIdType>(offsets->GetNumberOfValues() - 1, 0);
    for (vtkIdType c = 0; c < n; ++c)
    {
      ids.assign(point + offset[c], point + offset[c + 1]);
      visit(firstCellId + c, static_cast<vtkIdType>(ids.size()), ids.data());
    }
  };
  if (cells->IsStorage64Bit())
  {
    walk(cells->GetOffsetsArray64(), cells->GetConnectivityArray64());
  }
  else
  {
    walk(cells->GetOffsetsArray32(), cells->GetConnectivityArray32());
  }
}

// A cell array written straight into offsets and connectivity of their final size (on this kind
// of machine the page faults of growing buffers cost more than the copy itself).
struct CellArrayBuilder
{
  CellArrayBuilder(vtkIdType cells, vtkIdType connectivity)
  {
    AllocateTuples(this->Offsets, cells + 1);
    AllocateTuples(this->Connectivity, connectivity);
    this->Offset = this->Offsets->GetPointer(0);
    *this->Offset = 0;
    this->Next = this->Connectivity->GetPointer(0);
  }
  void Add(vtkIdType size, const vtkIdType* ids)
  {
    this->Next = std::copy(ids, ids + size, this->Next);
    this->Offset[1] = this->Offset[0] + size;
    ++this->Offset;
  }
  vtkSmartPointer<vtkCellArray> Make() const
  {
    vtkNew<vtkCellArray> cells;
    cells->SetData(this->Offsets, this->Connectivity);
    return cells;
  }
  vtkNew<vtkIdTypeArray> Offsets, Connectivity;
  vtkIdType* Offset;
  vtkIdType* Next;
};

// The cells of from, their points renumbered by map, into to, but those for which skip(cell id)
// holds; visit(cell id) for each cell copied.
template <typename Skip, typename Visit>
void CopyCellArray(vtkCellArray* from, vtkIdType firstCellId, const std::vector<vtkIdType>& map,
  CellArrayBuilder& to, Skip&& skip, Visit&& visit)
{
  std::vector<vtkIdType> ids;
  ForEachCell(from, firstCellId,
    [&](vtkIdType c, vtkIdType size, const vtkIdType* points)
    {
      if (!skip(c))
      {
        ids.resize(size);
        for (vtkIdType k = 0; k < size; ++k)
        {
          ids[k] = map[points[k]];
        }
        to.Add(size, ids.data());
        visit(c);
      }
    });
}

const char* const DestinationName = "TriToQuadDestination";
const char* const OriginIdName = "TriToQuadOriginId";
const char* const OriginRankName = "TriToQuadOriginRank";
} // namespace

//------------------------------------------------------------------------------
vtkSmartPointer<vtkPolyData> MoveSeamEars(vtkMultiProcessController* controller, vtkPolyData* input,
  const InputTriangles& triangles, const std::vector<int>& destination,
  const std::vector<vtkIdType>& boundaryPoints, LargeVector<vtkIdType>& originId,
  LargeVector<int>& originRank)
{
  const int rank = controller->GetLocalProcessId();
  const vtkIdType numberOfCells = input->GetNumberOfCells();
  // 1. What this rank hands away: whole triangle cells (not the triangles of a strip).
  std::vector<int> handed(numberOfCells, -1);
  vtkNew<vtkIdList> away;
  for (size_t t = 0; t < destination.size(); ++t)
  {
    const vtkIdType c = triangles.CellOf(static_cast<vtkIdType>(t));
    if (destination[t] >= 0 && destination[t] != rank && input->GetCellType(c) == VTK_TRIANGLE)
    {
      handed[c] = destination[t];
      away->InsertNextId(c);
    }
  }
  // 2. Every rank's handed cells, with their points and data, their destination and origin.
  vtkNew<vtkPolyData> parcel;
  {
    vtkNew<vtkPoints> points;
    points->SetDataType(input->GetPoints() ? input->GetPoints()->GetDataType() : VTK_FLOAT);
    parcel->SetPoints(points);
    parcel->AllocateEstimate(away->GetNumberOfIds(), 3);
    parcel->GetPointData()->CopyAllocate(input->GetPointData());
    parcel->GetCellData()->CopyAllocate(input->GetCellData());
    if (away->GetNumberOfIds() > 0)
    {
      parcel->CopyCells(input, away);
    }
    vtkNew<vtkIntArray> to, fromRank;
    vtkNew<vtkIdTypeArray> fromId;
    to->SetName(DestinationName);
    fromRank->SetName(OriginRankName);
    fromId->SetName(OriginIdName);
    for (vtkIdType k = 0; k < away->GetNumberOfIds(); ++k)
    {
      const vtkIdType c = away->GetId(k);
      to->InsertNextValue(handed[c]);
      fromId->InsertNextValue(originId[c]);
      fromRank->InsertNextValue(originRank[c]);
    }
    parcel->GetCellData()->AddArray(to);
    parcel->GetCellData()->AddArray(fromId);
    parcel->GetCellData()->AddArray(fromRank);
  }
  std::vector<vtkSmartPointer<vtkDataObject>> parcels;
  controller->AllGather(parcel, parcels);

  // 3. The triangles handed to this rank, and their points: those the piece has (same
  // coordinates, bit for bit) or new ones.
  struct Arrival
  {
    vtkPolyData* From;
    vtkIdType Cell;
  };
  std::vector<Arrival> arrivals;
  std::map<std::array<std::int64_t, 3>, vtkIdType> arrivingPoints; // key -> point id here
  for (size_t r = 0; r < parcels.size(); ++r)
  {
    vtkPolyData* from = vtkPolyData::SafeDownCast(parcels[r]);
    vtkDataArray* to = from ? from->GetCellData()->GetArray(DestinationName) : nullptr;
    for (vtkIdType c = 0; to && static_cast<int>(r) != rank && c < from->GetNumberOfCells(); ++c)
    {
      if (static_cast<int>(to->GetTuple1(c)) != rank)
      {
        continue;
      }
      arrivals.push_back({ from, c });
      vtkIdType size;
      const vtkIdType* points;
      from->GetCellPoints(c, size, points);
      for (vtkIdType k = 0; k < size; ++k)
      {
        double x[3];
        from->GetPoint(points[k], x);
        std::array<std::int64_t, 3> key;
        PointKey(x, key.data());
        arrivingPoints.emplace(key, -1);
      }
    }
  }
  if (away->GetNumberOfIds() == 0 && arrivals.empty())
  {
    return input;
  }

  // 4. The points: the piece's, but those only handed-away cells used, then the new ones. Which
  // cells use which points: from the cell arrays themselves (cells of polydata are numbered
  // verts, lines, polys, strips).
  const vtkIdType numberOfPoints = input->GetNumberOfPoints();
  std::vector<unsigned char> use(numberOfPoints, 0); // 1: by a kept cell, 2: handed only
  {
    auto mark = [&](vtkCellArray* cells, vtkIdType firstCellId, int pass)
    {
      ForEachCell(cells, firstCellId,
        [&](vtkIdType c, vtkIdType size, const vtkIdType* ids)
        {
          for (vtkIdType k = 0; k < size && (handed[c] < 0) == (pass == 1); ++k)
          {
            use[ids[k]] = use[ids[k]] == 0 ? static_cast<unsigned char>(pass) : use[ids[k]];
          }
        });
    };
    for (int pass = 1; pass <= 2; ++pass)
    {
      vtkIdType first = 0;
      for (vtkCellArray* cells :
        { input->GetVerts(), input->GetLines(), input->GetPolys(), input->GetStrips() })
      {
        mark(cells, first, pass);
        first += cells->GetNumberOfCells();
      }
    }
  }
  vtkNew<vtkIdList> keptPoints;
  std::vector<vtkIdType> map(numberOfPoints, -1);
  for (vtkIdType p = 0; p < numberOfPoints; ++p)
  {
    if (use[p] != 2)
    {
      map[p] = keptPoints->GetNumberOfIds();
      keptPoints->InsertNextId(p);
    }
  }
  // The arriving corners that this piece has: on its boundary, where the seams are.
  for (vtkIdType p : boundaryPoints)
  {
    double x[3];
    input->GetPoint(p, x);
    std::array<std::int64_t, 3> key;
    PointKey(x, key.data());
    auto found = arrivingPoints.find(key);
    if (found != arrivingPoints.end() && found->second < 0 && map[p] >= 0)
    {
      found->second = map[p];
    }
  }
  vtkNew<vtkPolyData> piece;
  vtkNew<vtkPoints> points;
  points->SetDataType(input->GetPoints() ? input->GetPoints()->GetDataType() : VTK_FLOAT);
  points->SetNumberOfPoints(keptPoints->GetNumberOfIds());
  input->GetPoints()->GetData()->GetTuples(keptPoints, points->GetData());
  piece->SetPoints(points);
  vtkPointData* pd = piece->GetPointData();
  pd->CopyAllocate(input->GetPointData(), numberOfPoints);
  pd->CopyData(input->GetPointData(), keptPoints, vtkIdType(0));
  // A tuple of a sender's data, array by array (by name; zeros where the sender lacks one).
  auto copyTuple =
    [](vtkDataSetAttributes* from, vtkIdType fromId, vtkDataSetAttributes* to, vtkIdType toId)
  {
    for (int i = 0; i < to->GetNumberOfArrays(); ++i)
    {
      vtkAbstractArray* target = to->GetAbstractArray(i);
      vtkAbstractArray* source =
        target->GetName() ? from->GetAbstractArray(target->GetName()) : nullptr;
      if (source && source->GetNumberOfComponents() == target->GetNumberOfComponents() &&
        source->GetDataType() == target->GetDataType())
      {
        target->InsertTuple(toId, fromId, source);
      }
      else if (auto* numbers = vtkDataArray::SafeDownCast(target))
      {
        numbers->InsertTuple(toId, std::vector<double>(numbers->GetNumberOfComponents()).data());
      }
    }
  };

  // 5. The cells, in polydata's order (verts, lines, polys, strips), the arrivals after the
  // piece's polygons; their data and origins.
  vtkNew<vtkIdList> keptCells;
  LargeVector<vtkIdType> newOriginId;
  LargeVector<int> newOriginRank;
  auto keep = [&](vtkIdType c)
  {
    keptCells->InsertNextId(c);
    newOriginId.push_back(originId[c]);
    newOriginRank.push_back(originRank[c]);
  };
  auto isHanded = [&](vtkIdType c) { return handed[c] >= 0; };
  auto never = [](vtkIdType) { return false; };
  auto sameSize = [](vtkCellArray* cells)
  { return CellArrayBuilder(cells->GetNumberOfCells(), cells->GetNumberOfConnectivityIds()); };
  CellArrayBuilder verts = sameSize(input->GetVerts()), lines = sameSize(input->GetLines()),
                   strips = sameSize(input->GetStrips());
  vtkIdType first = 0;
  CopyCellArray(input->GetVerts(), first, map, verts, never, keep);
  first += input->GetNumberOfVerts();
  CopyCellArray(input->GetLines(), first, map, lines, never, keep);
  first += input->GetNumberOfLines();
  // (Every cell handed away or arriving is a triangle.)
  const vtkIdType moved = static_cast<vtkIdType>(arrivals.size()) - away->GetNumberOfIds();
  CellArrayBuilder polys(input->GetPolys()->GetNumberOfCells() + moved,
    input->GetPolys()->GetNumberOfConnectivityIds() + 3 * moved);
  CopyCellArray(input->GetPolys(), first, map, polys, isHanded, keep);
  const vtkIdType arrivalsStart = keptCells->GetNumberOfIds();
  for (const Arrival& a : arrivals)
  {
    vtkIdType size;
    const vtkIdType* ids;
    a.From->GetCellPoints(a.Cell, size, ids);
    vtkIdType corners[3];
    for (vtkIdType k = 0; k < 3; ++k)
    {
      double x[3];
      a.From->GetPoint(ids[k], x);
      std::array<std::int64_t, 3> key;
      PointKey(x, key.data());
      vtkIdType& p = arrivingPoints[key];
      if (p < 0)
      {
        p = points->InsertNextPoint(x);
        copyTuple(a.From->GetPointData(), ids[k], pd, p);
      }
      corners[k] = p;
    }
    polys.Add(3, corners);
    newOriginId.push_back(
      static_cast<vtkIdType>(a.From->GetCellData()->GetArray(OriginIdName)->GetTuple1(a.Cell)));
    newOriginRank.push_back(
      static_cast<int>(a.From->GetCellData()->GetArray(OriginRankName)->GetTuple1(a.Cell)));
  }
  first += input->GetNumberOfPolys();
  vtkNew<vtkIdList> laterCells; // the strips, after the arrivals
  CopyCellArray(input->GetStrips(), first, map, strips, never,
    [&](vtkIdType c)
    {
      laterCells->InsertNextId(c);
      newOriginId.push_back(originId[c]);
      newOriginRank.push_back(originRank[c]);
    });
  vtkCellData* cd = piece->GetCellData();
  cd->CopyAllocate(input->GetCellData(), static_cast<vtkIdType>(newOriginId.size()));
  cd->CopyData(input->GetCellData(), keptCells, vtkIdType(0));
  for (size_t k = 0; k < arrivals.size(); ++k)
  {
    copyTuple(arrivals[k].From->GetCellData(), arrivals[k].Cell, cd,
      arrivalsStart + static_cast<vtkIdType>(k));
  }
  cd->CopyData(
    input->GetCellData(), laterCells, arrivalsStart + static_cast<vtkIdType>(arrivals.size()));
  piece->SetVerts(verts.Make());
  piece->SetLines(lines.Make());
  piece->SetPolys(polys.Make());
  piece->SetStrips(strips.Make());
  originId.swap(newOriginId);
  originRank.swap(newOriginRank);
  return piece;
}

//------------------------------------------------------------------------------
void RestoreInputCellIds(
  const LargeVector<vtkIdType>& originId, const LargeVector<int>* originRank, vtkPolyData* output)
{
  const std::pair<const char*, const char*> names[] = {
    { "vtkOriginalCellIds", "vtkOriginalProcessIds" }, { "vtkPairedCellIds", "vtkPairedProcessIds" }
  };
  for (const auto& name : names)
  {
    // (AddOutputCells makes both arrays vtkIdTypeArray; read through their pointers, not the
    // virtual tuple interface, which cost as much as writing the cells.)
    vtkIdTypeArray* ids =
      vtkIdTypeArray::SafeDownCast(output->GetCellData()->GetAbstractArray(name.first));
    if (!ids)
    {
      continue;
    }
    const vtkIdType n = ids->GetNumberOfValues();
    vtkIdType* id = ids->GetPointer(0);
    vtkNew<vtkIntArray> ranks;
    ranks->SetName(name.second);
    AllocateTuples(ranks, originRank ? n : 0);
    int* rank = ranks->GetPointer(0);
    vtkSMPTools::For(0, n,
      [&](vtkIdType begin, vtkIdType end)
      {
        for (vtkIdType c = begin; c < end; ++c)
        {
          const vtkIdType v = id[c];
          id[c] = v >= 0 ? originId[v] : v;
          if (originRank)
          {
            rank[c] = v >= 0 ? (*originRank)[v] : -1;
          }
        }
      });
    ids->Modified();
    if (originRank)
    {
      output->GetCellData()->AddArray(ranks);
    }
  }
}

//------------------------------------------------------------------------------
void AddGlobalPointIds(Communicator& comm, vtkPolyData* input, vtkIdType numberOfInputPoints,
  const QuadMesh& mesh, vtkPolyData* output)
{
  const vtkIdType numberOfPoints = output->GetNumberOfPoints();
  // The candidates: the ends of the piece's boundary edges, and the new points between two of
  // them (midpoints of seam edges among them).
  LargeVector<unsigned char> boundary(numberOfInputPoints, 0);
  for (vtkIdType p : mesh.PieceBoundaryPoints)
  {
    boundary[p] = 1;
  }
  LargeVector<vtkIdType> candidate(numberOfPoints, -1);
  std::vector<std::int64_t> keys;
  auto addCandidate = [&](vtkIdType p)
  {
    double x[3];
    output->GetPoint(p, x);
    std::int64_t key[3];
    PointKey(x, key);
    candidate[p] = static_cast<vtkIdType>(keys.size() / 3);
    keys.insert(keys.end(), key, key + 3);
  };
  for (vtkIdType p = 0; p < numberOfInputPoints; ++p)
  {
    if (boundary[p])
    {
      addCandidate(p);
    }
  }
  for (size_t k = 0; k < mesh.NewPoints.size(); ++k)
  {
    const NewPoint& np = mesh.NewPoints[k];
    if (np.NumberOfIds == 2 && boundary[np.Ids[0]] && boundary[np.Ids[1]])
    {
      addCandidate(numberOfInputPoints + static_cast<vtkIdType>(k));
    }
  }
  // The input's global ids are kept for the input points (read without a virtual call per
  // point where they are ids, as the pieces ParaView writes and redistributes hold them).
  LargeVector<vtkIdType> inputIds(numberOfPoints, -1);
  vtkDataArray* given = input->GetPointData()->GetGlobalIds();
  if (auto* givenIds = vtkIdTypeArray::SafeDownCast(given))
  {
    std::copy(
      givenIds->GetPointer(0), givenIds->GetPointer(0) + numberOfInputPoints, inputIds.begin());
  }
  else
  {
    for (vtkIdType p = 0; given && p < numberOfInputPoints; ++p)
    {
      inputIds[p] = static_cast<vtkIdType>(given->GetTuple1(p));
    }
  }
  LargeVector<vtkIdType> globalIds;
  LargeVector<unsigned char> owned;
  AssignGlobalPointIds(comm, keys, candidate, inputIds, globalIds, owned);

  vtkNew<vtkIdTypeArray> ids;
  ids->SetName(given && given->GetName() ? given->GetName() : "GlobalPointIds");
  AllocateTuples(ids, numberOfPoints);
  std::copy(globalIds.begin(), globalIds.end(), ids->GetPointer(0));
  vtkNew<vtkUnsignedCharArray> ghosts;
  ghosts->SetName(vtkDataSetAttributes::GhostArrayName());
  AllocateTuples(ghosts, numberOfPoints);
  unsigned char* ghost = ghosts->GetPointer(0);
  for (vtkIdType p = 0; p < numberOfPoints; ++p)
  {
    ghost[p] = owned[p] ? 0 : vtkDataSetAttributes::DUPLICATEPOINT;
  }
  vtkPointData* pd = output->GetPointData();
  pd->RemoveArray(ids->GetName());
  pd->RemoveArray(vtkDataSetAttributes::GhostArrayName());
  pd->SetGlobalIds(ids);
  pd->AddArray(ghosts);
}

//------------------------------------------------------------------------------
void AddSeamSummary(const QuadMesh& mesh, vtkPolyData* output)
{
  for (const auto& figure : { std::make_pair("SeamEdges", mesh.NumberOfSeamEdges),
         std::make_pair("SeamSplits", mesh.NumberOfSeamSplits) })
  {
    vtkNew<vtkIdTypeArray> value;
    value->SetName(figure.first);
    value->InsertNextValue(figure.second);
    output->GetFieldData()->AddArray(value);
  }
}

} // namespace tritoquad
