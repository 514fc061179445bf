// Opens the AVX2 kernels' region of a kernel translation unit: every function defined until target_end.h is
// compiled for x86-64-v3. Include it after every header the kernels use (the standard library's and ugvr's), and
// put the region's code in namespace ugvr::avx2: templates and inline functions defined before it keep the
// baseline target (GCC gives a template instantiation its definition's target), so no symbol that other
// translation units also emit is compiled with instructions they cannot assume. Not a header to include twice.
#if !defined(__GNUC__) || defined(__clang__)
#error "per-ISA kernel regions are written for GCC's target pragma (CMake builds them only with GCC)"
#endif
#pragma GCC push_options
#pragma GCC target("avx2,bmi,bmi2,lzcnt,popcnt")
#define UGVR_ISA_NAMESPACE avx2
#define UGVR_ISA_AVX2 1
#define UGVR_ISA_AVX512 0
