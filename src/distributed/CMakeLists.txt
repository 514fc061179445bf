# Distributed rendering over MPI (docs/distributed.md). Added only when MPI is found (UGVR_HAVE_MPI).
target_sources(ugvr_core PRIVATE comm.cpp mesh_share.cpp segment_exchange.cpp sort_last.cpp distributed_renderer.cpp surface_share.cpp piece_share.cpp region_exchange.cpp)
target_link_libraries(ugvr_core PUBLIC MPI::MPI_CXX)
target_compile_definitions(ugvr_core PUBLIC UGVR_HAVE_MPI=1)
