"""Meshes: read from files or built from numpy arrays, and what `ugvr info` says about them."""
import os

import numpy as np

from . import _ugvr
from ._errors import FormatError, UsageError, translated

__all__ = ["Mesh", "read", "info"]

# Points per cell of the VTK cell types whose size is fixed (vtkCellType.h); others (polygons, polyhedra) vary.
_FIXED_SIZE = {1: 1, 3: 2, 5: 3, 8: 4, 9: 4, 10: 4, 11: 8, 12: 8, 13: 6, 14: 5}
_TETRA = 10


def _bad(array, index, problem):
    return FormatError.from_parts(array, None if index is None else f"index {index}", problem)


def _check_points(points):
    points = np.asarray(points)
    if points.dtype not in (np.float32, np.float64):
        raise _bad("points", None, f"expected float32 or float64 coordinates, got {points.dtype}")
    if points.ndim != 2 or points.shape[1] != 3:
        raise _bad("points", None, f"expected shape (N, 3), got {points.shape}")
    if points.shape[0] == 0:
        raise _bad("points", None, "no points")
    finite = np.isfinite(points).all(axis=1)
    if not finite.all():
        i = int(np.flatnonzero(~finite)[0])
        raise _bad("points", i, f"coordinate {points[i].tolist()} is not finite")
    return np.ascontiguousarray(points, dtype=np.float64)


def _check_ints(name, values, ndim=None):
    values = np.asarray(values)
    if values.size and not np.issubdtype(values.dtype, np.integer):
        raise _bad(name, None, f"expected integers, got {values.dtype}")
    if ndim is not None and values.ndim != ndim:
        raise _bad(name, None, f"expected a {ndim}-D array, got shape {values.shape}")
    return values.astype(np.int64, copy=False)


def _check_range(name, values, lo, hi, what):
    bad = (values < lo) | (values >= hi)
    if bad.any():
        i = int(np.flatnonzero(bad.ravel())[0])
        raise _bad(name, i, f"{what} {int(values.ravel()[i])} is outside 0..{hi - 1}")


def _padded_offsets(cells, types):
    """The offsets of VTK's legacy cell list [n0, i0, i1, ..., n1, ...] (PyVista's grid.cells)."""
    m = len(types)
    _check_range("cell_types", types, 0, 256, "type")
    table = np.full(256, -1, np.int64)
    table[list(_FIXED_SIZE)] = list(_FIXED_SIZE.values())
    size = table[types]
    if (size > 0).all():  # every size known from its type: checked at once
        starts = np.concatenate(([0], np.cumsum(size + 1)[:-1]))
        if starts[-1] + size[-1] + 1 != len(cells):
            raise _bad("cells", None, f"{len(cells)} entries, but the {m} cell types need {starts[-1] + size[-1] + 1}")
        wrong = cells[starts] != size
        if wrong.any():
            i = int(np.flatnonzero(wrong)[0])
            raise _bad("cells", int(starts[i]), f"cell {i} ({_ugvr.cell_type_name(int(types[i]))}) has {int(cells[starts[i]])} points, expected {size[i]}")
    else:
        starts, size, pos = np.empty(m, np.int64), np.empty(m, np.int64), 0
        for i in range(m):
            if pos >= len(cells) or cells[pos] < 0 or pos + 1 + cells[pos] > len(cells):
                raise _bad("cells", pos, f"cell {i}'s point count runs past the end of the array")
            starts[i], size[i] = pos, cells[pos]
            pos += 1 + int(cells[pos])
        if pos != len(cells):
            raise _bad("cells", pos, f"{len(cells) - pos} entries after the last cell")
    keep = np.ones(len(cells), bool)
    keep[starts] = False
    return cells[keep], np.concatenate(([0], np.cumsum(size)))


