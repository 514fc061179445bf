// The eye's side of every face of a block, compiled for avx2 (eye_sides.inl; the dispatch: visibility_order.cpp).
#include <cstddef>
#include <cstdint>
#include <immintrin.h>

#include "partition/cell_blocks.h"
#include "ugvr/view.h"

#include "isa/target_avx2.h"
#include "partition/eye_sides.inl"
#include "isa/target_end.h"
