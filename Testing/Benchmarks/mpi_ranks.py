"""Distributed conversion, timed strictly: the wall time of the whole update, every rank included.

Usage: mpirun -np N pvbatch --symmetric mpi_ranks.py MESH.vtp WORK_DIR [REPEATS]

mpi_scaling.py times the filter's update as rank 0 sees it, and rank 0 can return before another
rank has finished. Here every rank runs the VTK filter on its own piece (the pieces mpi_scaling.py
wrote into WORK_DIR, WORK_DIR/pieces_of_N_R.vtp: run it first with the same N; with N = 1, MESH
itself), with barriers before and after each update: the time between the barriers is the wall
time of the distributed conversion. REPEATS updates (default 7); printed per rank for the fastest:
its wall time, its output cells and the seconds of each step of the run (TriToQuadStageSeconds,
which include the time a rank waits for the others in the steps' collective calls). Rank counts
should be alternated in one period (the machine's timings drift by tens of percent from one hour
to the next). Not a test: it only prints figures.
"""
import os
import sys
import time

from tritoquad import vtkTriangleToQuadFilter
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
from vtkmodules.vtkParallelCore import vtkMultiProcessController

path, work = sys.argv[1:3]
repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 7
controller = vtkMultiProcessController.GetGlobalController()
rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()

reader = vtkXMLPolyDataReader()
reader.SetFileName(
    path if ranks == 1 else os.path.join(work, "pieces_of_%d_%d.vtp" % (ranks, rank)))
reader.Update()
converter = vtkTriangleToQuadFilter()
converter.SetInputData(reader.GetOutput())

best, steps = None, []
for _ in range(repeats):
    controller.Barrier()
    start = time.perf_counter()
    converter.Modified()
    converter.UpdatePiece(rank, ranks, 0)
    controller.Barrier()
    seconds = time.perf_counter() - start
    if best is None or seconds < best:
        best = seconds
        stages = converter.GetOutput().GetFieldData().GetArray("TriToQuadStageSeconds")
        steps = [(stages.GetComponentName(k), stages.GetComponent(0, k))
                 for k in range(stages.GetNumberOfComponents())]
print("ranks %d, rank %d: wall %.3f s (best of %d), %d cells; steps: %s" % (
    ranks, rank, best, repeats, converter.GetOutput().GetNumberOfCells(),
    ", ".join("%s %.3f" % step for step in steps)), flush=True)
