target_sources(ugvr_core PRIVATE integrate.cpp interval_merger.cpp)
