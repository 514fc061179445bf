"""Scenes: the scene file's camera, transfer function, image and frames (docs/scene-format.md)."""
import json
import os
import tempfile

from . import _ugvr
from ._errors import SceneError, UsageError, translated

__all__ = ["Scene", "Camera", "Orbit", "colormap", "colormap_names"]

Camera = _ugvr.Camera
Orbit = _ugvr.Orbit


class Scene(_ugvr.Scene):
    """A scene: the same keys as a scene file (docs/scene-format.md).

    ``Scene()`` is empty (no transfer function yet); ``Scene(path)``, ``Scene.load(path)``,
    ``Scene.from_json(text)`` and ``Scene.from_dict(d)`` read one; ``Scene.auto(mesh)`` is the automatic scene,
    the one ``ugvr scene`` prints. Attributes: ``field``, ``component``, ``width``, ``height``, ``background``,
    ``camera`` (a Camera: ``position``, ``focal_point``, ``view_up``, ``view_angle``, ...), ``transfer_function``
    (a dict of ``color`` [(s, r, g, b)], ``opacity`` [(s, a)], ``unit_distance``), ``colormap``, ``orbit``,
    ``surfaces``, ``surface_color``, ``legend``, ``title``, ``axes``. Camera helpers ``zoom``, ``azimuth``,
    ``elevation`` (vtkCamera's) and ``fit(mesh, view)`` return the scene, so they chain.
    """

    def __init__(self, source=None):
        super().__init__()
        if source is None:
            return
        if isinstance(source, dict):
            self._assign(json.dumps(source), "scene")
        elif isinstance(source, (str, os.PathLike)):
            with translated(SceneError):
                self._load(os.fspath(source))
        elif isinstance(source, _ugvr.Scene):
            self._copy_from(source)
        else:
            raise UsageError.from_parts(None, None, f"Scene(): expected a path, a dict or a Scene, got {type(source).__name__}")

    def _assign(self, text, name):
        with translated(SceneError):
            self._set_json(text, name)

    @classmethod
    def load(cls, path):
        """Reads a scene file (raises SceneError naming the file and the key)."""
        return cls(os.fspath(path))

    @classmethod
    def from_json(cls, text, name="scene"):
        scene = cls()
        scene._assign(text, name)
        return scene

    @classmethod
    def from_dict(cls, d):
        return cls(d)

    @classmethod
    def auto(cls, mesh, field=None, component=None, *, width=None, height=None, range=None, colormap=None, view=None,
             zoom=1.0, azimuth=0.0, elevation=0.0):
        """The automatic scene for `mesh` (a Mesh or a path), as `ugvr scene` chooses it with the same options:
        the field, a three-quarter view of the walls (or the mesh), "Cool to Warm" over the field's range (or
        `range`, or `colormap`'s colours), an opacity ramp from the field's histogram, the walls drawn."""
        from ._mesh import as_mesh
        tet = as_mesh(mesh)._tet(field, component)
        with translated(SceneError):
            made = _ugvr.auto_scene(tet, width or 0, height or 0, None if range is None else tuple(range), colormap or "",
                                    view or "", zoom, azimuth, elevation)
        return cls(made)

    def copy(self):
        return type(self)(self)

    def to_dict(self):
        return json.loads(self.to_json())

    def save(self, path):
        """Writes the scene file (whole or not at all)."""
        path = os.fspath(path)
        folder = os.path.dirname(os.path.abspath(path))
        with tempfile.NamedTemporaryFile("w", dir=folder, prefix=".ugvr-scene-", suffix=".json", delete=False) as f:
            f.write(self.to_json())
        os.replace(f.name, path)

    @property
    def transfer_function(self):
        return self._transfer_function

    @transfer_function.setter
    def transfer_function(self, tf):
        """Replaces the colours and opacity (and drops `colormap`): a dict with color [(s, r, g, b)], opacity
        [(s, a)] and optionally unit_distance."""
        try:
            color = [tuple(float(v) for v in p) for p in tf["color"]]
            opacity = [tuple(float(v) for v in p) for p in tf["opacity"]]
            unit = float(tf.get("unit_distance", self._transfer_function["unit_distance"]))
        except (KeyError, TypeError, ValueError) as e:
            raise UsageError.from_parts(None, None, f"transfer_function: expected {{'color': [(s, r, g, b), ...], 'opacity': [(s, a), ...]}} ({e})") from None
        if any(len(p) != 4 for p in color) or any(len(p) != 2 for p in opacity):
            raise UsageError.from_parts(None, None, "transfer_function: color points are (s, r, g, b), opacity points (s, a)")
        self._set_transfer_function(color, opacity, unit)

    @property
    def colormap(self):
        """The scene's colour map name (applied over the field's range at render time), or None."""
        cm = self._colormap
        return None if cm is None else cm[0]

    @colormap.setter
    def colormap(self, name):
        self.set_colormap(name)

    def set_colormap(self, name, range=None):
        """A built-in colour map (or ParaView preset file) over `range` (default: the field's range)."""
        with translated(SceneError):
            self._set_colormap(str(name), None if range is None else tuple(range))
        return self

    def zoom(self, factor):
        self.camera.zoom(factor)
        return self

    def azimuth(self, degrees):
        self.camera.azimuth(degrees)
        return self

    def elevation(self, degrees):
        self.camera.elevation(degrees)
        return self

    def fit(self, mesh, view="iso", field=None):
        """The camera fitted to the mesh's walls (else the whole mesh) from `view`: "+x", "-x", ..., "iso"."""
        from ._mesh import as_mesh
        tet = as_mesh(mesh)._tet(field or self.field or None)
        with translated(SceneError):
            self._fit(tet, view)
        return self

    def frame_camera(self, frame):
        """The camera of frame `frame` of the orbit or camera path."""
        return self._frame_camera(int(frame))

    def __repr__(self):
        return f"ugvr.Scene(field={self.field!r}, {self.width}x{self.height}, frames={self.frames})"


def colormap(name):
    """A built-in colour map ("viridis", "Cool to Warm", "inferno_r", ...) or a ParaView preset file's, as a dict:
    name, color [(s, r, g, b)] and opacity [(s, a)] on the map's own scale, nan_color."""
    with translated(SceneError):
        return _ugvr.colormap(str(name))


def colormap_names():
    """The built-in colour maps' names."""
    return list(_ugvr.colormap_names())
