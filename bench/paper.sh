#!/usr/bin/env bash
# The paper's experiments (Hofsetz & Ma, section 3.6, Figures 7 to 11) on this machine, plus what the paper
# names but does not measure: memory-on-demand on/off, queue order, image size, a larger mesh.
# Writes CSVs and PNG plots into docs/benchmarks/ and the tables in docs/benchmarks/paper-tables.md (plot_paper.py).
#
#   bench/paper.sh [--quick]      (--quick: 3 views once instead of 10 views twice, for trying it out)
#
# Every sweep runs twice over its configurations, interleaved (ugvr bench --rounds 2), so that a shared
# machine slowing down for a minute slows all of a figure's points alike instead of a few of them.
#
# Needs the Release build (./run.sh or cmake --build build) and ../shared/data/onera-m6.
set -euo pipefail
cd "$(dirname "$0")/.."
UGVR=${UGVR:-build/apps/ugvr}
DATA=../shared/data/onera-m6
SCENES=bench/scenes
OUT=docs/benchmarks
VIEWS=10
ROUNDS=2
if [[ "${1:-}" == "--quick" ]]; then VIEWS=3; ROUNDS=1; fi
mkdir -p "$OUT"
[[ -x "$UGVR" ]] || { echo "paper.sh: $UGVR not built (run ./run.sh first)" >&2; exit 1; }
[[ -f "$DATA/onera-m6.vtu" ]] || { echo "paper.sh: $DATA/onera-m6.vtu not found" >&2; exit 1; }
N=$(nproc)
P2N=$(seq -s, 1 $((2 * N)))
M13=$(seq -s, 1 13)

bench() {  # name scene extra-args...
  local name=$1 scene=$2
  shift 2
  echo "== $name ($scene)" >&2
  "$UGVR" bench "$DATA/onera-m6.vtu" --scene "$SCENES/$scene" --views "$VIEWS" --rounds "$ROUNDS" --label "$name" \
    --csv "$OUT/$name.csv" --quiet "$@"
}

for view in wing full; do
  scene=onera-$view.json
  # Fig 7: speedup with one merger and 1..2N projectors (buffer 4096, k-d 7, queue 1024).
  bench fig7-$view $scene --sweep projectors=$P2N --sweep mergers=1 --sweep buffer-size=4096 --sweep kd-levels=7
  # Fig 8: frame time with 1..13 mergers (buffer 1024, k-d 7), N projectors.
  bench fig8-$view $scene --sweep mergers=$M13 --sweep projectors=$N --sweep buffer-size=1024 --sweep kd-levels=7
  # Fig 9: buffer size 256..4096, N projectors, one merger.
  bench fig9-$view $scene --sweep buffer-size=256,512,1024,2048,4096 --sweep projectors=$N --sweep mergers=1 --sweep kd-levels=7
  # Fig 10: k-d levels 4..14, N projectors, one merger, buffer 4096.
  bench fig10-$view $scene --sweep kd-levels=4,5,6,7,8,9,10,11,12,13,14 --sweep projectors=$N --sweep mergers=1
  # Fig 11: parallel efficiency with several mergers, against P1M1.
  bench fig11-$view $scene --sweep projectors=$P2N --sweep mergers=1,2,4
  # Threads: --threads 1..N (what a user gets by default: image-space bands), the 1 -> N efficiency, and the
  # paper's projector/merger pipeline beside it.
  bench threads-$view $scene --sweep threads=$(seq -s, 1 "$N") --sweep parallelism=image,object
  # Memory-on-demand against the system allocator, and the job queue's order.
  bench pool-$view $scene --sweep pool=on,off --sweep threads=$N
  bench order-$view $scene --sweep queue-order=view,alternate --sweep threads=$N --sweep parallelism=object
  # Image sizes.
  bench size-$view $scene --sweep size=400x400,1024x1024 --sweep threads=$N
done
# The 3.3M-tetrahedron mesh at 1024x1024.
if [[ -f "$DATA/onera-m6-large.vtu" ]]; then
  for view in wing full; do
    echo "== large-$view" >&2
    "$UGVR" bench "$DATA/onera-m6-large.vtu" --scene "$SCENES/onera-$view.json" --views "$VIEWS" --rounds "$ROUNDS" --label large-$view \
      --sweep size=1024x1024 --sweep threads=$N --csv "$OUT/large-$view.csv" --quiet
  done
fi
/usr/bin/python3 bench/plot_paper.py "$OUT"
echo "paper.sh: CSVs and plots in $OUT/" >&2
