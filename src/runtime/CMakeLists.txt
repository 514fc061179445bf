target_sources(ugvr_core PRIVATE segment_pool.cpp render_pipeline.cpp)
