target_sources(ugvr_core PRIVATE tet_projector.cpp block_culling.cpp)
