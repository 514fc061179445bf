target_sources(ugvr_core PRIVATE tet_projector.cpp surface_raster.cpp block_culling.cpp occlusion_tiles.cpp tet_kernels.cpp tet_kernel_scalar.cpp
  point_transform_scalar.cpp)
if(UGVR_KERNELS_X86)
  ugvr_vector_kernels(tet_kernel_avx2.cpp tet_kernel_avx512.cpp point_transform_avx2.cpp point_transform_avx512.cpp)
endif()
# point_transform.inl says why.
set_property(SOURCE point_transform_scalar.cpp point_transform_avx2.cpp point_transform_avx512.cpp
             DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY COMPILE_OPTIONS -fno-trapping-math)
