find_package(GTest REQUIRED)
include(GoogleTest)

# Where tests find data: the bundled default dataset and the shared datasets beside the checkout.
set(UGVR_TEST_DATA_DIR ${PROJECT_SOURCE_DIR}/data)
set(UGVR_SHARED_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data)
set(UGVR_BENCH_SCENES_DIR ${PROJECT_SOURCE_DIR}/bench/scenes)

add_library(ugvr_test_support STATIC support/test_support.cpp support/test_meshes.cpp support/program_run.cpp)
target_include_directories(ugvr_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ugvr_test_support PUBLIC ugvr_core GTest::gtest)
target_compile_definitions(ugvr_test_support PUBLIC
  UGVR_TEST_DATA_DIR="${UGVR_TEST_DATA_DIR}"
  UGVR_SHARED_DATA_DIR="${UGVR_SHARED_DATA_DIR}"
  UGVR_BENCH_SCENES_DIR="${UGVR_BENCH_SCENES_DIR}"
  UGVR_TESTS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  UGVR_PYTHON="/usr/bin/python3")

# ugvr_add_gtest(NAME source...): one GoogleTest executable, its tests registered with CTest one by one.
function(ugvr_add_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ugvr_test_support GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(sub io mesh scene integration projection merging runtime reference output cli stress bench distributed serve)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
if(UGVR_HAVE_PYTHON)
  add_subdirectory(python)  # the Python module's pytest tests
endif()
