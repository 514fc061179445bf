#!/usr/bin/env bash
# Installs the Debian 12 packages ugvr needs to build, test and benchmark. Idempotent: does nothing when all
# are present (so it also works offline once installed). Run as root or with sudo available.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libpugixml-dev        # XML (.vtu)
  zlib1g-dev            # deflate (the tests' compressed fixtures), PNG's and the formats' own zlib use
  libdeflate-dev        # inflating vtkZLibDataCompressor blocks of .vtu/.vtp: whole-buffer, twice zlib's speed
  liblz4-dev liblzma-dev  # the LZ4 and LZMA compressors of .vtu/.vtp (vtkLZ4DataCompressor, vtkLZMADataCompressor)
  libcgns-dev           # CGNS input (.cgns, HDF5 and ADF files) through the CGNS library; it writes the test files too
  libexodusii-dev       # Exodus II input (.exo): Sandia's library, the format's reference reader (NetCDF/HDF5 underneath)
  libpng-dev            # PNG output
  libfreetype-dev       # antialiased text of the legend and labels
  fonts-dejavu-core     # DejaVu Sans, the font of the legend and labels (found at run time)
  libjpeg62-turbo-dev   # JPEG output (.jpg)
  libavcodec-dev libavformat-dev libswscale-dev  # video output: H.264 .mp4 and VP9 .webm encoders, containers, RGB to yuv420p
  ffmpeg                # tests: ffprobe/ffmpeg check and decode the videos ugvr writes
  libcli11-dev          # command line
  nlohmann-json3-dev    # scene files, --stats
  libcerf-dev           # erfcx and Dawson's function for the exact integrator
  libgtest-dev libgmock-dev  # tests
  libbenchmark-dev      # microbenchmarks
  python3-vtk9 python3-numpy  # test fixtures written by VTK's own writers; VTK comparison benchmark
  python3-meshio        # Gmsh .msh test fixtures and fuzz seeds, written by meshio's Gmsh writers
  python3-dev pybind11-dev  # the Python module (import ugvr): Python's headers and the C++ bindings
  python3-pytest python3-pil  # the Python module's tests (pytest), reading back the PNGs they compare
  qemu-user valgrind    # the kernels on a processor without AVX-512, emulated (scripts/ci-other-processors.sh)
  libcpp-httplib-dev    # ugvr serve's HTTP server (cpp-httplib)
  chromium              # tests: the viewer page of ugvr serve end to end, headless (tests/serve/viewer_e2e.cjs)
)
# npm installs playwright-core, which drives chromium in that test (scripts/install-viewer-test-deps.sh). A Node.js
# from elsewhere (NodeSource) brings its own npm, with which Debian's npm package conflicts: only when there is none.
if ! command -v npm >/dev/null; then
  packages+=(npm)
fi
if [[ "${UGVR_WITH_MPI:-1}" == 1 ]]; then
  packages+=(libopenmpi-dev openmpi-bin)  # distributed renderer
fi
if [[ "${UGVR_WITH_BENCH_TOOLS:-0}" == 1 ]]; then
  packages+=(xvfb gnuplot-nox hyperfine python3-matplotlib)  # bench/ scripts
fi
if [[ "${UGVR_WITH_FUZZ:-0}" == 1 ]]; then
  packages+=(clang libclang-rt-14-dev)  # libFuzzer and sanitizer runtimes
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
if [[ $(id -u) != 0 ]]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
