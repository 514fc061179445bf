#pragma once
// Runs the projector with one instruction set's kernel, chosen through the dispatch table (TetProjector::setIsa),
// so that the kernel tests hold every kernel the test machine can run against the scalar one in one build.
#include <vector>

#include "projection/tet_projector.h"
#include "ugvr/isa.h"

namespace ugvr::test {

// Every block's segments in projection order, with row * width + column as pixel, and the anomaly count.
struct ProjectedSegments {
    std::vector<RaySegment> segments;
    std::uint64_t anomalies = 0;
};
// How the projector hands its segments over: through a StagedSink to a consumer taking them one by one (the
// pipeline's routing and the MPI exchange), or through a sink's own small buffer (image bands), whose frequent
// flushes the kernels must get right too.
enum class SinkKind { Staged, Cursor };

inline ProjectedSegments projectWithKernel(Isa isa, const Partition& partition, const ProjectionSetup& setup,
                                           SinkKind kind) {
    struct Collector : NoOcclusion {
        std::vector<RaySegment>* out;
        void take(int, int, const RaySegment& s) { out->push_back(s); }
    };
    struct CursorSink : NoOcclusion {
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
    projector.setIsa(isa);
    if (kind == SinkKind::Staged) {
        Collector collector;
        collector.out = &result.segments;
        StagedSink<Collector> sink(collector, setup.view->width);
        for (const CellBlock& b : partition.blocks()) projector.projectBlock(b, setup, sink);
    } else {
        CursorSink sink;
        sink.out = &result.segments;
        for (const CellBlock& b : partition.blocks()) projector.projectBlock(b, setup, sink);
    }
    result.anomalies = projector.counters.anomalies;
    return result;
}

} // namespace ugvr::test
