#!/usr/bin/env bash
# Checks ugvr as a library and as a Debian package, from a configured and built build folder (default: build):
#   1. `cmake --install` into a temporary prefix installs the libraries, the headers, ugvr, the video module
#      (which only it links FFmpeg, and which the installed ugvr finds) and the CMake package;
#   2. examples/embed, configured and built against that prefix (find_package(ugvr)), renders the bundled
#      dataset to the same PNG, byte for byte, as the build's `ugvr render`;
#   3. `cpack -G DEB` makes a package that holds them and depends on the legend's font; unpacked (dpkg -x), its
#      ugvr runs and renders the same PNG, one with a legend, and a video;
#   4. only as root with CI=true: the package installed for real (apt-get install), /usr/bin/ugvr run, and removed.
# When the build has the Python module (build/python/ugvr), it is checked at each step too: installed, it
# imports from the install folder and renders the same PNG.
# One line per check; the first failure prints what the command said and exits with status 1.
# test.sh runs it after the tests. Usage: scripts/check-install.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
mesh=data/onera-m6-small.vtu
scene=data/onera-small-default.json

ok() { printf 'check-install: ok: %s\n' "$1"; }
fail() {
  printf 'check-install: FAIL: %s\n' "$1" >&2
  if [[ -s "$tmp/log" ]]; then tail -n 40 "$tmp/log" | sed 's/^/  | /' >&2; fi
  exit 1
}
# run "what is checked" command...: the command's output goes to a log, shown only when it fails.
run() {
  local what=$1
  shift
  if "$@" >"$tmp/log" 2>&1; then rm -f "$tmp/log"; ok "$what"; else fail "$what (exit status $?: $*)"; fi
}

tmp=$(mktemp -d)
apt_installed=0
cleanup() {
  if ((apt_installed)); then
    DEBIAN_FRONTEND=noninteractive apt-get purge -y -qq ugvr >/dev/null 2>&1 ||
      printf 'check-install: FAIL: apt-get purge -y ugvr\n' >&2
  fi
  rm -rf "$tmp"
}
trap cleanup EXIT

[[ -f "$build/CMakeCache.txt" && -x "$build/apps/ugvr" ]] ||
  fail "$build is not a built ugvr build folder (cmake -S . -B $build && cmake --build $build)"
build=$(cd "$build" && pwd)
ugvr=$build/apps/ugvr
version=$(sed -n 's/^set(PACKAGE_VERSION "\(.*\)")$/\1/p' "$build/ugvrConfigVersion.cmake")
[[ -n "$version" ]] || fail "no version in $build/ugvrConfigVersion.cmake"

