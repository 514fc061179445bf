target_sources(ugvr_core PRIVATE tet_projector.cpp surface_raster.cpp block_culling.cpp occlusion_tiles.cpp tet_kernels.cpp tet_kernel_scalar.cpp)
if(UGVR_KERNELS_X86)
  ugvr_vector_kernels(tet_kernel_avx2.cpp tet_kernel_avx512.cpp)
endif()
