#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds ugvr with its tests (Release) and runs every test, checks the
# installed library and the Debian package (scripts/check-install.sh); then the
# sanitizer and fuzzing runs (scripts/ci-sanitizers.sh: ASan+UBSan over every test, TSan over the threaded
# renderer, 30 s per fuzz target; docs/robustness.md). UGVR_SANITIZERS="" skips those, UGVR_SANITIZERS="asan"
# (or "tsan", "fuzz", in any combination) picks some.
set -euo pipefail
cd "$(dirname "$0")"
sanitizers=${UGVR_SANITIZERS-asan tsan fuzz}
if [[ -n "$sanitizers" ]]; then export UGVR_WITH_FUZZ=1; fi  # clang and its libFuzzer runtime
./scripts/install-deps.sh
./scripts/install-viewer-test-deps.sh build  # playwright-core for the viewer's browser test, into build/e2e
export UGVR_REQUIRE_BROWSER_TEST=1           # so that this test runs here: without chromium it fails, not skips
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DUGVR_BUILD_TESTS=ON
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs" --timeout 900
./scripts/ci-other-processors.sh build  # the same binary without AVX-512 (qemu, valgrind)
# ugvr as a library and a package: install, build examples/embed against it, cpack -G DEB, unpack and run it.
./scripts/check-install.sh build
if [[ -n "$sanitizers" ]]; then
  UGVR_SANITIZERS="$sanitizers" ./scripts/ci-sanitizers.sh
fi
