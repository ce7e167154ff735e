/**
 * @file tqVTKOutput.h
 * @brief The VTK face, output side: the method's result (tqConvert.h's QuadMesh) as vtkPolyData.
 *
 * Points: the input's, with their ids, then the new points, with point data copied and
 * interpolated (vtkPointData::InterpolatePoint with the new points' weights) and the HangingNode
 * array. Cells: the input's vertices and lines, then the converted surface, then the input's other
 * polygons; each copies the cell data of its parent input cell and gets vtkOriginalCellIds,
 * vtkPairedCellIds and TriToQuadOrigin. Field data: the input's, the summary counts, and the
 * steps' wall times (TriToQuadStageSeconds).
 */
#ifndef tqVTKOutput_h
#define tqVTKOutput_h

#include "tqConvert.h"  // for QuadMesh
#include "tqVTKInput.h" // for InputTriangles

#include "vtkType.h" // for vtkIdType

#include <vector> // for the step timings

class vtkDataArray;
class vtkPolyData;

namespace tritoquad
{

/// Gives `array` (one of VTK's arrays of structures) room for `tuples` tuples of its components,
/// from tqMemory.h's AllocateLarge (in huge pages; the array frees it with FreeLarge), for values
/// about to be written in full: VTK's own allocation sits in 4 KiB pages, which on the machines we
/// measure on trap on their first write.
void AllocateTuples(vtkDataArray* array, vtkIdType tuples);

/// Output points and point data; coords: the input's coordinates as doubles; precision:
/// vtkAlgorithm::DesiredOutputPrecision.
void AddOutputPoints(vtkPolyData* input, const double* coords, const QuadMesh& mesh, int precision,
  vtkPolyData* output);

/// Output quads with a new or moved point that are valid in double precision but not once their
/// points are stored in the output's single precision (FaceScore below 0; tqGeometry.h): input
/// triangles smaller than the rounding of their coordinates. 0 when the output is double.
vtkIdType CountQuadsSpoiledByRounding(
  const QuadMesh& mesh, vtkIdType numberOfInputPoints, vtkPolyData* output);

struct OutputCellCounts
{
  vtkIdType Quads = 0, KeptTriangles = 0, PassedThrough = 0;
};

/// Output cells and cell data. The mesh's cell arrays are handed over to VTK (mesh's are empty
/// afterwards).
OutputCellCounts AddOutputCells(
  vtkPolyData* input, const InputTriangles& triangles, QuadMesh& mesh, vtkPolyData* output);

/// The summary in field data (after the input's field data).
void AddSummary(vtkPolyData* input, vtkIdType numberOfTriangles, const QuadMesh& mesh,
  const OutputCellCounts& counts, vtkPolyData* output);

/// TriToQuadStageSeconds: one tuple, a component per step, named after it (input, topology,
/// candidates, pairing, repair, stage2, smoothing, locality, points, cells, summary).
void AddStageSeconds(const std::vector<double>& seconds, vtkPolyData* output);

} // namespace tritoquad

#endif
