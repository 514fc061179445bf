// The point transform compiled for avx512 (point_transform.inl; the dispatch: tet_kernels.cpp).
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "projection/tet_projector.h"

#include "isa/target_avx512.h"
#include "projection/point_transform.inl"
#include "isa/target_end.h"
