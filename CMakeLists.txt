cmake_minimum_required(VERSION 3.24)
project(ugvr VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# ISO C++ (no GNU extensions): among other things this keeps GCC from contracting a*b+c into FMA, which the
# projector relies on: two tetrahedra that share a face must compute bit-identical values on it.
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(UGVR_BUILD_TESTS "Build the tests" ON)
option(UGVR_BUILD_BENCH "Build the Google Benchmark microbenchmarks" ON)
option(UGVR_ENABLE_MPI "Build the distributed (MPI) renderer when MPI is found" ON)
option(UGVR_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(UGVR_PYTHON "Build the Python module (import ugvr, docs/python.md) when Python 3's headers and pybind11 are found" ON)
set(UGVR_SANITIZE "" CACHE STRING "Sanitizers: address, thread or empty")
# The binary is built for the architecture's baseline and runs on any processor of it: the hot kernels are
# compiled once more per instruction set and picked at run time (src/isa/, docs/kernels.md). -march=native is
# there for experiments only; a binary built with it runs only on processors like the building one.
option(UGVR_MARCH_NATIVE "Compile everything for the building machine's processor (-march=native)" OFF)
# Per-ISA kernels need GCC's target pragma (src/isa/target_*.h) and x86-64; elsewhere only the scalar kernels.
set(UGVR_KERNELS_X86 OFF)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(UGVR_KERNELS_X86 ON)
endif()

# Install layout (cmake/UgvrInstall.cmake). On Debian and Ubuntu libraries go to lib/<multiarch> (as
# GNUInstallDirs does only for the prefix /usr), so that the package built by cpack puts them where dpkg expects.
if(NOT DEFINED CMAKE_INSTALL_LIBDIR AND CMAKE_LIBRARY_ARCHITECTURE AND EXISTS /etc/debian_version)
  set(CMAKE_INSTALL_LIBDIR lib/${CMAKE_LIBRARY_ARCHITECTURE} CACHE PATH "Object code libraries (lib/<multiarch> on Debian)")
endif()
include(GNUInstallDirs)

find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)  # the legend's and labels' text (src/output/text_renderer.cpp)
find_package(pugixml REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CERF REQUIRED IMPORTED_TARGET libcerf)
find_package(JPEG REQUIRED)  # libjpeg-turbo: .jpg output
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)  # .mp4 and .webm output (libugvr_video.so only)
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)  # vtkZLibDataCompressor blocks (whole-buffer inflate)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)     # vtkLZ4DataCompressor blocks in .vtu/.vtp
pkg_check_modules(LZMA REQUIRED IMPORTED_TARGET liblzma)   # vtkLZMADataCompressor blocks
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(CGNS)  # .cgns input (cmake/FindCGNS.cmake: Debian's libcgns-dev has no CMake or pkg-config file)
if(NOT CGNS_FOUND)
  message(FATAL_ERROR "ugvr needs the CGNS library for .cgns input: install libcgns-dev (Debian; scripts/install-deps.sh)")
endif()
# Exodus II input (src/io/exodus_*.cpp). Debian's libexodusii-dev has no pkg-config file; its library brings
# NetCDF (and HDF5) itself, which ugvr does not call directly.
find_path(UGVR_EXODUSII_INCLUDE_DIR exodusII.h)
find_library(UGVR_EXODUSII_LIBRARY exoIIv2c)
if(NOT UGVR_EXODUSII_INCLUDE_DIR OR NOT UGVR_EXODUSII_LIBRARY)
  message(FATAL_ERROR "ugvr needs the Exodus II library (exodusII.h and libexoIIv2c) to read .exo files: "
                      "install Debian's libexodusii-dev (scripts/install-deps.sh)")
endif()

add_compile_options(-Wall -Wextra -ffp-contract=off)
# The baseline: x86-64-v2 (SSE4.2, POPCNT: every x86-64 processor since 2009), which gives the non-kernel code
# rounding instructions for ceil/floor; everything beyond is in the dispatched kernels.
set(UGVR_BASELINE_ARCH "x86-64-v2" CACHE STRING "-march for everything but the per-ISA kernels (x86-64 only; empty: the compiler's default)")
if(UGVR_KERNELS_X86 AND NOT UGVR_MARCH_NATIVE AND UGVR_BASELINE_ARCH)
  add_compile_options(-march=${UGVR_BASELINE_ARCH})
