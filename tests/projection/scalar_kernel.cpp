// The scalar kernel: the only translation unit built with UGVR_PROJECTOR_SCALAR. Its sink type is local to this
// file, so its instantiation of the projector template cannot be confused with the vector one.
#define UGVR_PROJECTOR_SCALAR 1
#include "scalar_kernel.h"

namespace ugvr::test {
namespace {
struct ScalarSink {
    int width;
    std::vector<RaySegment>* out;
    void emit(int row, int col, float dIn, float dOut, float sIn, float sOut) {
        out->push_back({static_cast<std::uint32_t>(row * width + col), dIn, dOut, sIn, sOut});
    }
};
} // namespace

ProjectedSegments projectWithScalarKernel(const Partition& partition, const ProjectionSetup& setup) {
    static_assert(!UGVR_PROJECTOR_AVX512);
    ProjectedSegments result;
    ScalarSink sink{setup.view->width, &result.segments};
    TetProjector projector;
    for (const CellBlock& b : partition.blocks()) projector.projectBlock(b, setup, sink);
    result.anomalies = projector.counters.anomalies;
    return result;
}

} // namespace ugvr::test
