// The projector's kernel compiled for avx2: the shared setup, its own pixel loops, the loop over the tetrahedra
// (tet_kernel.inl; docs/kernels.md; the dispatch: tet_kernels.cpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>
// GCC 12 warns that the intrinsics' internal _mm512_undefined_* values "may be used uninitialized": a known
// false positive inside the header (GCC 13 no longer gives it).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop

#include "projection/tet_projector.h"

#include "isa/target_avx2.h"
#include "projection/tet_setup.inl"
#include "projection/pixel_loop_vector.inl"
#include "projection/pixel_loop_avx2.inl"
#include "projection/tet_kernel.inl"
#include "isa/target_end.h"
