#!/usr/bin/python3
"""Smoke test of `ugvr bench`: a tiny sweep on the bundled mesh; every expected column is there and every
number is positive (or zero where zero is meaningful) and finite."""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

ugvr, mesh, scene_with_surfaces = sys.argv[1:4]
# The volume alone: what opaque surfaces hide depends on how the image is cut into bands, so that the segment
# counts compared across thread layouts below would differ. The surfaces have a sweep of their own at the end.
volume_only = tempfile.TemporaryDirectory()
scene = os.path.join(volume_only.name, "volume.json")
volume_scene = json.load(open(scene_with_surfaces))
volume_scene.pop("surfaces", None)
json.dump(volume_scene, open(scene, "w"))
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "b.csv")
    subprocess.run([ugvr, "bench", mesh, "--scene", scene, "--sweep", "projectors=1,2", "--sweep", "mergers=1,2",
                    "--sweep", "size=48x32", "--views", "2", "--rounds", "2", "--csv", out, "--label", "smoke", "--quiet"],
                   check=True)
    with open(out) as f:
        rows = list(csv.DictReader(f))
expected = ["sweep_projectors", "sweep_mergers", "sweep_size", "projectors", "mergers", "threads", "buffer_size",
            "merger_queue_size", "kd_levels", "pool", "queue_order", "frame_ms_median", "frame_ms_min", "frame_ms_max",
            "tets_per_second", "segments_per_frame", "segments_merged_on_arrival", "peak_live_intervals",
            "peak_pool_bytes", "busy_pct", "speedup", "parallel_efficiency", "speedup_paired",
            "parallel_efficiency_paired", "interleave", "cores", "cpu_model", "git_revision"]
assert len(rows) == 4, f"expected 4 configurations, got {len(rows)}"
# Two rounds of two views: every configuration's medians are over four frames.
assert all(r["frames"] == "4" for r in rows), [r["frames"] for r in rows]
missing = [c for c in expected if c not in rows[0]]
assert not missing, f"missing columns {missing}"
positive = ["projectors", "mergers", "threads", "buffer_size", "merger_queue_size", "frame_ms_median", "frame_ms_min",
            "frame_ms_max", "tets_per_second", "segments_per_frame", "peak_live_intervals", "peak_pool_bytes",
            "speedup", "parallel_efficiency", "cores"]
for r in rows:
    for c in positive:
        v = float(r[c])
        assert math.isfinite(v) and v > 0, f"{c} = {r[c]} in {r}"
    assert float(r["frame_ms_min"]) <= float(r["frame_ms_median"]) <= float(r["frame_ms_max"])
    assert 0 <= float(r["segments_merged_on_arrival"]) <= float(r["segments_per_frame"])
    assert r["width"] == "48" and r["height"] == "32"
    busy = [float(x) for x in r["busy_pct"].split()]
    assert len(busy) == int(r["projectors"]) + int(r["mergers"]) and all(0 <= b <= 100.5 for b in busy), r["busy_pct"]
base = [r for r in rows if r["projectors"] == "1" and r["mergers"] == "1"][0]
assert abs(float(base["speedup"]) - 1) < 1e-9 and abs(float(base["parallel_efficiency"]) - 1) < 1e-9
# The segments do not depend on the thread configuration.
assert len({r["segments_per_frame"] for r in rows}) == 1, [r["segments_per_frame"] for r in rows]

