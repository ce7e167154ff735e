"""pvbatch under MPI: the distributed conversion is seamless across ranks.

Usage: mpirun -np N pvbatch TestMPI.py PLUGIN_SO DATA_DIR WORK_DIR

Two surfaces (the bundled scattered hemisphere, open; a jittered torus, closed) are split into
pieces and written as partitioned .pvtp files (slabs along x; Voronoi blobs of random seeds, whose
pieces are jagged and may fall apart); each rank reads its piece and the ranks convert together.
Also: the slabs with a layer of ghost cells (GhostCellsGenerator), one piece fewer than ranks (a
rank with an empty piece), two pieces per rank (with MergePoints), the whole mesh on rank 0 only (the serial reference), and ParaView's
RedistributeDataSet. The ranks' outputs are fetched to rank 0 and
merged by their global point ids, then checked against the definitions:
- every cell a quad, no hanging node marked;
- conforming: every edge used by at most two faces, and the edges used once have the length of
  the input's boundary (a hanging node on a seam would add the seam edge and its two halves);
- a point held by several ranks has the same coordinates and point data on each, and exactly one
  of them owns it (vtkGhostType);
- every input triangle in exactly one output face (by the SerialCellId cell array the pieces carry
  and the paired ids), the output's area equal to the input's;
- the output cell count within a bound of the serial run's (the seams' cost: see the README).
"""
import math
import os
import random
import sys

from paraview import servermanager
from paraview.simple import (GhostCellsGenerator, LoadPlugin, ProcessIdScalars,
                             RedistributeDataSet, XMLPartitionedPolydataReader, XMLPolyDataReader)
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkIdTypeArray, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLPolyDataWriter
from vtkmodules.vtkParallelCore import vtkMultiProcessController

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tqpieces  # noqa: E402 (the pieces' writer, next to this script)

plugin, data, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)
ranks = vtkMultiProcessController.GetGlobalController().GetNumberOfProcesses()
LoadPlugin(plugin, ns=globals())
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAILED:", message)


def torus(m, seed):
    """A closed torus of 4 m^2 triangles, its grid jittered so that the front leaves some."""
    rnd = random.Random(seed)
    nu, nv = 2 * m, m
    points = vtkPoints()
    points.SetDataTypeToDouble()
    for i in range(nu):
        for j in range(nv):
            u = 2 * math.pi * (i + rnd.uniform(-0.3, 0.3)) / nu
            v = 2 * math.pi * (j + rnd.uniform(-0.3, 0.3)) / nv
            points.InsertNextPoint((1 + 0.35 * math.cos(v)) * math.cos(u),
                                   (1 + 0.35 * math.cos(v)) * math.sin(u), 0.35 * math.sin(v))
    cells = vtkCellArray()
    for i in range(nu):
        for j in range(nv):
            a, b = i * nv + j, ((i + 1) % nu) * nv + j
            c, d = ((i + 1) % nu) * nv + (j + 1) % nv, i * nv + (j + 1) % nv
            for tri in ((a, b, c), (a, c, d)) if rnd.random() < 0.5 else ((a, b, d), (b, c, d)):
                cells.InsertNextCell(3, tri)
    mesh = vtkPolyData()
    mesh.SetPoints(points)
    mesh.SetPolys(cells)
    return mesh


def read(name):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(os.path.join(data, name))
    reader.Update()
    mesh = vtkPolyData()
    mesh.ShallowCopy(reader.GetOutput())
    return mesh


def annotate(mesh):
    """SerialCellId (cells) and Height (points: a linear field, interpolated at new points)."""
    ids = vtkIdTypeArray()
    ids.SetName("SerialCellId")
    for c in range(mesh.GetNumberOfCells()):
        ids.InsertNextValue(c)
    mesh.GetCellData().AddArray(ids)
    height = vtkDoubleArray()
    height.SetName("Height")
    for p in range(mesh.GetNumberOfPoints()):
        x = mesh.GetPoint(p)
        height.InsertNextValue(x[0] + 2 * x[1] + 3 * x[2])
    mesh.GetPointData().AddArray(height)
    return mesh


def centroids(mesh):
    result = []
    for c in range(mesh.GetNumberOfCells()):
        ids = mesh.GetCell(c).GetPointIds()
        xs = [mesh.GetPoint(ids.GetId(k)) for k in range(ids.GetNumberOfIds())]
        result.append([sum(x[i] for x in xs) / len(xs) for i in range(3)])
    return result


def slabs(mesh, count):
    xs = [c[0] for c in centroids(mesh)]
    low, high = min(xs), max(xs)
    return [min(count - 1, int((x - low) / (high - low + 1e-12) * count)) for x in xs]


def blobs(mesh, count, seeds, seed):
    cs = centroids(mesh)
    rnd = random.Random(seed)
    centres = [cs[rnd.randrange(len(cs))] for _ in range(seeds)]
    def nearest(c):
        return min(range(seeds), key=lambda s: sum((c[i] - centres[s][i]) ** 2 for i in range(3)))
    return [nearest(c) % count for c in cs]


