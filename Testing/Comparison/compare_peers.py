#!/usr/bin/env python3
"""Triangles To Quads against Gmsh, Blender and MeshLab on the same meshes.

  /usr/bin/python3 Testing/Comparison/compare_peers.py BUILD_DIR [DATA_DIR]

Needs the Debian packages python3-gmsh, blender and meshlab (those that are missing are skipped).
For each mesh (the paper's three samples, a planar Delaunay mesh of 10 thousand triangles, and
the meshes the tests generate as users have them: a strongly curved scattered surface, a
slivered CAD-like part and a scattered disk of 100 thousand triangles) it prints one row per tool
and mode: quads, triangles left, quads per input triangle, minimum and mean quad quality (Gmsh's
eta, computed the same way on every output), the smallest scaled Jacobian (vtkMeshQuality), the
share of acceptable quads (scaled Jacobian >= 0.3, every angle within 45..135 degrees) and the
time of the conversion call alone (no file reading or writing).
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
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData  # noqa: E402
from vtkmodules.vtkFiltersVerdict import vtkMeshQuality  # noqa: E402
from vtkmodules.vtkFiltersCore import vtkDelaunay2D  # noqa: E402
from vtkmodules.vtkIOGeometry import vtkOBJReader  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader  # noqa: E402
from peer_scripts import BLENDER_SCRIPT, MESHLAB_SCRIPT, write_mesh, write_text  # noqa: E402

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
    """Quads, triangles, the quads' eta values, their smallest scaled Jacobian and how many are
    acceptable (scaled Jacobian >= 0.3, angles within 45..135 degrees)."""
    quality = {}
    for measure in ("ScaledJacobian", "MinAngle", "MaxAngle"):
        q = vtkMeshQuality()
        q.SetInputData(mesh)
        getattr(q, "SetQuadQualityMeasureTo" + measure)()
        q.Update()
        quality[measure] = q.GetOutput().GetCellData().GetArray("Quality")
    quads, triangles, qualities, jacobian, acceptable = 0, 0, [], 1.0, 0
    for c in range(mesh.GetNumberOfCells()):
        cell = mesh.GetCell(c)
        n = cell.GetNumberOfPoints()
        if n == 4:
            quads += 1
            qualities.append(eta([cell.GetPoints().GetPoint(i) for i in range(4)]))
            sj = quality["ScaledJacobian"].GetValue(c)
            jacobian = min(jacobian, sj)
            acceptable += 1 if (sj >= 0.3 and quality["MinAngle"].GetValue(c) >= 45.0 and
                                quality["MaxAngle"].GetValue(c) <= 135.0) else 0
        elif n == 3:
            triangles += 1
    return quads, triangles, qualities, jacobian, acceptable


def quads_polydata(points, quads):
    """A polydata of the given quads (point lists), to be measured like the other outputs."""
    pts = vtkPoints()
    cells = vtkCellArray()
    for quad in quads:
        ids = [pts.InsertNextPoint(p) for p in quad]
        cells.InsertNextCell(4, ids)
    mesh = vtkPolyData()
    mesh.SetPoints(pts)
    mesh.SetPolys(cells)
    return mesh


def triangulate(points):
    """vtkDelaunay2D of points in the plane z = 0, as a mesh of its own."""
    cloud = vtkPolyData()
    cloud.SetPoints(points)
    d = vtkDelaunay2D()
    d.SetInputData(cloud)
    d.Update()
    mesh = vtkPolyData()
    mesh.DeepCopy(d.GetOutput())
    return mesh


def scattered_disk(count, seed, curved):
    """As the tests' ScatteredDisk: about 2 sqrt(count) points on the unit circle, the rest
    scattered inside, Delaunay; curved: lifted onto the unit hemisphere."""
    random = vtkMinimalStandardRandomSequence()
    random.SetSeed(seed)
    points = vtkPoints()
    points.SetDataTypeToDouble()
    rim = int(2.0 * math.sqrt(count))
    for i in range(rim):
        a = 2.0 * math.pi * i / rim
        points.InsertNextPoint(math.cos(a), math.sin(a), 0.0)
    while points.GetNumberOfPoints() < count:
        x = 2.0 * random.GetNextValue() - 1.0
        y = 2.0 * random.GetNextValue() - 1.0
        if x * x + y * y < 0.95:
            points.InsertNextPoint(x, y, 0.0)
    mesh = triangulate(points)
    if curved:
        p = mesh.GetPoints()
        for i in range(p.GetNumberOfPoints()):
            x, y, _ = p.GetPoint(i)
            p.SetPoint(i, x, y, math.sqrt(max(0.0, 1.0 - x * x - y * y)))
    return mesh


def slivered_cad_part(n):
    """As the tests' SliveredCadPart: a cylinder with a side band of tall slivers, a fillet of
    thin bands, a top cap of rings joined by slivers and a bottom cap fanned from one point."""
    xyz, cells = [], []

    def ring(r, z, count, phase):
        first = len(xyz)
        for i in range(count):
            a = 2.0 * math.pi * (i + phase) / count
            xyz.append((r * math.cos(a), r * math.sin(a), z))
        return first

    def band(a, na, b, nb):
        i = j = 0
        while i < na or j < nb:
            if j >= nb or (i < na and (i + 1) * nb <= (j + 1) * na):
                cells.append((a + i % na, a + (i + 1) % na, b + j % nb))
                i += 1
            else:
                cells.append((a + i % na, b + (j + 1) % nb, b + j % nb))
                j += 1

    r0, r1 = ring(1.0, 0.0, n, 0.0), ring(1.0, 0.9, n, 0.0)
    f1, f2, f3 = ring(0.99, 0.96, n, 0.5), ring(0.96, 0.99, n, 0.0), ring(0.9, 1.0, n, 0.5)
    n1, n2 = (n // 3) | 1, 7
    c1, c2 = ring(0.5, 1.0, n1, 0.0), ring(0.15, 1.0, n2, 0.0)
    top = len(xyz)
    xyz.append((0.0, 0.0, 1.0))
    for lo, nlo, hi, nhi in ((r0, n, r1, n), (r1, n, f1, n), (f1, n, f2, n), (f2, n, f3, n),
                             (f3, n, c1, n1), (c1, n1, c2, n2)):
        band(lo, nlo, hi, nhi)
    for i in range(n2):
        cells.append((c2 + i, c2 + (i + 1) % n2, top))
    for i in range(1, n - 1):
        cells.append((r0, r0 + i + 1, r0 + i))
    points = vtkPoints()
    points.SetDataTypeToDouble()
    for p in xyz:
        points.InsertNextPoint(p)
    polys = vtkCellArray()
    for c in cells:
        polys.InsertNextCell(3, c)
    mesh = vtkPolyData()
    mesh.SetPoints(points)
    mesh.SetPolys(polys)
    return mesh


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
    return triangulate(points)


def ours(mesh, strategy, mode, smoothing, passes=5):
    f = vtkTriangleToQuadFilter()
    f.SetInputData(mesh)
    f.SetPairingStrategy(strategy)
    f.SetAllQuadMode(mode)
    f.SetSmoothing(smoothing)
    f.SetSmoothingIterations(passes)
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
    quads, triangles = [], 0
    types, _, nodes = gmsh.model.mesh.getElements(2)
    for kind, node_list in zip(types, nodes):
        if kind == 3:  # 4-node quadrangle
            for i in range(0, len(node_list), 4):
                quads.append([where[int(n)] for n in node_list[i:i + 4]])
        elif kind == 2:
            triangles += len(node_list) // 3
    gmsh.finalize()
    count, _, qualities, jacobian, acceptable = measure_polydata(quads_polydata(where, quads))
    return count, triangles, qualities, jacobian, acceptable, seconds


def read_obj(path):
    reader = vtkOBJReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def main():
    meshes = [("hemisphere_uniform", read_vtp(os.path.join(data, "hemisphere_uniform.vtp"))),
              ("hemisphere_scattered", read_vtp(os.path.join(data, "hemisphere_scattered.vtp"))),
              ("torus", read_vtp(os.path.join(data, "torus.vtp"))),
              ("delaunay_10k", delaunay(5000)),
              ("curved_scattered", scattered_disk(300, 11, True)),
              ("slivered_cad_part", slivered_cad_part(95)),
              ("scattered_disk_100k", scattered_disk(50000, 7, False))]
    have_gmsh = True
    try:
        import gmsh  # noqa: F401
    except ImportError:
        have_gmsh = False
    blender = shutil.which("blender")
    meshlab = shutil.which("meshlabserver")
    print("| mesh | triangles | tool | mode | quads | triangles left | quads/triangle | eta min "
          "| eta mean | scaled Jacobian min | acceptable | time (s) |")
    print("|---|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")

    def row(name, n, tool, mode, quads, triangles, qualities, jacobian, acceptable, seconds):
        print("| %s | %d | %s | %s | %d | %d | %.3f | %.3f | %.3f | %.3f | %.0f%% | %.3f |" % (
            name, n, tool, mode, quads, triangles, quads / n,
            min(qualities) if qualities else 0.0,
            sum(qualities) / len(qualities) if qualities else 0.0, jacobian,
            100.0 * acceptable / quads if quads else 0.0, seconds), flush=True)

    for name, mesh in meshes:
        n = mesh.GetNumberOfCells()
        for label, strategy, mode, smoothing, passes in (
                ("front + repair, quad-dominant (default smoothing: none to move)", 0, 0, 1, 5),
                ("front + repair, quad-dominant, All Points", 0, 0, 2, 5),
                ("optimal, quad-dominant, All Points", 2, 0, 2, 5),
                ("front + repair, conforming, smoothing Off", 0, 1, 0, 5),
                ("front + repair, conforming (defaults: New Points)", 0, 1, 1, 5),
                ("front + repair, conforming, All Points", 0, 1, 2, 5),
                ("optimal, conforming, All Points", 2, 1, 2, 5),
                ("front + repair, flip walks (default smoothing)", 0, 4, 1, 5),
                ("front + repair, flip walks, All Points", 0, 4, 2, 5),
                ("best quality: optimal, flip walks, All Points, 20 passes", 2, 4, 2, 20),
                ("subdivide all (default smoothing)", 0, 3, 1, 5)):
            if strategy == 2 and n > 20000 and passes == 5:
                continue  # Optimal's time on large meshes: see the speed section
            out, seconds = ours(mesh, strategy, mode, smoothing, passes)
            row(name, n, "TriToQuad", label, *measure_polydata(out), seconds)
            if mode == 4 and smoothing == 1:
                # For the README's Flip Walks table: the walks and the triangles left to divide
                # (isolated before the walks: twice the walks plus those left).
                fields = out.GetFieldData()
                print("flip walks on %s: %d walks, %d divided triangles" % (
                    name, fields.GetArray("FlipWalks").GetValue(0),
                    fields.GetArray("DividedTriangles").GetValue(0)), file=sys.stderr, flush=True)
        stl = os.path.join(work, name + ".stl")
        obj = os.path.join(work, name + ".obj")
        write_mesh(mesh, stl)
        write_mesh(mesh, obj)
        if have_gmsh:
            # (Modes 2 and 3, "full-quad", subdivide only inside Gmsh's meshing pipeline;
            # recombine() on a given triangulation does what modes 0 and 1 do.)
            for algorithm, label in ((0, "simple"), (1, "blossom")):
                try:
                    row(name, n, "Gmsh 4.8", label, *gmsh_recombine(stl, algorithm))
                except Exception as error:  # an algorithm this build lacks
                    print("| %s | %d | Gmsh 4.8 | %s | failed: %s |" % (name, n, label, error))
        if blender:
            script = os.path.join(work, "blender_tris_to_quads.py")
            write_text(script, BLENDER_SCRIPT)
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
            write_mesh(mesh, ply)
            script = os.path.join(work, "quad_dominant.mlx")
            write_text(script, MESHLAB_SCRIPT)
            out = os.path.join(work, name + "_meshlab.obj")
            start = time.perf_counter()
            subprocess.run([meshlab, "-i", ply, "-o", out, "-s", script], capture_output=True,
                           text=True)
            seconds = time.perf_counter() - start  # whole process: meshlabserver prints no timing
            if os.path.exists(out):
                quads, triangles, qualities, jacobian, acceptable = measure_polydata(read_obj(out))
                if quads == 0:
                    print("| %s | %d | MeshLab 2020.09 | Quad-Dominant (fewest triangles) | "
                          "written as %d triangles: quads not countable | | | | | %.3f "
                          "(process) |" % (name, n, triangles, seconds))
                else:
                    row(name, n, "MeshLab 2020.09", "Quad-Dominant (process time)", quads,
                        triangles, qualities, jacobian, acceptable, seconds)
    shutil.rmtree(work)


if __name__ == "__main__":
    main()
