target_sources(ugvr_core PRIVATE reference_renderer.cpp)
