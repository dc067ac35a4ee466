#!/usr/bin/python3
"""Compress and decompress a tetrahedral mesh with Gatun from Python.

usage: PYTHONPATH=<build>/lib/python3/dist-packages /usr/bin/python3 gatun_example.py \
           [IN.vtu] OUT.gtn

Without IN.vtu it makes a small curvilinear grid split into tetrahedra with a "density" point
array, writes OUT.gtn with vtkGatunWriter, reads it back with vtkGatunReader and checks that
the coordinates and the point arrays came back bit for bit. Exit status 0 on success.
"""
import math
import os
import sys

from vtkmodules.vtkCommonCore import vtkFloatArray, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkStructuredGrid
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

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
    if len(argv) not in (2, 3):
        print(__doc__)
        return 2
    out = argv[-1]
    if len(argv) == 3:
        r = vtkXMLUnstructuredGridReader()
        r.SetFileName(argv[1])
        r.Update()
        grid = r.GetOutput()
    else:
        grid = make_grid()

    writer = vtkGatun.vtkGatunWriter()
    writer.SetInputData(grid)
    writer.SetFileName(out)
    writer.SetKeepOriginalOrder(True)
    if writer.Write() != 1:
        print("writing", out, "failed")
        return 1
    print("%d points, %d tetrahedra -> %s: %d bytes"
          % (grid.GetNumberOfPoints(), grid.GetNumberOfCells(), out, os.path.getsize(out)))

    reader = vtkGatun.vtkGatunReader()
    reader.SetFileName(out)
    reader.Update()
    back = reader.GetOutput()
    print("read back: %d points, %d tetrahedra" % (back.GetNumberOfPoints(), back.GetNumberOfCells()))

    same = (back.GetNumberOfPoints() == grid.GetNumberOfPoints()
            and back.GetNumberOfCells() == grid.GetNumberOfCells()
            and bytes(memoryview(back.GetPoints().GetData())) == bytes(memoryview(grid.GetPoints().GetData())))
    pd, bd = grid.GetPointData(), back.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        a = pd.GetArray(i)
        b = bd.GetArray(a.GetName())
        same = same and b is not None and bytes(memoryview(a)) == bytes(memoryview(b))
    print("bit-exact:", "yes" if same else "NO")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
