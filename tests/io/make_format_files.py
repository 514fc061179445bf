#!/usr/bin/python3
"""Writes, with third-party writers, the same grid in the formats the readers take beside .vtu, for the format
tests: VTK's parallel writer (.pvtu with 1, 3 and 7 pieces, and a larger grid in 3), VTK's writer with its LZ4 and
LZMA compressors, and meshio's Gmsh writers (.msh 2.2 and 4.1, ASCII and binary; only when python3-meshio is
installed) for the same grid and for a small grid of every volume cell type (mixed.vtu, written by VTK).

usage: make_format_files.py SOURCE.vtu OUT_DIR
"""
import os
import sys

import vtk


def read_vtu(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def write_pvtu(grid, path, pieces):
    # The pieces are extracted from the whole grid as the parallel writer asks for them (no ghost cells).
    extract = vtk.vtkExtractUnstructuredGridPiece()
    extract.SetInputData(grid)
    w = vtk.vtkXMLPUnstructuredGridWriter()
    w.SetInputConnection(extract.GetOutputPort())
    w.SetFileName(path)
    w.SetNumberOfPieces(pieces)
    w.SetStartPiece(0)
    w.SetEndPiece(pieces - 1)
    if w.Write() != 1:
        sys.exit("writing %s failed" % path)


def large_grid():
    """663,552 tetrahedra (48^3 blocks) with point fields: a joined grid of over 16 MB, whose arrays are populated on
    every core (src/io/sized_together.h), where the other grids here take the small path."""
    src = vtk.vtkCellTypeSource()
    src.SetCellType(vtk.VTK_TETRA)
    src.SetBlocksDimensions(48, 48, 48)
    elevation = vtk.vtkElevationFilter()
    elevation.SetInputConnection(src.GetOutputPort())
    elevation.Update()
    return elevation.GetOutput()


def write_compressed(grid, path, compressor, mode):
    w = vtk.vtkXMLUnstructuredGridWriter()
    w.SetInputData(grid)
    w.SetFileName(path)
    getattr(w, "SetCompressorTypeTo" + compressor)()
    getattr(w, "SetDataModeTo" + mode)()
    if w.Write() != 1:
        sys.exit("writing %s failed" % path)


def mixed_grid():
    """Blocks of hexahedra, wedges, pyramids and tetrahedra side by side, a point field and a cell field."""
    append = vtk.vtkAppendFilter()
    for k, cell in enumerate((vtk.VTK_HEXAHEDRON, vtk.VTK_WEDGE, vtk.VTK_PYRAMID, vtk.VTK_TETRA)):
        src = vtk.vtkCellTypeSource()
        src.SetCellType(cell)
        src.SetBlocksDimensions(2, 2, 2)
        move = vtk.vtkTransformFilter()
        t = vtk.vtkTransform()
        t.Translate(2.5 * k, 0, 0)
        move.SetTransform(t)
        move.SetInputConnection(src.GetOutputPort())
        append.AddInputConnection(move.GetOutputPort())
    append.Update()
    grid = vtk.vtkUnstructuredGrid()
    grid.DeepCopy(append.GetOutput())
    f = vtk.vtkDoubleArray()
    f.SetName("f")
    for i in range(grid.GetNumberOfPoints()):
        x, y, z = grid.GetPoint(i)
        f.InsertNextValue(x + 2 * y + 3 * z)
    grid.GetPointData().AddArray(f)
    c = vtk.vtkDoubleArray()
    c.SetName("c")
    for i in range(grid.GetNumberOfCells()):
        c.InsertNextValue(0.5 * i)
    grid.GetCellData().AddArray(c)
    return grid


def write_vtu(grid, path):
    w = vtk.vtkXMLUnstructuredGridWriter()
    w.SetInputData(grid)
    w.SetFileName(path)
    if w.Write() != 1:
        sys.exit("writing %s failed" % path)


def write_msh(vtu, out, stem):
    try:
        import meshio
    except ImportError:
        return
    import warnings
    mesh = meshio.read(vtu)
    if len(mesh.cells) > 1:
        # MSH 4.1 groups nodes and elements by entity: cell block k is volume k + 1 with its nodes (the blocks of
        # mixed_grid share no node).
        import numpy
        dim_tags = numpy.tile([3, 1], (len(mesh.points), 1))
        for k, block in enumerate(mesh.cells):
            dim_tags[block.data.ravel(), 1] = k + 1
        mesh.point_data["gmsh:dim_tags"] = dim_tags
        for key in ("gmsh:geometrical", "gmsh:physical"):
            mesh.cell_data[key] = [numpy.full(len(block.data), k + 1) for k, block in enumerate(mesh.cells)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for fmt, version in (("gmsh22", "22"), ("gmsh", "41")):
            for binary in (False, True):
                name = "%s-%s-%s.msh" % (stem, version, "binary" if binary else "ascii")
                meshio.write(os.path.join(out, name), mesh, file_format=fmt, binary=binary)


def main():
    source, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    grid = read_vtu(source)
    for n in (1, 3, 7):
        write_pvtu(grid, os.path.join(out, "pieces%d.pvtu" % n), n)
    write_pvtu(large_grid(), os.path.join(out, "large3.pvtu"), 3)
    for compressor in ("LZ4", "LZMA"):
        for mode in ("Appended", "Binary"):
            write_compressed(grid, os.path.join(out, "%s-%s.vtu" % (compressor.lower(), mode.lower())), compressor, mode)
    write_msh(source, out, "onera")
    mixed = os.path.join(out, "mixed.vtu")
    write_vtu(mixed_grid(), mixed)
    write_msh(mixed, out, "mixed")


if __name__ == "__main__":
    main()
