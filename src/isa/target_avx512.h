// Opens the AVX-512 kernels' region of a kernel translation unit (x86-64-v4): as target_avx2.h, for namespace
// ugvr::avx512.
#if !defined(__GNUC__) || defined(__clang__)
#error "per-ISA kernel regions are written for GCC's target pragma (CMake builds them only with GCC)"
#endif
#pragma GCC push_options
#pragma GCC target("avx2,fma,bmi,bmi2,lzcnt,popcnt,f16c,movbe,avx512f,avx512vl,avx512dq,avx512bw,avx512cd")
#define UGVR_ISA_NAMESPACE avx512
#define UGVR_ISA_AVX2 1
#define UGVR_ISA_AVX512 1
