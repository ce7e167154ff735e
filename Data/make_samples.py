#!/usr/bin/env python3
"""Make the sample meshes of Data/: the paper's own cases.

  hemisphere_uniform.vtp    a uniformly triangulated unit hemisphere: rings parallel to the rim
                            with evenly spaced points, near-equilateral triangles (a frontal-style
                            mesh), 2188 triangles
  hemisphere_scattered.vtp  the same surface with scattered points: 200 on the rim and 3000
                            random interior points (fixed seed), Delaunay, 6198 triangles
  torus.vtp                 a closed torus (R = 1, r = 0.35), 48 x 24 cells split into triangles

Run with a Python that has VTK: /usr/bin/python3 (python3-paraview) or pvpython:
  /usr/bin/python3 Data/make_samples.py [output directory]
The meshes are triangulated in the plane (azimuthal equidistant projection of the hemisphere)
with vtkDelaunay2D and lifted back onto the surface.
"""
import math
import os
import random
import sys

from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkFiltersCore import vtkDelaunay2D
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter


def lift_to_hemisphere(planar):
    """Map (x, y) = theta * (cos phi, sin phi) to the unit hemisphere z >= 0."""
    points = vtkPoints()
    points.SetDataTypeToDouble()
    for i in range(planar.GetNumberOfPoints()):
        x, y, _ = planar.GetPoint(i)
        theta = math.hypot(x, y)
        phi = math.atan2(y, x)
        points.InsertNextPoint(math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi),
                               math.cos(theta))
    return points


def delaunay_hemisphere(planar_points):
    planar = vtkPoints()
    planar.SetDataTypeToDouble()
    for x, y in planar_points:
        planar.InsertNextPoint(x, y, 0.0)
    cloud = vtkPolyData()
    cloud.SetPoints(planar)
    delaunay = vtkDelaunay2D()
    delaunay.SetInputData(cloud)
    delaunay.Update()
    mesh = vtkPolyData()
    mesh.DeepCopy(delaunay.GetOutput())
    mesh.SetPoints(lift_to_hemisphere(mesh.GetPoints()))
    return mesh


def hemisphere_uniform(rings=22):
    """A frontal-style mesh: rings parallel to the rim at equal polar steps h, each with an even
    number of points about h apart, each pair of rings zipped into a strip of triangles (always
    advancing on the ring whose next point comes first in angle)."""
    points = vtkPoints()
    points.SetDataTypeToDouble()
    ring_start = [0]
    points.InsertNextPoint(0.0, 0.0, 1.0)
    angles = [[0.0]]
    for i in range(1, rings + 1):
        theta = 0.5 * math.pi * i / rings
        count = 2 * max(3, round(math.sin(theta) * rings * 2))
        ring_start.append(points.GetNumberOfPoints())
        ring = []
        for j in range(count):
            # Every other ring is turned by half a step, so that no zipper seam lines up.
            phi = 2.0 * math.pi * (j + 0.5 * (i % 2)) / count
            ring.append(phi)
            points.InsertNextPoint(math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi),
                                   math.cos(theta))
        angles.append(ring)
    cells = vtkCellArray()
    for j in range(len(angles[1])):
        cells.InsertNextCell(3, (0, 1 + j, 1 + (j + 1) % len(angles[1])))
    for i in range(1, rings):
        inner, outer = angles[i], angles[i + 1]
        a, b = 0, 0
        n_in, n_out = len(inner), len(outer)
        while a < n_in or b < n_out:
            next_in = inner[(a + 1) % n_in] + (2.0 * math.pi if a + 1 >= n_in else 0.0)
            next_out = outer[(b + 1) % n_out] + (2.0 * math.pi if b + 1 >= n_out else 0.0)
            ia, ib = ring_start[i] + a % n_in, ring_start[i + 1] + b % n_out
            if b < n_out and (a >= n_in or next_out <= next_in):
                # Counter-clockwise seen from outside: inner, outer, next outer.
                cells.InsertNextCell(3, (ia, ib, ring_start[i + 1] + (b + 1) % n_out))
                b += 1
            else:
                cells.InsertNextCell(3, (ia, ib, ring_start[i] + (a + 1) % n_in))
                a += 1
    mesh = vtkPolyData()
    mesh.SetPoints(points)
    mesh.SetPolys(cells)
    return mesh


def hemisphere_scattered(rim=200, interior=3000, seed=1):
    rng = random.Random(seed)
    pts = []
    for j in range(rim):
        phi = 2.0 * math.pi * j / rim
        pts.append((0.5 * math.pi * math.cos(phi), 0.5 * math.pi * math.sin(phi)))
    # Uniform on the hemisphere's area: cos(theta) uniform in (0, 1); keep away from the rim so
    # that the rim points stay on the hull.
    while len(pts) < rim + interior:
        theta = math.acos(rng.uniform(0.0, 1.0))
        if theta > 0.5 * math.pi * 0.985:
            continue
        phi = rng.uniform(0.0, 2.0 * math.pi)
        pts.append((theta * math.cos(phi), theta * math.sin(phi)))
    return delaunay_hemisphere(pts)


def torus(nu=48, nv=24, big=1.0, small=0.35):
    points = vtkPoints()
    points.SetDataTypeToDouble()
    for i in range(nu):
        u = 2.0 * math.pi * i / nu
        for j in range(nv):
            v = 2.0 * math.pi * j / nv
            r = big + small * math.cos(v)
            points.InsertNextPoint(r * math.cos(u), r * math.sin(u), small * math.sin(v))
    cells = vtkCellArray()
    for i in range(nu):
        for j in range(nv):
            a = i * nv + j
            b = ((i + 1) % nu) * nv + j
            c = ((i + 1) % nu) * nv + (j + 1) % nv
            d = i * nv + (j + 1) % nv
            # Outward orientation: u then v is counter-clockwise seen from outside.
            cells.InsertNextCell(3, (a, b, c))
            cells.InsertNextCell(3, (a, c, d))
    mesh = vtkPolyData()
    mesh.SetPoints(points)
    mesh.SetPolys(cells)
    return mesh


def write(mesh, path):
    writer = vtkXMLPolyDataWriter()
    writer.SetInputData(mesh)
    writer.SetFileName(path)
    writer.SetDataModeToBinary()
    writer.SetCompressorTypeToZLib()
    if not writer.Write():
        raise RuntimeError("could not write " + path)
    print("%s: %d points, %d triangles" % (path, mesh.GetNumberOfPoints(), mesh.GetNumberOfCells()))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    write(hemisphere_uniform(), os.path.join(out, "hemisphere_uniform.vtp"))
    write(hemisphere_scattered(), os.path.join(out, "hemisphere_scattered.vtp"))
    write(torus(), os.path.join(out, "torus.vtp"))


if __name__ == "__main__":
    main()
