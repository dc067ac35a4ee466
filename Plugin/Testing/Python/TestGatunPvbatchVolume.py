"""pvbatch test of the plugin's "Gatun Volume" representation (vtkGatunStreamingRayCaster as a
volume mapper of ParaView's unstructured-grid volume representation).

    xvfb-run -a pvbatch TestGatunPvbatchVolume.py <GatunPlugin.so> <scratch directory>

Checks that unstructured grids offer "Gatun Volume", that it renders with
vtkGatunStreamingRayCaster (not a fallback mapper), that the image is not blank and that it
matches ParaView's own "Volume" (Projected tetra) rendering of the same mesh, colour map and
opacity: mean channel difference under 3/255 and at most 0.5% of the pixels off by more than 16.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from paraview import simple  # noqa: E402

import gatun_sample  # noqa: E402

plugin, scratch = sys.argv[1], sys.argv[2]
os.makedirs(scratch, exist_ok=True)
simple.LoadPlugin(plugin, remote=False, ns=globals())

path = os.path.join(scratch, "wavelet.gtn")
gatun_sample.make_sample(path)
reader = simple.OpenDataFile(path)
assert reader is not None and reader.GetXMLName() == "GatunReader"

view = simple.CreateView("RenderView")
view.ViewSize = [400, 300]
view.OrientationAxesVisibility = 0
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
view.Background = [0.0, 0.0, 0.0]
display = simple.Show(reader, view)
assert "Gatun Volume" in display.Representation.Available, display.Representation.Available

# ParaView's own volume rendering first: it sets up the colour map and opacity function that
# both representations share.
display.SetRepresentationType("Volume")
simple.ColorBy(display, ("POINTS", "RTData"))
display.RescaleTransferFunctionToDataRange(True, False)
view.ResetCamera()
camera = view.GetActiveCamera()
camera.Azimuth(30)
camera.Elevation(20)
view.ResetCamera()
reference = gatun_sample.screenshot_rgb(view, os.path.join(scratch, "projected-tetra.png"))

display.SetRepresentationType("Gatun Volume")
assert display.Representation == "Gatun Volume"
for name in ("GatunIntegrator", "GatunSampleDistance", "GatunNumberOfThreads", "GatunUseDepthBuffer"):
    assert name in display.ListProperties(), name + " is not a display property"
assert display.GatunIntegrator == "Exact", display.GatunIntegrator
gatun = gatun_sample.screenshot_rgb(view, os.path.join(scratch, "gatun-volume.png"))

# The representation that drew it, and its mapper (built-in session: client-side objects).
active = display.GetClientSideObject().GetActiveRepresentation()
assert active.GetClassName() == "vtkGatunVolumeRepresentation", active.GetClassName()
mapper = active.GetActiveVolumeMapper()
assert mapper.GetClassName() == "vtkGatunStreamingRayCaster", mapper.GetClassName()

n = len(gatun)
lit = gatun_sample.lit_pixels(gatun)
assert lit > 0.05 * n, "Gatun Volume image is (nearly) blank: %d of %d pixels lit" % (lit, n)
assert gatun_sample.lit_pixels(reference) > 0.05 * n, "reference image is blank"
diffs = [max(abs(a - b) for a, b in zip(p, q)) for p, q in zip(gatun, reference)]
mean = sum(diffs) / float(n)
far = sum(1 for d in diffs if d > 16)
print("Gatun Volume vs Projected tetra: %d of %d pixels lit, mean difference %.3f, max %d, "
      "%d pixels off by more than 16" % (lit, n, mean, max(diffs), far))
assert mean < 3.0, "mean difference %.3f to Projected tetra" % mean
assert far <= 0.005 * n, "%d pixels differ by more than 16 from Projected tetra" % far
print("all checks passed")
