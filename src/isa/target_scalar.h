// Opens the scalar kernels' region of a kernel translation unit: the baseline target, namespace ugvr::scalar.
#define UGVR_ISA_NAMESPACE scalar
#define UGVR_ISA_AVX2 0
#define UGVR_ISA_AVX512 0
