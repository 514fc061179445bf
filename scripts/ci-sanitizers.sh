#!/usr/bin/env bash
# Sanitizer and fuzzing runs (docs/robustness.md); test.sh calls this after the normal build and tests.
#   asan: the whole test suite built with AddressSanitizer + UndefinedBehaviorSanitizer (GCC), every test run;
#   tsan: the threaded-renderer tests (pipeline, stress, MPI renderer), the parallel .vtu reader, the
#         tetrahedral mesh's and the partition's builders, built with ThreadSanitizer (GCC);
#   fuzz: the libFuzzer targets (clang, ASan + UBSan), each fuzzing for UGVR_FUZZ_SECONDS from its seed corpus,
#         after a pass over every committed seed (crashers found earlier included).
# Any sanitizer report fails the run (halt_on_error, -fno-sanitize-recover), as does any crash the fuzzers find.
#
# Environment:
#   UGVR_SANITIZERS   which runs, in order (default "asan tsan fuzz")
#   UGVR_FUZZ_SECONDS seconds per fuzz target (default 30: eleven targets; longer runs are done by hand)
#   UGVR_FUZZ_SEED    libFuzzer's seed (default 1: a commit's result repeats; 0: a new one each run)
#   UGVR_JOBS         parallel build and test jobs (default: nproc)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${UGVR_SANITIZERS:-asan tsan fuzz}
jobs=${UGVR_JOBS:-$(nproc)}
fuzz_seconds=${UGVR_FUZZ_SECONDS:-30}
fuzz_seed=${UGVR_FUZZ_SEED:-1}

# Reports go to stderr (so ctest --output-on-failure shows them) and stop the process at the first one.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:history_size=4}
# Open MPI's own start-up allocations are not ours (they live until exit on purpose).
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp:print_suppressions=0}

section() { printf '\n== ci-sanitizers: %s (%s)\n' "$1" "$(date +%T)" >&2; }
t_start=$SECONDS

for run in $runs; do
  t0=$SECONDS
  case $run in
  asan)
    section "AddressSanitizer + UndefinedBehaviorSanitizer: build, whole test suite"
    # -O1: fast enough to run every test, keeps stacks readable; assertions on (no NDEBUG). Run with the scalar
    # kernels (UGVR_ISA): the Release run renders with the best vector kernels, this one with the portable code
    # (the kernel tests still hold every kernel against the scalar one).
    cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" -DCMAKE_C_FLAGS_DEBUG="-g -O1" \
      -DUGVR_SANITIZE=address -DUGVR_BUILD_TESTS=ON -DUGVR_BUILD_BENCH=OFF >/dev/null
    cmake --build build-asan -j"$jobs"
    UGVR_ISA=scalar ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 1800 -E '^Distributed'
    # The MPI runs: Open MPI's libraries have no frame pointers, so leak stacks need the slow unwinder for the
    # suppressions (scripts/lsan.supp) to recognise Open MPI's allocations.
    LSAN_OPTIONS="$LSAN_OPTIONS:fast_unwind_on_malloc=0" \
      ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 1800 -R '^Distributed' --no-tests=ignore
    ;;
  tsan)
    section "ThreadSanitizer: threaded renderer tests"
    cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" -DCMAKE_C_FLAGS_DEBUG="-g -O1" \
      -DUGVR_SANITIZE=thread -DUGVR_BUILD_TESTS=ON -DUGVR_BUILD_BENCH=OFF >/dev/null
    targets=(ugvr_runtime_tests ugvr_stress_tests ugvr_io_tests ugvr_mesh_tests ugvr_projection_tests)
    # (Not `| grep -q`: grep's early exit fails the pipeline under pipefail.)
    if [[ "$(cmake --build build-tsan --target help)" == *ugvr_distributed_tests* ]]; then  # built with MPI
      targets+=(ugvr ugvr_distributed_tests)
    fi
    cmake --build build-tsan -j"$jobs" --target "${targets[@]}"
    # Several projector/merger counts, tiny buffers, queues and pool (the stress test draws 200 of them), and the
    # .vtu reader's parallel inflate/convert on the bundled ONERA file, the boundary face matching's workers, the
    # tetrahedral mesh built on several threads, the partition built on several threads, the pipeline's merge order over repeated renders, the huge-page arrays
    # freed on other threads and the joined grid's arrays sized on every thread.
    ctest --test-dir build-tsan --output-on-failure -j"$jobs" --timeout 1800 \
      -R '^(Pipeline|PipelineImageSpace|Stress|FrameGate|FaceMatching|MeshBuildThreads|PartitionThreads|MedianSplit|Determinism|HugePageAllocator|GridJoin)\.|^IoOnera\.SmallBundledCopy$'
    # The MPI renderer's projector threads hand buffers to the communicating main thread. Open MPI is not
    # instrumented: its own lock order inside its transports is suppressed (tests/distributed/tsan-openmpi.supp).
    TSAN_OPTIONS="$TSAN_OPTIONS:suppressions=$PWD/tests/distributed/tsan-openmpi.supp" \
      ctest --test-dir build-tsan --output-on-failure -j"$jobs" --timeout 1800 -R '^Distributed' --no-tests=ignore
    ;;
  fuzz)
    section "libFuzzer: ${fuzz_seconds} s per target"
    cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
      -DUGVR_FUZZ=ON -DUGVR_FUZZ_SECONDS="$fuzz_seconds" -DUGVR_FUZZ_SEED="$fuzz_seed" -DUGVR_BUILD_TESTS=OFF -DUGVR_BUILD_BENCH=OFF \
      -DUGVR_ENABLE_MPI=OFF >/dev/null
    cmake --build build-fuzz -j"$jobs" --target fuzz_vtu fuzz_vtk fuzz_scene fuzz_vtp fuzz_stl fuzz_obj fuzz_colormap fuzz_pvcc fuzz_msh fuzz_cgns fuzz_exodus
    ctest --test-dir build-fuzz --output-on-failure -j"$jobs" -L fuzz
    ;;
  *)
    echo "ci-sanitizers: unknown run '$run' (expected asan, tsan or fuzz)" >&2
    exit 2
    ;;
  esac
  printf '== ci-sanitizers: %s done in %d s\n' "$run" $((SECONDS - t0)) >&2
done
printf '== ci-sanitizers: all done in %d s\n' $((SECONDS - t_start)) >&2
