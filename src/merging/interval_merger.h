#pragma once
// A merger's per-pixel state (paper 3.3, "merge segments early"): for each pixel it owns, a list of disjoint
// depth intervals sorted by depth, each already composited (premultiplied colour, opacity). A new segment is
// integrated and joined to the intervals it touches (bit-identical depths, see the projector), so contiguous
// runs collapse into one interval as they arrive and memory follows the live intervals, not the segments.
// Single-threaded by design: one merger owns each image area; the runtime serialises access.
#include <cstdint>
#include <vector>

#include "ugvr/image.h"
#include "ugvr/integrate.h"
#include "ugvr/ray_segment.h"
#include "ugvr/transfer_function.h"

namespace ugvr {

struct MergerCounters {
    std::uint64_t segments = 0;
    std::uint64_t mergedOnArrival = 0;  // segments that joined an existing interval at once
    std::uint64_t overlaps = 0;         // segments overlapping an interval (overlapping cells in the mesh)
    std::uint64_t liveIntervals = 0;
    std::uint64_t peakLiveIntervals = 0;
};

class IntervalMerger {
public:
    // `pixels`: number of local pixel slots this merger owns (segments carry local indices).
    void beginFrame(std::size_t pixels, const TransferFunction* tf);

    void add(const RaySegment& segment) {
        const float length = segment.depthOut - segment.depthIn;
        const Rgba c = integrateSegment(*tf_, segment.scalarIn, segment.scalarOut, length);
        addIntegrated(segment.pixel, segment.depthIn, segment.depthOut, c);
    }
    void addBuffer(const RaySegment* segments, std::size_t count) {
        for (std::size_t i = 0; i < count; ++i) add(segments[i]);
    }
    // Inserts an already integrated interval (used by add and by tests).
    void addIntegrated(std::uint32_t pixel, float depthIn, float depthOut, const Rgba& c);

    // Front-to-back composite of one local pixel's intervals.
    [[nodiscard]] Rgba composite(std::uint32_t pixel) const;
    [[nodiscard]] std::size_t intervalCount(std::uint32_t pixel) const;

    MergerCounters counters;

private:
    struct Node {
        float depthIn, depthOut;
        Rgba color;
        std::int32_t prev, next;
    };
    static_assert(sizeof(Node) == 32);
    std::int32_t allocate();
    void release(std::int32_t n);

    const TransferFunction* tf_ = nullptr;
    std::vector<std::int32_t> head_, tail_;
    std::vector<Node> nodes_;  // grows to the peak of live intervals once, then is reused frame after frame
    std::int32_t freeList_ = -1;
    std::size_t used_ = 0;
};

} // namespace ugvr
