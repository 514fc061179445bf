target_sources(ugvr_core PRIVATE partition.cpp)
