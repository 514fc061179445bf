"""ugvr: exact volume rendering of unstructured grids (tetrahedra and mixed cells), from Python.

    import ugvr
    mesh = ugvr.read("data/onera-m6-small.vtu")     # or ugvr.Mesh(points, cells, ...), ugvr.from_vtk(grid)
    image = ugvr.render(mesh)                        # the automatic scene; shown by Jupyter
    image.save("wing.png")                           # the same PNG as `ugvr render data/onera-m6-small.vtu`

    renderer = ugvr.Renderer(mesh, field="Pressure", threads=4)
    scene = ugvr.Scene.auto(mesh, "Pressure").azimuth(30)
    rgba = renderer.render(scene)                    # (H, W, 4) float32, premultiplied
    rgb = renderer.render(scene, dtype=np.uint8)     # (H, W, 3) uint8, as the PNG

docs/python.md describes the module.
"""
from ._ugvr import __version__
from ._errors import Error, FormatError, SceneError, UsageError
from ._image import Image, write_image
from ._mesh import Mesh, info, read
from ._render import Renderer, render, render_frames
from ._scene import Camera, Orbit, Scene, colormap, colormap_names
from ._vtk import from_pyvista, from_vtk

__all__ = ["__version__", "Camera", "Error", "FormatError", "Image", "Mesh", "Orbit", "Renderer", "Scene", "SceneError",
           "UsageError", "colormap", "colormap_names", "from_pyvista", "from_vtk", "info", "read", "render",
           "render_frames", "write_image"]
