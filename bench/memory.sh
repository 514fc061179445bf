#!/usr/bin/env bash
# The figures of docs/benchmarks.md, "Memory": the peak resident set size of one render (load, preprocessing,
# one frame of the full view at 1024 x 1024, 2 threads) of ONERA M6 refined 1:8 by ../shared/tools/refine_tets.py,
# with its load and preprocessing times from --stats (wall times: run it on a quiet machine), and the image
# against the unrefined mesh's (within 1/255).
#
#   bench/memory.sh [MESH [LEVELS]]   (default ../shared/data/onera-m6/onera-m6.vtu, 1 level: 4.8 M tetrahedra;
#                                      onera-m6-large.vtu 1 level: 26.3 M, about 6 GB while refine_tets.py runs)
#
# Needs python3-vtk9 and numpy for the refinement, /usr/bin/time and the Release build. The refined mesh is
# written to a temporary folder and removed at the end. UGVR_SHARED names the shared folder (default ../shared).
set -euo pipefail
cd "$(dirname "$0")/.."
shared=${UGVR_SHARED:-../shared}
mesh=${1:-$shared/data/onera-m6/onera-m6.vtu}
levels=${2:-1}
ugvr=build/apps/ugvr scene=bench/scenes/onera-full-1024.json
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 "$shared/tools/refine_tets.py" "$mesh" "$work/refined.vtu" --levels "$levels" --raw
echo "<!-- bench/memory.sh $(date -u +%Y-%m-%d), $(git rev-parse --short HEAD), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores -->"
echo "| mesh | tetrahedra | max RSS | bytes a tetrahedron | load / preprocess s | frame s |"
echo "|---|---|---|---|---|---|"
for input in "$mesh" "$work/refined.vtu"; do
  name=$(basename "$input")
  /usr/bin/time -f %M -o "$work/rss.txt" "$ugvr" render "$input" --scene "$scene" --frames 1 --threads 2 --quiet \
    -o "$work/$name.png" --stats "$work/$name.json"
  python3 - "$work/$name.json" "$work/rss.txt" "$name" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
rss = int(open(sys.argv[2]).read().split()[-1]) * 1024
tets = s["tets"]
print(f"| {sys.argv[3]} | {tets:,} | {rss / 2**20:.0f} MB | {rss / tets:.1f} | "
      f"{s['load_ms'] / 1000:.2f} / {s['preprocess_ms'] / 1000:.2f} | {s['frame_ms_median'] / 1000:.3f} |")
PY
done
/usr/bin/python3 - "$work/$(basename "$mesh").png" "$work/refined.vtu.png" <<'PY'
import sys
import numpy as np
from PIL import Image
a, b = (np.asarray(Image.open(p), dtype=int) for p in sys.argv[1:3])
print(f"\nimage: largest difference between the meshes {np.abs(a - b).max()}/255")
PY