def _check_cells(cells, cell_types, offsets, n_points):
    """(connectivity, offsets, types) from the ways numpy and VTK users hold cells."""
    if offsets is not None:
        connectivity = _check_ints("cells", cells, ndim=1)
        offsets = _check_ints("offsets", offsets, ndim=1)
        if cell_types is None:
            raise UsageError.from_parts(None, None, "cells with offsets need cell_types")
        types = _check_ints("cell_types", cell_types, ndim=1)
        if len(offsets) == len(types):  # VTK XML's: the end of each cell
            offsets = np.concatenate(([0], offsets))
        if len(offsets) != len(types) + 1 or offsets[0] != 0 or offsets[-1] != len(connectivity):
            raise _bad("offsets", None, f"expected {len(types) + 1} offsets from 0 to {len(connectivity)} (or {len(types)} cell ends)")
        dec = np.diff(offsets) < 0
        if dec.any():
            raise _bad("offsets", int(np.flatnonzero(dec)[0]) + 1, "offsets must not decrease")
    else:
        cells = _check_ints("cells", cells)
        if cells.ndim == 2:
            m = cells.shape[0]
            if cell_types is None:
                if cells.shape[1] != 4:
                    raise _bad("cells", None, f"expected shape (M, 4) for tetrahedra, got {cells.shape} (give cell_types for other cells)")
                types = np.full(m, _TETRA, np.int64)
            else:
                types = _check_ints("cell_types", cell_types, ndim=1)
            connectivity = cells.ravel()
            offsets = np.arange(m + 1, dtype=np.int64) * cells.shape[1]
        elif cells.ndim == 1:
            if cell_types is None:
                raise UsageError.from_parts(None, None, "a flat cells array needs cell_types (VTK's [n, i0, i1, ..., n, ...] layout)")
            types = _check_ints("cell_types", cell_types, ndim=1)
            if len(types) == 0:
                raise _bad("cells", None, "no cells")
            connectivity, offsets = _padded_offsets(cells, types)
        else:
            raise _bad("cells", None, f"expected shape (M, 4), or a flat VTK cell list with cell_types, got {cells.shape}")
    if len(types) == 0:
        raise _bad("cells", None, "no cells")
    if len(types) != len(offsets) - 1:
        raise _bad("cell_types", None, f"{len(types)} types for {len(offsets) - 1} cells")
    _check_range("cell_types", types, 0, 256, "type")
    _check_range("cells", connectivity, 0, n_points, "point index")
    return (np.ascontiguousarray(connectivity, np.int64), np.ascontiguousarray(offsets, np.int64),
            np.ascontiguousarray(types, np.uint8))


def _check_data(kind, data, count):
    out = []
    for name, values in (data or {}).items():
        label = f"{kind}[{name!r}]"
        values = np.asarray(values)
        if not (np.issubdtype(values.dtype, np.floating) or np.issubdtype(values.dtype, np.integer)):
            raise _bad(label, None, f"expected numbers, got {values.dtype}")
        if values.ndim not in (1, 2) or values.shape[0] != count:
            raise _bad(label, None, f"expected shape ({count},) or ({count}, C), got {values.shape}")
        if values.ndim == 2 and values.shape[1] == 0:
            raise _bad(label, None, "no components")
        out.append((str(name), np.ascontiguousarray(values, np.float64)))
    return out


