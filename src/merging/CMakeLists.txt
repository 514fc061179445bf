target_sources(ugvr_core PRIVATE integrate.cpp interval_merger.cpp)
if(UGVR_KERNELS_X86)
  ugvr_vector_kernels(integrate_kernel_avx2.cpp integrate_kernel_avx512.cpp)
endif()
