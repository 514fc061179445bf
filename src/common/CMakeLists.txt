target_sources(ugvr_core PRIVATE huge_page_allocator.cpp)
