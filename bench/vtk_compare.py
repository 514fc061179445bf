#!/usr/bin/python3
"""Side-by-side speed and accuracy: VTK 9.1's unstructured-grid volume mappers and ugvr on one scene file.

Renders the scene (docs/scene-format.md) with vtkUnstructuredGridVolumeRayCastMapper (linear and
pre-integrated ray integrators), vtkUnstructuredGridVolumeZSweepMapper and vtkProjectedTetrahedraMapper,
each with 1 and 2 threads where the mapper has threads, measuring the set-up (first) frame and the
steady-state frame time over the scene's orbit views, and runs ugvr (threads 1 and 2) in the same run.
Accuracy: PSNR of every image against ugvr's double-precision reference renderer (`ugvr render --reference`).

Run under Xvfb (VTK needs an X display even off screen):
  xvfb-run -a -s "-screen 0 1280x1024x24" /usr/bin/python3 bench/vtk_compare.py \
      --mesh ../shared/data/onera-m6/onera-m6.vtu --scene bench/scenes/onera-full.json \
      --ugvr build/apps/ugvr --out docs/benchmarks/vtk-full
Writes OUT.md (a markdown table), OUT.csv and OUT-montage.png (the images side by side).
"""
import argparse
import csv
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy


def load_scene(path):
    with open(path) as f:
        return json.load(f)


def transfer_functions(tf):
    color = vtk.vtkColorTransferFunction()
    color.SetColorSpaceToRGB()
    opacity = vtk.vtkPiecewiseFunction()
    if "points" in tf:
        for s, r, g, b, a in tf["points"]:
            color.AddRGBPoint(s, r, g, b)
            opacity.AddPoint(s, a)
    else:
        for s, r, g, b in tf["color_points"]:
            color.AddRGBPoint(s, r, g, b)
        for s, a in tf["opacity_points"]:
            opacity.AddPoint(s, a)
    return color, opacity


def read_mesh(path, field):
    reader = vtk.vtkXMLUnstructuredGridReader() if path.endswith(".vtu") else vtk.vtkUnstructuredGridReader()
    reader.SetFileName(path)
    if path.endswith(".vtk"):
        reader.ReadAllScalarsOn()
        reader.ReadAllFieldsOn()
    reader.Update()
    grid = reader.GetOutput()
    pd = grid.GetPointData()
    if pd.GetArray(field) is None:
        sys.exit(f"{path}: no point array {field!r}")
    pd.SetActiveScalars(field)
    return grid


def image_of(window):
    w2i = vtk.vtkWindowToImageFilter()
    w2i.SetInput(window)
    w2i.SetInputBufferTypeToRGB()
    w2i.ReadFrontBufferOff()
    w2i.Update()
    img = w2i.GetOutput()
    w, h, _ = img.GetDimensions()
    arr = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, 3)
    return arr[::-1].copy()  # VTK's row 0 is the bottom


def read_png(path):
    r = vtk.vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    w, h, _ = img.GetDimensions()
    n = img.GetPointData().GetScalars().GetNumberOfComponents()
    arr = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, n)[:, :, :3]
    return arr[::-1].copy()


def write_png(path, arr):
    h, w, _ = arr.shape
    img = vtk.vtkImageData()
    img.SetDimensions(w, h, 1)
    from vtk.util.numpy_support import numpy_to_vtk
    data = numpy_to_vtk(np.ascontiguousarray(arr[::-1]).reshape(-1, 3), deep=True, array_type=vtk.VTK_UNSIGNED_CHAR)
    img.GetPointData().SetScalars(data)
    wr = vtk.vtkPNGWriter()
    wr.SetFileName(path)
    wr.SetInputData(img)
    wr.Write()


def psnr(a, b):
    mse = np.mean((a.astype(np.float64) - b.astype(np.float64)) ** 2)
    return float("inf") if mse == 0 else 20 * np.log10(255.0 / np.sqrt(mse))


