"""Test data and helpers for the plugin's pvbatch and GUI tests, made with ParaView itself.

make_sample(path) writes a tetrahedralized Wavelet (21^3 points, 40000 tetrahedra, point scalar
RTData; make_sample(path, points=N): N^3 points) through the plugin's GatunWriter proxy (File > Save Data's writer factory) and returns the
source proxy it wrote. The plugin must be loaded first.

screenshot_rgb(view, path) saves a 400x300 screenshot of `view` and returns its pixels as a list
of (r, g, b) tuples.

As a script (pvbatch gatun_sample.py <GatunPlugin.so> <out.gtn> [gatun.png projected.png]
[--pieces N] [--reuse]) it loads the plugin and writes the file (in N pieces; --reuse: not at
all, the file exists), for tests that need a .gtn before ParaView starts; with
the PNG names it also saves gatun_volume_screenshot() of the file read back as "Gatun Volume"
and as "Volume" (the built-in session's images for the client/server test).
"""
import os
import sys

from paraview import simple

EXPECTED_POINTS = 21 * 21 * 21
EXPECTED_CELLS = 20 * 20 * 20 * 5


def make_sample(path, pieces=1, points=None):
    wavelet = simple.Wavelet()
    if points is not None:  # points^3 instead of the Wavelet's default 21^3
        wavelet.WholeExtent = [-(points // 2), points - 1 - points // 2] * 3
    tetrahedra = simple.Tetrahedralize(Input=wavelet)
    tetrahedra.UpdatePipeline()
    if os.path.exists(path):
        os.remove(path)
    writer = simple.CreateWriter(path, tetrahedra)
    if writer is None or writer.GetXMLName() != "GatunWriter":
        raise RuntimeError("the writer factory did not choose GatunWriter for %s (got %s)"
                           % (path, writer and writer.GetXMLName()))
    writer.TryGenericCompressors = 0  # faster; the default (1) is covered by the C++ test
    writer.NumberOfPieces = pieces
    writer.UpdatePipeline()
    del writer
    if not os.path.isfile(path) or os.path.getsize(path) == 0:
        raise RuntimeError("GatunWriter did not write %s" % path)
    return tetrahedra


def read_png(path):
    """The pixels of a PNG file as a list of (r, g, b) tuples, bottom row first."""
    from vtkmodules.vtkIOImage import vtkPNGReader
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    scalars = reader.GetOutput().GetPointData().GetScalars()
    if scalars is None:
        raise RuntimeError("cannot read " + path)
    return [tuple(int(scalars.GetComponent(i, c)) for c in range(3))
            for i in range(scalars.GetNumberOfTuples())]


def screenshot_rgb(view, path):
    if os.path.exists(path):
        os.remove(path)
    simple.SaveScreenshot(path, view, ImageResolution=[400, 300])
    if not os.path.isfile(path):
        raise RuntimeError("no screenshot " + path)
    return read_png(path)


def compare(a, b):
    """Differences between two equal-size screenshots, in levels of 255: per channel (r, g, b)
    the maximum, mean and RMS of |a - b|, and per pixel the largest channel difference."""
    if len(a) != len(b):
        raise ValueError("images of %d and %d pixels" % (len(a), len(b)))
    n = float(len(a))
    stats = {"max": [], "mean": [], "rms": []}
    for c in range(3):
        d = [abs(p[c] - q[c]) for p, q in zip(a, b)]
        stats["max"].append(max(d))
        stats["mean"].append(sum(d) / n)
        stats["rms"].append((sum(x * x for x in d) / n) ** 0.5)
    stats["pixel"] = [max(abs(x - y) for x, y in zip(p, q)) for p, q in zip(a, b)]
    return stats


def as_vtk_ray_cast_displays(pixels, width, height):
    """`pixels` (a width x height image, rows bottom-up as vtkPNGReader gives them) as VTK's
    vtkUnstructuredGridVolumeRayCastMapper would put the same picture on screen: its rays go
    through pixel corners instead of centres (half a pixel), and vtkRayCastImageDisplayHelper
    draws its image as a texture whose coordinates run from the first texel centre to the last
    with linear filtering (stretched by W/(W-1), H/(H-1)). Screen pixel x then shows the
    mapper's texel (x + 0.5)(W - 1)/W, i.e. the true image at that position minus half a pixel.
    Bilinear, clamped at the borders."""
    def source(i, n):
        t = (i + 0.5) * (n - 1) / float(n) - 0.5
        t = min(max(t, 0.0), n - 1.0)
        i0 = min(int(t), n - 2) if n > 1 else 0
        return i0, t - i0

    xs = [source(x, width) for x in range(width)]
    out = []
    for y in range(height):
        y0, fy = source(y, height)
        row0, row1 = y0 * width, min(y0 + 1, height - 1) * width
        for x0, fx in xs:
            x1 = min(x0 + 1, width - 1)
            a, b = pixels[row0 + x0], pixels[row0 + x1]
            c, d = pixels[row1 + x0], pixels[row1 + x1]
            out.append(tuple(int(round((1 - fy) * ((1 - fx) * a[k] + fx * b[k]) +
                                       fy * ((1 - fx) * c[k] + fx * d[k]))) for k in range(3)))
    return out


def psnr(stats):
    """PSNR in dB of the difference compare() measured, over all three channels."""
    import math
    rms = (sum(r * r for r in stats["rms"]) / 3.0) ** 0.5
    return float("inf") if rms == 0 else 20 * math.log10(255.0 / rms)


def describe(stats):
    """One line for the test log: max / mean / RMS per channel (r, g, b), in /255."""
    return "; ".join("%s max %d mean %.3f rms %.3f" % (ch, stats["max"][c], stats["mean"][c],
                                                        stats["rms"][c])
                     for c, ch in enumerate("rgb"))


def black_view():
    """A new 400x300 render view on black without the orientation axes: the tests' scene."""
    view = simple.CreateView("RenderView")
    view.ViewSize = [400, 300]
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]
    return view


def show_scene(source, representation="Gatun Volume"):
    """Show `source` as `representation` ("Gatun Volume", or "Volume": Projected tetra) coloured
    by RTData in a new 400x300 view on black, from an oblique camera: the scene of the
    client/server test and of the benchmark, set up the same way in every session. Returns
    (view, display)."""
    view = black_view()
    display = simple.Show(source, view)
    display.SetRepresentationType(representation)
    simple.ColorBy(display, ("POINTS", "RTData"))
    display.RescaleTransferFunctionToDataRange(True, False)
    view.ResetCamera()
    camera = view.GetActiveCamera()
    camera.Azimuth(30)
    camera.Elevation(20)
    view.ResetCamera()
    return view, display


def gatun_volume_screenshot(source, path, representation="Gatun Volume"):
    """show_scene(), and the screenshot's pixels. Returns (pixels, view, display)."""
    view, display = show_scene(source, representation)
    return screenshot_rgb(view, path), view, display


def info(proxy, name):
    """An information-only property of `proxy`, fetched again from the server."""
    proxy.UpdatePropertyInformation()
    return proxy.GetProperty(name).GetData()


def lit_pixels(pixels, threshold=8):
    """Pixels brighter than `threshold` in some channel (the tests render on black)."""
    return sum(1 for rgb in pixels if max(rgb) > threshold)


if __name__ == "__main__":
    # --pieces N: write the file in N pieces; --reuse: render the existing file, write nothing
    # (for runs under mpiexec, where the pipeline that makes the sample is distributed);
    # --beside-clip: also render the Gatun Volume beside a Clip of the reader (which makes the
    # reader give its mesh) and fail unless the image stays the same within 1/255: under
    # mpiexec every rank renders what it streams, and a rank without a share of the file must
    # not stream it all.
    args, pieces, reuse = sys.argv[1:], 1, False
    beside_clip = "--beside-clip" in args
    if beside_clip:
        args.remove("--beside-clip")
    if "--reuse" in args:
        args.remove("--reuse")
        reuse = True
    if "--pieces" in args:
        at = args.index("--pieces")
        pieces = int(args[at + 1])
        del args[at:at + 2]
    if len(args) not in (2, 4):
        sys.exit("usage: pvbatch gatun_sample.py <GatunPlugin.so> <out.gtn> [gatun.png projected.png]"
                 " [--pieces N] [--reuse] [--beside-clip]")
    sys.argv[1:] = args
    simple.LoadPlugin(sys.argv[1], remote=False, ns=globals())
    if not reuse:
        make_sample(sys.argv[2], pieces)
        print("wrote", sys.argv[2], "in", pieces, "piece(s)")
    if len(sys.argv) == 5:
        mesh = simple.OpenDataFile(sys.argv[2])
        for png, representation in ((sys.argv[3], "Gatun Volume"), (sys.argv[4], "Volume")):
            pixels, view, _ = gatun_volume_screenshot(mesh, png, representation)
            if beside_clip and representation == "Gatun Volume":
                clip = simple.Clip(Input=mesh)
                beside = screenshot_rgb(view, png.replace(".png", "-beside-clip.png"))
                stats = compare(pixels, beside)
                print("Gatun Volume beside a Clip of the reader vs alone: " + describe(stats))
                if max(stats["max"]) > 1:
                    sys.exit("a Clip of the reader changed the Gatun Volume")
                simple.Delete(clip)
                del clip
            # Hidden: a streaming Gatun Volume gives the reader's output back to the mesh.
            simple.Hide(mesh, view)
            if lit_pixels(pixels) < 0.05 * len(pixels):
                sys.exit("the reference image %s is blank" % png)
            print("wrote", png)
