"""pvpython test: load the plugin, run every mode on the Data/ samples, check the output.

Usage: pvpython TestPlugin.py PLUGIN_SO DATA_DIR
"""
import sys

from paraview import servermanager
from paraview.simple import LoadPlugin, XMLPolyDataReader

plugin, data = sys.argv[1], sys.argv[2]
LoadPlugin(plugin, ns=globals())
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)


def cell_types(polydata):
    counts = {}
    for i in range(polydata.GetNumberOfCells()):
        counts[polydata.GetCellType(i)] = counts.get(polydata.GetCellType(i), 0) + 1
    return counts


TRIANGLE, QUAD = 5, 9
for sample in ["hemisphere_uniform.vtp", "hemisphere_scattered.vtp", "torus.vtp"]:
    reader = XMLPolyDataReader(FileName=[data + "/" + sample])
    reader.UpdatePipeline()
    triangles = reader.GetDataInformation().GetNumberOfCells()
    f = TrianglesToQuads(Input=reader)  # noqa: F821 (defined by LoadPlugin)
    # The properties of the panel, with their defaults.
    check(f.PairingStrategy == "Advancing Front", "default PairingStrategy")
    check(abs(f.FeatureAngle - 30.0) < 1e-12, "default FeatureAngle")
    check(f.MinimumQuality == 0.0, "default MinimumQuality")
    check(f.RepairLeftovers == 1, "default RepairLeftovers")
    check(f.AllQuadMode == "Conforming", "default AllQuadMode")
    check(f.InteriorPoint == "Incenter", "default InteriorPoint")
    results = {}
    for mode in ["Conforming", "Hanging Nodes", "Subdivide All", "Flip Walks", "Keep Triangles"]:
        f.AllQuadMode = mode
        f.UpdatePipeline()
        out = servermanager.Fetch(f)
        types = cell_types(out)
        results[mode] = types
        cd, pd = out.GetCellData(), out.GetPointData()
        for name in ["vtkOriginalCellIds", "vtkPairedCellIds", "TriToQuadOrigin"]:
            check(cd.GetArray(name) is not None, "%s %s: cell array %s" % (sample, mode, name))
        check(pd.GetArray("HangingNode") is not None, "%s %s: HangingNode" % (sample, mode))
        check(out.GetFieldData().GetArray("InputTriangles").GetValue(0) == triangles,
              "%s %s: summary InputTriangles" % (sample, mode))
        if mode != "Keep Triangles":
            check(types.get(TRIANGLE, 0) == 0, "%s %s: no triangles left" % (sample, mode))
        print("%s %-14s %s" % (sample, mode, {"quads": types.get(QUAD, 0),
                                             "triangles": types.get(TRIANGLE, 0)}))
    kept = results["Keep Triangles"]
    # Keep Triangles: every input triangle is in one quad or kept.
    check(2 * kept.get(QUAD, 0) + kept.get(TRIANGLE, 0) == triangles, sample + ": pairing count")
    check(results["Hanging Nodes"].get(QUAD, 0) == kept.get(QUAD, 0) + 3 * kept.get(TRIANGLE, 0),
          sample + ": 3 quads per isolated triangle")
    check(results["Subdivide All"].get(QUAD, 0) ==
          4 * kept.get(QUAD, 0) + 3 * kept.get(TRIANGLE, 0), sample + ": subdivide all count")
    # Flip Walks joins isolated triangles without new points: never more quads than Conforming.
    check(results["Flip Walks"].get(QUAD, 0) <= results["Conforming"].get(QUAD, 0),
          sample + ": flip walks no more quads than conforming")

# Greedy strategy and the region array through the proxy.
f.PairingStrategy = "Greedy"
f.AllQuadMode = "Keep Triangles"
f.UpdatePipeline()
check(cell_types(servermanager.Fetch(f)).get(QUAD, 0) > 0, "greedy strategy gives quads")

# The help text is the proxy's documentation.
doc = f.SMProxy.GetDocumentation()
check("advancing" in (doc.GetDescription() or "").lower(), "proxy documentation")
check("Feature Angle" in (doc.GetDescription() or ""), "documentation names the properties")
check(f.GetProperty("FeatureAngle").SMProperty.GetDocumentation() is not None,
      "property documentation")

# Python trace records the filter and its properties, as a GUI session's trace does.
from paraview import smtrace  # noqa: E402

smtrace.start_trace()
traced = TrianglesToQuads(Input=reader, AllQuadMode="Hanging Nodes", FeatureAngle=45.0)  # noqa
trace = smtrace.stop_trace()
print(trace[trace.find("# create a new 'Triangles To Quads'"):].split("#=")[0])
check("TrianglesToQuads(" in trace, "trace records the filter")
check("AllQuadMode = 'Hanging Nodes'" in trace, "trace records AllQuadMode")
check("FeatureAngle = 45.0" in trace, "trace records FeatureAngle")

if failures:
    print("%d failure(s)" % len(failures))
    sys.exit(1)
print("TestPlugin: OK")