def tight_clipping(camera, bounds):
    pos = np.array(camera.GetPosition())
    fp = np.array(camera.GetFocalPoint())
    d = fp - pos
    d /= np.linalg.norm(d)
    corners = [np.array([bounds[i], bounds[2 + j], bounds[4 + k]]) for i in (0, 1) for j in (0, 1) for k in (0, 1)]
    depths = [float(np.dot(c - pos, d)) for c in corners]
    far = max(depths) * 1.01
    near = max(min(depths) * 0.99, far * 1e-4)
    camera.SetClippingRange(near, far)


def vtk_render(grid, scene, mapper_name, threads, views, azimuth, max_setup=None):
    w, h = scene.get("width", 512), scene.get("height", 512)
    color, opacity = transfer_functions(scene["transfer_function"])
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(scene["transfer_function"].get("unit_distance", 1.0))
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOff()
    if mapper_name.startswith("raycast"):
        mapper = vtk.vtkUnstructuredGridVolumeRayCastMapper()
        mapper.SetNumberOfThreads(threads)
        integ = (vtk.vtkUnstructuredGridLinearRayIntegrator() if mapper_name == "raycast-linear"
                 else vtk.vtkUnstructuredGridPreIntegration())
        mapper.SetRayIntegrator(integ)
    elif mapper_name == "zsweep":
        mapper = vtk.vtkUnstructuredGridVolumeZSweepMapper()
    else:
        mapper = vtk.vtkProjectedTetrahedraMapper()
    mapper.SetInputData(grid)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    ren = vtk.vtkRenderer()
    ren.AddVolume(volume)
    ren.SetBackground(*scene.get("background", [0, 0, 0]))
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetMultiSamples(0)
    win.AddRenderer(ren)
    win.SetSize(w, h)
    cam = ren.GetActiveCamera()
    c = scene["camera"]
    cam.SetPosition(*c["position"])
    cam.SetFocalPoint(*c["focal_point"])
    cam.SetViewUp(*c.get("view_up", [0, 1, 0]))
    cam.SetViewAngle(c.get("view_angle_deg", 30))
    if c.get("parallel", False):
        cam.ParallelProjectionOn()
        cam.SetParallelScale(c.get("parallel_scale", 1))
    bounds = grid.GetBounds()
    tight_clipping(cam, bounds)
    t0 = time.perf_counter()
    win.Render()
    setup = time.perf_counter() - t0
    first = image_of(win)
    times = []
    if max_setup is not None and setup > max_setup:
        views = 0  # the set-up frame was slow enough: it stands for the frame time too
    for k in range(1, views + 1):
        cam.Azimuth(azimuth)
        tight_clipping(cam, bounds)
        t0 = time.perf_counter()
        win.Render()
        times.append(time.perf_counter() - t0)
    return setup, times, first