# is_png FILE: the 8-byte PNG signature.
is_png() { [[ -s "$1" && "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" == 89504e470d0a1a0a ]]; }
# not_blank FILE: the decoded 8-bit RGB(A) image has at least 1 % of its pixels unlike the top-left one.
not_blank() {
  python3 - "$1" <<'EOF'
import struct, sys, zlib
data = open(sys.argv[1], "rb").read()
pos, idat, hdr = 8, b"", None
while pos < len(data):
    n, kind = struct.unpack(">I4s", data[pos:pos + 8])
    if kind == b"IHDR": hdr = struct.unpack(">IIBB", data[pos + 8:pos + 18])
    if kind == b"IDAT": idat += data[pos + 8:pos + 8 + n]
    pos += 12 + n
w, h, depth, color = hdr
if depth != 8 or color not in (2, 6): sys.exit(f"not an 8-bit RGB or RGBA PNG (depth {depth}, colour type {color})")
bpp = 3 if color == 2 else 4
raw, stride, prev, rows = zlib.decompress(idat), w * bpp, bytearray(w * bpp), []
for y in range(h):
    f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    for i in range(stride):
        a = line[i - bpp] if i >= bpp else 0
        b, c = prev[i], prev[i - bpp] if i >= bpp else 0
        p = a + b - c
        pred = [0, a, b, (a + b) // 2,
                a if abs(p - a) <= abs(p - b) and abs(p - a) <= abs(p - c) else b if abs(p - b) <= abs(p - c) else c][f]
        line[i] = (line[i] + pred) & 255
    rows.append(bytes(line))
    prev = line
corner = rows[0][:bpp]
differ = sum(row[i:i + bpp] != corner for row in rows for i in range(0, stride, bpp))
print(f"{differ} of {w * h} pixels differ from the top-left one")
sys.exit(0 if differ >= w * h // 100 else 1)
EOF
}

# 1. Install into a temporary prefix.
prefix=$tmp/prefix
run "cmake --install $build into a temporary prefix" cmake --install "$build" --prefix "$prefix"
libdir=$(sed -n 's/^CMAKE_INSTALL_LIBDIR:PATH=//p' "$build/CMakeCache.txt")
have_mpi=$(sed -n 's/^set(ugvr_HAVE_MPI \([A-Z]*\)).*/\1/p' "$build/ugvrConfig.cmake")
for f in bin/ugvr "$libdir/libugvr.so" "$libdir/libugvr.a" include/ugvr/renderer.h include/ugvr/error.h \
  "$libdir/cmake/ugvr/ugvrConfig.cmake" "$libdir/cmake/ugvr/ugvrConfigVersion.cmake" "$libdir/cmake/ugvr/ugvrTargets.cmake"; do
  [[ -e "$prefix/$f" ]] || fail "installed: $f is missing"
done
ok "installed: bin/ugvr, $libdir/libugvr.so and libugvr.a, include/ugvr/, $libdir/cmake/ugvr/"
if [[ "$have_mpi" == ON ]]; then
  [[ -e "$prefix/include/ugvr/distributed.h" ]] || fail "installed: MPI build without include/ugvr/distributed.h"
  ok "installed: include/ugvr/distributed.h (MPI build)"
else
  [[ ! -e "$prefix/include/ugvr/distributed.h" ]] || fail "installed: include/ugvr/distributed.h in a build without MPI"
  ok "installed: no include/ugvr/distributed.h (built without MPI)"
fi
[[ "$(ls "$prefix/bin")" == ugvr ]] || fail "installed: bin/ holds more than ugvr: $(ls "$prefix/bin" | tr '\n' ' ')"
if find "$prefix" -name '*test*' -o -name '*bench*' -o -name 'fuzz_*' | grep -q .; then
  fail "installed: tests, benchmarks or fuzzers: $(find "$prefix" -name '*test*' -o -name '*bench*' -o -name 'fuzz_*' | tr '\n' ' ')"
fi
ok "installed: no tests, benchmarks or fuzzers"
# The video encoder is a module loaded on demand: installed in <libdir>/ugvr/, found from bin/ugvr, and the only
# file that links FFmpeg's libraries.
[[ -f "$prefix/$libdir/ugvr/libugvr_video.so" ]] || fail "installed: $libdir/ugvr/libugvr_video.so (the video module) is missing"
if readelf -d "$prefix/bin/ugvr" "$prefix/$libdir/libugvr.so" | grep -E 'NEEDED.*lib(avcodec|avformat|avutil|swscale)'; then
  fail "installed: bin/ugvr or libugvr.so links FFmpeg's libraries (they are the video module's)"
fi
ok "installed: $libdir/ugvr/libugvr_video.so; bin/ugvr and libugvr.so do not link FFmpeg"
# is_mp4 FILE: an ISO media file (its first box is ftyp).
is_mp4() { [[ -s "$1" && "$(head -c 8 "$1" | tail -c 4)" == ftyp ]]; }
run "installed bin/ugvr render -o video.mp4 (finds the video module)" \
  env -u UGVR_VIDEO_MODULE "$prefix/bin/ugvr" render "$mesh" --scene "$scene" -o "$tmp/installed.mp4" --orbit 4 --width 64 --height 48 --quiet
is_mp4 "$tmp/installed.mp4" || fail "installed bin/ugvr's video.mp4 is not an MP4 file"
ok "installed bin/ugvr's video.mp4 is an MP4 file"

# 2. The example project against the installed package, compared with the build's own ugvr.
run "ugvr render of $mesh (the reference image)" "$ugvr" render "$mesh" --scene "$scene" -o "$tmp/ugvr.png" --quiet
run "examples/embed configured against the installed package" \
  cmake -S examples/embed -B "$tmp/embed" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release
run "examples/embed built" cmake --build "$tmp/embed"
run "embed_example $mesh $scene embed.png" "$tmp/embed/embed_example" "$mesh" "$scene" "$tmp/embed.png"
is_png "$tmp/embed.png" || fail "embed.png is not a PNG file"
ok "embed.png is a PNG"
run "embed.png is not blank" not_blank "$tmp/embed.png"
run "embed.png is byte-identical to ugvr render's image" cmp "$tmp/embed.png" "$tmp/ugvr.png"
if "$tmp/embed/embed_example" "$mesh" no-such-scene.json "$tmp/bad.png" >"$tmp/log" 2>&1; then
  fail "embed_example with a missing scene file exits with status 0"
fi
grep -q '^embed_example: error: no-such-scene.json: ' "$tmp/log" || fail "embed_example's message for a missing scene file"
ok "embed_example reports a missing scene file and exits with status 1"
# A program linked with the installed libugvr.so writes a video: the module is found beside the library.
mkdir -p "$tmp/video_example"
cat >"$tmp/video_example/CMakeLists.txt" <<'EOF'
cmake_minimum_required(VERSION 3.22)
project(video_example LANGUAGES CXX)
find_package(ugvr REQUIRED)
add_executable(video_example main.cpp)
target_link_libraries(video_example PRIVATE ugvr::ugvr)
EOF
cat >"$tmp/video_example/main.cpp" <<'EOF'
#include <cstdio>
#include <ugvr/video.h>
int main(int, char** argv) {
    try {
        ugvr::VideoWriter video(argv[1], ugvr::VideoCodec::H264, 32, 16, {});
        for (int k = 0; k < 3; ++k) video.addFrame(ugvr::Image8(32, 16, 3));
        video.finish();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "video_example: %s\n", e.what());
        return 1;
    }
}
EOF
run "a program against the installed libugvr.so configured" \
  cmake -S "$tmp/video_example" -B "$tmp/video_example/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release
