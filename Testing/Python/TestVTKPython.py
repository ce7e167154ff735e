"""Plain VTK Python test (pvpython or /usr/bin/python3 with PYTHONPATH at the wrapped module):
use vtkTriangleToQuadFilter in a vtkmodules pipeline.

Usage: python3 TestVTKPython.py DATA_DIR
"""
import sys

from tritoquad import vtkTriangleToQuadFilter
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

reader = vtkXMLPolyDataReader()
reader.SetFileName(sys.argv[1] + "/hemisphere_uniform.vtp")
f = vtkTriangleToQuadFilter()
f.SetInputConnection(reader.GetOutputPort())
progress = []
f.AddObserver(vtkCommand.ProgressEvent, lambda obj, event: progress.append(obj.GetProgress()))
f.SetAllQuadMode(vtkTriangleToQuadFilter.CONFORMING)
f.Update()
out = f.GetOutput()
types = [out.GetCellType(i) for i in range(out.GetNumberOfCells())]
ok = len(types) > 0 and all(t == 9 for t in types)
ok = ok and progress == sorted(progress) and progress[-1] == 1.0
print("vtk python: %d quads, progress %s" % (len(types), progress))
sys.exit(0 if ok else 1)
