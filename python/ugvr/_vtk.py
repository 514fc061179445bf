"""Meshes from VTK and PyVista objects, through numpy views of their arrays (no VTK import needed for PyVista)."""
import numpy as np

from ._errors import UsageError
from ._mesh import Mesh

__all__ = ["from_vtk", "from_pyvista"]


def _vtk_arrays(data):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    out = {}
    for i in range(data.GetNumberOfArrays()):
        array = data.GetArray(i)  # None for string and other non-numeric arrays, skipped as the readers skip them
        if array is not None and array.GetName():
            out[array.GetName()] = vtk_to_numpy(array)
    return out


def from_vtk(grid, field=None):
    """A Mesh from a vtkUnstructuredGrid (python3-vtk9): its points, cells, cell types and numeric point and cell
    arrays, read through numpy views; its active scalars are the default field, as a file's are."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    if not hasattr(grid, "GetCells") or not hasattr(grid, "GetCellTypesArray"):
        raise UsageError.from_parts(None, None, f"from_vtk: expected a vtkUnstructuredGrid, got {type(grid).__name__}")
    if grid.GetNumberOfPoints() == 0 or grid.GetPoints() is None:
        points = np.empty((0, 3))
    else:
        points = vtk_to_numpy(grid.GetPoints().GetData())
    cells = grid.GetCells()
    connectivity = vtk_to_numpy(cells.GetConnectivityArray())
    offsets = vtk_to_numpy(cells.GetOffsetsArray())
    types = vtk_to_numpy(grid.GetCellTypesArray()) if grid.GetNumberOfCells() else np.empty(0, np.uint8)
    scalars = grid.GetPointData().GetScalars() or grid.GetCellData().GetScalars()
    return Mesh(points, connectivity, types, _vtk_arrays(grid.GetPointData()), _vtk_arrays(grid.GetCellData()),
                offsets=offsets, field=field, name="vtkUnstructuredGrid",
                active_scalars=scalars.GetName() if scalars is not None else None)


def from_pyvista(grid, field=None):
    """A Mesh from a pyvista.UnstructuredGrid, or any object with its attributes: ``points`` (N, 3), ``cells``
    (VTK's flat [n, i0, ..., n, ...] list), ``celltypes``, ``point_data`` and ``cell_data`` (name -> array
    mappings), and optionally ``active_scalars_name``. PyVista itself is not needed."""
    for attr in ("points", "cells", "celltypes"):
        if not hasattr(grid, attr):
            raise UsageError.from_parts(None, None, f"from_pyvista: {type(grid).__name__} has no .{attr} (expected a pyvista.UnstructuredGrid)")
    point_data = {str(k): np.asarray(grid.point_data[k]) for k in getattr(grid, "point_data", {}).keys()}
    cell_data = {str(k): np.asarray(grid.cell_data[k]) for k in getattr(grid, "cell_data", {}).keys()}
    return Mesh(np.asarray(grid.points), np.asarray(grid.cells), np.asarray(grid.celltypes), point_data, cell_data,
                field=field, name="pyvista grid", active_scalars=getattr(grid, "active_scalars_name", None))