run "it builds" cmake --build "$tmp/video_example/build"
run "it writes a video through libugvr.so (finds $libdir/ugvr/libugvr_video.so)" \
  env -u UGVR_VIDEO_MODULE "$tmp/video_example/build/video_example" "$tmp/library.mp4"
is_mp4 "$tmp/library.mp4" || fail "the video written through libugvr.so is not an MP4 file"
ok "the video written through libugvr.so is an MP4 file"

# The Python module, when built: installed for Debian's python3, imported from there, the same PNG.
pydir=
if compgen -G "$build/python/ugvr/_ugvr*.so" >/dev/null; then
  pydir=$(sed -n 's/^UGVR_PYTHON_INSTALL_DIR:PATH=//p' "$build/CMakeCache.txt")
  [[ -n "$pydir" ]] || fail "no UGVR_PYTHON_INSTALL_DIR in $build/CMakeCache.txt"
  for f in __init__.py __init__.pyi py.typed; do
    [[ -e "$prefix/$pydir/ugvr/$f" ]] || fail "installed: $pydir/ugvr/$f is missing"
  done
  compgen -G "$prefix/$pydir/ugvr/_ugvr*.so" >/dev/null || fail "installed: no $pydir/ugvr/_ugvr*.so"
  ok "installed: the Python package in $pydir/ugvr"
fi
# python_render ROOT OUT: the installed module under ROOT renders $mesh with $scene to OUT.
python_render() {
  PYTHONPATH="$1/$pydir" /usr/bin/python3 -c '
import sys, ugvr
assert ugvr.__file__.startswith(sys.argv[1]), ugvr.__file__
ugvr.render(sys.argv[2], sys.argv[3]).save(sys.argv[4])' "$1" "$mesh" "$scene" "$2"
}
if [[ -n "$pydir" ]]; then
  run "python3: import ugvr from $pydir, render $mesh" python_render "$prefix" "$tmp/python.png"
  run "its image is byte-identical to ugvr render's" cmp "$tmp/python.png" "$tmp/ugvr.png"
fi

# 3. The Debian package: its contents, then unpacked and run.
run "cpack -G DEB" cpack -G DEB --config "$build/CPackConfig.cmake" -B "$tmp/pkg"
deb=$(ls "$tmp"/pkg/ugvr_*.deb 2>/dev/null | head -n 1)
[[ -n "$deb" ]] || fail "cpack -G DEB made no ugvr_*.deb"
ok "package: $(basename "$deb")"
dpkg-deb --contents "$deb" >"$tmp/contents" || fail "dpkg-deb --contents $(basename "$deb")"
for f in usr/bin/ugvr usr/include/ugvr/renderer.h "usr/$libdir/libugvr.so" "usr/$libdir/libugvr.a" \
  "usr/$libdir/libugvr.so.$version" "usr/$libdir/cmake/ugvr/ugvrConfig.cmake"; do
  grep -q " \./$f\( ->.*\)\?$" "$tmp/contents" || fail "package: no $f in dpkg-deb --contents"
