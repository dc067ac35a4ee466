#!/usr/bin/python3
"""Volume-render a compressed tetrahedral mesh while it decodes, from Python.

usage: PYTHONPATH=<build>/lib/python3/dist-packages /usr/bin/python3 render_gtn.py \
           [IN.gtn] OUT.png [--size W H]

Without IN.gtn it makes a small curvilinear grid split into tetrahedra with a "density" point
array and writes it as OUT.gtn first. vtkGatunStreamingRayCaster streams the file itself
(SetFileName: no vtkUnstructuredGrid is built) in an offscreen render window; the picture is
saved as OUT.png. Needs an X display (run under xvfb-run without one). Exit status 0 on success.
"""
import math
import os
import sys

from vtkmodules.vtkCommonCore import vtkFloatArray, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction, vtkStructuredGrid
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderWindow, vtkRenderer,
                                         vtkVolume, vtkVolumeProperty, vtkWindowToImageFilter)
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the OpenGL render window)

import vtkGatun


def make_grid(ni=30, nj=40, nk=20):
    sg = vtkStructuredGrid()
    sg.SetDimensions(ni, nj, nk)
    points = vtkPoints()
    density = vtkFloatArray()
    density.SetName("density")
    for k in range(nk):
        for j in range(nj):
            for i in range(ni):
                theta, r = 4.7 * j / (nj - 1), 1.0 + i / (ni - 1)
                x, y, z = r * math.cos(theta), r * math.sin(theta), 0.1 * k
                points.InsertNextPoint(x, y, z)
                density.InsertNextValue(math.exp(-x * x - y * y) + z)
    sg.SetPoints(points)
    sg.GetPointData().SetScalars(density)
    tetrahedralize = vtkDataSetTriangleFilter()  # 5 tetrahedra per hexahedron
    tetrahedralize.SetInputData(sg)
    tetrahedralize.Update()
    return tetrahedralize.GetOutput()


def main(argv):
    args, size = [], (480, 360)
    i = 1
    while i < len(argv):
        if argv[i] == "--size" and i + 2 < len(argv):
            size = (int(argv[i + 1]), int(argv[i + 2]))
            i += 3
        else:
            args.append(argv[i])
            i += 1
    if not 1 <= len(args) <= 2:
        print(__doc__, file=sys.stderr)
        return 2
    png = args[-1]
    gtn = args[0] if len(args) == 2 else os.path.splitext(png)[0] + ".gtn"
    if len(args) == 1:
        writer = vtkGatun.vtkGatunWriter()
        writer.SetInputData(make_grid())
        writer.SetFileName(gtn)
        if writer.Write() != 1:
            return 1
        print("wrote", gtn)

    mapper = vtkGatun.vtkGatunStreamingRayCaster()
    mapper.SetFileName(gtn)  # stream the file itself; default scalar: its first point array
    scalar_range = [0.0, 1.0]
    if not mapper.ComputeScalarRange(scalar_range):  # streams that one array once
        return 1
    lo, hi = scalar_range

    color = vtkColorTransferFunction()
    color.AddRGBPoint(lo, 0.23, 0.30, 0.75)
    color.AddRGBPoint(0.5 * (lo + hi), 0.87, 0.87, 0.87)
    color.AddRGBPoint(hi, 0.71, 0.02, 0.15)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(hi, 0.8)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    b = mapper.GetBounds()
    diagonal = math.sqrt((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2)
    prop.SetScalarOpacityUnitDistance(diagonal / 20.0)

    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    renderer = vtkRenderer()
    renderer.AddVolume(volume)
    renderer.SetBackground(0.1, 0.1, 0.15)
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(*size)
    window.AddRenderer(renderer)
    renderer.ResetCamera()
    camera = renderer.GetActiveCamera()
    camera.Azimuth(30)
    camera.Elevation(25)
    camera.OrthogonalizeViewUp()
    renderer.ResetCameraClippingRange()
    window.Render()
    if not mapper.GetLastRenderSucceeded():
        return 1
    print("%s: scalar range [%g, %g], %d tetrahedra decoded, %d touched, peak %d live, %.3f s"
          % (gtn, lo, hi, mapper.GetTetsDecoded(), mapper.GetTetsTouched(),
             mapper.GetPeakLiveTets(), mapper.GetTotalSeconds()))

    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.ReadFrontBufferOff()
    grab.ShouldRerenderOff()
    writer = vtkPNGWriter()
    writer.SetInputConnection(grab.GetOutputPort())
    writer.SetFileName(png)
    writer.Write()
    print("wrote %s (%dx%d)" % (png, size[0], size[1]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
