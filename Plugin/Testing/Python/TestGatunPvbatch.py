"""pvbatch test of the Gatun plugin: load it, write a .gtn, open it with OpenDataFile, volume
render it and check the screenshot is not blank.

    xvfb-run -a pvbatch TestGatunPvbatch.py <GatunPlugin.so> <scratch directory>

Exits non-zero (AssertionError) on any failed check.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from paraview import simple  # noqa: E402

import gatun_sample  # noqa: E402

plugin, scratch = sys.argv[1], sys.argv[2]
os.makedirs(scratch, exist_ok=True)
simple.LoadPlugin(plugin, remote=False, ns=globals())

# ---- write through the plugin's writer, read through the reader factory ----------------------
path = os.path.join(scratch, "wavelet.gtn")
source = gatun_sample.make_sample(path)
source_info = source.GetDataInformation()
expected_range = source.PointData["RTData"].GetRange()

reader = simple.OpenDataFile(path)
assert reader is not None, "OpenDataFile found no reader for " + path
assert reader.GetXMLName() == "GatunReader", "OpenDataFile chose " + reader.GetXMLName()
assert list(reader.PointArrayStatus) == ["RTData"], reader.PointArrayStatus
reader.UpdatePipeline()
info = reader.GetDataInformation()
assert info.GetDataSetTypeAsString() == "vtkUnstructuredGrid", info.GetDataSetTypeAsString()
assert info.GetNumberOfPoints() == gatun_sample.EXPECTED_POINTS == source_info.GetNumberOfPoints(), \
    "points: %d" % info.GetNumberOfPoints()
assert info.GetNumberOfCells() == gatun_sample.EXPECTED_CELLS == source_info.GetNumberOfCells(), \
    "cells: %d" % info.GetNumberOfCells()
got_range = reader.PointData["RTData"].GetRange()
assert got_range == expected_range, "RTData range %s != %s" % (got_range, expected_range)
print("read %d points, %d tetrahedra, RTData range %s"
      % (info.GetNumberOfPoints(), info.GetNumberOfCells(), got_range))

# Deselecting the only point array: the reader does not decode it.
reader.PointArrayStatus = []
reader.UpdatePipeline()
assert reader.PointData.GetArray("RTData") is None, "RTData still read after deselection"
reader.PointArrayStatus = ["RTData"]
reader.UpdatePipeline()

# ---- volume rendering (ParaView's standard unstructured-grid volume mapper) ------------------
view = gatun_sample.black_view()
display = simple.Show(reader, view)
display.SetRepresentationType("Volume")
simple.ColorBy(display, ("POINTS", "RTData"))
display.RescaleTransferFunctionToDataRange(True, False)
assert display.Representation == "Volume", display.Representation
view.ResetCamera()
camera = view.GetActiveCamera()
camera.Azimuth(30)
camera.Elevation(20)
view.ResetCamera()


def screenshot_stats(name):
    pixels = gatun_sample.screenshot_rgb(view, os.path.join(scratch, name))
    return len(pixels), gatun_sample.lit_pixels(pixels), len(set(pixels))


n, lit, colours = screenshot_stats("volume.png")
print("volume rendering: %d of %d pixels lit, %d distinct colours" % (lit, n, colours))
assert lit > 0.05 * n, "volume rendering is (nearly) blank: %d of %d pixels lit" % (lit, n)
assert colours > 50, "volume rendering has only %d distinct colours" % colours

# The check itself can fail: with the mesh hidden the same view is blank.
simple.Hide(reader, view)
n, lit, colours = screenshot_stats("hidden.png")
assert lit == 0, "empty view has %d lit pixels; the blank check is not measuring the mesh" % lit
print("all checks passed")
