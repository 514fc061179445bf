// The integrator's vector kernels compiled for avx512 (integrate_kernel.inl; the dispatch: integrate.cpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <type_traits>
// GCC 12 warns that the gathers' (and the AVX-512 conversions') internal _mm256_undefined_pd "may be used" or "is
// used uninitialized": a known false positive inside the header (GCC 13 no longer gives it).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

#include "merging/integrate.h"
#include "merging/piece_coefficients.h"

#include "isa/target_avx512.h"
#include "merging/integrate_kernel.inl"
#include "isa/target_end.h"
