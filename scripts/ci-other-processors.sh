#!/usr/bin/env bash
# The default build on a processor without AVX-512, emulated on whatever machine CI has (docs/kernels.md):
#  * qemu-x86_64 -cpu max (Debian qemu-user: AVX2, no AVX-512): the binary runs, --version reports the AVX2 kernels
#    and no AVX-512 ones, the projector's and the integrator's kernel tests and the dispatch tests pass through the
#    dispatch table, and a render of the bundled mesh is byte-identical to the native one;
#  * valgrind (no AVX-512 either; its own, independent AVX2 implementation): the same render and kernel tests;
#  * the binary holds no instruction beyond the baseline outside the per-ISA kernels (check-isa-symbols.py), and no
#    gather indexed by xmm4/ymm4, which Debian 12's qemu 7.2 executes as if it had no index (docs/kernels.md,
#    scripts/qemu-vsib-index4.cpp).
# Usage: scripts/ci-other-processors.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
ugvr=$build/apps/ugvr
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "ci-other-processors: FAIL: $*" >&2; exit 1; }
ok() { echo "ci-other-processors: ok: $*"; }

python3 scripts/check-isa-symbols.py "$ugvr" >/dev/null || { python3 scripts/check-isa-symbols.py "$ugvr"; fail "instructions beyond the baseline outside the kernels"; }
ok "no instruction beyond x86-64 outside ugvr::avx2 / ugvr::avx512"
# qemu 7.2 takes a VSIB index field of 4 for "no index": such a gather would give wrong lanes under it (and only there).
if objdump -d --no-show-raw-insn "$ugvr" | grep -E 'v(p)?gather' | grep -E ',%[xy]mm4,'; then
  fail "gathers indexed by xmm4/ymm4 (qemu 7.2 executes them without the index; write them as the integration kernel's gatherAvx2)"
fi
ok "no gather indexed by xmm4/ymm4"

if [[ "$("$ugvr" --version)" != *"runnable here: scalar, avx2, avx512"* ]]; then
  echo "ci-other-processors: this machine has no AVX-512: the emulated runs below test what the native one does" >&2
fi

version=$(qemu-x86_64 -cpu max "$ugvr" --version)
[[ "$version" == *"kernels chosen: avx2"* && "$version" == *"runnable here: scalar, avx2"* && "$version" != *"runnable here: scalar, avx2, avx512"* ]] ||
  fail "under qemu -cpu max --version says: $version"
ok "qemu-x86_64 -cpu max: runs, chooses the AVX2 kernels"
qemu-x86_64 -cpu max "$build/tests/projection/ugvr_projection_tests" \
  --gtest_filter='ProjectorKernels.*:VisibilityKernels.*:KernelDispatch.*' --gtest_brief=1 > "$tmp/qemu-tests.txt" 2>&1 ||
  { cat "$tmp/qemu-tests.txt"; fail "projector kernel tests under qemu"; }
ok "qemu-x86_64 -cpu max: projector kernels give the scalar kernel's bits, dispatch tests pass"
qemu-x86_64 -cpu max "$build/tests/integration/ugvr_integration_tests" --gtest_filter='IntegrateSegment.Batched*' \
  --gtest_brief=1 > "$tmp/qemu-tests.txt" 2>&1 || { cat "$tmp/qemu-tests.txt"; fail "integration kernel tests under qemu"; }
ok "qemu-x86_64 -cpu max: the integration kernels give the scalar kernel's bits"

args=(render data/onera-m6-small.vtu --scene data/onera-small-default.json --width 160 --height 120)
"$ugvr" "${args[@]}" --quiet -o "$tmp/native.png"
out=$(qemu-x86_64 -cpu max "$ugvr" "${args[@]}" -o "$tmp/qemu.png")
[[ "$out" == *"avx2 kernels"* ]] || fail "under qemu: $out"
cmp -s "$tmp/native.png" "$tmp/qemu.png" || fail "under qemu -cpu max the AVX2 kernels render another image than the native run"
ok "qemu-x86_64 -cpu max: the AVX2 kernels render the native run's image byte for byte"
# Valgrind 3.19 tells a program its processor has RDTSCP and then refuses the instruction where the real one has
# none (some VMs); libhwy, which FFmpeg's libraries load, uses it at start-up. ugvr and the tests do not link
# FFmpeg (the video encoder is a module loaded for .mp4/.webm only), so they run under valgrind there too.
out=$(valgrind --tool=none -q "$ugvr" "${args[@]}" -o "$tmp/valgrind.png")
[[ "$out" == *"avx2 kernels"* ]] || fail "under valgrind: $out"
cmp -s "$tmp/native.png" "$tmp/valgrind.png" || fail "under valgrind the AVX2 kernels render another image than the native run"
ok "valgrind (no AVX-512): the AVX2 kernels render the native run's image byte for byte"
valgrind --tool=none -q "$build/tests/integration/ugvr_integration_tests" --gtest_filter='IntegrateSegment.Batched*' \
  --gtest_brief=1 > "$tmp/valgrind-tests.txt" 2>&1 || { cat "$tmp/valgrind-tests.txt"; fail "integration kernel tests under valgrind"; }
valgrind --tool=none -q "$build/tests/projection/ugvr_projection_tests" --gtest_filter='ProjectorKernels.*:VisibilityKernels.*:KernelDispatch.*' \
  --gtest_brief=1 > "$tmp/valgrind-tests.txt" 2>&1 || { cat "$tmp/valgrind-tests.txt"; fail "projector kernel tests under valgrind"; }
ok "valgrind (no AVX-512): the AVX2 integration and projector kernels give the scalar kernels' bits"
