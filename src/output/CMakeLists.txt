target_sources(ugvr_core PRIVATE png_image.cpp jpeg_image.cpp video_writer.cpp atomic_file.cpp
  annotate.cpp axes_triad.cpp draw.cpp font_file.cpp legend.cpp screen_box.cpp text_renderer.cpp ticks.cpp)
