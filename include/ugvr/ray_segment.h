#pragma once
// A ray segment (paper 3.3): where one pixel's ray crosses one tetrahedron. Depths are distances along the
// pixel's ray (SCENE.md). Both tetrahedra that share a face compute bit-identical depth and scalar on it,
// so that contiguous segments can be recognised by exact equality of their depths.
#include <cstdint>

namespace ugvr {

struct RaySegment {
    std::uint32_t pixel;  // row * width + column
    float depthIn, depthOut;
    float scalarIn, scalarOut;
};
static_assert(sizeof(RaySegment) == 20);

} // namespace ugvr
