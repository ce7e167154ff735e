"""Partitioned .pvtp files for the MPI tests and benchmarks: piece k holds the cells of one list
(with the points they use and their point and cell data), one inline-binary .vtp per piece."""
import os

from vtkmodules.vtkCommonCore import vtkIdList, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

XML_TYPES = {10: "Float32", 11: "Float64", 12: "Int64", 16: "Int64", 6: "Int32"}


def _header(data, tag):
    lines = []
    for i in range(data.GetNumberOfArrays()):
        array = data.GetArray(i)
        if array is not None and array.GetName():
            lines.append('   <PDataArray type="%s" Name="%s" NumberOfComponents="%d"/>\n'
                         % (XML_TYPES.get(array.GetDataType(), "Float64"), array.GetName(),
                            array.GetNumberOfComponents()))
    return "  <%s>\n%s  </%s>\n" % (tag, "".join(lines), tag) if lines else ""


def write_pieces(mesh, pieces, work, name):
    """pieces: one list of cell ids per piece (in increasing order); returns the .pvtp path."""
    sources = []
    for k, cells in enumerate(pieces):
        ids = vtkIdList()
        ids.SetNumberOfIds(len(cells))
        for i, c in enumerate(cells):
            ids.SetId(i, int(c))
        piece = vtkPolyData()
        points = vtkPoints()
        points.SetDataType(mesh.GetPoints().GetDataType())
        piece.SetPoints(points)
        piece.AllocateCopy(mesh)
        piece.GetPointData().CopyAllocate(mesh.GetPointData())
        piece.GetCellData().CopyAllocate(mesh.GetCellData())
        piece.CopyCells(mesh, ids)
        writer = vtkXMLPolyDataWriter()
        writer.SetInputData(piece)
        writer.SetDataModeToBinary()
        source = "%s_%d.vtp" % (name, k)
        writer.SetFileName(os.path.join(work, source))
        writer.Write()
        sources.append(source)
    path = os.path.join(work, name + ".pvtp")
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="PPolyData" version="0.1" '
                'byte_order="LittleEndian" header_type="UInt64">\n <PPolyData GhostLevel="0">\n')
        f.write(_header(mesh.GetPointData(), "PPointData"))
        f.write(_header(mesh.GetCellData(), "PCellData"))
        f.write('  <PPoints><PDataArray type="%s" NumberOfComponents="3"/></PPoints>\n'
                % XML_TYPES.get(mesh.GetPoints().GetDataType(), "Float64"))
        for source in sources:
            f.write('  <Piece Source="%s"/>\n' % source)
        f.write(' </PPolyData>\n</VTKFile>\n')
    return path
