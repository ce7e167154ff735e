#!/usr/bin/env python3
"""Conversion times of Triangles To Quads, MeshLab and Blender on the same large meshes.

  xvfb-run -a /usr/bin/python3 Testing/Comparison/peer_speed.py BUILD_DIR MESH.vtp ...

Needs the Debian packages meshlab and blender (a missing one is skipped; meshlabserver needs
a display, hence xvfb-run); the meshes are for
instance those of Testing/Benchmarks/make_user_meshes.py. For each mesh it prints one row per
tool: the conversion time alone, best of `REPEATS` runs, on one core (Sequential backend here):
- TriToQuad: vtkTriangleToQuadFilter.Update() with its defaults (conforming, all quads), and in
  quad-dominant mode (Keep Triangles), in this process;
- MeshLab 2020.09, Turn into Quad-Dominant mesh (fewest triangles): meshlabserver prints no
  timing, so its process time with the filter minus its process time with an empty script on the
  same files (reading and writing the same mesh);
- Blender 3.4, Tris to Quads (defaults): the operator call, timed inside Blender.
Not a test: it only prints figures.
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time

build = sys.argv[1]
sys.path.insert(0, os.path.join(build, "lib", "python3.11", "site-packages"))
from tritoquad import vtkTriangleToQuadFilter  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader  # noqa: E402
from peer_scripts import (BLENDER_SCRIPT, MESHLAB_NOTHING, MESHLAB_SCRIPT, write_mesh,  # noqa: E402
                          write_text)

REPEATS = 3


def best_of(run):
    return min(run() for _ in range(REPEATS))


def ours(mesh, mode):
    def run():
        f = vtkTriangleToQuadFilter()
        f.SetInputData(mesh)
        f.SetAllQuadMode(mode)
        start = time.perf_counter()
        f.Update()
        return time.perf_counter() - start
    return best_of(run)


def main():
    work = tempfile.mkdtemp(prefix="tritoquad_peer_speed_")
    meshlab = shutil.which("meshlabserver")
    blender = shutil.which("blender")
    print("| mesh | triangles | tool | mode | conversion (s) | TriToQuad conforming faster by |")
    print("|---|---:|---|---|---:|---:|")
    for path in sys.argv[2:]:
        name = os.path.splitext(os.path.basename(path))[0]
        reader = vtkXMLPolyDataReader()
        reader.SetFileName(path)
        reader.Update()
        mesh = reader.GetOutput()
        n = mesh.GetNumberOfCells()
        conforming = ours(mesh, vtkTriangleToQuadFilter.CONFORMING)
        dominant = ours(mesh, vtkTriangleToQuadFilter.KEEP_TRIANGLES)
        print("| %s | %d | TriToQuad | conforming (default) | %.3f | |" % (name, n, conforming))
        print("| %s | %d | TriToQuad | quad-dominant | %.3f | |" % (name, n, dominant), flush=True)
        if meshlab:
            ply = os.path.join(work, name + ".ply")
            write_mesh(mesh, ply)
            out = os.path.join(work, name + "_meshlab.ply")
            scripts = {}
            for key, text in (("filter", MESHLAB_SCRIPT), ("nothing", MESHLAB_NOTHING)):
                scripts[key] = os.path.join(work, key + ".mlx")
                write_text(scripts[key], text)

            def process(key):
                def run():
                    start = time.perf_counter()
                    subprocess.run([meshlab, "-i", ply, "-o", out, "-s", scripts[key]],
                                   capture_output=True, text=True, check=True)
                    return time.perf_counter() - start
                return run
            seconds = best_of(process("filter")) - best_of(process("nothing"))
            print("| %s | %d | MeshLab 2020.09 | Quad-Dominant (process with - without it) | "
                  "%.3f | %.1f |" % (name, n, seconds, seconds / conforming), flush=True)
        if blender:
            obj = os.path.join(work, name + ".obj")
            write_mesh(mesh, obj)
            script = os.path.join(work, "blender_tris_to_quads.py")
            write_text(script, BLENDER_SCRIPT)
            out = os.path.join(work, name + "_blender.obj")

            def run():
                result = subprocess.run([blender, "-b", "--factory-startup", "--python", script,
                                         "--", obj, out], capture_output=True, text=True)
                return [float(line.split()[1]) for line in result.stdout.splitlines()
                        if line.startswith("TRITOQUAD_SECONDS")][0]
            seconds = best_of(run)
            print("| %s | %d | Blender 3.4 | Tris to Quads (operator) | %.3f | %.1f |" % (
                name, n, seconds, seconds / conforming), flush=True)
    shutil.rmtree(work)


if __name__ == "__main__":
    main()
