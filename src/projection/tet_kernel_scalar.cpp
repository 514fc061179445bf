// The projector's kernel compiled for scalar: the shared setup, its own pixel loops, the loop over the tetrahedra
// (tet_kernel.inl; docs/kernels.md; the dispatch: tet_kernels.cpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>


#include "projection/tet_projector.h"

#include "isa/target_scalar.h"
#include "projection/tet_setup.inl"
#include "projection/pixel_loop_scalar.inl"
#include "projection/tet_kernel.inl"
#include "isa/target_end.h"