# Frames interleaved across configurations: the same frame counts and segments as configuration by
# configuration, and the paired speedup (median of per-frame ratios against the base) of the base is exactly 1.
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "i.csv")
    subprocess.run([ugvr, "bench", mesh, "--scene", scene, "--sweep", "threads=1,2", "--sweep", "size=48x32", "--views",
                    "3", "--rounds", "2", "--interleave", "frames", "--csv", out, "--quiet"], check=True)
    rows = {r["threads"]: r for r in csv.DictReader(open(out))}
    assert set(rows) == {"1", "2"}, rows.keys()
    assert all(r["frames"] == "6" and r["interleave"] == "frames" for r in rows.values()), rows
    assert float(rows["1"]["speedup_paired"]) == 1 and float(rows["1"]["parallel_efficiency_paired"]) == 1, rows["1"]
    two = rows["2"]
    assert math.isfinite(float(two["speedup_paired"])) and float(two["speedup_paired"]) > 0, two
    assert abs(float(two["parallel_efficiency_paired"]) - float(two["speedup_paired"]) / 2) < 1e-3, two
    assert rows["1"]["segments_per_frame"] == two["segments_per_frame"]
    bad = subprocess.run([ugvr, "bench", mesh, "--scene", scene, "--interleave", "views", "--csv", out],
                         capture_output=True, text=True)
    assert bad.returncode == 1 and "--interleave" in bad.stderr, (bad.returncode, bad.stderr)

# Early ray termination through the command line, on a dense version of the scene (most rays turn opaque):
# the bench sweep's columns, and render's flag and statistics.
with tempfile.TemporaryDirectory() as tmp:
    dense = json.load(open(scene))
    tf = dense["transfer_function"]
    lo, hi = tf["opacity_points"][0][0], tf["opacity_points"][-1][0]
    tf["opacity_points"] = [[lo, 1.0], [hi, 1.0]]
    tf["unit_distance"] = 0.01
    dense_scene = os.path.join(tmp, "dense.json")
    json.dump(dense, open(dense_scene, "w"))
    out = os.path.join(tmp, "e.csv")
    subprocess.run([ugvr, "bench", mesh, "--scene", dense_scene, "--sweep", "early-termination=on,off", "--sweep",
                    "size=64x48", "--views", "1", "--csv", out, "--quiet"], check=True)
    rows = {r["early_termination"]: r for r in csv.DictReader(open(out))}
    assert set(rows) == {"on", "off"}, rows.keys()
    assert float(rows["off"]["segments_terminated"]) == 0, rows["off"]
    assert 0 < float(rows["on"]["segments_terminated"]) <= float(rows["on"]["segments_per_frame"]), rows["on"]
    stats = {}
    for flag in ([], ["--no-early-termination"]):
        path = os.path.join(tmp, f"s{len(flag)}.json")
        subprocess.run([ugvr, "render", mesh, "--scene", dense_scene, "--width", "64", "--height", "48", "--frames", "1",
                        "-o", os.path.join(tmp, "e.png"), "--stats", path, "--quiet"] + flag, check=True)
        stats[bool(flag)] = json.load(open(path))
    assert stats[False]["early_termination"] is True and stats[True]["early_termination"] is False
    assert stats[False]["frames"][0]["segments_terminated"] > 0
    assert stats[True]["frames"][0]["segments_terminated"] == 0
    assert stats[True]["frames"][0]["tets_hidden"] == 0 and stats[True]["frames"][0]["blocks_occluded"] == 0
print("bench smoke test: ok")

# Surfaces as a sweep: the wing hides the flow behind it, so that fewer segments are merged than without it.
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "s.csv")
    subprocess.run([ugvr, "bench", mesh, "--scene", scene_with_surfaces, "--sweep", "surfaces=none,walls", "--sweep",
                    "size=96x64", "--views", "1", "--csv", out, "--quiet"], check=True)
    rows = {r["sweep_surfaces"]: r for r in csv.DictReader(open(out))}
    assert set(rows) == {"none", "walls"}, rows.keys()
    assert float(rows["walls"]["segments_per_frame"]) < float(rows["none"]["segments_per_frame"]), rows
    bad = subprocess.run([ugvr, "bench", mesh, "--scene", scene, "--sweep", "surfaces=wing", "--csv", out],
                         capture_output=True, text=True)
    assert bad.returncode == 1 and "surfaces" in bad.stderr, (bad.returncode, bad.stderr)