def ugvr_run(ugvr, mesh, scene_path, scene, threads, views, out_png, reference=False):
    with tempfile.TemporaryDirectory() as tmp:
        stats = os.path.join(tmp, "stats.json")
        frames = 1 if reference else views + 1
        cmd = [ugvr, "render", mesh, "--scene", scene_path, "-o", os.path.join(tmp, "f.png"), "--frames", str(frames),
               "--threads", str(threads), "--stats", stats, "--quiet"]
        if reference:
            cmd.append("--reference")
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True)
        total = time.perf_counter() - t0
        with open(stats) as f:
            st = json.load(f)
        first = os.path.join(tmp, "f.png" if frames == 1 else "f-0000.png")
        os.replace(first, out_png)
        ms = [f["ms"] / 1000 for f in st["frames"]]
        setup = (st["load_ms"] + st["preprocess_ms"]) / 1000 + ms[0]
        return setup, ms[1:] if len(ms) > 1 else ms, total


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mesh", required=True)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--ugvr", required=True, help="path to the ugvr binary")
    ap.add_argument("--out", required=True, help="output prefix (OUT.md, OUT.csv, OUT-montage.png)")
    ap.add_argument("--views", type=int, default=None, help="steady-state views (default: the scene's orbit frames - 1)")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--mappers", default="raycast-linear,raycast-preint,zsweep,pt")
    ap.add_argument("--skip-zsweep-over", type=float, default=120.0,
                    help="ZSweep is single-threaded and slow: skip its steady-state frames when set-up took longer (s)")
    args = ap.parse_args()

    scene = load_scene(args.scene)
    field = scene["field"]
    orbit = scene.get("orbit", {})
    views = args.views if args.views is not None else max(1, orbit.get("frames", 1) - 1)
    azimuth = orbit.get("azimuth_deg", 0.0)
    threads = [int(t) for t in args.threads.split(",")]
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)

    ref_png = args.out + "-reference.png"
    ref_setup, ref_times, _ = ugvr_run(args.ugvr, args.mesh, args.scene, scene, max(threads), views, ref_png, reference=True)
    reference = read_png(ref_png)

    rows, images = [], [("ugvr reference", reference)]
    for t in threads:
        png = args.out + f"-ugvr-t{t}.png"
        setup, times, _ = ugvr_run(args.ugvr, args.mesh, args.scene, scene, t, views, png)
        img = read_png(png)
        rows.append(dict(renderer="ugvr", threads=t, setup_s=setup, frame_s=statistics.median(times), frames=len(times),
                         psnr=psnr(img, reference)))
        if t == max(threads):
            images.append((f"ugvr {t} threads", img))

    grid = read_mesh(args.mesh, field)
    for name in args.mappers.split(","):
        for t in (threads if name.startswith("raycast") else [1]):
            v = views
            if name == "zsweep":
                v = 1
            setup, times, img = vtk_render(grid, scene, name, t, v, azimuth,
                                           args.skip_zsweep_over if name == "zsweep" else None)
            if not times:
                times = [setup]
            rows.append(dict(renderer=f"VTK {name}", threads=t, setup_s=setup, frame_s=statistics.median(times),
                             frames=len(times), psnr=psnr(img, reference)))
            if t == max(threads if name.startswith("raycast") else [1]):
                images.append((f"VTK {name}", img))
            print(f"{name} threads={t}: setup {setup:.2f} s, frame {statistics.median(times):.3f} s", file=sys.stderr)

    ugvr_best = {r["threads"]: r["frame_s"] for r in rows if r["renderer"] == "ugvr"}
    with open(args.out + ".csv", "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=["renderer", "threads", "setup_s", "frame_s", "frames", "psnr", "ratio_to_ugvr"])
        wr.writeheader()
        for r in rows:
            r["ratio_to_ugvr"] = r["frame_s"] / ugvr_best.get(r["threads"], min(ugvr_best.values()))
            wr.writerow(r)
    cpu = "unknown"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    with open(args.out + ".md", "w") as f:
        f.write(f"Scene `{os.path.basename(args.scene)}` on `{os.path.basename(args.mesh)}`, "
                f"{scene.get('width')}x{scene.get('height')}, {views} steady-state views; machine: {os.cpu_count()} cores, "
                f"{cpu}; VTK {vtk.vtkVersion.GetVTKVersion()}.\n\n")
        f.write("| renderer | threads | set-up (s) | frame (s, median) | frame time / ugvr's (same threads) | PSNR vs reference (dB) |\n")
        f.write("|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['renderer']} | {r['threads']} | {r['setup_s']:.2f} | {r['frame_s']:.3f} | "
                    f"{r['ratio_to_ugvr']:.1f} | {r['psnr']:.1f} |\n")
    # Montage: the images in one row, all at the scene's size.
    h = max(img.shape[0] for _, img in images)
    strip = np.concatenate([np.pad(img, ((0, h - img.shape[0]), (0, 4), (0, 0))) for _, img in images], axis=1)
    write_png(args.out + "-montage.png", strip)
    with open(args.out + "-montage.txt", "w") as f:
        f.write("left to right: " + ", ".join(name for name, _ in images) + "\n")
    print(open(args.out + ".md").read())


if __name__ == "__main__":
    main()
