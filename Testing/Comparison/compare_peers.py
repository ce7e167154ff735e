#!/usr/bin/env python3
"""Triangles To Quads against Gmsh, Blender and MeshLab on the same meshes.

  /usr/bin/python3 Testing/Comparison/compare_peers.py BUILD_DIR [DATA_DIR]

Needs the Debian packages python3-gmsh, blender and meshlab (those that are missing are skipped).
For each mesh (the paper's three samples and a planar Delaunay mesh of 10 thousand triangles) it
prints one row per tool and mode: quads, triangles left, quads per input triangle, minimum and mean
quad quality (Gmsh's eta, computed the same way on every output) and the time of the conversion
call alone (no file reading or writing).
"""
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

build = sys.argv[1]
data = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(__file__), "..", "..",
                                                        "Data")
sys.path.insert(0, os.path.join(build, "lib", "python3.11", "site-packages"))
from tritoquad import vtkTriangleToQuadFilter  # noqa: E402
from vtkmodules.vtkCommonCore import vtkMinimalStandardRandomSequence, vtkPoints  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkPolyData  # noqa: E402
from vtkmodules.vtkFiltersCore import vtkDelaunay2D  # noqa: E402
from vtkmodules.vtkIOGeometry import vtkOBJReader, vtkOBJWriter, vtkSTLWriter  # noqa: E402
from vtkmodules.vtkIOPLY import vtkPLYWriter  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader  # noqa: E402

work = tempfile.mkdtemp(prefix="tritoquad_peers_")


def eta(p):
    """Gmsh's quad quality (1 - max |90 - angle| / 90), 0 for a non-convex quad."""
    normal = [0.0, 0.0, 0.0]
    for i in range(4):
        a, b = p[i], p[(i + 1) % 4]
        normal[0] += (a[1] - b[1]) * (a[2] + b[2])
        normal[1] += (a[2] - b[2]) * (a[0] + b[0])
        normal[2] += (a[0] - b[0]) * (a[1] + b[1])
    worst = 0.0
    for i in range(4):
        u = [p[(i + 1) % 4][k] - p[i][k] for k in range(3)]
        v = [p[(i + 3) % 4][k] - p[i][k] for k in range(3)]
        lu, lv = math.sqrt(sum(x * x for x in u)), math.sqrt(sum(x * x for x in v))
        if lu == 0 or lv == 0:
            return 0.0
        cross = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        if sum(cross[k] * normal[k] for k in range(3)) <= 0:
            return 0.0
        cosine = max(-1.0, min(1.0, sum(u[k] * v[k] for k in range(3)) / (lu * lv)))
        worst = max(worst, abs(math.degrees(math.acos(cosine)) - 90.0))
    return max(0.0, 1.0 - worst / 90.0)


def measure_polydata(mesh):
    quads, triangles, qualities = 0, 0, []
    for c in range(mesh.GetNumberOfCells()):
        cell = mesh.GetCell(c)
        n = cell.GetNumberOfPoints()
        if n == 4:
            quads += 1
            qualities.append(eta([cell.GetPoints().GetPoint(i) for i in range(4)]))
        elif n == 3:
            triangles += 1
    return quads, triangles, qualities


def read_vtp(path):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def delaunay(count):
    random = vtkMinimalStandardRandomSequence()
    random.SetSeed(42)
    points = vtkPoints()
    for _ in range(count):
        x = random.GetNextValue()
        y = random.GetNextValue()
        points.InsertNextPoint(x, y, 0.0)
    cloud = vtkPolyData()
    cloud.SetPoints(points)
    d = vtkDelaunay2D()
    d.SetInputData(cloud)
    d.Update()
    return d.GetOutput()


def ours(mesh, strategy, mode):
    f = vtkTriangleToQuadFilter()
    f.SetInputData(mesh)
    f.SetPairingStrategy(strategy)
    f.SetAllQuadMode(mode)
    start = time.perf_counter()
    f.Update()
    return f.GetOutput(), time.perf_counter() - start


def gmsh_recombine(stl, algorithm):
    """Gmsh's recombination of the given triangles (RecombinationAlgorithm 0 simple, 1 blossom,
    2 simple full-quad, 3 blossom full-quad); returns the output quads' points and the time."""
    import gmsh
    gmsh.initialize(["-v", "0"])
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.merge(stl)
    gmsh.option.setNumber("Mesh.RecombinationAlgorithm", algorithm)
    start = time.perf_counter()
    gmsh.model.mesh.recombine()
    seconds = time.perf_counter() - start
    tags, coords, _ = gmsh.model.mesh.getNodes()
    where = {int(t): (coords[3 * i], coords[3 * i + 1], coords[3 * i + 2])
             for i, t in enumerate(tags)}
    quads, triangles, qualities = 0, 0, []
    types, _, nodes = gmsh.model.mesh.getElements(2)
    for kind, node_list in zip(types, nodes):
        if kind == 3:  # 4-node quadrangle
            for i in range(0, len(node_list), 4):
                quads += 1
                qualities.append(eta([where[int(n)] for n in node_list[i:i + 4]]))
        elif kind == 2:
            triangles += len(node_list) // 3
    gmsh.finalize()
    return quads, triangles, qualities, seconds


BLENDER_SCRIPT = r'''
import sys, time, bpy
args = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.object.select_all(action="SELECT")
bpy.ops.object.delete()
bpy.ops.import_scene.obj(filepath=args[0], split_mode="OFF")
obj = bpy.context.selected_objects[0]
bpy.context.view_layer.objects.active = obj
bpy.ops.object.mode_set(mode="EDIT")
bpy.ops.mesh.select_all(action="SELECT")
start = time.perf_counter()
bpy.ops.mesh.tris_convert_to_quads()
seconds = time.perf_counter() - start
bpy.ops.object.mode_set(mode="OBJECT")
bpy.ops.export_scene.obj(filepath=args[1], use_selection=True, use_materials=False,
                         use_normals=False, use_uvs=False, use_triangles=False)
print("TRITOQUAD_SECONDS", seconds)
'''

