# libFuzzer targets (UGVR_FUZZ=ON, clang): the .vtu reader, the legacy .vtk reader, the Gmsh .msh and Exodus II readers, the CGNS
# reader (its seeds written by the CGNS library: tests/io/make_cgns_seeds.cpp), the
# scene parser, the ParaView colour-map preset and camera (.pvcc) readers and the surface readers (.vtp, .stl,
# .obj). The whole build is instrumented for coverage and runs under AddressSanitizer + UndefinedBehaviorSanitizer
# (see the top-level CMakeLists); only these executables link libFuzzer's main.
#
# Each target has a CTest entry (label "fuzz") that fuzzes for UGVR_FUZZ_SECONDS seconds, starting from the
# committed seed corpus fuzz/corpus/<target>/ (read only) and writing what it discovers to the build folder.
# A crash fails the test; the crashing input is left as build/fuzz/artifacts/<target>/crash-*. Reproduce with
#   build-fuzz/fuzz/fuzz_<target> path/to/crash-file
# and, once fixed, add the input to fuzz/corpus/<target>/ (and to a regression test).
set(UGVR_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz target runs under CTest")
# 0: libFuzzer picks a new seed each run (runs by hand); CI fixes one, so that a commit's CI result repeats.
set(UGVR_FUZZ_SEED 0 CACHE STRING "libFuzzer -seed for the CTest fuzzing entries (0: a random one)")
set(UGVR_FUZZ_RSS_MB 2048 CACHE STRING "libFuzzer -rss_limit_mb (also the largest single allocation)")

foreach(target vtu vtk scene vtp stl obj colormap pvcc msh cgns exodus)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE ugvr_core)
  target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)

  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${target})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${target}/)
  file(MAKE_DIRECTORY ${work} ${artifacts})
  set(dict)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${target}.dict)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${target}.dict)
  endif()
  add_test(NAME fuzz_${target}
           COMMAND fuzz_${target} -max_total_time=${UGVR_FUZZ_SECONDS} -seed=${UGVR_FUZZ_SEED} -timeout=20 -rss_limit_mb=${UGVR_FUZZ_RSS_MB}
                   -print_final_stats=1 -artifact_prefix=${artifacts} ${dict}
                   ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  # The whole seed corpus must pass first (a regression run over every committed input, crashers included).
  add_test(NAME fuzz_${target}_corpus
           COMMAND fuzz_${target} -runs=0 -timeout=20 -rss_limit_mb=${UGVR_FUZZ_RSS_MB} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  math(EXPR fuzz_timeout "${UGVR_FUZZ_SECONDS} + 300")
  set_tests_properties(fuzz_${target} PROPERTIES LABELS fuzz TIMEOUT ${fuzz_timeout})
  set_tests_properties(fuzz_${target}_corpus PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()
