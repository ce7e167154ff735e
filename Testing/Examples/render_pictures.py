"""Example: before/after pictures and a quality histogram, rendered with pvbatch.

  xvfb-run -a pvbatch render_pictures.py PLUGIN_SO DATA_DIR OUTPUT_DIR [MESH_FILE ...]

For each mesh (default: the paper's hemispheres and torus from DATA_DIR, a marching-cubes
isosurface standing in for a scanned model, and the OpenCASCADE sample head.stl when installed):
NAME_triangles.png (the input with its edges), NAME_quads.png (the conforming all-quad output
with the default options, cells coloured by QuadQuality, with edges), NAME_unsmoothed.png (the
same with Smoothing Off: before the quality stage) and NAME_all_points.png (Smoothing All Points,
the best quads); and quality_histogram.png, the distribution of QuadQuality for each mesh, with
the quality stage off, default (New Points) and All Points (matplotlib). The OCC
"head" is a machined part (Debian ships no scanned model), meshed by a CAD tessellator: long thin
triangles, which make poor quads.
"""
import os
import sys

from paraview.simple import (ColorBy, Contour, CreateView, Delete, GetColorTransferFunction,
                             GetScalarBar, Hide, LoadPlugin, OpenDataFile, Render,
                             SaveScreenshot, Show, Wavelet, servermanager)
from vtkmodules.util.numpy_support import vtk_to_numpy

plugin, data, out = sys.argv[1:4]
meshes = sys.argv[4:] or [os.path.join(data, "hemisphere_uniform.vtp"),
                          os.path.join(data, "hemisphere_scattered.vtp"),
                          os.path.join(data, "torus.vtp")]
if len(sys.argv) == 4:
    # What scan users hold is mostly a marching-cubes surface of volume data (CT, MRI, fused
    # depth scans); Debian ships no scanned mesh, so the isosurface of ParaView's Wavelet
    # source stands in for one.
    meshes.append("wavelet_isosurface")
    if os.path.exists("/usr/share/opencascade/data/stl/head.stl"):
        meshes.append("/usr/share/opencascade/data/stl/head.stl")
LoadPlugin(plugin, ns=globals())
os.makedirs(out, exist_ok=True)

view = CreateView("RenderView")
view.ViewSize = [480, 400]
view.OrientationAxesVisibility = 0
view.Background = [1.0, 1.0, 1.0]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass
histogram = {}
for path in meshes:
    name = os.path.splitext(os.path.basename(path))[0]
    if path == "wavelet_isosurface":
        reader = Contour(Input=Wavelet(WholeExtent=[-30, 30, -30, 30, -30, 30]),
                         ContourBy=["POINTS", "RTData"], Isosurfaces=[160.0])
    else:
        reader = OpenDataFile(path)
    quads = TrianglesToQuads(Input=reader)  # noqa: F821 (defined by LoadPlugin)
    quads.ComputeQuality = 1
    quads.MergePoints = 1 if path.lower().endswith(".stl") else 0

    shown = Show(reader, view)
    shown.SetRepresentationType("Surface With Edges")
    shown.ColorArrayName = ["POINTS", ""]
    shown.DiffuseColor = [0.85, 0.85, 0.9]
    shown.EdgeColor = [0.1, 0.1, 0.3]
    view.ResetCamera()
    camera = view.GetActiveCamera()
    camera.Elevation(35)
    camera.Azimuth(20)
    view.ResetCamera()
    Render(view)
    SaveScreenshot(os.path.join(out, name + "_triangles.png"), view, ImageResolution=[480, 400])
    Hide(reader, view)

    for suffix, smoothing in (("_quads", "New Points"), ("_unsmoothed", "Off"),
                              ("_all_points", "All Points")):
        quads.Smoothing = smoothing
        shown = Show(quads, view)
        shown.SetRepresentationType("Surface With Edges")
        ColorBy(shown, ("CELLS", "QuadQuality"))
        lut = GetColorTransferFunction("QuadQuality")
        lut.ApplyPreset("Viridis (matplotlib)", True)
        lut.RescaleTransferFunction(0.0, 1.0)
        bar = GetScalarBar(lut, view)
        bar.Title = "quad quality (eta)"
        bar.ComponentTitle = ""
        bar.TitleColor = [0.0, 0.0, 0.0]
        bar.LabelColor = [0.0, 0.0, 0.0]
        shown.SetScalarBarVisibility(view, True)
        shown.EdgeColor = [0.1, 0.1, 0.1]
        Render(view)
        SaveScreenshot(os.path.join(out, name + suffix + ".png"), view, ImageResolution=[480, 400])
        shown.SetScalarBarVisibility(view, False)
        Hide(quads, view)

        values = vtk_to_numpy(servermanager.Fetch(quads).GetCellData().GetArray("QuadQuality"))
        histogram[(name, smoothing)] = values[values == values]  # drop NaN (non-quads)
    Delete(quads)
    Delete(reader)

import matplotlib  # noqa: E402 (after ParaView, which sets up its Python)
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

figure, panels = plt.subplots(1, 3, figsize=(12, 3.6), dpi=80, sharey=True)
for axes, smoothing in zip(panels, ("Off", "New Points", "All Points")):
    for (name, variant), values in histogram.items():
        if variant == smoothing:
            axes.hist(values, bins=40, range=(0.0, 1.0), histtype="step", density=True,
                      label="%s (mean %.2f)" % (name, values.mean()))
    axes.set_xlabel("quad quality eta (1 = rectangle)")
    axes.set_title("conforming, Smoothing %s%s" % (smoothing,
                                                   " (default)" if smoothing == "New Points"
                                                   else ""))
    axes.legend(fontsize=7)
panels[0].set_ylabel("density")
figure.tight_layout()
figure.savefig(os.path.join(out, "quality_histogram.png"))
print("pictures written to", out)
