"""pvbatch under MPI: the filter runs on each rank's piece without crash or deadlock.

Usage: mpirun -np 2 pvbatch TestMPI.py PLUGIN_SO DATA_DIR WORK_DIR

The uniform hemisphere is split in two pieces (x < 0, x >= 0) written as a partitioned .pvtp
(inline binary: appended XML does not survive ParaView 5.11's readers on Debian bookworm, and
RedistributeDataSet ships data as appended XML too); each rank reads and converts its piece.
"""
import os
import sys

from paraview import servermanager
from paraview.simple import LoadPlugin, XMLPartitionedPolydataReader
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkFiltersCore import vtkThreshold
from vtkmodules.vtkFiltersGeometry import vtkGeometryFilter
from vtkmodules.vtkCommonCore import vtkDoubleArray
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLPolyDataWriter
from vtkmodules.vtkParallelCore import vtkMultiProcessController

plugin, data, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)
ranks = vtkMultiProcessController.GetGlobalController().GetNumberOfProcesses()

# Two pieces of the sample, split by the x of each cell's first point.
reader = vtkXMLPolyDataReader()
reader.SetFileName(os.path.join(data, "hemisphere_uniform.vtp"))
reader.Update()
mesh = reader.GetOutput()
side = vtkDoubleArray()
side.SetName("Side")
for c in range(mesh.GetNumberOfCells()):
    side.InsertNextValue(1.0 if mesh.GetPoint(mesh.GetCell(c).GetPointId(0))[0] >= 0 else 0.0)
mesh.GetCellData().AddArray(side)
counts = []
for piece, (low, high) in enumerate(((-0.5, 0.5), (0.5, 1.5))):
    threshold = vtkThreshold()
    threshold.SetInputData(mesh)
    threshold.SetInputArrayToProcess(0, 0, 0, 1, "Side")
    threshold.SetLowerThreshold(low)
    threshold.SetUpperThreshold(high)
    surface = vtkGeometryFilter()
    surface.SetInputConnection(threshold.GetOutputPort())
    surface.Update()
    writer = vtkXMLPolyDataWriter()
    writer.SetInputData(surface.GetOutput())
    writer.SetDataModeToBinary()
    writer.SetFileName(os.path.join(work, "piece%d.vtp" % piece))
    writer.Write()
    counts.append(surface.GetOutput().GetNumberOfCells())
with open(os.path.join(work, "hemisphere.pvtp"), "w") as f:
    f.write('<?xml version="1.0"?>\n<VTKFile type="PPolyData" version="0.1" '
            'byte_order="LittleEndian" header_type="UInt32">\n <PPolyData GhostLevel="0">\n'
            '  <PPoints><PDataArray type="Float64" NumberOfComponents="3"/></PPoints>\n'
            '  <Piece Source="piece0.vtp"/>\n  <Piece Source="piece1.vtp"/>\n'
            ' </PPolyData>\n</VTKFile>\n')

LoadPlugin(plugin, ns=globals())
pieces = XMLPartitionedPolydataReader(FileName=[os.path.join(work, "hemisphere.pvtp")])
quads = TrianglesToQuads(Input=pieces)  # noqa: F821 (defined by LoadPlugin)
quads.UpdatePipeline()
info = quads.GetDataInformation()
print("ranks %d, input pieces %s triangles: output %d cells, %d points (input %d points)"
      % (ranks, counts, info.GetNumberOfCells(), info.GetNumberOfPoints(),
         mesh.GetNumberOfPoints()))
# Each rank converts its own piece: every output cell is a quad (a piece's leftovers are divided,
# and its cut edges are boundary edges there), so the total is at least half the triangles.
if ranks < 2 or info.GetNumberOfCells() < sum(counts) // 2:
    raise RuntimeError("unexpected output under MPI")
