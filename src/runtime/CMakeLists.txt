target_sources(ugvr_core PRIVATE segment_pool.cpp render_strategy.cpp object_space_pipeline.cpp image_space_bands.cpp renderer.cpp)
