#pragma once
// A ray segment (paper 3.3): where one pixel's ray crosses one tetrahedron. Depths are distances along the
// pixel's ray (docs/scene-format.md). Both tetrahedra that share a face compute bit-identical depth and scalar on it,
// so that contiguous segments can be recognised by exact equality of their depths.
#include <cstddef>
#include <cstdint>

namespace ugvr {

struct RaySegment {
    std::uint32_t pixel;  // row * width + column
    float depthIn, depthOut;
    float scalarIn, scalarOut;
};
static_assert(sizeof(RaySegment) == 20);
// The projector's vector kernels store the four floats at once, from depthIn on.
static_assert(offsetof(RaySegment, depthOut) == offsetof(RaySegment, depthIn) + 4 &&
              offsetof(RaySegment, scalarIn) == offsetof(RaySegment, depthIn) + 8 &&
              offsetof(RaySegment, scalarOut) == offsetof(RaySegment, depthIn) + 12);

} // namespace ugvr
