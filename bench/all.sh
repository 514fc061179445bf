#!/usr/bin/env bash
# Every benchmark behind docs/benchmarks.md, one after the other, on an otherwise idle machine:
#   the core renderer's targets (bench/targets.sh), the paper's experiments (bench/paper.sh), VTK side by side
#   (bench/vtk_compare.py, both scenes), the kernel microbenchmarks (Google Benchmark) and the distributed
#   renderer (bench/mpi_bench.sh). Results go to docs/benchmarks/; docs/benchmarks.md shows them.
#
#   bench/all.sh [--quick]     (--quick: 3 views per configuration in the paper's set, 2 MPI frames; otherwise 10 and 4)
#
# Needs the Release build (./run.sh builds it, the microbenchmarks included) and the benchmark tools:
#   UGVR_WITH_BENCH_TOOLS=1 scripts/install-deps.sh     (xvfb, matplotlib, gnuplot, hyperfine)
# Takes about 75 minutes on a 2-core machine (--quick: about 30 minutes); ZSweep on the close-up alone can take
# a quarter of an hour (bench/vtk_compare.py --mappers without zsweep skips it).
set -euo pipefail
cd "$(dirname "$0")/.."
quick=""
mpi_frames=4
if [[ "${1:-}" == "--quick" ]]; then quick="--quick"; mpi_frames=2; fi
OUT=docs/benchmarks
mkdir -p "$OUT"
step() { printf '\n== bench/all.sh: %s (%s)\n' "$1" "$(date +%T)" >&2; }

step "machine"
{
  echo "date: $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo "git: $(git rev-parse --short HEAD)"
  echo "cores: $(nproc)"
  grep -m1 'model name' /proc/cpuinfo | sed 's/.*: /cpu: /'
  echo "memory: $(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo)"
  echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "compiler: $(c++ --version | head -1)"
} | tee "$OUT/machine.txt"

step "targets"
bench/targets.sh
step "early ray termination"
bench/early_termination.sh $([[ -n "$quick" ]] && echo 3 || echo 10)
step "paper's experiments"
bench/paper.sh $quick
step "VTK side by side"
for view in full wing; do
  xvfb-run -a -s "-screen 0 1280x1024x24" /usr/bin/python3 bench/vtk_compare.py \
    --mesh ../shared/data/onera-m6/onera-m6.vtu --scene bench/scenes/onera-$view.json \
    --ugvr build/apps/ugvr --out "$OUT/vtk-$view"
done
step "kernel microbenchmarks"
if [[ -x build/bench/ugvr_bench_kernels ]]; then
  build/bench/ugvr_bench_kernels --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
    --benchmark_out="$OUT/kernels.json" --benchmark_out_format=json | tee "$OUT/kernels.txt"
else
  echo "bench/all.sh: build/bench/ugvr_bench_kernels not built (-DUGVR_BUILD_BENCH=ON); skipped" >&2
fi
step "distributed renderer"
bench/mpi_bench.sh --frames "$mpi_frames"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$OUT/machine.txt"
step "done"
