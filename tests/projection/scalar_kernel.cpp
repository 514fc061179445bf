// The scalar kernel: the only translation unit built with UGVR_PROJECTOR_SCALAR. Its unit tag is local to this
// file, so its instantiation of the projector template cannot be confused with the vector one.
#define UGVR_PROJECTOR_SCALAR 1
#include "scalar_kernel.h"

namespace ugvr::test {
namespace {
struct ScalarUnit {};
} // namespace

ProjectedSegments projectWithScalarKernel(const Partition& partition, const ProjectionSetup& setup, SinkKind sink) {
    static_assert(!UGVR_PROJECTOR_AVX512);
    return projectEveryBlock<ScalarUnit>(partition, setup, sink);
}

} // namespace ugvr::test
