#!/usr/bin/env python3
"""Benchmark meshes as meshers make them, written as binary .vtp files.

  /usr/bin/python3 Testing/Benchmarks/make_user_meshes.py OUTPUT_DIR [TRIANGLES ...]

Needs the Debian package python3-gmsh (Gmsh 4.8). For each size (default 100000 and 1000000
triangles, roughly) it writes:
- frontal_square_N.vtp: the unit square meshed by Gmsh's frontal-Delaunay algorithm
  (Mesh.Algorithm 6): well-shaped triangles, Gmsh's own numbering;
- frontal_square_shuffled_N.vtp: the same mesh with its point and cell ids randomly permuted
  (fixed seed), as a mesh that went through other tools arrives;
- torus_N.vtp: a closed curved surface (a torus of radii 1 and 0.3) meshed by Gmsh's default
  surface algorithm.
Not a test: tritoquad_speed --files reads them (see user_mesh_table.sh).
"""
import math
import os
import sys

import gmsh
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter


def mesh_model(size):
    """Mesh the current Gmsh model with element size `size`; its points and triangles."""
    gmsh.option.setNumber("Mesh.MeshSizeMin", size)
    gmsh.option.setNumber("Mesh.MeshSizeMax", size)
    gmsh.model.mesh.generate(2)
    tags, coords, _ = gmsh.model.mesh.getNodes()
    types, _, nodes = gmsh.model.mesh.getElements(2)
    triangles = np.array(nodes[list(types).index(2)], dtype=np.int64).reshape(-1, 3)
    index = np.zeros(int(tags.max()) + 1, dtype=np.int64)
    index[tags.astype(np.int64)] = np.arange(len(tags))
    return coords.reshape(-1, 3), index[triangles]


def write(path, points, triangles):
    vtk_points = vtkPoints()
    vtk_points.SetData(numpy_to_vtk(np.ascontiguousarray(points), deep=True))
    cells = vtkCellArray()
    offsets = np.arange(0, 3 * len(triangles) + 1, 3, dtype=np.int64)
    cells.SetData(numpy_to_vtkIdTypeArray(offsets, deep=True),
                  numpy_to_vtkIdTypeArray(np.ascontiguousarray(triangles.ravel()), deep=True))
    mesh = vtkPolyData()
    mesh.SetPoints(vtk_points)
    mesh.SetPolys(cells)
    writer = vtkXMLPolyDataWriter()
    writer.SetFileName(path)
    writer.SetInputData(mesh)
    writer.SetDataModeToBinary()  # inline binary, as the samples
    writer.Write()
    print(path, len(triangles), "triangles", flush=True)


def shuffled(points, triangles, seed=12345):
    """The same mesh with point and cell ids randomly permuted."""
    rng = np.random.default_rng(seed)
    new_of_old = rng.permutation(len(points))
    moved = np.empty_like(points)
    moved[new_of_old] = points
    return moved, new_of_old[triangles][rng.permutation(len(triangles))]


def main():
    out = sys.argv[1]
    sizes = [int(s) for s in sys.argv[2:]] or [100000, 1000000]
    os.makedirs(out, exist_ok=True)
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    for triangles in sizes:
        # Frontal-Delaunay square: about 2.33 / h^2 triangles of size h.
        gmsh.model.add("square")
        gmsh.model.occ.addRectangle(0, 0, 0, 1, 1)
        gmsh.model.occ.synchronize()
        gmsh.option.setNumber("Mesh.Algorithm", 6)
        points, cells = mesh_model(math.sqrt(2.33 / triangles))
        gmsh.model.remove()
        write(os.path.join(out, "frontal_square_%d.vtp" % triangles), points, cells)
        write(os.path.join(out, "frontal_square_shuffled_%d.vtp" % triangles),
              *shuffled(points, cells))
        # A torus: area 4 pi^2 R r, about 2.3 area / h^2 triangles.
        gmsh.model.add("torus")
        gmsh.model.occ.addTorus(0, 0, 0, 1.0, 0.3)
        gmsh.model.occ.synchronize()
        gmsh.option.setNumber("Mesh.Algorithm", 6)
        area = 4 * math.pi ** 2 * 1.0 * 0.3
        points, cells = mesh_model(math.sqrt(2.33 * area / triangles))
        gmsh.model.remove()
        write(os.path.join(out, "torus_%d.vtp" % triangles), points, cells)
    gmsh.finalize()


if __name__ == "__main__":
    main()
