#!/usr/bin/env bash
# Early ray termination on and off, in one interleaved run per scene: the benchmark scenes (translucent: what it
# costs when nothing turns opaque) and the same views with a dense transfer function (bench/scenes/*-dense.json:
# the shared scenes with opacity 0.3-1 instead of 0.002-1, so most rays turn opaque inside the mesh).
#   bench/early_termination.sh [VIEWS]      (default 10 views, 2 rounds; 1 and 2 threads)
# Writes docs/benchmarks/early-termination-{wing,full,wing-dense,full-dense}.csv.
set -euo pipefail
cd "$(dirname "$0")/.."
UGVR=${UGVR:-build/apps/ugvr}
VIEWS=${1:-10}
OUT=docs/benchmarks
mkdir -p "$OUT"
for scene in bench/scenes/onera-wing.json bench/scenes/onera-full.json bench/scenes/onera-wing-dense.json \
             bench/scenes/onera-full-dense.json; do
  name=$(basename "$scene" .json)
  "$UGVR" bench ../shared/data/onera-m6/onera-m6.vtu --scene "$scene" --views "$VIEWS" --rounds 2 \
    --sweep early-termination=on,off --sweep threads=1,2 --label "$name" --quiet \
    --csv "$OUT/early-termination-${name#onera-}.csv"
done
/usr/bin/python3 - "$OUT" <<'PY'
import csv, sys
out = sys.argv[1]
print("| scene | threads | on: ms | off: ms | on / off | segments scan-converted, on / off | of those dropped by the mergers |")
print("|---|---|---|---|---|---|---|")
for name in ("wing", "full", "wing-dense", "full-dense"):
    rows = list(csv.DictReader(open(f"{out}/early-termination-{name}.csv")))
    for t in ("1", "2"):
        on = [r for r in rows if r["threads"] == t and r["early_termination"] == "on"][0]
        off = [r for r in rows if r["threads"] == t and r["early_termination"] == "off"][0]
        a, b = float(on["frame_ms_median"]), float(off["frame_ms_median"])
        son, soff = float(on["segments_per_frame"]), max(1.0, float(off["segments_per_frame"]))
        dropped = 100 * float(on["segments_terminated"]) / max(1.0, son)
        print(f"| {name} | {t} | {a:.0f} | {b:.0f} | {a / b:.2f} | {100 * son / soff:.0f} % | {dropped:.0f} % |")
PY
