#!/usr/bin/env python3
"""Writes the steps of tests/io/series_reader_test.cpp with VTK's own XML writer into OUTDIR: a small
tetrahedral grid (a 4 x 3 x 3 point block split into tetrahedra) with point arrays p and q and cell array c.
  a0.vtu, a1.vtu  appended base64 zlib; a1 has other p and c values, the same points and cells (a field-only change)
  r2.vtu          appended raw, uncompressed: a1's grid written otherwise (other bytes, the same decoded values)
  r3.vtu          r2 with two vertices of cell 0 swapped: other connectivity bytes, the same sizes
  i4.vtu          inline binary LZ4 of a1's grid, i5.vtu the same with other p values
  x6.vtu, x7.vtu  ascii, field-only change
  a8.vtu          appended base64 zlib of r3's grid: other connectivity bytes than a1's, the same sizes
usage: make_series_steps.py OUTDIR
"""
import os
import sys

import numpy as np
import vtk
from vtk.util import numpy_support


def block():
    image = vtk.vtkImageData()
    image.SetDimensions(4, 3, 3)
    tets = vtk.vtkDataSetTriangleFilter()
    tets.SetInputData(image)
    tets.Update()
    grid = vtk.vtkUnstructuredGrid()
    grid.DeepCopy(tets.GetOutput())
    return grid


def with_fields(grid, scale):
    n, m = grid.GetNumberOfPoints(), grid.GetNumberOfCells()
    for name, values, data in (("p", np.arange(n) * scale, grid.GetPointData()),
                               ("q", np.arange(n) * 0.5, grid.GetPointData()),
                               ("c", np.arange(m) * scale + 1, grid.GetCellData())):
        a = numpy_support.numpy_to_vtk(values.astype(np.float64), deep=1, array_type=vtk.VTK_DOUBLE)
        a.SetName(name)
        data.RemoveArray(name)
        data.AddArray(a)
    grid.GetPointData().SetActiveScalars("p")
    return grid


def write(grid, path, mode):
    w = vtk.vtkXMLUnstructuredGridWriter()
    w.SetFileName(path)
    w.SetInputData(grid)
    if mode == "appended-zlib":
        w.SetDataModeToAppended()
        w.SetCompressorTypeToZLib()
    elif mode == "appended-raw":
        w.SetDataModeToAppended()
        w.SetEncodeAppendedData(0)
        w.SetCompressorTypeToNone()
    elif mode == "binary-lz4":
        w.SetDataModeToBinary()
        w.SetCompressorTypeToLZ4()
    else:
        w.SetDataModeToAscii()
    if w.Write() != 1:
        sys.exit("vtkXMLUnstructuredGridWriter failed on " + path)


def main():
    out = sys.argv[1]
    base = block()
    write(with_fields(base, 1.0), os.path.join(out, "a0.vtu"), "appended-zlib")
    g1 = with_fields(base, 2.0)
    write(g1, os.path.join(out, "a1.vtu"), "appended-zlib")
    write(g1, os.path.join(out, "r2.vtu"), "appended-raw")
    swapped = vtk.vtkUnstructuredGrid()
    swapped.DeepCopy(g1)
    ids = numpy_support.vtk_to_numpy(swapped.GetCells().GetConnectivityArray())
    ids[0], ids[1] = ids[1], ids[0]
    swapped.GetCells().Modified()
    write(swapped, os.path.join(out, "r3.vtu"), "appended-raw")
    write(swapped, os.path.join(out, "a8.vtu"), "appended-zlib")
    write(g1, os.path.join(out, "i4.vtu"), "binary-lz4")
    write(with_fields(base, 3.0), os.path.join(out, "i5.vtu"), "binary-lz4")
    write(with_fields(base, 1.0), os.path.join(out, "x6.vtu"), "ascii")
    write(with_fields(base, 4.0), os.path.join(out, "x7.vtu"), "ascii")


if __name__ == "__main__":
    main()
