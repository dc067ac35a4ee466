"""Still renders in pvbatch: "Gatun Volume" (streaming the .gtn) against ParaView's own "Volume"
representation with its Projected tetra and Bunyk ray cast mappers, same mesh, colour map,
opacity and view, in one run (prints figures, asserts nothing about speed).

    run_with_xvfb.sh pvbatch BenchmarkGatunVolume.py <GatunPlugin.so> <scratch directory>
        [--points N] [--sizes 400x300,1280x1024] [--renders K]

The mesh: a Wavelet of N^3 points (default 21: 40,000 tetrahedra), tetrahedralized and saved
as .gtn by the plugin's writer (gatun_sample.make_sample). Each representation renders K + 1 times per size (default K = 4), the camera turned by
half a degree before each, so nothing drawn before is reused: the first render (the mesh read
and, for ParaView's mappers, their set-up) and the median of the next K. Ratios are to Gatun
Volume's median. The process's peak resident set is printed at the end (one process holds all
three representations, so it is not per representation). Exits non-zero when a representation
does not render with the expected mapper or draws a blank image.
"""
import argparse
import os
import resource
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from paraview import simple  # noqa: E402

import gatun_sample  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("plugin")
parser.add_argument("scratch")
parser.add_argument("--points", type=int, default=21)
parser.add_argument("--sizes", default="400x300,1280x1024")
parser.add_argument("--renders", type=int, default=4)
args = parser.parse_args()
sizes = [tuple(int(v) for v in s.split("x")) for s in args.sizes.split(",")]
os.makedirs(args.scratch, exist_ok=True)
simple.LoadPlugin(args.plugin, remote=False, ns=globals())

n = args.points
path = os.path.join(args.scratch, "wavelet-%d.gtn" % n)
gatun_sample.make_sample(path, points=n)

reader = simple.OpenDataFile(path)
reader.UpdatePipeline()
cells = reader.GetDataInformation().GetNumberOfCells()
# ParaView's own representation first: it sets up the colour map and opacity function all share.
view, display = gatun_sample.show_scene(reader, "Volume")
camera = view.GetActiveCamera()

# (representation, ParaView's mapper choice, the class that must have drawn the image)
CONFIGS = [
    ("Gatun Volume", None, "vtkGatunStreamingRayCaster"),
    ("Volume", "Projected tetra", "vtkProjectedTetrahedraMapper"),
    ("Volume", "Bunyk ray cast", "vtkUnstructuredGridVolumeRayCastMapper"),
]


def drawing_mapper():
    active = display.GetClientSideObject().GetActiveRepresentation()
    return active.GetActiveVolumeMapper()


def screenshot(width, height):
    """The view's pixels, at its own size."""
    path = os.path.join(args.scratch, "last.png")
    if os.path.exists(path):
        os.remove(path)
    simple.SaveScreenshot(path, view, ImageResolution=[width, height])
    return gatun_sample.read_png(path)


print("%s: %d tetrahedra, %d^3 points, .gtn %d bytes; still renders, pvbatch, %d cores"
      % (os.path.basename(path), cells, n, os.path.getsize(path), os.cpu_count()))
print("%-10s %-34s %9s %9s %9s  %s" % ("size", "representation", "first s", "median s", "max s",
                                        "median / Gatun Volume's"))
failures = []
for width, height in sizes:
    view.ViewSize = [width, height]
    gatun_median = None
    for representation, mapper, expected in CONFIGS:
        display.SetRepresentationType(representation)
        if mapper:
            display.SelectMapper = mapper
        times = []
        for _ in range(args.renders + 1):
            camera.Azimuth(0.5)
            start = time.perf_counter()
            simple.Render(view)
            times.append(time.perf_counter() - start)
        drew = drawing_mapper()
        lit = gatun_sample.lit_pixels(screenshot(width, height))
        if not drew.IsA(expected) or lit == 0:
            failures.append("%dx%d %s: drawn by %s, %d pixels lit"
                            % (width, height, representation, drew.GetClassName(), lit))
        median = statistics.median(times[1:])
        if gatun_median is None:
            gatun_median = median
        name = representation + (" (%s)" % mapper if mapper else "")
        print("%-10s %-34s %9.3f %9.3f %9.3f  %.2fx" % ("%dx%d" % (width, height), name, times[0], median,
                                                       max(times[1:]), median / gatun_median), flush=True)
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print("peak resident set of this pvbatch: %.1f MiB" % (peak / 1024.0))
if failures:
    print("FAILED: " + "; ".join(failures), file=sys.stderr)
    sys.exit(1)
