# The command line against hostile input: runs the built ugvr binary on the corpus of bad inputs (cases.json).
ugvr_add_gtest(ugvr_cli_tests cli_test.cpp outputs_test.cpp)
target_compile_definitions(ugvr_cli_tests PRIVATE
  UGVR_BINARY="$<TARGET_FILE:ugvr>"
  UGVR_VERSION_FOR_TESTS="${PROJECT_VERSION}"
  UGVR_CLI_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_dependencies(ugvr_cli_tests ugvr)

# The zero-configuration path (`ugvr render` without --scene, `ugvr scene`, the warnings, `ugvr info`'s histograms).
ugvr_add_gtest(ugvr_auto_scene_cli_tests auto_scene_cli_test.cpp)
target_compile_definitions(ugvr_auto_scene_cli_tests PRIVATE UGVR_BINARY="$<TARGET_FILE:ugvr>")
add_dependencies(ugvr_auto_scene_cli_tests ugvr)
# The command's frame writer (apps/ugvr/frame_writer.cpp) on its own: order, the queue's bound, and errors of the
# writer thread.
ugvr_add_gtest(ugvr_frame_writer_tests frame_writer_test.cpp
  ${PROJECT_SOURCE_DIR}/apps/ugvr/frame_writer.cpp ${PROJECT_SOURCE_DIR}/apps/ugvr/output_files.cpp)
target_include_directories(ugvr_frame_writer_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/ugvr)
target_link_libraries(ugvr_frame_writer_tests PRIVATE CLI11::CLI11)
# `ugvr render --time all` on a time series written at test time by VTK (make_time_series.py).
ugvr_add_gtest(ugvr_time_series_cli_tests time_series_cli_test.cpp)
target_compile_definitions(ugvr_time_series_cli_tests PRIVATE UGVR_BINARY="$<TARGET_FILE:ugvr>")
add_dependencies(ugvr_time_series_cli_tests ugvr)
# The output pipeline through the binary: a write failing at frame k (a name taken, a full disk simulated by a
# file size limit), a video that cannot be written, and the video encoder module loaded on demand.
ugvr_add_gtest(ugvr_output_pipeline_tests output_pipeline_test.cpp)
target_compile_definitions(ugvr_output_pipeline_tests PRIVATE UGVR_BINARY="$<TARGET_FILE:ugvr>")
add_dependencies(ugvr_output_pipeline_tests ugvr)
# CGNS input through the binary, on files the CGNS library writes at test time (tests/io/cgns_writer.cpp).
ugvr_add_gtest(ugvr_cgns_cli_tests cgns_cli_test.cpp ${PROJECT_SOURCE_DIR}/tests/io/cgns_writer.cpp)
target_include_directories(ugvr_cgns_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
target_link_libraries(ugvr_cgns_cli_tests PRIVATE CGNS::CGNS)
target_compile_definitions(ugvr_cgns_cli_tests PRIVATE UGVR_BINARY="$<TARGET_FILE:ugvr>")
add_dependencies(ugvr_cgns_cli_tests ugvr)
# Large meshes through the built binary: peak memory per tetrahedron on a million-tetrahedron box written at test
# time (maximum resident set size from wait4), the memory model against it, --max-memory, 32-bit index limits.
ugvr_add_gtest(ugvr_scale_cli_tests scale_cli_test.cpp)
target_compile_definitions(ugvr_scale_cli_tests PRIVATE UGVR_BINARY="$<TARGET_FILE:ugvr>")
add_dependencies(ugvr_scale_cli_tests ugvr)
# An Exodus II file of three time steps (written at test time by VTK): `ugvr info`, --time all, --time, --time-index.
ugvr_add_gtest(ugvr_exodus_cli_tests exodus_cli_test.cpp)
target_compile_definitions(ugvr_exodus_cli_tests PRIVATE UGVR_BINARY="$<TARGET_FILE:ugvr>")
add_dependencies(ugvr_exodus_cli_tests ugvr)
# Exodus II side sets as surfaces through the binary, on files the Exodus library writes at test time
# (tests/io/exodus_cube.cpp): `ugvr info`, --surfaces sideset:NAME against a surface file and --reference, errors.
ugvr_add_gtest(ugvr_exodus_side_set_cli_tests exodus_side_set_cli_test.cpp ${PROJECT_SOURCE_DIR}/tests/io/exodus_cube.cpp)
target_include_directories(ugvr_exodus_side_set_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/io)
target_link_libraries(ugvr_exodus_side_set_cli_tests PRIVATE ${UGVR_EXODUSII_LIBRARY})
target_compile_definitions(ugvr_exodus_side_set_cli_tests PRIVATE UGVR_BINARY="$<TARGET_FILE:ugvr>")
add_dependencies(ugvr_exodus_side_set_cli_tests ugvr)
