"""Meshes from numpy arrays, VTK objects and PyVista-like objects render as the file they came from."""
import numpy as np
import pytest
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

import ugvr
from conftest import MIXED, ONERA

THREADS = 2


def vtk_grid(path):
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def vtk_arrays(data):
    return {data.GetArrayName(i): vtk_to_numpy(data.GetArray(i)) for i in range(data.GetNumberOfArrays())}


def frame(mesh, field=None, component=None):
    """The 8-bit frame of the file's automatic scene, rendered from `mesh`."""
    scene = ugvr.Scene.auto(ugvr.read(ONERA if mesh_is_onera(mesh) else MIXED), field, component, width=120, height=90)
    return ugvr.Renderer(mesh, field, component, threads=THREADS).render(scene, dtype=np.uint8)


def mesh_is_onera(mesh):
    return mesh.n_points == 14671


def test_tetrahedra_as_an_m_by_4_array():
    grid = vtk_grid(ONERA)
    points = vtk_to_numpy(grid.GetPoints().GetData())
    cells = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 4)
    mesh = ugvr.Mesh(points, cells, point_data=vtk_arrays(grid.GetPointData()), field="p")
    assert (mesh.n_points, mesh.n_cells) == (14671, 68965)
    assert set(mesh.point_data) == {"p", "Umag", "Cp", "Phi", "U"}
    assert np.array_equal(frame(mesh, "p"), frame(ugvr.read(ONERA), "p"))
    assert np.array_equal(frame(mesh, "U", 2), frame(ugvr.read(ONERA), "U", 2))


def test_float32_and_float64_points_are_the_same_mesh():
    grid = vtk_grid(ONERA)
    points = vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float32)  # float64 in the file
    cells = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 4).astype(np.int32)
    p = {"p": vtk_to_numpy(grid.GetPointData().GetArray("p"))}
    a = ugvr.Mesh(points, cells, point_data=p)
    b = ugvr.Mesh(points.astype(np.float64), cells, point_data=p)
    assert np.array_equal(a.points, b.points)
    assert np.array_equal(frame(a, "p"), frame(b, "p"))


def test_from_vtk_mixed_cells_and_cell_data():
    mesh = ugvr.from_vtk(vtk_grid(MIXED))
    file = ugvr.read(MIXED)
    assert mesh.n_cells == file.n_cells and mesh.default_field() == "temperature"
    assert np.array_equal(frame(mesh), frame(file))
    assert np.array_equal(frame(mesh, "pressure"), frame(file, "pressure"))


def test_from_vtk_onera():
    mesh = ugvr.from_vtk(vtk_grid(ONERA))
    assert mesh.default_field() == "p"
    assert np.array_equal(frame(mesh), frame(ugvr.read(ONERA)))


class PyVistaLike:
    """What from_pyvista reads of a pyvista.UnstructuredGrid: VTK's flat cell list [n, i0, ..., n, ...]."""

    def __init__(self, grid):
        self.points = vtk_to_numpy(grid.GetPoints().GetData())
        conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray())
        offsets = vtk_to_numpy(grid.GetCells().GetOffsetsArray())
        self.cells = np.concatenate([np.concatenate(([offsets[i + 1] - offsets[i]], conn[offsets[i]:offsets[i + 1]]))
                                     for i in range(len(offsets) - 1)])
        self.celltypes = vtk_to_numpy(grid.GetCellTypesArray())
        self.point_data = vtk_arrays(grid.GetPointData())
        self.cell_data = vtk_arrays(grid.GetCellData())
        self.active_scalars_name = grid.GetPointData().GetScalars().GetName()


@pytest.mark.parametrize("path", [MIXED, ONERA])
def test_from_pyvista_duck_typed(path):
    duck = PyVistaLike(vtk_grid(path))
    mesh = ugvr.from_pyvista(duck)
    assert np.array_equal(frame(mesh), frame(ugvr.read(path)))


def test_mixed_cells_with_offsets():
    grid = vtk_grid(MIXED)
    conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray())
    offsets = vtk_to_numpy(grid.GetCells().GetOffsetsArray())
    types = vtk_to_numpy(grid.GetCellTypesArray())
    for offs in (offsets, offsets[1:]):  # VTK 9's M + 1 starts, or the M ends of a .vtu file
        mesh = ugvr.Mesh(vtk_to_numpy(grid.GetPoints().GetData()), conn, types, vtk_arrays(grid.GetPointData()),
                         vtk_arrays(grid.GetCellData()), offsets=offs)
        assert np.array_equal(frame(mesh, "temperature"), frame(ugvr.read(MIXED), "temperature"))