def write_pieces(mesh, piece_of, count, name):
    """A partitioned .pvtp: piece k holds the cells piece_of assigns to k (with their points)."""
    pieces = [[c for c, p in enumerate(piece_of) if p == k] for k in range(count)]
    return tqpieces.write_pieces(mesh, pieces, work, name)


def boundary_length(mesh):
    uses = {}
    for c in range(mesh.GetNumberOfCells()):
        ids = mesh.GetCell(c).GetPointIds()
        n = ids.GetNumberOfIds()
        for k in range(n):
            a, b = ids.GetId(k), ids.GetId((k + 1) % n)
            key = (min(a, b), max(a, b))
            uses[key] = uses.get(key, 0) + 1
    return sum(math.dist(mesh.GetPoint(a), mesh.GetPoint(b))
               for (a, b), u in uses.items() if u == 1)


def area(xs):
    n = [0.0, 0.0, 0.0]
    for k in range(1, len(xs) - 1):
        ab = [xs[k][i] - xs[0][i] for i in range(3)]
        ac = [xs[k + 1][i] - xs[0][i] for i in range(3)]
        n[0] += ab[1] * ac[2] - ab[2] * ac[1]
        n[1] += ab[2] * ac[0] - ab[0] * ac[2]
        n[2] += ab[0] * ac[1] - ab[1] * ac[0]
    return 0.5 * math.sqrt(sum(v * v for v in n))


def check_union(label, mesh, output, piece_ids=None, serial_cells=None):
    """output: the ranks' outputs appended (Fetch); piece_ids[rank]: serial id of each cell of the
    rank's input piece (for the paired ids), or None to check the area only."""
    out = dsa.WrapDataObject(output)
    gids = out.PointData["GlobalPointIds"]
    ghosts = out.PointData["vtkGhostType"]
    heights = out.PointData["Height"]
    hanging = out.PointData["HangingNode"]
    cells = output.GetNumberOfCells()
    print("%s: %d ranks, %d output cells (serial %s), %d points, %d distinct global ids"
          % (label, ranks, cells, serial_cells, output.GetNumberOfPoints(), len(set(gids))))
    check(cells > 0, label + ": empty output")
    # Points with one global id: the same coordinates and data, one owner.
    seen, owners = {}, {}
    for p in range(output.GetNumberOfPoints()):
        g = int(gids[p])
        value = (output.GetPoint(p), float(heights[p]))
        check(seen.setdefault(g, value) == value, "%s: point %d differs between ranks" % (label, g))
        owners[g] = owners.get(g, 0) + (1 if ghosts[p] == 0 else 0)
    check(all(v == 1 for v in owners.values()), label + ": a global id without exactly one owner")
    check(int(sum(hanging)) == 0, label + ": hanging nodes marked")
    # Conforming union.
    uses, total_area = {}, 0.0
    for c in range(cells):
        ids = output.GetCell(c).GetPointIds()
        n = ids.GetNumberOfIds()
        check(n == 4, "%s: cell %d has %d points" % (label, c, n))
        total_area += area([output.GetPoint(ids.GetId(k)) for k in range(n)])
        for k in range(n):
            a, b = int(gids[ids.GetId(k)]), int(gids[ids.GetId((k + 1) % n)])
            key = (min(a, b), max(a, b))
            uses[key] = uses.get(key, 0) + 1
    check(max(uses.values()) <= 2, label + ": an edge used by more than two faces")
    once = sum(math.dist(seen[a][0], seen[b][0]) for (a, b), u in uses.items() if u == 1)
    expected = boundary_length(mesh)
    check(abs(once - expected) <= 1e-9 * (1 + expected),
          "%s: edges used once %.12g, input boundary %.12g (hanging nodes on a seam?)"
          % (label, once, expected))
    input_area = sum(area([mesh.GetPoint(mesh.GetCell(c).GetPointId(k)) for k in range(3)])
                     for c in range(mesh.GetNumberOfCells()))
    check(abs(total_area - input_area) <= 0.02 * input_area, label + ": area not kept")
    if piece_ids is not None:
        # (The ids are of the input of the rank in vtkOriginalProcessIds: an ear of a jagged cut
        # may be converted by the rank across its seams.)
        parent = out.CellData["vtkOriginalCellIds"]
        parent_rank = out.CellData["vtkOriginalProcessIds"]
        partner = out.CellData["vtkPairedCellIds"]
        partner_rank = out.CellData["vtkPairedProcessIds"]
        rank = out.PointData["ProcessId"]  # (per point: a cell's is its first point's)
        global handed_over
        handed_over += sum(1 for c in range(cells)
                           if int(parent_rank[c]) != int(rank[output.GetCell(c).GetPointId(0)]))
        faces = set()
        for c in range(cells):
            face = [int(piece_ids[int(parent_rank[c])][int(parent[c])])]
            if partner[c] >= 0:
                face.append(int(piece_ids[int(partner_rank[c])][int(partner[c])]))
            faces.add(tuple(sorted(face)))
        covered = [0] * mesh.GetNumberOfCells()
        for face in faces:
            for t in face:
                covered[t] += 1
        check(all(v == 1 for v in covered), label + ": a triangle not in exactly one face")
    if serial_cells is not None:
        # Pairs do not cross seams: the seams' cost is bounded by their length.
        check(cells <= 1.5 * serial_cells, label + ": far more cells than the serial run")


