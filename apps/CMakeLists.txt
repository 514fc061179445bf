add_executable(ugvr ugvr/main.cpp ugvr/render_command.cpp ugvr/info_command.cpp ugvr/bench_command.cpp ugvr/progress.cpp
  ugvr/mpi_render.cpp ugvr/output_files.cpp)
target_link_libraries(ugvr PRIVATE ugvr_core CLI11::CLI11)
target_include_directories(ugvr PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse --short HEAD
                OUTPUT_VARIABLE UGVR_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT UGVR_GIT_REVISION)
  set(UGVR_GIT_REVISION unknown)
endif()
target_compile_definitions(ugvr PRIVATE UGVR_VERSION="${PROJECT_VERSION}" UGVR_GIT_REVISION="${UGVR_GIT_REVISION}"
                                         UGVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
