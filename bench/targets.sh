#!/usr/bin/env bash
# The core renderer's performance targets (issue 2), measured in one run on this machine:
#   median frame time, full view and wing close-up, 400x400, 10 views, 2 threads;
#   parallel efficiency 1 -> 2 threads (frames interleaved: each view with 1 and N threads back to back);
#   peak segment memory against segments x segment size;
#   load + preprocessing of onera-m6.vtu; the 3.3M-tetrahedron mesh at 1024x1024.
# Writes docs/benchmarks/targets.md and the CSV/JSON behind it.
set -euo pipefail
cd "$(dirname "$0")/.."
UGVR=${UGVR:-build/apps/ugvr}
DATA=../shared/data/onera-m6
SCENES=bench/scenes
OUT=docs/benchmarks
mkdir -p "$OUT"
images=$(mktemp -d)  # the renders' images are not kept, only their stats
trap 'rm -rf "$images"' EXIT
N=$(nproc)
for view in full wing; do
  "$UGVR" bench "$DATA/onera-m6.vtu" --scene "$SCENES/onera-$view.json" --views 10 --rounds 3 --interleave frames --sweep threads=1,$N \
    --label "targets-$view" --csv "$OUT/targets-$view.csv" --quiet
  "$UGVR" render "$DATA/onera-m6.vtu" --scene "$SCENES/onera-$view.json" --frames 10 --threads "$N" \
    -o "$images/targets-$view.png" --stats "$OUT/targets-$view-stats.json" --quiet
done
if [[ -f "$DATA/onera-m6-large.vtu" ]]; then
  "$UGVR" render "$DATA/onera-m6-large.vtu" --scene "$SCENES/onera-full-1024.json" --frames 10 --threads "$N" \
    -o "$images/targets-large.png" --stats "$OUT/targets-large-stats.json" --quiet
  "$UGVR" render "$DATA/onera-m6-large.vtu" --scene "$SCENES/onera-wing.json" --width 1024 --height 1024 --frames 10 \
    --threads "$N" -o "$images/targets-large-wing.png" --stats "$OUT/targets-large-wing-stats.json" --quiet
fi
/usr/bin/python3 - "$OUT" "$N" <<'PY'
import csv, json, os, statistics, sys
out, n = sys.argv[1], sys.argv[2]
def row(view, threads):
    with open(f"{out}/targets-{view}.csv") as f:
        return [r for r in csv.DictReader(f) if r["threads"] == threads][0]
def stats(name):
    p = f"{out}/{name}-stats.json"
    return json.load(open(p)) if os.path.exists(p) else None
lines = []
r1 = {v: row(v, "1") for v in ("full", "wing")}
rn = {v: row(v, n) for v in ("full", "wing")}
cpu = rn["full"]["cpu_model"]
lines.append(f"Machine: {n} cores, {cpu}; git {rn['full']['git_revision']}. Command: `bench/targets.sh`.\n")
lines.append("| target | measured | goal |")
lines.append("|---|---|---|")
for v, goal in (("full", 80), ("wing", 120)):
    lines.append(f"| {v} view 400x400, median of 10 views, {n} threads | {float(rn[v]['frame_ms_median']):.0f} ms "
                 f"(min {float(rn[v]['frame_ms_min']):.0f}, max {float(rn[v]['frame_ms_max']):.0f}) | <= {goal} ms |")
for v in ("full", "wing"):
    t1, tn = float(r1[v]["frame_ms_median"]), float(rn[v]["frame_ms_median"])
    paired = float(rn[v]["parallel_efficiency_paired"])
    lines.append(f"| {v}: parallel efficiency 1 -> {n} threads (median of per-frame ratios, each view rendered with 1 "
                 f"and {n} threads back to back) | {100 * paired:.0f} % (ratio of medians {100 * t1 / (int(n) * tn):.0f} %: "
                 f"{t1:.0f} ms -> {tn:.0f} ms) | >= 90 % |")
for v in ("full", "wing"):
    s = stats(f"targets-{v}")
    fr = s["frames"]
    seg = statistics.median(f["segments"] for f in fr)
    peak = max(f["peak_pool_bytes"] + f["peak_interval_bytes"] for f in fr)
    lines.append(f"| {v}: peak segment memory (pool + intervals) / (segments x {s['segment_bytes']} B) | "
                 f"{100 * peak / (seg * s['segment_bytes']):.1f} % ({peak / 2**20:.1f} MiB of {seg * s['segment_bytes'] / 2**20:.0f} MiB) | <= 10 % |")
s = stats("targets-full")
lines.append(f"| load + preprocessing of onera-m6.vtu | {s['load_ms'] + s['preprocess_ms']:.0f} ms "
             f"(load {s['load_ms']:.0f}, preprocess {s['preprocess_ms']:.0f}) | <= 1000 ms |")
for name, label in (("targets-large", "full view"), ("targets-large-wing", "wing close-up")):
    s = stats(name)
    if s:
        med = statistics.median(f["ms"] for f in s["frames"])
        lines.append(f"| onera-m6-large (3.3M tets) 1024x1024, {label}, median of 10 views | {med:.0f} ms "
                     f"({statistics.median(f['segments'] for f in s['frames']) / 1e6:.1f} M segments) | <= 1000 ms |")
text = "\n".join(lines) + "\n"
open(f"{out}/targets.md", "w").write(text)
print(text)
PY
