#!/usr/bin/env bash
# The figures of docs/benchmarks.md, "Runtime kernel dispatch": a binary built with -march=native (OLD, e.g. the
# last commit before dispatch, configured with -DUGVR_MARCH_NATIVE=ON) against the default, dispatched build
# (NEW), alternated (bench/compare_binaries.sh); the projector/merger pipeline and MPI `segments` too; and the
# default build under qemu-x86_64 -cpu max and valgrind, as a processor without AVX-512.
#
#   bench/dispatch.sh OLD_UGVR NEW_UGVR [OUT.md]     (default OUT: docs/benchmarks/dispatch.md)
#
# Needs ../shared/data/onera-m6 (onera-m6.vtu and onera-m6-large.vtu), Open MPI, qemu-user and valgrind.
set -euo pipefail
cd "$(dirname "$0")/.."
[[ $# -ge 2 ]] || { sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 1; }
old=$1 new=$2 out=${3:-docs/benchmarks/dispatch.md}
mesh=../shared/data/onera-m6/onera-m6.vtu large=../shared/data/onera-m6/onera-m6-large.vtu
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
median() { tail -n 1 | sed 's/^median old\/new over \([0-9]*\) rounds: \([0-9.]*\).*/\2 (\1 rounds)/'; }
frames() {  # the medians over the rounds of each binary's median frame time
  python3 - "$1" <<'PY'
import re, statistics, sys
rounds = re.findall(r"old ([0-9.]+) ms, new ([0-9.]+) ms", open(sys.argv[1]).read())
print(f"{statistics.median(float(o) for o, _ in rounds):.1f} / {statistics.median(float(n) for _, n in rounds):.1f}")
PY
}
row() {  # label, compare_binaries arguments...
  local label=$1; shift
  bench/compare_binaries.sh "$old" "$new" "$@" > "$work/run.txt" 2>&1
  echo "| $label | $(frames "$work/run.txt") | $(median < "$work/run.txt") |"
}
python3 - "$work/wing1024.json" <<'PY'
import json, sys
s = json.load(open("bench/scenes/onera-wing.json")); s["width"] = s["height"] = 1024
json.dump(s, open(sys.argv[1], "w"), indent=1)
PY
{
  echo "<!-- bench/dispatch.sh $(date -u +%Y-%m-%d), $(git rev-parse --short HEAD), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores -->"
  echo "| view (2 threads unless said) | median frame ms: native / dispatched | native / dispatched (above 1: dispatched faster) |"
  echo "|---|---|---|"
  row "close-up (onera-wing.json, 400 x 400)" --rounds 6
  row "full view (onera-full.json, 400 x 400)" --rounds 6 --scene bench/scenes/onera-full.json
  row "onera-m6-large close-up, 1024 x 1024" --mesh "$large" --scene "$work/wing1024.json" --frames 6 --rounds 3
  for cfg in "1 1" "2 2"; do
    set -- $cfg
    row "close-up, pipeline $1 projector(s) + $2 merger(s)" --rounds 4 -- --projectors "$1" --mergers "$2"
    row "full view, pipeline $1 projector(s) + $2 merger(s)" --rounds 4 --scene bench/scenes/onera-full.json -- --projectors "$1" --mergers "$2"
  done
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  for scene in onera-wing onera-full; do
    ratios=() olds=() news=()
    for r in 1 2 3; do
      for b in "$old" "$new"; do
        mpirun -np 2 --oversubscribe --bind-to none "$b" render "$mesh" --scene "bench/scenes/$scene.json" --frames 10 \
          --threads 1 --mpi-strategy segments -o "$work/mpi.png" --stats "$work/$([[ $b == "$old" ]] && echo old || echo new).json" --quiet
      done
      read -r o n < <(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['frame_ms_median'], json.load(open(sys.argv[2]))['frame_ms_median'])" "$work/old.json" "$work/new.json")
      olds+=("$o") news+=("$n")
    done
    python3 - "$scene" "${olds[*]}" "${news[*]}" <<'PY'
import statistics, sys
o = [float(x) for x in sys.argv[2].split()]; n = [float(x) for x in sys.argv[3].split()]
r = statistics.median(a / b for a, b in zip(o, n))
print(f"| MPI segments, 2 ranks x 1 thread, {sys.argv[1]} | {statistics.median(o):.1f} / {statistics.median(n):.1f} | {r:.4f} (3 rounds) |")
PY
  done
  echo
  args=(render data/onera-m6-small.vtu --scene data/onera-small-default.json --width 160 --height 120)
  "$new" "${args[@]}" --quiet -o "$work/native.png"
  qemu=$(qemu-x86_64 -cpu max "$new" "${args[@]}" -o "$work/qemu.png")
  valgrind --tool=none -q "$new" "${args[@]}" --quiet -o "$work/valgrind.png"
  /usr/bin/python3 - "$work/native.png" "$work/qemu.png" "$work/valgrind.png" "$qemu" <<'PY'
import sys, vtk
from vtk.util.numpy_support import vtk_to_numpy
def read(p):
    r = vtk.vtkPNGReader(); r.SetFileName(p); r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).astype(int)
native, qemu, grind = (read(p) for p in sys.argv[1:4])
kernels = sys.argv[4].split(", ")[-1].split(" -> ")[0]
print(f"Under `qemu-x86_64 -cpu max` the default build runs with the {kernels}; its image of the bundled mesh "
      f"(160 x 120) differs from the native run's by at most {abs(qemu - native).max()}/255 "
      f"({(abs(qemu - native).max(axis=1) > 0).sum()} of {len(native)} pixels). Under valgrind (also no AVX-512) "
      f"the AVX2 kernels' image differs by {abs(grind - native).max()}/255.")
PY
} > "$out"
cat "$out"
