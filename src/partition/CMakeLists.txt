target_sources(ugvr_core PRIVATE partition.cpp visibility_order.cpp)
