target_sources(ugvr_core PRIVATE partition.cpp median_split.cpp visibility_order.cpp eye_sides_scalar.cpp)
if(UGVR_KERNELS_X86)
  ugvr_vector_kernels(eye_sides_avx2.cpp)
endif()
