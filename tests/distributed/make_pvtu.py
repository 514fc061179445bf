#!/usr/bin/python3
"""Writes a .vtu as a .pvtu of PIECES pieces with VTK's own parallel writer, each piece's cells extracted as
the writer asks for them (vtkExtractUnstructuredGridPiece, no ghost cells), for the per-piece loading tests.

usage: make_pvtu.py SOURCE.vtu OUT.pvtu PIECES [raw] [slabs]

raw: the pieces' arrays appended uncompressed and unencoded (as a solver writing for speed would), instead of
VTK's default (appended, zlib, base64). slabs: the cells ordered by their centres' x first (vtkAppendFilter
of vtkExtractCells slabs), so that each piece is a slab of the domain, as a solver's domain decomposition
gives, instead of a run of the file's cell order (which, on a mesh in no spatial order, puts nearly every
point in every piece).
"""
import sys

import vtk
from vtk.util import numpy_support


def in_slabs(grid, pieces):
    centres = vtk.vtkCellCenters()
    centres.SetInputData(grid)
    centres.Update()
    x = numpy_support.vtk_to_numpy(centres.GetOutput().GetPoints().GetData())[:, 0]
    order = x.argsort(kind="stable")
    append = vtk.vtkAppendFilter()
    for k in range(pieces):
        ids = vtk.vtkIdList()
        for i in order[len(order) * k // pieces:len(order) * (k + 1) // pieces]:
            ids.InsertNextId(int(i))
        extract = vtk.vtkExtractCells()
        extract.SetInputData(grid)
        extract.SetCellList(ids)
        extract.Update()
        append.AddInputData(extract.GetOutput())
    append.Update()
    return append.GetOutput()


def main():
    source, out, pieces = sys.argv[1], sys.argv[2], int(sys.argv[3])
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(source)
    r.Update()
    extract = vtk.vtkExtractUnstructuredGridPiece()
    grid = r.GetOutput()
    if "slabs" in sys.argv[4:]:
        grid = in_slabs(grid, pieces)
    extract.SetInputData(grid)
    w = vtk.vtkXMLPUnstructuredGridWriter()
    w.SetInputConnection(extract.GetOutputPort())
    w.SetFileName(out)
    w.SetNumberOfPieces(pieces)
    w.SetStartPiece(0)
    w.SetEndPiece(pieces - 1)
    if "raw" in sys.argv[4:]:
        w.SetDataModeToAppended()
        w.EncodeAppendedDataOff()
        w.SetCompressorTypeToNone()
    if w.Write() != 1:
        sys.exit("writing %s failed" % out)


if __name__ == "__main__":
    main()
