"""Meshes for the automatic scene's tests, written by VTK's own writer: VTK's wavelet source (vtkRTAnalyticSource,
a smooth field with one dominant range) as hexahedra with point data, and as voxels with cell data only.

usage: make_auto_scene_meshes.py OUT_FOLDER
"""
import os
import sys

import vtk


def unstructured(algorithm):
    append = vtk.vtkAppendFilter()
    append.SetInputConnection(algorithm.GetOutputPort())
    append.Update()
    return append.GetOutput()


def write(grid, path):
    w = vtk.vtkXMLUnstructuredGridWriter()
    w.SetFileName(path)
    w.SetInputData(grid)
    w.SetDataModeToBinary()
    if not w.Write():
        sys.exit("cannot write " + path)


def main(out):
    wavelet = vtk.vtkRTAnalyticSource()
    wavelet.SetWholeExtent(-12, 12, -12, 12, -12, 12)
    # As hexahedra (VTK_HEXAHEDRON), not the voxels vtkAppendFilter would keep.
    explicit = vtk.vtkImageDataToExplicitStructuredGrid()
    explicit.SetInputConnection(wavelet.GetOutputPort())
    to_hexes = vtk.vtkExplicitStructuredGridToUnstructuredGrid()
    to_hexes.SetInputConnection(explicit.GetOutputPort())
    to_hexes.Update()
    hexes = to_hexes.GetOutput()
    write(hexes, os.path.join(out, "wavelet-hex.vtu"))

    to_cells = vtk.vtkPointDataToCellData()
    to_cells.SetInputConnection(wavelet.GetOutputPort())
    to_cells.Update()
    cells = unstructured(to_cells)
    cells.GetPointData().Initialize()
    write(cells, os.path.join(out, "wavelet-cells.vtu"))


if __name__ == "__main__":
    main(sys.argv[1])