endif()
if(UGVR_MARCH_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native UGVR_HAVE_MARCH_NATIVE)
  if(UGVR_HAVE_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()
# ugvr_vector_kernels(SOURCE...): the per-ISA kernel translation units of a src/ folder, added to ugvr_core. Under
# AddressSanitizer their functions keep their frames on the real stack: with detect_stack_use_after_return ASan
# moves frames to a fake stack that does not keep GCC's realignment of 64-byte vector spills, and an aligned
# AVX-512 load from such a frame faults.
function(ugvr_vector_kernels)
  target_sources(ugvr_core PRIVATE ${ARGN})
  if(UGVR_SANITIZE STREQUAL "address")
    set_source_files_properties(${ARGN} DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES COMPILE_OPTIONS "--param=asan-use-after-return=0")
  endif()
endfunction()
if(UGVR_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(UGVR_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(UGVR_FUZZ)
  # libFuzzer: every object is instrumented for coverage and built with ASan + UBSan; fuzz/ links the fuzzers.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "UGVR_FUZZ=ON needs clang: -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The library. ugvr_core is the static library libugvr.a (installed as ugvr::ugvr_static); src/*/ add their
# sources to it, and the ugvr executable, the tests, benchmarks and fuzzers link it. The shared library
# libugvr.so (ugvr_shared, installed as ugvr::ugvr) is compiled from the same sources a second time,
# position-independent (cmake/UgvrInstall.cmake): -fPIC cost the executable 1-2 % of a frame.
add_library(ugvr_core STATIC)
if(UGVR_KERNELS_X86)
  target_compile_definitions(ugvr_core PRIVATE UGVR_KERNELS_AVX2=1 UGVR_KERNELS_AVX512=1)
else()
  target_compile_definitions(ugvr_core PRIVATE UGVR_KERNELS_AVX2=0 UGVR_KERNELS_AVX512=0)
endif()
add_library(ugvr::ugvr_static ALIAS ugvr_core)
set_target_properties(ugvr_core PROPERTIES OUTPUT_NAME ugvr EXPORT_NAME ugvr_static)
include(CheckCXXCompilerFlag)
target_compile_features(ugvr_core PUBLIC cxx_std_20)  # the headers are C++20 (<span>, <bit>)
target_include_directories(ugvr_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# nlohmann_json is header-only and no public header includes it: the in-tree programs get it from here, a
# program built against the installed library does not need it.
target_link_libraries(ugvr_core
  PUBLIC Threads::Threads $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
  PRIVATE ZLIB::ZLIB PNG::PNG JPEG::JPEG Freetype::Freetype pugixml::pugixml PkgConfig::CERF
          PkgConfig::LIBDEFLATE PkgConfig::LZ4 PkgConfig::LZMA CGNS::CGNS ${UGVR_EXODUSII_LIBRARY})

# Before src/: src/distributed is built only with MPI.
find_package(MPI COMPONENTS CXX QUIET)
set(UGVR_HAVE_MPI OFF)
if(UGVR_ENABLE_MPI AND MPI_CXX_FOUND)
  set(UGVR_HAVE_MPI ON)
endif()

add_subdirectory(src)

add_subdirectory(apps)

# The Python module (python/, docs/python.md), from the library's position-independent objects; not under
# sanitizers (the interpreter would need their runtime preloaded). Found before cmake/UgvrInstall.cmake, whose
# Debian package then recommends numpy. Debian's python3 (the one with python3-numpy and python3-vtk9, whose
# dist-packages it installs into), not another interpreter first on PATH.
set(UGVR_HAVE_PYTHON OFF)
if(UGVR_PYTHON AND NOT UGVR_SANITIZE AND NOT UGVR_FUZZ)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    set(UGVR_HAVE_PYTHON ON)
  else()
    message(STATUS "ugvr: no Python module (needs python3-dev and pybind11-dev)")
  endif()
endif()

# libugvr.so, the installed files (library, headers, ugvr, CMake package) and the Debian package (cpack -G DEB).
include(cmake/UgvrInstall.cmake)
if(UGVR_HAVE_PYTHON)
  add_subdirectory(python)
endif()

if(UGVR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(UGVR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(UGVR_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
