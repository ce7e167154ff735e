"""Command-line tool test: with no argument it converts the bundled sample; it converts one file
of each format it reads (.vtp .vtu .vtk .stl .obj .ply) and writes each output format.

Usage: /usr/bin/python3 TestCommandLine.py TRITOQUAD_EXE DATA_DIR
"""
import os
import subprocess
import sys
import tempfile

from vtkmodules.vtkFiltersCore import vtkAppendFilter
from vtkmodules.vtkIOGeometry import vtkOBJWriter, vtkSTLWriter
from vtkmodules.vtkIOLegacy import vtkPolyDataWriter
from vtkmodules.vtkIOPLY import vtkPLYWriter
from vtkmodules.vtkIOXML import (vtkXMLPolyDataReader, vtkXMLPolyDataWriter,
                                 vtkXMLUnstructuredGridWriter)

exe, data = sys.argv[1], sys.argv[2]
failures = 0
work = tempfile.mkdtemp()


def run(args, expect_in_output=()):
    global failures
    result = subprocess.run([exe, "--quiet"] + args, cwd=work, capture_output=True, text=True)
    ok = result.returncode == 0 and all(s in result.stdout for s in expect_in_output)
    print(("ok   " if ok else "FAIL ") + " ".join(args))
    if not ok:
        print(result.stdout, result.stderr)
        failures += 1
    return result.stdout


# The main job: no arguments.
summary = run([], ["input triangles:", "output quads:", "hanging nodes:         0"])
if not os.path.exists(os.path.join(work, "hemisphere_scattered_quads.vtp")):
    print("FAIL main job wrote no output")
    failures += 1

reader = vtkXMLPolyDataReader()
reader.SetFileName(os.path.join(data, "hemisphere_uniform.vtp"))
reader.Update()
mesh = reader.GetOutput()
grid = vtkAppendFilter()
grid.AddInputData(mesh)
grid.Update()
writers = {
    ".vtp": (vtkXMLPolyDataWriter(), mesh),
    ".vtu": (vtkXMLUnstructuredGridWriter(), grid.GetOutput()),
    ".vtk": (vtkPolyDataWriter(), mesh),
    ".stl": (vtkSTLWriter(), mesh),
    ".obj": (vtkOBJWriter(), mesh),
    ".ply": (vtkPLYWriter(), mesh),
}
outputs = [".vtp", ".vtk", ".ply", ".stl"]
for i, (ext, (writer, dataset)) in enumerate(sorted(writers.items())):
    path = os.path.join(work, "mesh" + ext)
    writer.SetFileName(path)
    writer.SetInputData(dataset)
    if ext in (".vtp", ".vtu"):
        # Inline binary, as the tool writes.
        writer.SetDataModeToBinary()
    writer.Write()
    out = os.path.join(work, "out_%s%s" % (ext[1:], outputs[i % len(outputs)]))
    text = run(["--AllQuadMode", "Conforming", "--FeatureAngle", "45", path, out],
               ["input triangles:       2456"])
    if not os.path.exists(out):
        print("FAIL no output", out)
        failures += 1

# Options named as the panel's; a bad value is refused.
run(["--PairingStrategy", "Greedy", "--AllQuadMode", "Keep Triangles", "--InteriorPoint",
     "Centroid", "--MinimumQuality", "0.3", "--RepairLeftovers", "0",
     os.path.join(data, "torus.vtp"), "torus_q.vtp"], ["input triangles:       2304"])
bad = subprocess.run([exe, "--AllQuadMode", "Nonsense"], cwd=work, capture_output=True)
if bad.returncode == 0:
    print("FAIL bad option accepted")
    failures += 1

print("command line: %d checks failed" % failures)
sys.exit(1 if failures else 0)
