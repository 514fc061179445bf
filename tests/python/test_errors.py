"""Bad arrays, scenes, files and arguments raise ugvr.Error's subclasses naming what is wrong; none crashes."""
import json
import os

import numpy as np
import pytest

import ugvr
from conftest import ONERA, run_python

TET_POINTS = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]], dtype=np.float64)
TET_CELLS = np.array([[0, 1, 2, 3], [1, 2, 3, 4]])


def nan_points():
    p = TET_POINTS.copy()
    p[3, 1] = np.nan
    return p


# (name, a call that must raise, the exception class, the file/array, the position, a word of the problem)
BAD_ARRAYS = [
    ("points (N, 2)", lambda: ugvr.Mesh(TET_POINTS[:, :2], TET_CELLS), ugvr.FormatError, "points", None, "shape"),
    ("integer points", lambda: ugvr.Mesh(TET_POINTS.astype(int), TET_CELLS), ugvr.FormatError, "points", None, "float"),
    ("NaN point", lambda: ugvr.Mesh(nan_points(), TET_CELLS), ugvr.FormatError, "points", "index 3", "finite"),
    ("no points", lambda: ugvr.Mesh(np.empty((0, 3)), TET_CELLS), ugvr.FormatError, "points", None, "no points"),
    ("no cells", lambda: ugvr.Mesh(TET_POINTS, np.empty((0, 4), int)), ugvr.FormatError, "cells", None, "no cells"),
    ("negative index", lambda: ugvr.Mesh(TET_POINTS, [[0, 1, 2, 3], [1, -2, 3, 4]]), ugvr.FormatError, "cells", "index 5", "-2"),
    ("index too large", lambda: ugvr.Mesh(TET_POINTS, [[0, 1, 2, 3], [1, 2, 3, 5]]), ugvr.FormatError, "cells", "index 7", "0..4"),
    ("float cells", lambda: ugvr.Mesh(TET_POINTS, TET_CELLS.astype(float)), ugvr.FormatError, "cells", None, "integers"),
    ("cells (M, 3)", lambda: ugvr.Mesh(TET_POINTS, TET_CELLS[:, :3]), ugvr.FormatError, "cells", None, "(M, 4)"),
    ("cell type too large", lambda: ugvr.Mesh(TET_POINTS, TET_CELLS, [10, 300]), ugvr.FormatError, "cell_types", "index 1", "300"),
    ("types for other cells", lambda: ugvr.Mesh(TET_POINTS, TET_CELLS, [10]), ugvr.FormatError, "cell_types", None, "1 types"),
    ("flat cells, wrong count", lambda: ugvr.Mesh(TET_POINTS, [4, 0, 1, 2, 3, 3, 1, 2, 3], [10, 10]), ugvr.FormatError, "cells", None, "entries"),
    ("flat cells, bad size", lambda: ugvr.Mesh(TET_POINTS, [4, 0, 1, 2, 3, 5, 1, 2, 3, 4], [10, 10]), ugvr.FormatError, "cells", "index 5", "points"),
    ("offsets past the end", lambda: ugvr.Mesh(TET_POINTS, [0, 1, 2, 3], [10], offsets=[0, 5]), ugvr.FormatError, "offsets", None, "offsets"),
    ("point data length", lambda: ugvr.Mesh(TET_POINTS, TET_CELLS, point_data={"p": np.ones(4)}), ugvr.FormatError, "point_data['p']", None, "shape"),
    ("cell data strings", lambda: ugvr.Mesh(TET_POINTS, TET_CELLS, cell_data={"c": np.array(["a", "b"])}), ugvr.FormatError, "cell_data['c']", None, "numbers"),
    ("NaN in the field", lambda: ugvr.Renderer(ugvr.Mesh(TET_POINTS, TET_CELLS, point_data={"p": [0, 1, np.nan, 2, 3]})), ugvr.FormatError, "arrays", None, "p"),
]


@pytest.mark.parametrize("case", BAD_ARRAYS, ids=[c[0] for c in BAD_ARRAYS])
def test_bad_arrays(case):
    _, call, kind, file, position, word = case
    with pytest.raises(kind) as info:
        call()
    e = info.value
    assert isinstance(e, ugvr.Error) and e.file == file and e.position == position, (str(e), e.file, e.position)
    assert word in e.problem and str(e).startswith(file)


def test_unknown_field_lists_the_arrays():
    with pytest.raises(ugvr.FormatError) as info:
        ugvr.Renderer(ONERA, field="nope")
    assert info.value.file == ONERA and "Cp" in str(info.value)


