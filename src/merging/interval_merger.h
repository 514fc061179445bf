#pragma once
// A merger's per-pixel state (paper 3.3, "merge segments early"): for each pixel it owns, disjoint depth
// intervals sorted by depth, each already composited (premultiplied colour, opacity). A new segment is
// integrated and joined to the intervals it touches (bit-identical depths, see the projector), so contiguous
// runs collapse into one interval as they arrive and memory follows the live intervals, not the segments.
//
// Layout: segments mostly arrive front to back, and when not, usually one step out of order (the ray's next
// tetrahedron but one arrives before the next). So each pixel keeps its two deepest intervals inline; only
// intervals in front of those go to a doubly linked list in a node pool. The merger is bound by memory
// access to this per-pixel state, so the deepest interval's exit depth and colour, all the common case
// needs, live in dense arrays of their own (20 bytes a pixel, neighbours sharing cache lines) and the rest
// of the record in a third array touched only on the slower paths.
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
    std::uint64_t mergedOnArrival = 0;    // segments that joined an existing interval at once
    std::uint64_t overlaps = 0;           // segments overlapping an interval (overlapping cells in the mesh)
    std::uint64_t liveIntervals = 0;      // intervals now, inline or in the list
    std::uint64_t peakLiveIntervals = 0;
    std::uint64_t listNodes = 0;          // of which in the overflow list
};

class IntervalMerger {
public:
    // `pixels`: number of local pixel slots this merger owns (segments carry local indices).
    void beginFrame(std::size_t pixels, const TransferFunction* tf);

    void add(const RaySegment& segment) {
        const float length = segment.depthOut - segment.depthIn;
        const Rgba c = integrateSegment(*tf_, segment.scalarIn, segment.scalarOut, length, pieceHint_);
        addIntegrated(segment.pixel, segment.depthIn, segment.depthOut, c);
    }
    // A buffer's segments: integrated in batches (integrateSegments), then merged one by one.
    void addBuffer(const RaySegment* segments, std::size_t count);

    // Inserts an already integrated interval.
    void addIntegrated(std::uint32_t pixel, float depthIn, float depthOut, const Rgba& c) {
        ++counters.segments;
        if (out1_[pixel] == depthIn) {  // the common case: the segment continues the deepest interval
            color1_[pixel] = over(color1_[pixel], c);
            out1_[pixel] = depthOut;
            ++counters.mergedOnArrival;
            return;
        }
        addSlow(pixel, depthIn, depthOut, c);
    }

    // Front-to-back composite of one local pixel's intervals.
    [[nodiscard]] Rgba composite(std::uint32_t pixel) const;
    [[nodiscard]] std::size_t intervalCount(std::uint32_t pixel) const;

    MergerCounters counters;

private:
    // Slot 1 is the deepest interval (its exit depth and colour in out1_ and color1_), slot 0 the one in
    // front of it, the list holds the rest (in front of slot 0). An empty slot has in = +inf, out = -inf,
    // which no depth can touch. Slot 0 is empty only when the list is, and slot 1 only when slot 0 is.
    struct Pixel {
        float in1;
        float in0, out0;
        Rgba color0;
        std::int32_t head, tail;
    };
    struct Node {
        float depthIn, depthOut;
        Rgba color;
        std::int32_t prev, next;
    };
    static_assert(sizeof(Pixel) == 36 && sizeof(Node) == 32);

    void addSlow(std::uint32_t pixel, float depthIn, float depthOut, const Rgba& c);
    void insertInList(Pixel& p, float depthIn, float depthOut, const Rgba& c);
    void pushListTail(Pixel& p, float depthIn, float depthOut, const Rgba& c);
    void refillSlot0(Pixel& p);  // slot 0 emptied: take the list's last interval, if any
    std::int32_t allocate();
    void release(std::int32_t n);
    void gained() {
        if (++counters.liveIntervals > counters.peakLiveIntervals) counters.peakLiveIntervals = counters.liveIntervals;
    }

    const TransferFunction* tf_ = nullptr;
    int pieceHint_ = 0;  // the last segment's transfer-function piece (see integrateSegment)
    std::vector<float> out1_;
    std::vector<Rgba> color1_;
    std::vector<Pixel> pixels_;
    std::vector<Node> nodes_;  // grows to the peak of listed intervals once, then is reused frame after frame
    std::int32_t freeList_ = -1;
    std::size_t used_ = 0;
};

} // namespace ugvr
