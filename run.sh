#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds ugvr (Release) and renders the bundled ONERA M6 dataset to
# out/default.png with the automatic scene (no scene file: the camera, colours and opacity chosen from the mesh,
# the wing drawn) and a colour legend, printing a one-line summary.
set -euo pipefail
cd "$(dirname "$0")"
./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target ugvr
mkdir -p out
./build/apps/ugvr render data/onera-m6-small.vtu -o out/default.png --legend "$@"