MESHLAB_SCRIPT = '''<!DOCTYPE FilterScript>
<FilterScript>
 <filter name="Turn into Quad-Dominant mesh">
  <Param type="RichEnum" value="0" name="level" enum_val0="Fewest triangles" enum_val1="(in between)" enum_val2="Better quad shape" enum_cardinal="3"/>
 </filter>
</FilterScript>
'''


def read_obj(path):
    reader = vtkOBJReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def main():
    meshes = [("hemisphere_uniform", read_vtp(os.path.join(data, "hemisphere_uniform.vtp"))),
              ("hemisphere_scattered", read_vtp(os.path.join(data, "hemisphere_scattered.vtp"))),
              ("torus", read_vtp(os.path.join(data, "torus.vtp"))),
              ("delaunay_10k", delaunay(5000))]
    have_gmsh = True
    try:
        import gmsh  # noqa: F401
    except ImportError:
        have_gmsh = False
    blender = shutil.which("blender")
    meshlab = shutil.which("meshlabserver")
    print("| mesh | triangles | tool | mode | quads | triangles left | quads/triangle | eta min "
          "| eta mean | time (s) |")
    print("|---|---:|---|---|---:|---:|---:|---:|---:|---:|")

    def row(name, n, tool, mode, quads, triangles, qualities, seconds):
        print("| %s | %d | %s | %s | %d | %d | %.3f | %.3f | %.3f | %.3f |" % (
            name, n, tool, mode, quads, triangles, quads / n,
            min(qualities) if qualities else 0.0,
            sum(qualities) / len(qualities) if qualities else 0.0, seconds), flush=True)

    for name, mesh in meshes:
        n = mesh.GetNumberOfCells()
        for label, strategy, mode in (
                ("advancing front + repair, quad-dominant", 0, 0),
                ("optimal, quad-dominant", 2, 0),
                ("advancing front + repair, conforming all-quad", 0, 1),
                ("subdivide all", 0, 3)):
            out, seconds = ours(mesh, strategy, mode)
            row(name, n, "TriToQuad", label, *measure_polydata(out), seconds)
        stl = os.path.join(work, name + ".stl")
        obj = os.path.join(work, name + ".obj")
        writer = vtkSTLWriter()
        writer.SetInputData(mesh)
        writer.SetFileName(stl)
        writer.Write()
        writer = vtkOBJWriter()
        writer.SetInputData(mesh)
        writer.SetFileName(obj)
        writer.Write()
        if have_gmsh:
            # (Modes 2 and 3, "full-quad", subdivide only inside Gmsh's meshing pipeline;
            # recombine() on a given triangulation does what modes 0 and 1 do.)
            for algorithm, label in ((0, "simple"), (1, "blossom")):
                try:
                    quads, triangles, qualities, seconds = gmsh_recombine(stl, algorithm)
                    row(name, n, "Gmsh 4.8", label, quads, triangles, qualities, seconds)
                except Exception as error:  # an algorithm this build lacks
                    print("| %s | %d | Gmsh 4.8 | %s | failed: %s |" % (name, n, label, error))
        if blender:
            script = os.path.join(work, "blender_tris_to_quads.py")
            with open(script, "w") as f:
                f.write(BLENDER_SCRIPT)
            out = os.path.join(work, name + "_blender.obj")
            result = subprocess.run([blender, "-b", "--factory-startup", "--python", script,
                                     "--", obj, out], capture_output=True, text=True)
            seconds = [float(l.split()[1]) for l in result.stdout.splitlines()
                       if l.startswith("TRITOQUAD_SECONDS")]
            if seconds and os.path.exists(out):
                row(name, n, "Blender 3.4", "Tris to Quads (defaults)",
                    *measure_polydata(read_obj(out)), seconds[0])
            else:
                print("| %s | %d | Blender 3.4 | failed | %s |" % (
                    name, n, result.stderr.strip().splitlines()[-1:] or "?"))
        if meshlab:
            # MeshLab reads PLY (its OBJ reader rejects VTK's OBJ). Its quad-dominant result
            # lives in "faux" edges that meshlabserver's exporters drop: the file holds the
            # triangles again, so its quads cannot be counted from the command line.
            ply = os.path.join(work, name + ".ply")
            writer = vtkPLYWriter()
            writer.SetInputData(mesh)
            writer.SetFileName(ply)
            writer.Write()
            script = os.path.join(work, "quad_dominant.mlx")
            with open(script, "w") as f:
                f.write(MESHLAB_SCRIPT)
            out = os.path.join(work, name + "_meshlab.obj")
            start = time.perf_counter()
            subprocess.run([meshlab, "-i", ply, "-o", out, "-s", script], capture_output=True,
                           text=True)
            seconds = time.perf_counter() - start  # whole process: meshlabserver prints no timing
            if os.path.exists(out):
                quads, triangles, qualities = measure_polydata(read_obj(out))
                if quads == 0:
                    print("| %s | %d | MeshLab 2020.09 | Quad-Dominant (fewest triangles) | "
                          "written as %d triangles: quads not countable | | | | | %.3f "
                          "(process) |" % (name, n, triangles, seconds))
                else:
                    row(name, n, "MeshLab 2020.09", "Quad-Dominant (process time)", quads,
                        triangles, qualities, seconds)
    shutil.rmtree(work)


if __name__ == "__main__":
    main()
