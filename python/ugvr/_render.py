"""Rendering: a Renderer keeps one mesh's preprocessing and threads across frames."""
import os
import warnings

import numpy as np

from . import _ugvr
from ._errors import SceneError, UsageError, translated
from ._image import Image
from ._mesh import as_mesh
from ._scene import Camera, Scene

__all__ = ["Renderer", "render", "render_frames"]


def _as_scene(scene):
    if scene is None or isinstance(scene, Scene):
        return scene
    if isinstance(scene, (str, os.PathLike, dict)):
        return Scene(scene)
    raise UsageError.from_parts(None, None, f"scene: expected a ugvr.Scene, a path or a dict, got {type(scene).__name__}")


def _camera(camera):
    if isinstance(camera, Camera):
        return camera
    if isinstance(camera, dict):
        c = Camera()
        for key, value in camera.items():
            if not hasattr(c, key):
                raise UsageError.from_parts(None, None, f"camera: unknown key {key!r}")
            setattr(c, key, value)
        return c
    raise UsageError.from_parts(None, None, f"camera: expected a ugvr.Camera or a dict, got {type(camera).__name__}")


class Renderer:
    """Renders one field of a mesh, again and again: the k-d tree, cell blocks and threads are made once.

    ``Renderer(mesh, field=None, component=None, threads=None)``: `mesh` a Mesh or a path; `field` the array
    (default: the mesh's, else the automatic choice), `component` an index or None (magnitude of a vector);
    `threads` hardware threads (default: all). Options as ``ugvr render``'s: ``kd_levels``, ``parallelism``
    ("image" bands, the default, or the "object" pipeline), ``early_termination``, ``cell_order``.

    ``render()`` releases the GIL: Python threads can render on several renderers at once (one frame at a time
    per renderer).
    """

    def __init__(self, mesh, field=None, component=None, threads=None, *, kd_levels=None, parallelism="image",
                 early_termination=True, cell_order="auto"):
        self.mesh = as_mesh(mesh)
        self._tet = self.mesh._tet(field, component)
        with translated(UsageError):
            self._core = _ugvr.Renderer(self._tet, int(threads or 0), -1 if kd_levels is None else int(kd_levels),
                                        parallelism, bool(early_termination), cell_order)
        self._auto = None
        self._settled = None  # (the scene's JSON, the scene settled for this mesh) of the last frame

    @property
    def field(self):
        return self._tet.field

    @property
    def component(self):
        return None if self._tet.component < 0 else self._tet.component

    @property
    def n_tets(self):
        return self._tet.n_tets

    @property
    def range(self):
        """The field's (min, max) over the mesh."""
        return self._tet.range

    @property
    def last_frame_ms(self):
        """The last frame's render time in milliseconds, as `ugvr render --stats` reports it."""
        return self._core.last_frame_ms

    def auto_scene(self, **options):
        """The automatic scene of this renderer's field (Scene.auto's options)."""
        if options:
            return Scene.auto(self.mesh, self.field, self.component, **options)
        if self._auto is None:
            self._auto = Scene.auto(self.mesh, self.field, self.component)
        return self._auto.copy()

    def _scene(self, scene, camera, transfer_function, colormap, width, height, background):
        scene = _as_scene(scene)
        scene = self.auto_scene() if scene is None else scene.copy()
        if scene.field and scene.field != self.field:
            raise UsageError.from_parts(None, None, f"the scene renders field {scene.field!r}, this Renderer {self.field!r}: make a Renderer(mesh, field={scene.field!r})")
        if scene.component != self._tet.component:
            raise UsageError.from_parts(None, None, f"the scene renders component {scene.component}, this Renderer {self._tet.component} (-1: magnitude)")
        if camera is not None:
            scene.camera = _camera(camera)
        if transfer_function is not None:
            scene.transfer_function = transfer_function
        if colormap is not None:
            scene.set_colormap(colormap)
        if width is not None:
            scene.width = int(width)
        if height is not None:
            scene.height = int(height)
        if background is not None:
            scene.background = tuple(background)
        # Settling checks the transfer function over the whole mesh: done again only for another scene.
        key = scene.to_json()
        last = self._settled
        if last is not None and last[0] == key:
            return last[1]
        with translated(SceneError):
            settled, notes = _ugvr.settle_scene(scene, self._tet, "scene")
        for note in notes:
            warnings.warn(note, stacklevel=3)
        self._settled = (key, settled)
        return settled

    @staticmethod
    def _eight_bit(dtype):
        dtype = np.dtype(dtype)
        if dtype not in (np.float32, np.uint8):
            raise UsageError.from_parts(None, None, f"dtype: expected np.float32 or np.uint8, got {dtype}")
        return dtype == np.uint8

    def render(self, scene=None, *, camera=None, transfer_function=None, colormap=None, width=None, height=None,
               background=None, frame=0, dtype=np.float32, alpha=False):
        """One frame as a numpy array.

        `scene`: a Scene, a scene file's path or a dict (default: the automatic scene); the keywords override it.
        `frame`: the frame of the scene's orbit or camera path. dtype=np.float32 (default): (H, W, 4) premultiplied
        RGBA before the background, alpha = 1 - transmittance. dtype=np.uint8: the 8-bit image `ugvr render`
        writes, (H, W, 3) over the background (alpha=True: (H, W, 4), colour un-premultiplied), with the legend,
        title and axes when the scene asks for them; bit-identical to the PNG's pixels.
        """
        eight = self._eight_bit(dtype)
        settled = self._scene(scene, camera, transfer_function, colormap, width, height, background)
        if not 0 <= int(frame) < settled.frames:
            raise UsageError.from_parts(None, None, f"frame {frame}: the scene has frames 0..{settled.frames - 1}")
        annotator = _ugvr.annotator(settled) if eight else None
        with translated(SceneError):
            return self._core.render(settled, int(frame), eight, bool(alpha), annotator)

    def render_frames(self, scene=None, *, frames=None, orbit=None, dtype=np.uint8, alpha=False, **overrides):
        """The frames of the scene's orbit or camera path, one array at a time (a generator), as `ugvr render`
        renders them: `orbit=N` is a full turn in N frames (``--orbit N``), `frames=N` sets the count
        (``--frames N``). dtype and the other keywords as render()."""
        eight = self._eight_bit(dtype)
        scene = _as_scene(scene)
        scene = self.auto_scene() if scene is None else scene.copy()
        if orbit is not None:
            if scene.has_camera_path:
                raise UsageError.from_parts(None, None, "orbit: the scene has a camera_path; give one or the other")
            scene.orbit.full_turn = True
            scene.orbit.frames = int(orbit)
        if frames is not None:
            scene.orbit.frames = int(frames)
        settled = self._scene(scene, overrides.pop("camera", None), overrides.pop("transfer_function", None),
                              overrides.pop("colormap", None), overrides.pop("width", None), overrides.pop("height", None),
                              overrides.pop("background", None))
        if overrides:
            raise UsageError.from_parts(None, None, f"render_frames: unknown keywords {sorted(overrides)}")
        return self._frames(settled, eight, bool(alpha))

    def _frames(self, settled, eight, alpha):
        annotator = _ugvr.annotator(settled) if eight else None  # one for all frames: the legend stays put
        for k in range(settled.frames):
            with translated(SceneError):
                yield self._core.render(settled, k, eight, alpha, annotator)


def render(mesh_or_path, scene=None, *, field=None, component=None, threads=None, alpha=False, **overrides):
    """Renders once and returns a ugvr.Image (the 8-bit image `ugvr render` writes; a Jupyter cell shows it).

    `scene`: a Scene, path or dict (default: the automatic scene); `field` defaults to the scene's field.
    Keywords as Renderer.render."""
    scene = _as_scene(scene)
    if field is None and scene is not None and scene.field:
        field = scene.field
    if component is None and scene is not None and scene.component >= 0:
        component = scene.component
    renderer = Renderer(mesh_or_path, field, component, threads)
    return Image(renderer.render(scene, dtype=np.uint8, alpha=alpha, **overrides))


def render_frames(mesh_or_path, scene=None, *, field=None, component=None, threads=None, **options):
    """The frames of an orbit or camera path as ugvr.Image objects (Renderer.render_frames' options)."""
    scene = _as_scene(scene)
    if field is None and scene is not None and scene.field:
        field = scene.field
    if component is None and scene is not None and scene.component >= 0:
        component = scene.component
    renderer = Renderer(mesh_or_path, field, component, threads)
    return (Image(frame) for frame in renderer.render_frames(scene, dtype=np.uint8, **options))
