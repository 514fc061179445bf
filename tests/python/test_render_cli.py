"""The module against `ugvr render` and `ugvr scene`: the same scene gives the same PNG bytes."""
import numpy as np
import pytest
from PIL import Image as PILImage

import ugvr
from conftest import MIXED, ONERA, ONERA_SCENE

THREADS = 2


def same_png(tmp_path, array, cli_png):
    """The module's 8-bit frame written by ugvr.write_image is the CLI's PNG, byte for byte, and its pixels too."""
    ours = tmp_path / "module.png"
    ugvr.write_image(array, ours)
    theirs = tmp_path / cli_png
    assert np.array_equal(np.asarray(PILImage.open(theirs)), array)
    assert ours.read_bytes() == theirs.read_bytes()


def auto_case(tmp_path, cli, mesh_path, field=None, component=None, extra=()):
    args = ["render", mesh_path, "-o", "cli.png", "--threads", THREADS, "--width", 160, "--height", 120, "--quiet", *extra]
    if field:
        args += ["--field", field]
    if component is not None:
        args += ["--component", component]
    cli(*args)
    mesh = ugvr.read(mesh_path)
    scene = ugvr.Scene.auto(mesh, field, None if component == "magnitude" else component, width=160, height=120)
    renderer = ugvr.Renderer(mesh, field, None if component == "magnitude" else component, threads=THREADS)
    return scene, renderer


def test_onera_automatic_scene(tmp_path, cli):
    scene, renderer = auto_case(tmp_path, cli, ONERA)
    image = renderer.render(scene, dtype=np.uint8)
    assert image.shape == (120, 160, 3) and image.dtype == np.uint8
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 50  # a picture, not a flat colour
    same_png(tmp_path, image, "cli.png")


def test_onera_scene_file(tmp_path, cli):
    cli("render", ONERA, "--scene", ONERA_SCENE, "-o", "cli.png", "--threads", THREADS, "--quiet")
    scene = ugvr.Scene.load(ONERA_SCENE)
    image = ugvr.Renderer(ONERA, scene.field, threads=THREADS).render(scene, dtype=np.uint8)
    same_png(tmp_path, image, "cli.png")
    # The one-shot function and Image.save give the same file.
    ugvr.render(ONERA, ONERA_SCENE, threads=THREADS).save(tmp_path / "oneshot.png")
    assert (tmp_path / "oneshot.png").read_bytes() == (tmp_path / "cli.png").read_bytes()


def test_automatic_scene_is_ugvr_scene(cli):
    printed = cli("scene", ONERA, "--width", 160, "--height", 120, "--quiet")
    assert ugvr.Scene.auto(ugvr.read(ONERA), width=160, height=120).to_json() == printed
    printed = cli("scene", ONERA, "--field", "Cp", "--view", "+y", "--zoom", 1.5, "--azimuth", 30, "--elevation", 10,
                  "--colormap", "viridis", "--range=-1,1", "--quiet")
    scene = ugvr.Scene.auto(ONERA, "Cp", view="+y", zoom=1.5, azimuth=30, elevation=10, colormap="viridis", range=(-1, 1))
    assert scene.to_json() == printed


def test_scene_round_trip(tmp_path):
    scene = ugvr.Scene.auto(ONERA, width=64, height=48).azimuth(20)
    scene.save(tmp_path / "s.json")
    assert ugvr.Scene.load(tmp_path / "s.json").to_json() == scene.to_json()
    assert ugvr.Scene(scene.to_dict()).to_json() == scene.to_json()


def test_mixed_cells(tmp_path, cli):
    scene, renderer = auto_case(tmp_path, cli, MIXED)
    assert renderer.field == "temperature"
    same_png(tmp_path, renderer.render(scene, dtype=np.uint8), "cli.png")


def test_cell_data(tmp_path, cli):
    scene, renderer = auto_case(tmp_path, cli, MIXED, field="pressure")
    assert renderer._tet.association == "cell"
    same_png(tmp_path, renderer.render(scene, dtype=np.uint8), "cli.png")


@pytest.mark.parametrize("component", [1, "magnitude"])
def test_multi_component_field(tmp_path, cli, component):
    scene, renderer = auto_case(tmp_path, cli, ONERA, field="U", component=component)
    same_png(tmp_path, renderer.render(scene, dtype=np.uint8), "cli.png")


