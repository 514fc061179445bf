#pragma once
// The projector's scalar kernel, compiled in its own translation unit (UGVR_PROJECTOR_SCALAR), so that a test
// can hold it against the vector kernel the rest of the build uses.
#include <vector>

#include "projection/tet_projector.h"

namespace ugvr::test {

// Every block's segments in projection order, with row * width + column as pixel, and the anomaly count.
struct ProjectedSegments {
    std::vector<RaySegment> segments;
    std::uint64_t anomalies = 0;
};
ProjectedSegments projectWithScalarKernel(const Partition& partition, const ProjectionSetup& setup);
ProjectedSegments projectWithBuildKernel(const Partition& partition, const ProjectionSetup& setup);
bool buildKernelIsVector();

} // namespace ugvr::test
