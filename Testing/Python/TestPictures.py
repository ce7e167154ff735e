"""pvbatch test: the picture script runs and its PNGs show something, and differ before/after.

Usage: xvfb-run -a pvbatch TestPictures.py RENDER_SCRIPT PLUGIN_SO DATA_DIR OUTPUT_DIR
"""
import os
import runpy
import sys

import numpy
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

script, plugin, data, out = sys.argv[1:5]
sys.argv = [script, plugin, data, out]
runpy.run_path(script, run_name="__main__")


def pixels(path):
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    return vtk_to_numpy(image.GetPointData().GetScalars()).astype(float)


failures = 0
names = ["hemisphere_uniform", "hemisphere_scattered", "torus"]
for name in names:
    before = pixels(os.path.join(out, name + "_triangles.png"))
    after = pixels(os.path.join(out, name + "_quads.png"))
    # Not blank: many distinct colours and a spread of values; before and after differ.
    for label, image in (("triangles", before), ("quads", after)):
        colours = len(numpy.unique(image[:, :3], axis=0))
        if colours < 50 or image[:, :3].std() < 10:
            print("FAIL %s_%s.png looks blank (%d colours)" % (name, label, colours))
            failures += 1
    if before.shape != after.shape or numpy.abs(before - after).mean() < 5:
        print("FAIL %s: the before and after pictures do not differ" % name)
        failures += 1
    # The quality stage: All Points moves the quads of the scattered hemisphere visibly.
    unsmoothed = pixels(os.path.join(out, name + "_unsmoothed.png"))
    smoothed = pixels(os.path.join(out, name + "_all_points.png"))
    if name == "hemisphere_scattered" and numpy.abs(unsmoothed - smoothed).mean() < 1:
        print("FAIL %s: the pictures before and after smoothing do not differ" % name)
        failures += 1
histogram = pixels(os.path.join(out, "quality_histogram.png"))
if len(numpy.unique(histogram[:, :3], axis=0)) < 5:
    print("FAIL the histogram looks blank")
    failures += 1
print("pictures: %d failure(s)" % failures)
if failures:
    # An exception makes pvbatch exit non-zero (sys.exit inside pvbatch crashes its teardown).
    raise RuntimeError("%d picture check(s) failed" % failures)
