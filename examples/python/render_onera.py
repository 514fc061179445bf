#!/usr/bin/env python3
"""Renders ONERA M6 from numpy arrays with ugvr, as docs/python.md shows.

    PYTHONPATH=build/python python3 examples/python/render_onera.py data/onera-m6-small.vtu onera.png

The mesh is read with VTK (python3-vtk9) into plain numpy arrays, as a simulation would hold it in memory, and
handed to ugvr.Mesh; the automatic scene frames the wing, coloured by the pressure. The script checks that the
picture equals the one rendered from the file itself, and writes it.
"""
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

import ugvr


def main(mesh_path, out_path):
    # A simulation's arrays: points (N, 3), tetrahedra (M, 4), the pressure p and the velocity U per point.
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(mesh_path)
    reader.Update()
    grid = reader.GetOutput()
    points = vtk_to_numpy(grid.GetPoints().GetData())
    tets = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 4)
    pressure = vtk_to_numpy(grid.GetPointData().GetArray("p"))
    velocity = vtk_to_numpy(grid.GetPointData().GetArray("U"))

    mesh = ugvr.Mesh(points, tets, point_data={"p": pressure, "U": velocity})
    scene = ugvr.Scene.auto(mesh, "p", width=640, height=480).azimuth(-20)
    scene.legend = True
    renderer = ugvr.Renderer(mesh, "p")          # preprocessing and threads, kept for more frames
    image = ugvr.Image(renderer.render(scene, dtype=np.uint8))  # in Jupyter, `image` alone shows it
    image.save(out_path)

    # The same scene from the file gives the same pixels.
    from_file = ugvr.Renderer(ugvr.read(mesh_path), "p").render(scene, dtype=np.uint8)
    if not np.array_equal(np.asarray(image), from_file):
        sys.exit("render_onera: the image from arrays differs from the image from the file")
    print(f"render_onera: {mesh.n_cells} tetrahedra, {image.width}x{image.height}, "
          f"{renderer.last_frame_ms:.0f} ms -> {out_path}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: render_onera.py MESH.vtu OUT.png")
    main(sys.argv[1], sys.argv[2])
