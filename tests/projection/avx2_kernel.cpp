// The AVX2 kernel in a translation unit of its own (UGVR_PROJECTOR_NO_AVX512), so that a build on an AVX-512
// machine tests it too. Its unit tag is local to this file, as scalar_kernel.cpp's.
#define UGVR_PROJECTOR_NO_AVX512 1
#include "scalar_kernel.h"

namespace ugvr::test {
namespace {
struct Avx2Unit {};
} // namespace

ProjectedSegments projectWithAvx2Kernel(const Partition& partition, const ProjectionSetup& setup, SinkKind sink) {
    static_assert(!UGVR_PROJECTOR_AVX512);
    return projectEveryBlock<Avx2Unit>(partition, setup, sink);
}

bool avx2KernelBuilt() { return UGVR_PROJECTOR_AVX2; }

} // namespace ugvr::test
