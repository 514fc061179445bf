add_executable(ugvr ugvr/main.cpp ugvr/render_command.cpp ugvr/render_frame.cpp ugvr/render_stats.cpp ugvr/series_render.cpp ugvr/series_range.cpp ugvr/info_command.cpp ugvr/bench_command.cpp ugvr/progress.cpp
  ugvr/mpi_render.cpp ugvr/output_files.cpp ugvr/render_args.cpp ugvr/isa_option.cpp ugvr/frame_writer.cpp
  ugvr/annotation_options.cpp ugvr/scene_setup.cpp ugvr/scene_command.cpp ugvr/input_series.cpp
  ugvr/nan_color_option.cpp ugvr/mpi_pieces.cpp ugvr/memory_budget.cpp
  ugvr/serve_command.cpp ugvr/serve_session.cpp ugvr/serve_gate.cpp ugvr/serve_http.cpp ugvr/serve_info.cpp
  ugvr/serve_request.cpp)
target_link_libraries(ugvr PRIVATE ugvr_core CLI11::CLI11)
add_dependencies(ugvr ugvr_video)  # loaded at run time (.mp4, .webm), built beside it

# ugvr serve: HTTP through cpp-httplib (Debian libcpp-httplib-dev), and the viewer page compiled in as byte arrays
# (nothing is read at run time).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(ugvr PRIVATE PkgConfig::HTTPLIB)
set(UGVR_SERVE_PAGE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/ugvr/serve_page/index.html
    ${CMAKE_CURRENT_SOURCE_DIR}/ugvr/serve_page/viewer.css ${CMAKE_CURRENT_SOURCE_DIR}/ugvr/serve_page/viewer.js
    ${CMAKE_CURRENT_SOURCE_DIR}/ugvr/serve_page/favicon.svg)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/serve_page_files.h
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/serve_page_files.h "-DFILES=${UGVR_SERVE_PAGE_FILES}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${UGVR_SERVE_PAGE_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the viewer page (apps/ugvr/serve_page)" VERBATIM)
target_sources(ugvr PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/serve_page_files.h)
target_include_directories(ugvr PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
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
