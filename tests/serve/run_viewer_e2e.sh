#!/usr/bin/env bash
# ctest's ugvr_serve_viewer_e2e: the viewer page in headless chromium (viewer_e2e.cjs), with playwright-core
# installed into BUILD_DIR/e2e by scripts/install-viewer-test-deps.sh. Skips (exit 77) only when chromium, node or
# playwright-core cannot be had; with UGVR_REQUIRE_BROWSER_TEST=1 (test.sh sets it) that is a failure instead.
# Usage: run_viewer_e2e.sh UGVR_BINARY MESH BUILD_DIR OUT_DIR
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
ugvr=$1 mesh=$2 build=$(mkdir -p "$3" && cd "$3" && pwd) out=$4
skip() {
  echo "viewer end to end: SKIPPED: $1" >&2
  if [[ "${UGVR_REQUIRE_BROWSER_TEST:-0}" == 1 ]]; then exit 1; fi
  exit 77
}
chromium=$(command -v chromium || true)
[[ -n "$chromium" ]] || skip "no chromium: apt-get install chromium (scripts/install-deps.sh does)"
command -v node >/dev/null || skip "no node: apt-get install npm (scripts/install-deps.sh does)"
"$here/../../scripts/install-viewer-test-deps.sh" "$build" || skip "playwright-core could not be installed with npm (offline?)"
exec node "$here/viewer_e2e.cjs" "$ugvr" "$mesh" "$build/e2e/node_modules" "$chromium" "$out"