def test_missing_mesh_file(tmp_path):
    path = str(tmp_path / "missing.vtu")
    with pytest.raises(ugvr.FormatError) as info:
        ugvr.read(path)
    assert info.value.file == path


def test_malformed_mesh_file(tmp_path):
    bad = tmp_path / "bad.vtu"
    bad.write_text('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid"><UnstructuredGrid><Piece NumberOfPoints="x"')
    with pytest.raises(ugvr.FormatError) as info:
        ugvr.read(bad)
    assert info.value.file == str(bad) and info.value.problem


def test_bad_scenes(tmp_path):
    with pytest.raises(ugvr.SceneError) as info:
        ugvr.Scene.from_json('{"camera": {"position": [0, 0]}}', "s.json")
    assert info.value.file == "s.json" and info.value.position.startswith("key camera")
    with pytest.raises(ugvr.SceneError):
        ugvr.Scene.from_json("{not json")
    with pytest.raises(ugvr.SceneError) as info:
        ugvr.Scene.load(tmp_path / "none.json")
    assert info.value.file == str(tmp_path / "none.json")
    with pytest.raises(ugvr.SceneError):
        ugvr.Renderer(ONERA).render(ugvr.Scene())  # no transfer function
    scene = ugvr.Scene.auto(ONERA, width=32, height=32)
    scene.camera.focal_point = scene.camera.position  # the eye at the focal point
    with pytest.raises(ugvr.SceneError):
        ugvr.Renderer(ONERA).render(scene)
    with pytest.raises(ugvr.SceneError):
        scene.colormap = "no-such-map"


def test_bad_arguments():
    renderer = ugvr.Renderer(ONERA, threads=1)
    scene = ugvr.Scene.auto(ONERA, width=32, height=32)
    with pytest.raises(ugvr.UsageError):
        renderer.render(scene, dtype=np.int16)
    with pytest.raises(ugvr.UsageError):
        scene.width = 0
    with pytest.raises(ugvr.UsageError):
        ugvr.Renderer(ONERA, threads=-3)
    with pytest.raises(ugvr.UsageError):
        ugvr.Renderer(ONERA, parallelism="both")
    with pytest.raises(ugvr.UsageError):
        renderer.render(scene, frame=5)
    with pytest.raises(ugvr.UsageError):
        ugvr.Renderer(ONERA, field="Cp").render(scene)  # the scene renders p
    with pytest.raises(ugvr.UsageError):
        ugvr.write_image(np.zeros((4, 4, 3), np.uint8), "out.bmp")
    with pytest.raises(ugvr.UsageError):
        ugvr.write_image(np.zeros((4, 4, 2), np.uint8), "out.png")
    with pytest.raises(ugvr.UsageError):
        ugvr.render(42)


def test_write_image_into_a_missing_folder(tmp_path):
    with pytest.raises(ugvr.FormatError):
        ugvr.write_image(np.zeros((4, 4, 3), np.uint8), tmp_path / "no" / "such" / "x.png")
    assert not (tmp_path / "no").exists()


HOSTILE = r"""
import sys, numpy as np, ugvr
from test_errors import BAD_ARRAYS
failures = 0
for name, call, kind, *_ in BAD_ARRAYS:
    try:
        call()
        print("no exception:", name); failures += 1
    except kind:
        pass
for text in ["{", "[]", '{"width": -1}', '{"transfer_function": {"color_points": [[0, 1]]}}', '{"camera": {"view_up": [0, 0, 0]}}']:
    try:
        ugvr.Scene.from_json(text)
    except ugvr.Error:
        pass
for points, cells in [(np.zeros((5, 3)), [[0, 0, 0, 0]]), (np.full((4, 3), 1e308), [[0, 1, 2, 3]])]:
    try:
        ugvr.Renderer(ugvr.Mesh(points, cells, point_data={"p": np.arange(len(points))})).render()
    except ugvr.Error:
        pass
print("survived")
sys.exit(failures)
"""


def test_hostile_cases_in_a_subprocess():
    rc, out, err = run_python(f"import sys; sys.path.insert(0, {os.path.dirname(__file__)!r})\n" + HOSTILE)
    assert rc == 0 and "survived" in out, out + err


def test_objects_that_are_not_grids():
    with pytest.raises(ugvr.UsageError):
        ugvr.from_vtk(object())
    with pytest.raises(ugvr.UsageError) as info:
        ugvr.from_pyvista(type("NoCells", (), {"points": TET_POINTS})())
    assert ".cells" in str(info.value)
    with pytest.raises(ugvr.UsageError):
        ugvr.Mesh(TET_POINTS, TET_CELLS).array("nope")
