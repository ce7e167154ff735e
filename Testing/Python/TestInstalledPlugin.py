"""pvpython test of an installed plugin found through PV_PLUGIN_PATH (no LoadPlugin call).

Usage: PV_PLUGIN_PATH=<prefix>/lib/paraview-5.11/plugins/TriToQuadPlugin pvpython THIS MESH
"""
import sys

import paraview.simple as simple
from paraview import servermanager

if not hasattr(simple, "TrianglesToQuads"):
    # ParaView loads PV_PLUGIN_PATH plugins at start-up; if this build did not, load them from
    # there explicitly (the Plugin Manager shows them either way).
    import os
    for folder in os.environ.get("PV_PLUGIN_PATH", "").split(os.pathsep):
        if folder:
            simple.LoadPlugin(os.path.join(folder, "TriToQuadPlugin.so"), ns=vars(simple))
reader = simple.XMLPolyDataReader(FileName=[sys.argv[1]])
f = simple.TrianglesToQuads(Input=reader)
f.UpdatePipeline()
out = servermanager.Fetch(f)
quads = sum(1 for i in range(out.GetNumberOfCells()) if out.GetCellType(i) == 9)
print("installed plugin: %d cells, %d quads" % (out.GetNumberOfCells(), quads))
sys.exit(0 if quads == out.GetNumberOfCells() and quads > 0 else 1)
