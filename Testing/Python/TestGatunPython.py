#!/usr/bin/python3
"""Python round trip through the wrapped vtkGatun module (import vtkGatun).

usage: PYTHONPATH=<build>/lib/python3/dist-packages /usr/bin/python3 TestGatunPython.py \
           --temp DIR [--vtu FILE.vtu ...]

Checks, comparing raw bytes (memoryview of the VTK arrays), never values printed by eye:
  * a grid built here (float64 points, float32/float64/int16 arrays, component names, field data
    with a string array, active scalars/vectors) written with vtkGatunWriter and read back with
    vtkGatunReader is identical: point bytes, connectivity, cell order, cell types, every array,
    active attributes, field data;
  * each --vtu file round trips exactly with KeepOriginalOrder on, and order-free with it off;
  * the reader's array selection from Python; CanReadFile; errors (missing file, hexahedron) are
    reported through VTK's error events and do not raise or crash.
"""
import argparse
import math
import os
import sys

from vtkmodules.vtkCommonCore import (vtkCommand, vtkDoubleArray, vtkFloatArray, vtkPoints,
                                      vtkShortArray, vtkStringArray, vtkIntArray)
from vtkmodules.vtkCommonDataModel import (VTK_HEXAHEDRON, VTK_TETRA, vtkDataSetAttributes,
                                           vtkStructuredGrid, vtkUnstructuredGrid)
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING

import vtkGatun  # the module under test

failures = []


def check(ok, what):
    if not ok:
        print("FAIL:", what)
        failures.append(what)


class Errors:
    """Collects the ErrorEvents of one VTK object (so they are checked, not just printed)."""

    def __init__(self, obj):
        self.messages = []
        obj.AddObserver(vtkCommand.ErrorEvent, self.on_error)

    @calldata_type(VTK_STRING)
    def on_error(self, caller, event, calldata=None):
        self.messages.append(str(calldata))


def raw(array):
    """The array's bytes (tuple-major), or its strings for a vtkStringArray."""
    if array is None:
        return None
    if isinstance(array, vtkStringArray):
        return [array.GetValue(i) for i in range(array.GetNumberOfValues())]
    if array.GetNumberOfValues() == 0:
        return b""
    return bytes(memoryview(array))


def describe(array):
    names = None
    if array.HasAComponentName():
        names = [array.GetComponentName(c) for c in range(array.GetNumberOfComponents())]
    return (array.GetName(), array.GetDataType(), array.GetNumberOfComponents(),
            array.GetNumberOfTuples(), names)


def active(attrs):
    return [_active_index(attrs, k) for k in range(vtkDataSetAttributes.NUM_ATTRIBUTES)]


def _active_index(attrs, kind):
    array = attrs.GetAbstractAttribute(kind)
    if array is None:
        return -1
    for i in range(attrs.GetNumberOfArrays()):
        if attrs.GetAbstractArray(i) is array:
            return i
    return -2


def cells(grid):
    out = []
    for c in range(grid.GetNumberOfCells()):
        ids = grid.GetCell(c).GetPointIds()
        out.append((grid.GetCellType(c), tuple(ids.GetId(k) for k in range(ids.GetNumberOfIds()))))
    return out


def compare_exact(expected, actual, where):
    check(expected.GetNumberOfPoints() == actual.GetNumberOfPoints(), where + ": point count")
    check(expected.GetNumberOfCells() == actual.GetNumberOfCells(), where + ": cell count")
    if expected.GetNumberOfPoints() and actual.GetNumberOfPoints():
        ep, ap = expected.GetPoints().GetData(), actual.GetPoints().GetData()
        check(ep.GetDataType() == ap.GetDataType(), where + ": point type")
        check(raw(ep) == raw(ap), where + ": point coordinate bytes")
    check(cells(expected) == cells(actual), where + ": cell types, connectivity and cell order")
    for kind in ("GetPointData", "GetCellData", "GetFieldData"):
        e, a = getattr(expected, kind)(), getattr(actual, kind)()
        check(e.GetNumberOfArrays() == a.GetNumberOfArrays(), where + ": " + kind + " array count")
        for i in range(min(e.GetNumberOfArrays(), a.GetNumberOfArrays())):
            ea, aa = e.GetAbstractArray(i), a.GetAbstractArray(i)
            check(describe(ea) == describe(aa),
                  "%s: %s array %d metadata %s != %s" % (where, kind, i, describe(ea), describe(aa)))
            check(raw(ea) == raw(aa), "%s: %s array %d (%s) bytes" % (where, kind, i, ea.GetName()))
        if kind != "GetFieldData":
            check(active(e) == active(a), "%s: %s active attributes %s != %s"
                  % (where, kind, active(e), active(a)))


