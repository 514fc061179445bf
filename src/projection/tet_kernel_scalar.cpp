// The projector's kernel compiled for scalar (tet_kernel.inl; the dispatch: tet_kernels.cpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>


#include "projection/tet_projector.h"

#include "isa/target_scalar.h"
#include "projection/tet_kernel.inl"
#include "isa/target_end.h"
