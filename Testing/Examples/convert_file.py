"""Example: convert a mesh file to quads with the Triangles To Quads filter in pvpython.

  pvpython convert_file.py PLUGIN_SO INPUT OUTPUT [AllQuadMode]

INPUT is any mesh ParaView reads (.vtp, .vtu, .stl, .obj, .ply, ...); OUTPUT is written by
SaveData (format by extension). Prints the filter's summary.
"""
import sys

from paraview.simple import LoadPlugin, OpenDataFile, SaveData, servermanager

plugin, source, target = sys.argv[1:4]
mode = sys.argv[4] if len(sys.argv) > 4 else "Conforming"
LoadPlugin(plugin, ns=globals())

reader = OpenDataFile(source)
quads = TrianglesToQuads(Input=reader)  # noqa: F821 (defined by LoadPlugin)
quads.AllQuadMode = mode
quads.MergePoints = 1 if source.lower().endswith(".stl") else 0
quads.ComputeQuality = 1
SaveData(target, proxy=quads)

summary = servermanager.Fetch(quads).GetFieldData()
for name in ["InputTriangles", "OutputQuads", "KeptTriangles", "DividedTriangles", "SplitQuads",
             "AddedPoints", "HangingNodes", "QuadQualityMean", "AcceptableQuads"]:
    array = summary.GetArray(name)
    print("%-18s %s" % (name, array.GetValue(0) if array else "-"))
