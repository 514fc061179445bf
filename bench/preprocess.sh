#!/usr/bin/env bash
# Load and preprocessing of one mesh, RUNS times (default 3): --stats' read_ms, load_ms (read + the
# tetrahedral mesh + the scene's checks), preprocess_ms (the k-d tree and cell blocks) and the frame, with the
# process's user and system CPU time and peak resident set from /usr/bin/time. Wall times need a quiet
# machine; the CPU times say how much work there was.
#
#   bench/preprocess.sh MESH [RUNS [THREADS]]   (scene: bench/scenes/onera-full-1024.json, one frame)
#
# e.g. a 26.3 M-tetrahedron mesh: python3 ../shared/tools/refine_tets.py \
#   ../shared/data/onera-m6/onera-m6-large.vtu big.vtu --raw; bench/preprocess.sh big.vtu
set -euo pipefail
cd "$(dirname "$0")/.."
mesh=${1:?usage: bench/preprocess.sh MESH [RUNS [THREADS]]}
runs=${2:-3}
threads=${3:-2}
ugvr=build/apps/ugvr scene=bench/scenes/onera-full-1024.json
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "| run | read s | load s | preprocess s | frame s | user + sys CPU s | max RSS MB |"
echo "|---|---|---|---|---|---|---|"
for run in $(seq "$runs"); do
  /usr/bin/time -f "%U %S %M" -o "$work/time.txt" "$ugvr" render "$mesh" --scene "$scene" --frames 1 \
    --threads "$threads" --quiet -o "$work/frame.png" --stats "$work/stats.json"
  python3 - "$work/stats.json" "$work/time.txt" "$run" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
user, system, rss = open(sys.argv[2]).read().split()[-3:]
print(f"| {sys.argv[3]} | {s['read_ms'] / 1000:.2f} | {s['load_ms'] / 1000:.2f} | {s['preprocess_ms'] / 1000:.2f} | "
      f"{s['frame_ms_median'] / 1000:.3f} | {float(user):.1f} + {float(system):.1f} | {int(rss) / 1024:.0f} |")
PY
done
