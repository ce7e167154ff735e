#include "tqVTKSeams.h"

#include "vtkCellData.h"
#include "vtkDataSetAttributes.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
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
vtkSmartPointer<vtkPolyData> WithoutGhostCells(vtkPolyData* input, std::vector<vtkIdType>& kept)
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
  points->SetDataType(input->GetPoints()->GetDataType());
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
void AddGlobalPointIds(Communicator& comm, vtkPolyData* input, vtkIdType numberOfInputPoints,
  const QuadMesh& mesh, vtkPolyData* output)
{
  const vtkIdType numberOfPoints = output->GetNumberOfPoints();
  // The candidates: the ends of the piece's boundary edges, and the new points between two of
  // them (midpoints of seam edges among them).
  std::vector<unsigned char> boundary(numberOfInputPoints, 0);
  for (vtkIdType p : mesh.PieceBoundaryPoints)
  {
    boundary[p] = 1;
  }
  std::vector<vtkIdType> candidate(numberOfPoints, -1);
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
  // The input's global ids are kept for the input points.
  std::vector<vtkIdType> inputIds(numberOfPoints, -1);
  vtkDataArray* given = input->GetPointData()->GetGlobalIds();
  for (vtkIdType p = 0; given && p < numberOfInputPoints; ++p)
  {
    inputIds[p] = static_cast<vtkIdType>(given->GetTuple1(p));
  }
  std::vector<vtkIdType> globalIds;
  std::vector<unsigned char> owned;
  AssignGlobalPointIds(comm, keys, candidate, inputIds, globalIds, owned);

  vtkNew<vtkIdTypeArray> ids;
  ids->SetName(given && given->GetName() ? given->GetName() : "GlobalPointIds");
  ids->SetNumberOfValues(numberOfPoints);
  vtkNew<vtkUnsignedCharArray> ghosts;
  ghosts->SetName(vtkDataSetAttributes::GhostArrayName());
  ghosts->SetNumberOfValues(numberOfPoints);
  for (vtkIdType p = 0; p < numberOfPoints; ++p)
  {
    ids->SetValue(p, globalIds[p]);
    ghosts->SetValue(p, owned[p] ? 0 : vtkDataSetAttributes::DUPLICATEPOINT);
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
