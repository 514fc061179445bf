#!/usr/bin/env bash
# Installs playwright-core, with which tests/serve/viewer_e2e.cjs drives Debian's chromium, into BUILD_DIR/e2e
# (npm install --prefix: nothing global, nothing in the source tree). Idempotent: does nothing when present.
# Usage: scripts/install-viewer-test-deps.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
prefix="${1:-build}/e2e"
version=1.66.1
if [[ -f "$prefix/node_modules/playwright-core/package.json" ]] &&
   grep -q "\"version\": \"$version\"" "$prefix/node_modules/playwright-core/package.json"; then
  exit 0
fi
command -v npm >/dev/null || { echo "install-viewer-test-deps: npm not found (scripts/install-deps.sh installs it)" >&2; exit 1; }
mkdir -p "$prefix"
echo "install-viewer-test-deps: npm install playwright-core@$version into $prefix" >&2
npm install --prefix "$prefix" --no-audit --no-fund --no-save "playwright-core@$version" >&2