def test_orbit_of_three_frames(tmp_path, cli):
    cli("render", ONERA, "--scene", ONERA_SCENE, "--orbit", 3, "--width", 96, "--height", 72, "-o", "orbit.png",
        "--threads", THREADS, "--quiet")
    scene = ugvr.Scene.load(ONERA_SCENE)
    frames = list(ugvr.Renderer(ONERA, scene.field, threads=THREADS).render_frames(scene, orbit=3, width=96, height=72))
    assert len(frames) == 3
    assert not np.array_equal(frames[0], frames[1])  # the camera moved
    for k, frame in enumerate(frames):
        same_png(tmp_path, frame, f"orbit-{k:04d}.png")


def test_legend_and_title(tmp_path, cli):
    scene, renderer = auto_case(tmp_path, cli, ONERA, extra=["--legend", "--title", "Wing"])
    scene.legend = True
    scene.title = "Wing"
    same_png(tmp_path, renderer.render(scene, dtype=np.uint8), "cli.png")


def test_float_image_is_the_eight_bit_one_before_rounding(tmp_path):
    scene = ugvr.Scene.auto(ONERA, width=80, height=60)
    scene.background = (0.1, 0.2, 0.3)
    renderer = ugvr.Renderer(ONERA, threads=THREADS)
    rgba = renderer.render(scene)
    assert rgba.shape == (60, 80, 4) and rgba.dtype == np.float32
    assert 0 <= rgba.min() and rgba.max() <= 1 and (rgba[..., :3] <= rgba[..., 3:] + 1e-6).all()  # premultiplied
    eight = renderer.render(scene, dtype=np.uint8)
    ugvr.write_image(rgba, tmp_path / "f.png", background=scene.background)
    assert np.array_equal(np.asarray(PILImage.open(tmp_path / "f.png")), eight)
    rgba8 = renderer.render(scene, dtype=np.uint8, alpha=True)
    assert rgba8.shape == (60, 80, 4)
    assert np.array_equal(rgba8[..., 3], np.round(rgba[..., 3] * 255).astype(np.uint8))


def test_image_object_for_jupyter(tmp_path):
    image = ugvr.render(ONERA, ugvr.Scene.auto(ONERA, width=40, height=30), threads=THREADS)
    png = image._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    (tmp_path / "j.png").write_bytes(png)
    assert np.array_equal(np.asarray(PILImage.open(tmp_path / "j.png")), np.asarray(image))


def test_info_matches_ugvr_info(cli):
    d = ugvr.info(ONERA)
    assert d["text"] == cli("info", ONERA)
    assert d["points"] == 14671 and d["cells"] == 68965 and d["cell_types"] == {"tetra": 68965}
    assert d["active_scalars"] == "p"
    assert d["point_data"]["U"]["components"] == 3
    lo, hi = d["point_data"]["p"]["range"]
    assert lo == pytest.approx(-0.284995, abs=1e-6) and hi == pytest.approx(0.46628, abs=1e-5)


def test_colormap_and_help():
    viridis = ugvr.colormap("viridis")
    assert viridis["color"][0][1:] == pytest.approx((0.267004, 0.004874, 0.329415), abs=1e-5)
    assert "Viridis" in " ".join(ugvr.colormap_names())
    assert "GIL" in ugvr.Renderer.__doc__ and "dtype" in ugvr.Renderer.render.__doc__


def test_one_renderer_across_scenes_renders_as_fresh_ones():
    """The renderer keeps its threads and surfaces between frames; a change of scene must still show fully."""
    renderer = ugvr.Renderer(ONERA, threads=THREADS)
    a = ugvr.Scene.auto(ONERA, width=64, height=48)
    b = a.copy()
    b.colormap = "viridis"
    b.surfaces = "none"
    c = a.copy()
    c.surface_color = (1.0, 0.0, 0.0)
    frames = {}
    for name, scene in (("a", a), ("b", b), ("c", c), ("a again", a)):
        frames[name] = renderer.render(scene, dtype=np.uint8)
        assert np.array_equal(frames[name], ugvr.Renderer(ONERA, threads=THREADS).render(scene, dtype=np.uint8)), name
    assert not np.array_equal(frames["a"], frames["b"]) and not np.array_equal(frames["a"], frames["c"])
