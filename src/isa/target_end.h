// Closes the region opened by target_avx2.h, target_avx512.h or target_scalar.h.
#if UGVR_ISA_AVX2
#pragma GCC pop_options
#endif
#undef UGVR_ISA_NAMESPACE
#undef UGVR_ISA_AVX2
#undef UGVR_ISA_AVX512
