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
// How the projector hands its segments over: through the sink's emit(), or written through a SegmentCursor
// (the pipeline's sinks; the vector kernels then keep a segment's numbers in one vector to the store).
enum class SinkKind { Emit, Cursor };
ProjectedSegments projectWithScalarKernel(const Partition& partition, const ProjectionSetup& setup, SinkKind sink);
ProjectedSegments projectWithBuildKernel(const Partition& partition, const ProjectionSetup& setup, SinkKind sink);
bool buildKernelIsVector();
// The AVX2 kernel (UGVR_PROJECTOR_NO_AVX512), where the build's processor has AVX2: on an AVX-512 machine a kernel
// of its own, elsewhere the build kernel again.
ProjectedSegments projectWithAvx2Kernel(const Partition& partition, const ProjectionSetup& setup, SinkKind sink);
bool avx2KernelBuilt();

// The collecting loop both translation units instantiate. `Unit` is a type local to the calling translation
// unit, so that each unit gets its own instantiation of the projector (compiled with its own kernel).
template <class Unit>
ProjectedSegments projectEveryBlock(const Partition& partition, const ProjectionSetup& setup, SinkKind kind) {
    struct Sink {
        int width;
        std::vector<RaySegment>* out;
        void emit(int row, int col, float dIn, float dOut, float sIn, float sOut) {
            out->push_back({static_cast<std::uint32_t>(row * width + col), dIn, dOut, sIn, sOut});
        }
    };
    // A small buffer, so that the projector's flushes are exercised too.
    struct CursorSink {
        std::vector<RaySegment>* out;
        RaySegment buffer[37];
        SegmentCursor openCursor() { return {buffer, buffer + std::size(buffer), 0}; }
        SegmentCursor flushCursor(RaySegment* next) {
            closeCursor(next);
            return openCursor();
        }
        void closeCursor(RaySegment* next) { out->insert(out->end(), buffer, next); }
    };
    ProjectedSegments result;
    TetProjector projector;
    if (kind == SinkKind::Emit) {
        Sink sink{setup.view->width, &result.segments};
        for (const CellBlock& b : partition.blocks()) projector.projectBlock(b, setup, sink);
    } else {
        CursorSink sink{&result.segments, {}};
        for (const CellBlock& b : partition.blocks()) projector.projectBlock(b, setup, sink);
    }
    result.anomalies = projector.counters.anomalies;
    return result;
}

} // namespace ugvr::test
