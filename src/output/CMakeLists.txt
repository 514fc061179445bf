target_sources(ugvr_core PRIVATE png_image.cpp jpeg_image.cpp video_writer.cpp atomic_file.cpp)
