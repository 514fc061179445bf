target_sources(ugvr_core PRIVATE png_image.cpp)
