#!/usr/bin/python3
"""Writes Exodus II files with VTK's own Exodus writer (vtkExodusIIWriter), for the Exodus reader's tests:
onera.exo (SOURCE.vtu as one time step), series.exo (SOURCE's point field Cp shifted by 0.3 x k at step k, times
0, 0.5, 1) with step_k.vtu (the same steps as .vtu), mixed.exo and mixed.vtu (hexahedra, wedges, pyramids and
tetrahedra in blocks of their own, a point and a cell field), quadratic-CELL.exo (2 x 2 x 2 unit blocks of each
quadratic volume cell vtkCellTypeSource makes: the volume is 8), and surface-and-volume.exo (tetrahedra beside triangles, a block of
each).

usage: make_exodus_files.py SOURCE.vtu OUT_DIR
"""
import os
import sys

import numpy as np
import vtk
from vtk.util import numpy_support
from vtk.util.vtkAlgorithm import VTKPythonAlgorithmBase

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_format_files import mixed_grid, read_vtu, write_vtu  # noqa: E402

SHIFT = 0.3
TIMES = [0.0, 0.5, 1.0]


class ShiftedSteps(VTKPythonAlgorithmBase):
    """A source of TIMES steps: the grid with its point field FIELD shifted by k x SHIFT at step k."""

    def __init__(self, grid, field):
        VTKPythonAlgorithmBase.__init__(self, nInputPorts=0, nOutputPorts=1, outputType="vtkUnstructuredGrid")
        self.grid, self.field = grid, field

    def step(self, k):
        out = vtk.vtkUnstructuredGrid()
        out.DeepCopy(self.grid)
        base = numpy_support.vtk_to_numpy(self.grid.GetPointData().GetArray(self.field)).astype(np.float64)
        array = numpy_support.numpy_to_vtk(base + k * SHIFT, deep=1, array_type=vtk.VTK_DOUBLE)
        array.SetName(self.field)
        out.GetPointData().RemoveArray(self.field)
        out.GetPointData().AddArray(array)
        return out

    def RequestInformation(self, request, inInfo, outInfo):
        info = outInfo.GetInformationObject(0)
        sddp = vtk.vtkStreamingDemandDrivenPipeline
        info.Set(sddp.TIME_STEPS(), TIMES, len(TIMES))
        info.Set(sddp.TIME_RANGE(), [TIMES[0], TIMES[-1]], 2)
        return 1

    def RequestData(self, request, inInfo, outInfo):
        info = outInfo.GetInformationObject(0)
        sddp = vtk.vtkStreamingDemandDrivenPipeline
        t = info.Get(sddp.UPDATE_TIME_STEP()) if info.Has(sddp.UPDATE_TIME_STEP()) else TIMES[0]
        k = min(range(len(TIMES)), key=lambda i: abs(TIMES[i] - t))
        vtk.vtkUnstructuredGrid.GetData(outInfo).ShallowCopy(self.step(k))
        return 1


def write_exodus(path, grid=None, port=None, all_steps=False):
    w = vtk.vtkExodusIIWriter()
    w.SetFileName(path)
    if port is not None:
        w.SetInputConnection(port)
    else:
        w.SetInputData(grid)
    w.SetWriteAllTimeSteps(all_steps)
    if w.Write() != 1:
        sys.exit("writing %s failed" % path)


def cells(cell_type):
    src = vtk.vtkCellTypeSource()
    src.SetCellType(cell_type)
    src.SetBlocksDimensions(2, 2, 2)
    src.Update()
    return src.GetOutput()


def surface_and_volume():
    append = vtk.vtkAppendFilter()
    append.AddInputData(cells(vtk.VTK_TETRA))
    tris = vtk.vtkTransformFilter()
    move = vtk.vtkTransform()
    move.Translate(5, 0, 0)
    tris.SetTransform(move)
    tris.SetInputData(cells(vtk.VTK_TRIANGLE))
    append.AddInputConnection(tris.GetOutputPort())
    append.Update()
    return append.GetOutput()


def main():
    source, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    grid = read_vtu(source)
    write_exodus(os.path.join(out, "onera.exo"), grid)
    steps = ShiftedSteps(grid, "Cp")
    write_exodus(os.path.join(out, "series.exo"), port=steps.GetOutputPort(), all_steps=True)
    for k in range(len(TIMES)):
        write_vtu(steps.step(k), os.path.join(out, "step_%d.vtu" % k))
    mixed = mixed_grid()
    write_vtu(mixed, os.path.join(out, "mixed.vtu"))
    write_exodus(os.path.join(out, "mixed.exo"), mixed)
    for name, cell in (("tetra10", vtk.VTK_QUADRATIC_TETRA), ("hex20", vtk.VTK_QUADRATIC_HEXAHEDRON),
                       ("wedge15", vtk.VTK_QUADRATIC_WEDGE),
                       ("pyramid13", vtk.VTK_QUADRATIC_PYRAMID)):
        write_exodus(os.path.join(out, "quadratic-%s.exo" % name), cells(cell))
    write_exodus(os.path.join(out, "surface-and-volume.exo"), surface_and_volume())


if __name__ == "__main__":
    main()
