add_executable(ugvr ugvr/main.cpp ugvr/render_command.cpp ugvr/render_frame.cpp ugvr/series_render.cpp ugvr/series_range.cpp ugvr/info_command.cpp ugvr/bench_command.cpp ugvr/progress.cpp
  ugvr/mpi_render.cpp ugvr/output_files.cpp ugvr/render_args.cpp ugvr/isa_option.cpp ugvr/frame_writer.cpp
  ugvr/annotation_options.cpp ugvr/scene_setup.cpp ugvr/scene_command.cpp ugvr/input_series.cpp
  ugvr/nan_color_option.cpp ugvr/mpi_pieces.cpp ugvr/memory_budget.cpp)
target_link_libraries(ugvr PRIVATE ugvr_core CLI11::CLI11)
add_dependencies(ugvr ugvr_video)  # loaded at run time (.mp4, .webm), built beside it
target_include_directories(ugvr PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse --short HEAD
                OUTPUT_VARIABLE UGVR_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT UGVR_GIT_REVISION)
  set(UGVR_GIT_REVISION unknown)
endif()
# Configure again after every commit or checkout, so that --version names the revision that was built.
if(EXISTS ${PROJECT_SOURCE_DIR}/.git/logs/HEAD)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/.git/logs/HEAD)
endif()
target_compile_definitions(ugvr PRIVATE UGVR_VERSION="${PROJECT_VERSION}" UGVR_GIT_REVISION="${UGVR_GIT_REVISION}"
                                         UGVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
