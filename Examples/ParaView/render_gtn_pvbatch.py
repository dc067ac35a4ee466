"""Volume-render a .gtn file in ParaView (pvbatch) with Gatun's streaming ray caster.

usage (Debian's pvbatch needs the unpacked python3-paraview on PYTHONPATH, see Plugin/README.md,
and an X display: xvfb-run -a without one):

    PYTHONPATH=<build-plugin>/python3-paraview/usr/lib/python3/dist-packages \
      xvfb-run -a pvbatch render_gtn_pvbatch.py <GatunPlugin.so> IN.gtn OUT.png \
        [--array NAME] [--size W H]

Loads the plugin, opens IN.gtn (OpenDataFile picks the plugin's GatunReader), shows it with the
"Gatun Volume" representation (vtkGatunStreamingRayCaster), colours it by NAME (default: the
file's first point array), and saves a screenshot. With the representation's default
GatunStreamFromFile=1 the ray caster streams IN.gtn itself while it renders. Exit status 0 when
the screenshot was written.
"""
import argparse
import os
import sys

from paraview import simple


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("plugin", help="path of GatunPlugin.so")
    parser.add_argument("input", help="the .gtn file")
    parser.add_argument("output", help="the screenshot (.png)")
    parser.add_argument("--array", help="point array to render (default: the first)")
    parser.add_argument("--size", nargs=2, type=int, default=[600, 450], metavar=("W", "H"))
    args = parser.parse_args(argv)

    simple.LoadPlugin(args.plugin, remote=False, ns=globals())
    mesh = simple.OpenDataFile(args.input)
    if mesh is None or mesh.GetXMLName() != "GatunReader":
        sys.exit("%s: not opened by the Gatun reader (is the plugin loaded?)" % args.input)
    arrays = list(mesh.PointData.keys())
    array = args.array or (arrays[0] if arrays else None)
    if array not in arrays:
        sys.exit("%s: no point array %r (has %s)" % (args.input, array, arrays))

    view = simple.CreateView("RenderView")
    view.ViewSize = args.size
    view.OrientationAxesVisibility = 0
    display = simple.Show(mesh, view)
    display.SetRepresentationType("Gatun Volume")
    simple.ColorBy(display, ("POINTS", array))
    display.RescaleTransferFunctionToDataRange(True, False)
    display.GatunIntegrator = "Exact"
    view.ResetCamera()
    view.GetActiveCamera().Azimuth(30)
    view.GetActiveCamera().Elevation(20)
    view.ResetCamera()
    simple.SaveScreenshot(args.output, view, ImageResolution=args.size)
    if not os.path.isfile(args.output):
        sys.exit("no screenshot written to " + args.output)
    print("wrote %s (%dx%d, array %s)" % (args.output, args.size[0], args.size[1], array))


if __name__ == "__main__":
    main(sys.argv[1:])
