"""Check a screenshot written by an example: its size, and that the mesh is on it.

    pvbatch check_screenshot.py IMAGE.png W H

Passes when the image is W x H and more than 5% of its pixels differ from the background (the
colour of the corner pixel) by more than 8 levels in some channel, with more than 50 colours.
"""
import sys

from vtkmodules.vtkIOImage import vtkPNGReader

path, width, height = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
reader = vtkPNGReader()
if not reader.CanReadFile(path):
    sys.exit("not a PNG file: " + path)
reader.SetFileName(path)
reader.Update()
image = reader.GetOutput()
dims = image.GetDimensions()
if (dims[0], dims[1]) != (width, height):
    sys.exit("%s is %dx%d, expected %dx%d" % (path, dims[0], dims[1], width, height))
scalars = image.GetPointData().GetScalars()
pixels = [tuple(int(scalars.GetComponent(i, c)) for c in range(3))
          for i in range(scalars.GetNumberOfTuples())]
background = pixels[0]
lit = sum(1 for p in pixels if max(abs(a - b) for a, b in zip(p, background)) > 8)
colours = len(set(pixels))
print("%s: %dx%d, %d of %d pixels differ from the background %s, %d colours"
      % (path, dims[0], dims[1], lit, len(pixels), background, colours))
if lit <= 0.05 * len(pixels) or colours <= 50:
    sys.exit("the mesh is not on the screenshot")
