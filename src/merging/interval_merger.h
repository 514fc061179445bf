#pragma once
// A merger's per-pixel state (paper 3.3, "merge segments early"): for each pixel it owns, disjoint depth
// intervals sorted by depth, each already composited (premultiplied colour, opacity). A new segment is
// integrated and joined to the intervals it touches (bit-identical depths, see the projector), so contiguous
// runs collapse into one interval as they arrive and memory follows the live intervals, not the segments.
//
// Layout: segments mostly arrive front to back, so the deepest interval of each pixel (the "open" one, where
// the next segment usually attaches) lives inline in a dense per-pixel array; the intervals in front of it,
// if any, sit in a doubly linked list in a node pool. The common case touches 32 bytes of the pixel's own
// record and nothing else.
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
    std::uint64_t liveIntervals = 0;    // intervals besides the open ones
    std::uint64_t openIntervals = 0;    // pixels with at least one interval
    std::uint64_t peakLiveIntervals = 0;  // peak of liveIntervals + openIntervals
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

    // Inserts an already integrated interval.
    void addIntegrated(std::uint32_t pixel, float depthIn, float depthOut, const Rgba& c) {
        ++counters.segments;
        Open& o = open_[pixel];
        if (o.depthOut == depthIn) {  // the common case: the segment continues the deepest interval
            o.color = over(o.color, c);
            o.depthOut = depthOut;
            ++counters.mergedOnArrival;
            return;
        }
        addSlow(o, depthIn, depthOut, c);
    }

    // Front-to-back composite of one local pixel's intervals.
    [[nodiscard]] Rgba composite(std::uint32_t pixel) const;
    [[nodiscard]] std::size_t intervalCount(std::uint32_t pixel) const;

    MergerCounters counters;

private:
    // depthIn > depthOut marks a pixel with no interval yet (no segment can match its depthOut).
    struct Open {
        float depthIn, depthOut;
        Rgba color;
        std::int32_t head, tail;  // the closed intervals in front, or -1
    };
    struct Node {
        float depthIn, depthOut;
        Rgba color;
        std::int32_t prev, next;
    };
    static_assert(sizeof(Open) == 32 && sizeof(Node) == 32);

    void addSlow(Open& o, float depthIn, float depthOut, const Rgba& c);
    void insertClosed(Open& o, float depthIn, float depthOut, const Rgba& c);
    std::int32_t allocate();
    void release(std::int32_t n);
    void notePeak() {
        const std::uint64_t live = counters.liveIntervals + counters.openIntervals;
        if (live > counters.peakLiveIntervals) counters.peakLiveIntervals = live;
    }

    const TransferFunction* tf_ = nullptr;
    std::vector<Open> open_;
    std::vector<Node> nodes_;  // grows to the peak of live intervals once, then is reused frame after frame
    std::int32_t freeList_ = -1;
    std::size_t used_ = 0;
};

} // namespace ugvr