class Mesh:
    """An unstructured grid (tetrahedra, hexahedra, wedges, pyramids, voxels) with its point and cell arrays.

    ``Mesh(points, cells, cell_types=None, point_data={}, cell_data={})`` builds one from numpy arrays:

    - ``points``: (N, 3) float32 or float64;
    - ``cells``: (M, 4) integer point indices of tetrahedra; or (M, K) with ``cell_types`` (M,) for cells of K
      points; or VTK's flat list ``[n0, i0, ..., n1, ...]`` with ``cell_types`` (PyVista's ``grid.cells``); or the
      flat connectivity with ``offsets=`` (M + 1 starts, or M ends) and ``cell_types``;
    - ``point_data`` / ``cell_data``: name -> (N,) / (M,) or with components (N, C) / (M, C).

    The arrays are checked as a file is (shapes, dtypes, finite coordinates, indices in range): a FormatError
    names the array and the first bad index. ``field`` is the array rendered by default (else the automatic
    choice: the active scalars, the first point array, the first cell array).
    """

    def __init__(self, points, cells, cell_types=None, point_data=None, cell_data=None, *, offsets=None, field=None,
                 name="arrays", active_scalars=None):
        pts = _check_points(points)
        connectivity, offs, types = _check_cells(cells, cell_types, offsets, pts.shape[0])
        pdata = _check_data("point_data", point_data, pts.shape[0])
        cdata = _check_data("cell_data", cell_data, len(types))
        active_point = active_scalars if active_scalars in (point_data or {}) else ""
        active_cell = active_scalars if active_scalars in (cell_data or {}) and not active_point else ""
        with translated(FormatError):
            grid = _ugvr.grid_from_arrays(name, pts, connectivity, offs, types, pdata, cdata, active_point, active_cell)
        self._init(grid, field)

    @classmethod
    def _from_grid(cls, grid, field=None):
        mesh = cls.__new__(cls)
        mesh._init(grid, field)
        return mesh

    def _init(self, grid, field):
        self._grid = grid
        self.field = field
        self._prepared = {}

    @property
    def n_points(self):
        return self._grid.n_points

    @property
    def n_cells(self):
        return self._grid.n_cells

    @property
    def points(self):
        """The (N, 3) coordinates (a copy, float64)."""
        return self._grid.points

    @property
    def cell_types(self):
        return self._grid.cell_types

    @property
    def point_data(self):
        """Names of the point arrays."""
        return [n for n, _ in self._grid.point_arrays]

    @property
    def cell_data(self):
        """Names of the cell arrays."""
        return [n for n, _ in self._grid.cell_arrays]

    def array(self, name):
        """The point or cell array `name` as (tuples, components) float64 (a copy)."""
        values = self._grid.point_array(name)
        if values is None:
            values = self._grid.cell_array(name)
        if values is None:
            raise UsageError.from_parts(None, None, f"no array {name!r}: the mesh has {self.point_data + self.cell_data}")
        return values

    def default_field(self):
        """The field rendered when none is given: `field`, else the automatic scene's choice."""
        if self.field:
            return self.field
        with translated(FormatError):
            return self._grid.choose_field()[0]

    def _tet(self, field=None, component=None):
        """The tetrahedral mesh of one field (built once per field)."""
        field = field or self.default_field()
        component = -1 if component in (None, "magnitude") else int(component)
        key = (field, component)
        if key not in self._prepared:
            with translated(FormatError):
                self._prepared[key] = _ugvr.prepare(self._grid, field, component)
        return self._prepared[key]

    def info(self):
        """What `ugvr info` says about the mesh, as a dict (its text under "text")."""
        return _describe(self._grid)

    def __repr__(self):
        return f"ugvr.Mesh({self._grid.source!r}: {self.n_points} points, {self.n_cells} cells, point_data={self.point_data}, cell_data={self.cell_data})"


def _array_summary(values):
    scalar = values[:, 0] if values.shape[1] == 1 else np.linalg.norm(values, axis=1)
    finite = scalar[np.isfinite(scalar)]
    rng = (float(finite.min()), float(finite.max())) if finite.size else (float("nan"), float("nan"))
    return {"components": int(values.shape[1]), "range": rng}


def _describe(grid):
    types, counts = np.unique(grid.cell_types, return_counts=True)
    pts = grid.points
    bounds = tuple(float(v) for lo, hi in zip(pts.min(axis=0), pts.max(axis=0)) for v in (lo, hi)) if len(pts) else ()
    return {
        "file": grid.source,
        "points": grid.n_points,
        "cells": grid.n_cells,
        "cell_types": {_ugvr.cell_type_name(int(t)): int(c) for t, c in zip(types, counts)},
        "bounds": bounds,
        "point_data": {n: _array_summary(grid.point_array(n)) for n, _ in grid.point_arrays},
        "cell_data": {n: _array_summary(grid.cell_array(n)) for n, _ in grid.cell_arrays},
        "active_scalars": grid.active_point_scalars or grid.active_cell_scalars or None,
        "warnings": list(grid.warnings),
        "text": grid.describe(),
    }


def read(path, field=None, *, merge_points=False, time=None, time_index=None):
    """Reads a mesh file (.vtu, .pvtu, .vtk, .msh, .pvd) as `ugvr render` does; `field` is the array rendered by
    default. `time` / `time_index` pick a step of a .pvd or .msh. Raises FormatError naming the file."""
    path = os.fspath(path)
    with translated(FormatError):
        grid = _ugvr.read_grid(path, merge_points, time, time_index)
    return Mesh._from_grid(grid, field)


def info(path, **read_options):
    """What `ugvr info` prints about a mesh file, as a dict: counts, cell types, bounds, arrays and their ranges
    (magnitude for vectors), warnings, and the text itself under "text"."""
    return read(path, **read_options).info()


def as_mesh(mesh_or_path, field=None):
    if isinstance(mesh_or_path, Mesh):
        return mesh_or_path
    if isinstance(mesh_or_path, (str, os.PathLike)):
        return read(mesh_or_path, field)
    raise UsageError.from_parts(None, None, f"expected a ugvr.Mesh or a path, got {type(mesh_or_path).__name__}")
