find_package(benchmark REQUIRED)
# Microbenchmarks of the hot kernels (Google Benchmark). Not part of the test run.
add_executable(ugvr_bench_kernels bench_kernels.cpp ${PROJECT_SOURCE_DIR}/tests/support/test_meshes.cpp)
target_include_directories(ugvr_bench_kernels PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(ugvr_bench_kernels PRIVATE ugvr_core benchmark::benchmark)
target_compile_definitions(ugvr_bench_kernels PRIVATE UGVR_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
                                                   UGVR_BENCH_SCENES_DIR="${PROJECT_SOURCE_DIR}/bench/scenes")
