#!/usr/bin/env bash
# The finished-frames target of docs/benchmarks.md: an orbit written to disk takes at most 1.1 x the work it
# holds. Renders a 36-frame orbit of MESH at 512 x 512 (PNG by default) with --stats, and prints, per round, the
# wall time of the whole `ugvr render` (process start to exit, every file fsynced and renamed) against the
# sum of what --stats counts: load + preprocessing (+ surfaces) + the frames' render times, and their ratio.
# Above 1.1 the output stage (encoding, writing, fsync) or the start is not hidden behind the rendering.
#
#   bench/orbit_pipeline.sh MESH [--scene S.json] [--threads N] [--frames F] [--size W] [--format png|jpg|mp4|webm]
#                                [--rounds R] [--out DIR] [--ugvr BINARY] [-- RENDER_OPTION...]
#
# Defaults: the automatic scene, 2 threads, 36 frames, 512 x 512, png, 3 rounds, a temporary folder from
# mktemp -d (its file system is printed: tmpfs hides the cost of fsync; quote the disk's figure), build/apps/ugvr.
# Run it on an otherwise idle machine; prints the median ratio last.
set -euo pipefail
usage() { sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 1; }
[[ $# -ge 1 && "$1" != -* ]] || usage
mesh=$1
shift
scene="" threads=2 frames=36 size=512 format=png rounds=3 out="" ugvr=build/apps/ugvr
extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --scene) scene=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --format) format=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --ugvr) ugvr=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) usage ;;
  esac
done
[[ -x "$ugvr" ]] || { echo "orbit_pipeline: no ugvr binary at $ugvr (build it, or --ugvr BINARY)" >&2; exit 1; }
[[ -f "$mesh" ]] || { echo "orbit_pipeline: no mesh $mesh" >&2; exit 1; }
made_out=0
if [[ -z "$out" ]]; then out=$(mktemp -d); made_out=1; fi
mkdir -p "$out"
cleanup() { if ((made_out)); then rm -rf "$out"; fi; }
trap cleanup EXIT

args=(render "$mesh" -o "$out/orbit.$format" --stats "$out/stats.json" --orbit "$frames" --width "$size" --height "$size"
      --threads "$threads" --quiet)
[[ -z "$scene" ]] || args+=(--scene "$scene")
args+=("${extra[@]}")
echo "orbit_pipeline: $ugvr ${args[*]}"
echo "orbit_pipeline: output folder $out on $(stat -f -c %T "$out"); $(nproc) cores; load average $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%-6s %10s %10s %10s %10s %10s %8s\n' round wall_ms load_ms prep_ms frames_ms sum_ms ratio
ratios=()
for ((r = 1; r <= rounds; ++r)); do
  rm -f "$out"/orbit* "$out/stats.json"
  t0=$(date +%s%N)
  "$ugvr" "${args[@]}"
  t1=$(date +%s%N)
  line=$(python3 - "$out/stats.json" "$(( (t1 - t0) / 1000 ))" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
wall = int(sys.argv[2]) / 1000.0
load, prep = s.get("load_ms", 0.0), s.get("preprocess_ms", 0.0) + s.get("surfaces_ms", 0.0)
frames = sum(f["ms"] for f in s["frames"])
total = load + prep + frames
print(f"{wall:10.1f} {load:10.1f} {prep:10.1f} {frames:10.1f} {total:10.1f} {wall / total:8.3f}")
PY
)
  printf '%-6s %s\n' "$r" "$line"
  ratios+=("${line##* }")
done
median=$(printf '%s\n' "${ratios[@]}" | sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}')
echo "orbit_pipeline: median wall / (load + preprocess + frames) = $median (target <= 1.1)"