def point_keys(grid):
    """Per point: coordinate bytes + the bytes of every point array's tuple."""
    pts = raw(grid.GetPoints().GetData()) if grid.GetNumberOfPoints() else b""
    w = grid.GetPoints().GetData().GetDataTypeSize() * 3 if grid.GetNumberOfPoints() else 0
    arrays = []
    pd = grid.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        a = pd.GetAbstractArray(i)
        arrays.append((raw(a), a.GetDataTypeSize() * a.GetNumberOfComponents()))
    keys = []
    for p in range(grid.GetNumberOfPoints()):
        k = pts[p * w:(p + 1) * w]
        for data, width in arrays:
            k += data[p * width:(p + 1) * width]
        keys.append(k)
    return keys


EVEN = [(0, 1, 2, 3), (0, 2, 3, 1), (0, 3, 1, 2), (1, 0, 3, 2), (1, 2, 0, 3), (1, 3, 2, 0),
        (2, 0, 1, 3), (2, 1, 3, 0), (2, 3, 0, 1), (3, 0, 2, 1), (3, 1, 0, 2), (3, 2, 1, 0)]


def compare_unordered(expected, actual, where):
    check(expected.GetNumberOfPoints() == actual.GetNumberOfPoints(), where + ": point count")
    check(expected.GetNumberOfCells() == actual.GetNumberOfCells(), where + ": cell count")
    ek, ak = point_keys(expected), point_keys(actual)
    check(sorted(ek) == sorted(ak), where + ": multiset of (coordinates + point data) bytes")
    rank = {k: i for i, k in enumerate(sorted(set(ek)))}

    def tets(grid, keys):
        cd = grid.GetCellData()
        data = [(raw(cd.GetAbstractArray(i)),
                 cd.GetAbstractArray(i).GetDataTypeSize() * cd.GetAbstractArray(i).GetNumberOfComponents())
                for i in range(cd.GetNumberOfArrays())]
        out = []
        for c, (t, ids) in enumerate(cells(grid)):
            r = [rank.get(keys[i], -1) for i in ids]
            if t == VTK_TETRA:
                r = min(tuple(r[p] for p in perm) for perm in EVEN)
            out.append((t, tuple(r), b"".join(d[c * w:(c + 1) * w] for d, w in data)))
        return sorted(out)

    check(tets(expected, ek) == tets(actual, ak),
          where + ": multiset of (type, oriented vertices, cell data)")


def write(grid, path, keep_order=True, pieces=1):
    w = vtkGatun.vtkGatunWriter()
    errors = Errors(w)
    w.SetInputData(grid)
    w.SetFileName(path)
    w.SetKeepOriginalOrder(keep_order)
    w.SetNumberOfPieces(pieces)
    ok = w.Write()
    return ok, errors.messages


def read(path, disable_point=None):
    r = vtkGatun.vtkGatunReader()
    errors = Errors(r)
    r.SetFileName(path)
    if disable_point:
        r.UpdateInformation()
        r.SetPointArrayStatus(disable_point, 0)
    r.Update()
    return r.GetOutput(), errors.messages


