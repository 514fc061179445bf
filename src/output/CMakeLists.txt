target_sources(ugvr_core PRIVATE png_image.cpp png_encoder.cpp jpeg_image.cpp video_writer.cpp video_module.cpp atomic_file.cpp
  annotate.cpp axes_triad.cpp draw.cpp font_file.cpp legend.cpp screen_box.cpp text_renderer.cpp ticks.cpp)
# Where the installed video module lies relative to the prefix (video_module.cpp looks there from bin/ugvr).
target_compile_definitions(ugvr_core PRIVATE UGVR_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(ugvr_core PRIVATE ${CMAKE_DL_LIBS})

# libugvr_video.so: the video encoder, the only part of ugvr that links FFmpeg's libraries, loaded with dlopen
# when a .mp4 or .webm is asked for (video_module.cpp). Built beside the ugvr executable, where the build
# tree's ugvr finds it; installed in <libdir>/ugvr/ (cmake/UgvrInstall.cmake).
add_library(ugvr_video MODULE video_encoder_module.cpp)
set_target_properties(ugvr_video PROPERTIES
  PREFIX lib OUTPUT_NAME ugvr_video SUFFIX .so
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/apps
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(ugvr_video PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ugvr_video PRIVATE PkgConfig::LIBAV)
if(NOT UGVR_SANITIZE AND NOT UGVR_FUZZ)
  target_link_options(ugvr_video PRIVATE LINKER:--no-undefined)
endif()
