"""Distributed conversion at scale: the same mesh on 1, 2, 3, 4 ranks.

Usage: mpirun -np N pvbatch mpi_scaling.py PLUGIN_SO MESH.vtp WORK_DIR [REPEATS]

Plain pvbatch, not --symmetric: the script runs on rank 0 and drives the others through the
proxies. Under --symmetric every rank runs it and writes the same piece files at once, and a rank
can read a piece another is still writing (a "not well-formed" XML error).

Rank 0 splits MESH into N pieces along a k-d tree of the cell centroids (x, then y, ...: the
partition RedistributeDataSet makes, without shipping the data as XML), writes them as a
partitioned .pvtp, and each rank reads its piece. The filter (default options) runs REPEATS times
(default 3); printed: the best wall time of the filter's update seen from rank 0 (the ranks meet at
the end of the conversion to number the points), the output cells, and the checks of the union
merged by global point ids: T-junctions (edges used once that are not on the input's boundary),
edges used by more than two faces, input triangles not covered exactly once. With N = 1 the mesh is
one piece and the conversion serial.
"""
import os
import sys
import time

import numpy as np
from paraview import servermanager
from paraview.simple import LoadPlugin, ProcessIdScalars, XMLPartitionedPolydataReader
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
from vtkmodules.vtkParallelCore import vtkMultiProcessController

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import tqpieces  # noqa: E402 (the pieces' writer, shared with the MPI test)

plugin, path, work = sys.argv[1:4]
repeats = int(sys.argv[4]) if len(sys.argv) > 4 else 3
os.makedirs(work, exist_ok=True)
ranks = vtkMultiProcessController.GetGlobalController().GetNumberOfProcesses()
LoadPlugin(plugin, ns=globals())

reader = vtkXMLPolyDataReader()
reader.SetFileName(path)
reader.Update()
mesh = reader.GetOutput()
n = mesh.GetNumberOfCells()
conn = dsa.WrapDataObject(mesh).Polygons.reshape(-1, 4)[:, 1:]
xyz = dsa.WrapDataObject(mesh).Points
centroids = xyz[conn].mean(axis=1)


def kd_split(cells, parts, axis=0):
    """Split cell indices into `parts` groups of nearly equal size by alternating axes."""
    if parts == 1:
        return [cells]
    left = parts // 2
    order = cells[np.argsort(centroids[cells, axis], kind="stable")]
    cut = len(order) * left // parts
    return (kd_split(order[:cut], left, (axis + 1) % 2) +
            kd_split(order[cut:], parts - left, (axis + 1) % 2))


groups = kd_split(np.arange(n), ranks)
pvtp = tqpieces.write_pieces(mesh, [np.sort(g) for g in groups], work, "pieces_of_%d" % ranks)

pieces = XMLPartitionedPolydataReader(FileName=[pvtp])
pieces.UpdatePipeline()
quads = TrianglesToQuads(Input=pieces)  # noqa: F821 (defined by LoadPlugin)
best = float("inf")
for r in range(repeats):
    quads.FeatureAngle = 30.0 + 1e-9 * (r % 2)  # a change (of no effect), so that it runs again
    start = time.perf_counter()
    quads.UpdatePipeline()
    best = min(best, time.perf_counter() - start)
cells = quads.GetDataInformation().GetNumberOfCells()

# The union, merged by global point ids.
ranked = ProcessIdScalars(Input=quads)
out = servermanager.Fetch(ranked)
o = dsa.WrapDataObject(out)
polys = np.asarray(o.Polygons)
gids = (np.asarray(o.PointData["GlobalPointIds"]) if ranks > 1
        else np.arange(out.GetNumberOfPoints()))
if len(polys) != 5 * out.GetNumberOfCells() or np.any(polys.reshape(-1, 5)[:, 0] != 4):
    raise RuntimeError("not all quads")
cell_points = polys.reshape(-1, 5)[:, 1:]
g = gids[cell_points]
edges = np.stack([g, np.roll(g, -1, axis=1)], axis=2).reshape(-1, 2)
edges.sort(axis=1)
unique, counts = np.unique(edges, axis=0, return_counts=True)
# Input boundary edges by the input's own point ids, compared by coordinates.
tri = conn
ie = np.stack([tri, np.roll(tri, -1, axis=1)], axis=2).reshape(-1, 2)
ie.sort(axis=1)
iu, ic = np.unique(ie, axis=0, return_counts=True)
boundary_length = np.linalg.norm(xyz[iu[ic == 1, 0]] - xyz[iu[ic == 1, 1]], axis=1).sum()
pts = np.asarray(o.Points)
idx = np.zeros(gids.max() + 1, dtype=np.int64)
idx[gids] = np.arange(len(gids))
once = unique[counts == 1]
once_length = np.linalg.norm(pts[idx[once[:, 0]]] - pts[idx[once[:, 1]]], axis=1).sum()
# Coverage: every input triangle in exactly one face (parent and paired ids map through the
# piece of the rank that read them: vtkOriginalProcessIds, vtkPairedProcessIds).
maps = np.concatenate([np.sort(cells_k) for cells_k in groups])
start_of = np.concatenate([[0], np.cumsum([len(cells_k) for cells_k in groups])])
parent = np.asarray(o.CellData["vtkOriginalCellIds"])
partner = np.asarray(o.CellData["vtkPairedCellIds"])
if ranks > 1:
    parent_rank = np.asarray(o.CellData["vtkOriginalProcessIds"])
    partner_rank = np.maximum(np.asarray(o.CellData["vtkPairedProcessIds"]), 0)
else:
    parent_rank = partner_rank = np.zeros(len(parent), dtype=np.int64)
serial_parent = maps[start_of[parent_rank] + parent]
serial_partner = np.where(partner >= 0, maps[start_of[partner_rank] + np.maximum(partner, 0)], -1)
face_keys = np.unique(np.stack([serial_parent, serial_partner], axis=1), axis=0)
covered = np.bincount(face_keys[:, 0], minlength=n) + np.bincount(
    face_keys[face_keys[:, 1] >= 0, 1], minlength=n)
print("ranks %d: %d triangles -> %d cells, best of %d: %.3f s; edges used >2: %d; "
      "T-junction length (edges used once beyond the input boundary): %.3g; "
      "triangles not covered exactly once: %d"
      % (ranks, n, cells, repeats, best, int((counts > 2).sum()),
         abs(once_length - boundary_length), int((covered != 1).sum())))