def convert(source, merge=0):
    quads = TrianglesToQuads(Input=source, MergePoints=merge)  # noqa: F821 (from LoadPlugin)
    ids = ProcessIdScalars(Input=quads)
    ids.UpdatePipeline()
    return servermanager.Fetch(ids)


handed_over = 0  # output cells made from a triangle of another rank's input (an ear of a cut)
meshes = [("hemisphere", annotate(read("hemisphere_scattered.vtp"))),
          ("torus", annotate(torus(24, 3)))]
for name, mesh in meshes:
    # The serial reference: the whole mesh on rank 0 (the other ranks have empty pieces).
    whole = os.path.join(work, name + "_whole.vtp")
    writer = vtkXMLPolyDataWriter()
    writer.SetInputData(mesh)
    writer.SetDataModeToBinary()
    writer.SetFileName(whole)
    writer.Write()
    serial = convert(XMLPolyDataReader(FileName=[whole]))
    serial_cells = serial.GetNumberOfCells()
    check_union(name + " on rank 0 only", mesh, serial,
                [[c for c in range(mesh.GetNumberOfCells())]] * ranks, None)

    partitions = [("slabs", slabs(mesh, ranks), ranks),
                  ("blobs", blobs(mesh, ranks, 3 * ranks, 5), ranks)]
    if ranks > 2:
        partitions.append(("one piece fewer", slabs(mesh, ranks - 1), ranks - 1))
    for label, piece_of, count in partitions:
        path = write_pieces(mesh, piece_of, count, "%s_%s" % (name, label.replace(" ", "_")))
        piece_ids = [[c for c, p in enumerate(piece_of) if p == k] for k in range(count)]
        piece_ids += [[]] * (ranks - count)
        result = convert(XMLPartitionedPolydataReader(FileName=[path]))
        check_union("%s, %s" % (name, label), mesh, result, piece_ids, serial_cells)
        if label == "slabs" and name == "hemisphere":
            # With a layer of ghost cells from the neighbours (they follow the piece's own
            # cells): the filter converts only its own.
            ghosts = GhostCellsGenerator(Input=XMLPartitionedPolydataReader(FileName=[path]),
                                         BuildIfRequired=0, MinimumNumberOfGhosts=1)
            ghosts.UpdatePipeline()
            if ghosts.GetDataInformation().GetNumberOfCells() == mesh.GetNumberOfCells():
                # (ParaView 5.11's generator does not always make them on polydata; the filter
                # dropping ghost cells is also tested without MPI, in TestDistributed.cxx.)
                print("note: GhostCellsGenerator made no ghost cell here")
            check_union("%s, %s with ghost cells" % (name, label), mesh, convert(ghosts),
                        piece_ids, serial_cells)

    # Two pieces per rank (read one after the other, their shared points duplicated within the
    # rank: MergePoints merges them, and the seams between ranks are agreed on as before).
    piece_of = slabs(mesh, 2 * ranks)
    path = write_pieces(mesh, piece_of, 2 * ranks, name + "_two_per_rank")
    piece_ids = [[c for k in (2 * r, 2 * r + 1) for c, p in enumerate(piece_of) if p == k]
                 for r in range(ranks)]
    result = convert(XMLPartitionedPolydataReader(FileName=[path]), merge=1)
    check_union(name + ", two pieces per rank, MergePoints", mesh, result, piece_ids,
                serial_cells)

    # ParaView's own redistribution (a k-d tree of the cells).
    redistributed = RedistributeDataSet(Input=XMLPolyDataReader(FileName=[whole]))
    redistributed.UpdatePipeline()
    cells = redistributed.GetDataInformation().GetNumberOfCells()
    check(cells == mesh.GetNumberOfCells(),
          "%s: RedistributeDataSet gives %d cells of %d" % (name, cells, mesh.GetNumberOfCells()))
    check_union(name + ", RedistributeDataSet", mesh, convert(redistributed), None, serial_cells)

# The slabs and blobs of the scattered hemisphere leave isolated triangles beyond parity: the
# ranks hand the ears of their cuts over.
print("cells made on another rank than their triangle's: %d" % handed_over)
check(handed_over > 0, "no ear of a cut was handed over")
if failures:
    raise RuntimeError("%d checks failed" % len(failures))
print("ranks %d: all checks passed" % ranks)
