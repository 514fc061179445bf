#!/usr/bin/env python3
"""Frame time through the Python module against the C++ renderer, and building a Mesh from numpy arrays
against reading the .vtu (issue 30's performance targets: within 5 %, and no slower).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_frame.py [--mesh ../shared/data/onera-m6/onera-m6.vtu]
        [--ugvr build/apps/ugvr] [--threads 2] [--rounds 5] [--frames 10] [SCENE.json ...]

For each scene (default: bench/scenes/onera-wing.json and onera-full.json) it alternates, round after round,
`ugvr render --stats` (its per-frame medians over --frames frames of an orbit of zero degrees) with the same
frames through one ugvr.Renderer (Renderer.last_frame_ms, the same clock), and prints the medians and their
ratio. Then it times ugvr.read of the file against ugvr.Mesh of the same arrays (read with VTK beforehand).
Run it on an otherwise idle machine.
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time

import numpy as np

import ugvr

HERE = os.path.dirname(os.path.abspath(__file__))


def cli_frame_ms(args, scene_path, tmp):
    stats = os.path.join(tmp, "stats.json")
    subprocess.run([args.ugvr, "render", args.mesh, "--scene", scene_path, "--frames", str(args.frames), "--threads",
                    str(args.threads), "-o", os.path.join(tmp, "f.png"), "--stats", stats, "--quiet"], check=True)
    with open(stats) as f:
        return json.load(f)["frame_ms_median"]


def python_frame_ms(renderer, scene, frames):
    times = []
    for _ in range(frames):
        renderer.render(scene, dtype=np.uint8)
        times.append(renderer.last_frame_ms)
    return statistics.median(times)


def compare_frames(args, mesh):
    with tempfile.TemporaryDirectory() as tmp:
        for scene_path in args.scenes:
            scene = ugvr.Scene.load(scene_path)
            renderer = ugvr.Renderer(mesh, scene.field, threads=args.threads)
            renderer.render(scene)  # threads and surfaces made before timing
            cli, py = [], []
            for _ in range(args.rounds):
                cli.append(cli_frame_ms(args, scene_path, tmp))
                py.append(python_frame_ms(renderer, scene, args.frames))
            c, p = statistics.median(cli), statistics.median(py)
            print(f"{os.path.basename(scene_path)}: ugvr render {c:.1f} ms, Renderer.render {p:.1f} ms, ratio {p / c:.3f}")


def compare_mesh_build(args):
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(args.mesh)
    reader.Update()
    grid = reader.GetOutput()
    cells = grid.GetCells()
    arrays = (vtk_to_numpy(grid.GetPoints().GetData()), vtk_to_numpy(cells.GetConnectivityArray()),
              vtk_to_numpy(grid.GetCellTypesArray()), vtk_to_numpy(cells.GetOffsetsArray()),
              {grid.GetPointData().GetArrayName(i): vtk_to_numpy(grid.GetPointData().GetArray(i))
               for i in range(grid.GetPointData().GetNumberOfArrays())})
    read_s, build_s = [], []
    for _ in range(args.rounds):
        t = time.perf_counter()
        ugvr.read(args.mesh)
        read_s.append(time.perf_counter() - t)
        points, conn, types, offsets, pdata = arrays
        t = time.perf_counter()
        ugvr.Mesh(points, conn, types, pdata, offsets=offsets)
        build_s.append(time.perf_counter() - t)
    r, b = statistics.median(read_s), statistics.median(build_s)
    print(f"mesh: ugvr.read {1000 * r:.0f} ms, ugvr.Mesh from arrays {1000 * b:.0f} ms, ratio {b / r:.3f}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenes", nargs="*", default=[os.path.join(HERE, "scenes", s) for s in ("onera-wing.json", "onera-full.json")])
    p.add_argument("--mesh", default=os.path.join(HERE, "..", "..", "shared", "data", "onera-m6", "onera-m6.vtu"))
    p.add_argument("--ugvr", default=os.path.join(HERE, "..", "build", "apps", "ugvr"))
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--frames", type=int, default=10)
    args = p.parse_args()
    mesh = ugvr.read(args.mesh)
    compare_frames(args, mesh)
    compare_mesh_build(args)


if __name__ == "__main__":
    main()
