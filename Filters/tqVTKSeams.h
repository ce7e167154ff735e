/**
 * @file tqVTKSeams.h
 * @brief The VTK face of the distributed conversion (tqSeams.h): the seams' collective calls over
 * a vtkMultiProcessController, and the output's global point ids and ghost marks.
 */
#ifndef tqVTKSeams_h
#define tqVTKSeams_h

#include "tqConvert.h"  // for QuadMesh
#include "tqMemory.h"   // for LargeVector
#include "tqSeams.h"    // for Communicator
#include "tqVTKInput.h" // for InputTriangles

#include "vtkSmartPointer.h" // for the returned piece

class vtkMultiProcessController;
class vtkPolyData;

namespace tritoquad
{

/// Communicator over a vtkMultiProcessController (MPI under pvbatch and pvserver).
class VTKCommunicator : public Communicator
{
public:
  explicit VTKCommunicator(vtkMultiProcessController* controller)
    : Controller(controller)
  {
  }
  int GetRank() const override;
  int GetSize() const override;
  void AllGather(const std::vector<std::int64_t>& mine, std::vector<std::int64_t>& all,
    std::vector<std::int64_t>& counts) override;
  void AllSum(std::vector<std::int64_t>& values) override;

private:
  vtkMultiProcessController* Controller;
};

/**
 * The cells of input that are not ghost cells (vtkGhostType DUPLICATECELL or HIDDENCELL), with
 * their points and data, and in kept the input id of each (empty and input returned as it is when
 * it has no ghost cell). Ghost cells belong to another piece: the rank that owns them converts
 * them.
 */
vtkSmartPointer<vtkPolyData> WithoutGhostCells(vtkPolyData* input, LargeVector<vtkIdType>& kept);

/**
 * Collective: hands each triangle with a destination (per triangle of triangles, the collected
 * input; QuadMesh::EarDestinations) to that rank, and takes those handed to this one. Returns the
 * new piece: input's cells but those handed away, in their order, the triangles received after
 * its polygons (their points merged with the piece's by exact coordinates, their point and cell
 * data as the sending rank had them). Points that only handed-away cells used are dropped.
 * boundaryPoints: the piece's boundary points (QuadMesh::PieceBoundaryPoints), the only ones an
 * arrival can share. originId, originRank: per cell of input, the input id and rank it stands for;
 * rewritten for the new piece's cells.
 */
vtkSmartPointer<vtkPolyData> MoveSeamEars(vtkMultiProcessController* controller, vtkPolyData* input,
  const InputTriangles& triangles, const std::vector<int>& destination,
  const std::vector<vtkIdType>& boundaryPoints, LargeVector<vtkIdType>& originId,
  LargeVector<int>& originRank);

/**
 * The output's vtkOriginalCellIds and vtkPairedCellIds, given as cells of the piece, rewritten
 * as the input cells they stand for (originId); with originRank, the ranks whose inputs those
 * are added as vtkOriginalProcessIds and vtkPairedProcessIds (-1 where the id is).
 */
void RestoreInputCellIds(
  const LargeVector<vtkIdType>& originId, const LargeVector<int>* originRank, vtkPolyData* output);

/**
 * Collective: the output's global point ids (the input's, when it has them, for the input points;
 * assigned for the others: AssignGlobalPointIds) and ghost marks (vtkGhostType DUPLICATEPOINT on
 * the points that a lower rank holds too), so that the pieces merge without cracks.
 * numberOfInputPoints: the input points, which come first in output.
 */
void AddGlobalPointIds(Communicator& comm, vtkPolyData* input, vtkIdType numberOfInputPoints,
  const QuadMesh& mesh, vtkPolyData* output);

/// The distributed summary in output's field data: SeamEdges (this piece's), SeamSplits (seam
/// edges split to even the parity across seams).
void AddSeamSummary(const QuadMesh& mesh, vtkPolyData* output);

} // namespace tritoquad

#endif