def build_grid():
    ni, nj, nk = 7, 6, 5
    sg = vtkStructuredGrid()
    sg.SetDimensions(ni, nj, nk)
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    rho = vtkFloatArray()
    rho.SetName("density")
    vel = vtkDoubleArray()
    vel.SetName("velocity")
    vel.SetNumberOfComponents(3)
    for c, n in enumerate("uvw"):
        vel.SetComponentName(c, n)
    tag = vtkShortArray()
    tag.SetName("tag")
    for k in range(nk):
        for j in range(nj):
            for i in range(ni):
                t = 1.5 * math.pi * j / (nj - 1)
                r = 1.0 + i / (ni - 1)
                x, y, z = r * math.cos(t), r * math.sin(t), 0.5 * k + 0.1 * math.sin(3 * t)
                pts.InsertNextPoint(x, y, z)
                rho.InsertNextValue(1.0 / (1.0 + x * x + y * y))
                vel.InsertNextTuple3(-y, x, math.pi * z)
                tag.InsertNextValue((i * 7 + j * 13 + k * 31) % 200 - 100)
    sg.SetPoints(pts)
    sg.GetPointData().AddArray(rho)
    sg.GetPointData().AddArray(vel)
    sg.GetPointData().AddArray(tag)
    sg.GetPointData().SetActiveScalars("density")
    sg.GetPointData().SetActiveVectors("velocity")
    tri = vtkDataSetTriangleFilter()
    tri.SetInputData(sg)
    tri.Update()
    grid = vtkUnstructuredGrid()
    grid.ShallowCopy(tri.GetOutput())
    grid.SetPoints(pts)  # the filter makes float points; its point order is the input's
    cid = vtkIntArray()
    cid.SetName("cell_id")
    for c in range(grid.GetNumberOfCells()):
        cid.InsertNextValue(c * 3 - 7)
    grid.GetCellData().AddArray(cid)
    notes = vtkStringArray()
    notes.SetName("notes")
    for s in ("made in Python", "", "\u00fcnic\u00f6de"):
        notes.InsertNextValue(s)
    grid.GetFieldData().AddArray(notes)
    time = vtkDoubleArray()
    time.SetName("TimeValue")
    time.InsertNextValue(2.5)
    grid.GetFieldData().AddArray(time)
    return grid


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--temp", required=True)
    parser.add_argument("--vtu", nargs="*", default=[])
    args = parser.parse_args()
    os.makedirs(args.temp, exist_ok=True)
    print("vtkGatun module:", vtkGatun.__file__ if hasattr(vtkGatun, "__file__") else vtkGatun)

    grid = build_grid()
    path = os.path.join(args.temp, "python_grid.gtn")
    ok, msgs = write(grid, path)
    check(ok == 1 and not msgs, "write the Python-built grid: %s %s" % (ok, msgs))
    check(vtkGatun.vtkGatunReader().CanReadFile(path) == 1, "CanReadFile on the written file")
    out, msgs = read(path)
    check(not msgs, "read the Python-built grid: %s" % msgs)
    compare_exact(grid, out, "python grid")
    print("python grid: %d points, %d tetrahedra, %d bytes"
          % (grid.GetNumberOfPoints(), grid.GetNumberOfCells(), os.path.getsize(path)))

    # array selection
    partial, msgs = read(path, disable_point="velocity")
    check(not msgs, "read with velocity disabled: %s" % msgs)
    check(partial.GetPointData().GetArray("velocity") is None, "disabled array is absent")
    check(raw(partial.GetPointData().GetArray("density")) == raw(grid.GetPointData().GetArray("density")),
          "other arrays still bit-exact with one disabled")

    # order not kept
    path2 = os.path.join(args.temp, "python_grid.noorder.gtn")
    ok, msgs = write(grid, path2, keep_order=False)
    check(ok == 1 and not msgs, "write without order: %s" % msgs)
    out2, msgs = read(path2)
    check(not msgs, "read without order: %s" % msgs)
    compare_unordered(grid, out2, "python grid, no order")

    # pieces: a multi-piece file reads back bit for bit, and two processes' shares split it
    path3 = os.path.join(args.temp, "python_grid.pieces.gtn")
    ok, msgs = write(grid, path3, pieces=3)
    check(ok == 1 and not msgs, "write in 3 pieces: %s" % msgs)
    out3, msgs = read(path3)
    check(not msgs, "read 3 pieces: %s" % msgs)
    compare_exact(grid, out3, "python grid, 3 pieces")
    r = vtkGatun.vtkGatunReader()
    r.SetFileName(path3)
    r.UpdateInformation()
    check(r.GetNumberOfFilePieces() == 3, "NumberOfFilePieces %d" % r.GetNumberOfFilePieces())
    share_cells = 0
    for rank in (0, 1):
        r.UpdatePiece(rank, 2, 0)
        share_cells += r.GetOutput().GetNumberOfCells()
        check(0 < r.GetOutput().GetNumberOfCells() < grid.GetNumberOfCells(),
              "share %d of 2 holds part of the mesh" % rank)
    check(share_cells == grid.GetNumberOfCells(), "the two shares hold every cell once")
    os.remove(path3)

    for vtu in args.vtu:
        xr = vtkXMLUnstructuredGridReader()
        xr.SetFileName(vtu)
        xr.Update()
        g = xr.GetOutput()
        name = os.path.splitext(os.path.basename(vtu))[0]
        for keep in (True, False):
            p = os.path.join(args.temp, "%s.%s.py.gtn" % (name, "order" if keep else "noorder"))
            ok, msgs = write(g, p, keep_order=keep)
            check(ok == 1 and not msgs, "%s: write: %s" % (name, msgs))
            o, msgs = read(p)
            check(not msgs, "%s: read: %s" % (name, msgs))
            (compare_exact if keep else compare_unordered)(g, o, "%s (%s)" % (name, "order" if keep else "no order"))
            print("%s: %d points, %d cells, order %s: %d bytes" % (
                name, g.GetNumberOfPoints(), g.GetNumberOfCells(), keep, os.path.getsize(p)))
            os.remove(p)

    # errors: reported, not raised, no crash
    missing = os.path.join(args.temp, "does-not-exist.gtn")
    out, msgs = read(missing)
    check(len(msgs) > 0, "reading a missing file reports an error")
    check(any("does-not-exist.gtn" in m for m in msgs), "the error names the file: %s" % msgs)
    check(vtkGatun.vtkGatunReader().CanReadFile(missing) == 0, "CanReadFile(missing) == 0")
    # CanReadFile looks at the header only: a damaged .gtn is still one (reading it then says
    # what is wrong), another format or an unknown version is not.
    with open(path, "rb") as f:
        data = f.read()
    damaged = os.path.join(args.temp, "python_damaged.gtn")
    with open(damaged, "wb") as f:
        f.write(data[: len(data) // 2])
    check(vtkGatun.vtkGatunReader().CanReadFile(damaged) == 1, "CanReadFile(truncated .gtn) == 1")
    out, msgs = read(damaged)
    check(out.GetNumberOfCells() == 0 and any("python_damaged.gtn" in m for m in msgs),
          "reading the truncated file reports an error naming it: %s" % msgs)
    future = os.path.join(args.temp, "python_future.gtn")
    with open(future, "wb") as f:
        f.write(data[:8] + bytes([9, 0]) + data[10:])
    check(vtkGatun.vtkGatunReader().CanReadFile(future) == 0, "CanReadFile(version 9) == 0")
    notgtn = os.path.join(args.temp, "python_not_gtn.txt")
    with open(notgtn, "w") as f:
        f.write("not a mesh\n")
    check(vtkGatun.vtkGatunReader().CanReadFile(notgtn) == 0, "CanReadFile(text file) == 0")
    for p in (damaged, future, notgtn):
        os.remove(p)
    hexgrid = vtkUnstructuredGrid()
    hp = vtkPoints()
    for p in [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]:
        hp.InsertNextPoint(p)
    hexgrid.SetPoints(hp)
    hexgrid.InsertNextCell(VTK_HEXAHEDRON, 8, list(range(8)))
    hexpath = os.path.join(args.temp, "python_hex.gtn")
    ok, msgs = write(hexgrid, hexpath)
    check(ok != 1, "writing a hexahedron fails")
    check(any("hexahedron" in m.lower() for m in msgs), "the error names the hexahedron: %s" % msgs)
    check(not os.path.exists(hexpath), "no file left after the failed write")

    for p in (path, path2):
        if not failures:
            os.remove(p)
    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
