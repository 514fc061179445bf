#!/usr/bin/env bash
# The figures of docs/benchmarks.md, "Opaque surfaces": frames with the wing's walls drawn against the volume
# alone (ugvr bench, surfaces=none,walls, views interleaved so that the paired ratios cancel the VM's drift), and
# the walls' time (render --stats' surfaces_ms, median of 5 loads: the walls taken from the boundary that the load
# matched for the scene's checks; the matching itself is in load_ms).
#
#   bench/surfaces.sh [ROUNDS]     (default 3; writes docs/benchmarks/surfaces-{wing,full}.csv and surfaces.md)
#
# Needs ../shared/data/onera-m6/onera-m6.vtu and the Release build.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
ugvr=build/apps/ugvr mesh=../shared/data/onera-m6/onera-m6.vtu out=docs/benchmarks
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
{
  echo "<!-- bench/surfaces.sh $(date -u +%Y-%m-%d), $(git rev-parse --short HEAD), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores -->"
  echo "| view (400 x 400, 2 threads, 10 views x $rounds rounds) | median frame ms: volume alone / with walls | segments a frame: alone / with walls | paired speedup with walls |"
  echo "|---|---|---|---|"
  for view in wing full; do
    "$ugvr" bench "$mesh" --scene "bench/scenes/onera-$view.json" --sweep surfaces=none,walls --sweep threads=2 \
      --views 10 --rounds "$rounds" --interleave frames --csv "$out/surfaces-$view.csv" --quiet
    python3 - "$out/surfaces-$view.csv" "$view" <<'PY'
import csv, sys
rows = {r["sweep_surfaces"]: r for r in csv.DictReader(open(sys.argv[1]))}
n, w = rows["none"], rows["walls"]
name = {"wing": "close-up (onera-wing.json)", "full": "full view (onera-full.json)"}[sys.argv[2]]
print(f"| {name} | {float(n['frame_ms_median']):.1f} / {float(w['frame_ms_median']):.1f} | "
      f"{float(n['segments_per_frame']) / 1e6:.2f} M / {float(w['segments_per_frame']) / 1e6:.2f} M | {float(w['speedup_paired']):.3f} |")
PY
  done
  for k in 1 2 3 4 5; do
    "$ugvr" render "$mesh" --scene bench/scenes/onera-wing.json -o "$work/x.png" --frames 4 --surfaces walls \
      --stats "$work/s$k.json" --quiet
  done
  python3 - "$work" <<'PY'
import json, statistics, sys
stats = [json.load(open(f"{sys.argv[1]}/s{k}.json")) for k in range(1, 6)]
print()
print(f"Walls of onera-m6.vtu ({stats[0]['tets']:,} tetrahedra -> {stats[0]['surface_triangles']:,} wall "
      f"triangles) from the boundary the load matched: median {statistics.median(s['surfaces_ms'] for s in stats):.1f} ms of 5 loads "
      f"(the matching is in the load, median {statistics.median(s['load_ms'] for s in stats):.0f} ms); rasterising them "
      f"for the close-up {statistics.median(f['surface_ms'] for s in stats for f in s['frames'][1:]):.1f} ms a frame "
      f"(median of frames 2-4 of each load; the band threads' time on them together, shared out in the frame).")
PY
} > "$out/surfaces.md"
cat "$out/surfaces.md"