done
ok "package: holds usr/bin/ugvr, usr/include/ugvr/renderer.h, usr/$libdir/libugvr.{so,a}, the CMake package"
grep -q " \./usr/$libdir/ugvr/libugvr_video.so$" "$tmp/contents" || fail "package: no usr/$libdir/ugvr/libugvr_video.so (the video module)"
ok "package: holds usr/$libdir/ugvr/libugvr_video.so"
depends=$(dpkg-deb --field "$deb" Depends)
[[ -n "$depends" ]] || fail "package: no Depends"
ok "package: Depends: $depends"
# The legend's text: FreeType is found by dpkg-shlibdeps, the font (opened at run time) is declared by hand.
for dep in fonts-dejavu-core libfreetype6; do
  [[ ", $depends," == *", $dep"[\ ,]* ]] || fail "package: Depends lacks $dep (the legend's text)"
done
ok "package: Depends names fonts-dejavu-core and libfreetype6"
[[ "$depends" == *libavcodec* && "$depends" == *libavformat* ]] || fail "package: Depends lacks libavcodec/libavformat (the video module's)"
ok "package: Depends names libavcodec and libavformat (the video module's)"
run "package unpacked (dpkg -x)" dpkg -x "$deb" "$tmp/root"
staged=$tmp/root/usr/bin/ugvr
"$staged" --version >"$tmp/log" 2>&1 || fail "unpacked usr/bin/ugvr --version"
grep -q "^ugvr $version " "$tmp/log" || fail "unpacked usr/bin/ugvr --version says: $(head -n 1 "$tmp/log")"
ok "unpacked usr/bin/ugvr --version: $(head -n 1 "$tmp/log")"
run "unpacked usr/bin/ugvr render of $mesh" "$staged" render "$mesh" --scene "$scene" -o "$tmp/staged.png" --quiet
run "its image is byte-identical to the build's" cmp "$tmp/staged.png" "$tmp/ugvr.png"
run "unpacked usr/bin/ugvr render --legend --title (finds the font)" \
  "$staged" render "$mesh" --scene "$scene" -o "$tmp/legend.png" --legend --title ugvr --quiet
run "unpacked usr/bin/ugvr render -o video.webm (finds the video module)" \
  env -u UGVR_VIDEO_MODULE "$staged" render "$mesh" --scene "$scene" -o "$tmp/staged.webm" --orbit 4 --width 64 --height 48 --quiet
[[ "$(head -c 4 "$tmp/staged.webm" | od -An -tx1 | tr -d ' \n')" == 1a45dfa3 ]] || fail "the unpacked ugvr's video.webm is not a WebM (EBML) file"
ok "the unpacked ugvr's video.webm is a WebM file"
if [[ -n "$pydir" ]]; then
  grep -q " \./usr/$pydir/ugvr/__init__.py$" "$tmp/contents" || fail "package: no usr/$pydir/ugvr/__init__.py"
  run "unpacked Python module renders $mesh" python_render "$tmp/root/usr" "$tmp/staged-python.png"
  run "its image is byte-identical to the build's" cmp "$tmp/staged-python.png" "$tmp/ugvr.png"
fi

# 4. Installed for real: in CI only (it changes the machine), as root.
if [[ $(id -u) == 0 && "${CI:-}" == true ]]; then
  export DEBIAN_FRONTEND=noninteractive
  if dpkg-query -W -f='${Status}' ugvr 2>/dev/null | grep -q "install ok installed"; then
    fail "a ugvr package is installed already; not replacing it"
  fi
  apt_installed=1  # from here on the trap removes it, whatever fails
  run "apt-get install $(basename "$deb")" apt-get install -y -qq "$deb"
  /usr/bin/ugvr --version >"$tmp/log" 2>&1 && grep -q "^ugvr $version " "$tmp/log" ||
    fail "/usr/bin/ugvr --version after apt-get install"
  ok "/usr/bin/ugvr --version: $(head -n 1 "$tmp/log")"
  run "/usr/bin/ugvr info $mesh" /usr/bin/ugvr info "$mesh"
  if [[ -n "$pydir" ]]; then
    run "/usr/bin/python3 -c 'import ugvr' (installed)" /usr/bin/python3 -c 'import ugvr; ugvr.info("'"$mesh"'")'
  fi
  run "apt-get purge ugvr (removed, nothing left)" apt-get purge -y -qq ugvr
  apt_installed=0
  [[ ! -e /usr/bin/ugvr ]] || fail "/usr/bin/ugvr is still there after apt-get purge"
else
  printf 'check-install: skipped: apt-get install of the package (only as root with CI=true)\n'
fi
printf 'check-install: all checks passed\n'
