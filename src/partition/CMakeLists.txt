target_sources(ugvr_core PRIVATE partition.cpp visibility_order.cpp eye_sides_scalar.cpp)
if(UGVR_KERNELS_X86)
  target_sources(ugvr_core PRIVATE eye_sides_avx2.cpp)
endif()
