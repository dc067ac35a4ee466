"""Test data and helpers for the plugin's pvbatch and GUI tests, made with ParaView itself.

make_sample(path) writes a tetrahedralized Wavelet (21^3 points, 40000 tetrahedra, point scalar
RTData) through the plugin's GatunWriter proxy (File > Save Data's writer factory) and returns the
source proxy it wrote. The plugin must be loaded first.

screenshot_rgb(view, path) saves a 400x300 screenshot of `view` and returns its pixels as a list
of (r, g, b) tuples.

As a script (pvbatch gatun_sample.py <GatunPlugin.so> <out.gtn>) it loads the plugin and writes
the file, for tests that need a .gtn before ParaView starts.
"""
import os
import sys

from paraview import simple

EXPECTED_POINTS = 21 * 21 * 21
EXPECTED_CELLS = 20 * 20 * 20 * 5


def make_sample(path):
    wavelet = simple.Wavelet()
    tetrahedra = simple.Tetrahedralize(Input=wavelet)
    tetrahedra.UpdatePipeline()
    if os.path.exists(path):
        os.remove(path)
    writer = simple.CreateWriter(path, tetrahedra)
    if writer is None or writer.GetXMLName() != "GatunWriter":
        raise RuntimeError("the writer factory did not choose GatunWriter for %s (got %s)"
                           % (path, writer and writer.GetXMLName()))
    writer.TryGenericCompressors = 0  # faster; the default (1) is covered by the C++ test
    writer.UpdatePipeline()
    del writer
    if not os.path.isfile(path) or os.path.getsize(path) == 0:
        raise RuntimeError("GatunWriter did not write %s" % path)
    return tetrahedra


def screenshot_rgb(view, path):
    from vtkmodules.vtkIOImage import vtkPNGReader
    if os.path.exists(path):
        os.remove(path)
    simple.SaveScreenshot(path, view, ImageResolution=[400, 300])
    if not os.path.isfile(path):
        raise RuntimeError("no screenshot " + path)
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    scalars = reader.GetOutput().GetPointData().GetScalars()
    return [tuple(int(scalars.GetComponent(i, c)) for c in range(3))
            for i in range(scalars.GetNumberOfTuples())]


def lit_pixels(pixels, threshold=8):
    """Pixels brighter than `threshold` in some channel (the tests render on black)."""
    return sum(1 for rgb in pixels if max(rgb) > threshold)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: pvbatch gatun_sample.py <GatunPlugin.so> <out.gtn>")
    simple.LoadPlugin(sys.argv[1], remote=False, ns=globals())
    make_sample(sys.argv[2])
    print("wrote", sys.argv[2])
