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
# An Exodus II file of three time steps (written at test time by VTK): `ugvr info`, --time all, --time, --time-index.
ugvr_add_gtest(ugvr_exodus_cli_tests exodus_cli_test.cpp)
target_compile_definitions(ugvr_exodus_cli_tests PRIVATE UGVR_BINARY="$<TARGET_FILE:ugvr>")
add_dependencies(ugvr_exodus_cli_tests ugvr)
