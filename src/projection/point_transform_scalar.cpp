// The point transform compiled for scalar (point_transform.inl; the dispatch: tet_kernels.cpp).
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "projection/tet_projector.h"

#include "isa/target_scalar.h"
#include "projection/point_transform.inl"
#include "isa/target_end.h"
