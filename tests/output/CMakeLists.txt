# The annotations drawn into the finished frame: text, the colour legend and its placement, the title, the
# triad, their scene keys and command-line options; the PNG encoder and its settings; the JPEG encoder in memory.
ugvr_add_gtest(ugvr_output_tests text_test.cpp legend_test.cpp annotation_scene_test.cpp annotate_cli_test.cpp
  png_encoder_test.cpp jpeg_memory_test.cpp)
target_link_libraries(ugvr_output_tests PRIVATE ZLIB::ZLIB)  # the PNG test inflates what the encoder wrote
target_compile_definitions(ugvr_output_tests PRIVATE UGVR_BINARY="$<TARGET_FILE:ugvr>")
add_dependencies(ugvr_output_tests ugvr)
