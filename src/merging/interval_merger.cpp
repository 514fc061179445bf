#include "merging/interval_merger.h"

namespace ugvr {

void IntervalMerger::beginFrame(std::size_t pixels, const TransferFunction* tf) {
    tf_ = tf;
    head_.assign(pixels, -1);
    tail_.assign(pixels, -1);
    freeList_ = -1;
    used_ = 0;
    counters = MergerCounters{};
}

std::int32_t IntervalMerger::allocate() {
    ++counters.liveIntervals;
    if (counters.liveIntervals > counters.peakLiveIntervals) counters.peakLiveIntervals = counters.liveIntervals;
    if (freeList_ >= 0) {
        const std::int32_t n = freeList_;
        freeList_ = nodes_[n].next;
        return n;
    }
    if (used_ == nodes_.size()) nodes_.resize(nodes_.empty() ? 4096 : nodes_.size() * 2);
    return static_cast<std::int32_t>(used_++);
}

void IntervalMerger::release(std::int32_t n) {
    --counters.liveIntervals;
    nodes_[n].next = freeList_;
    freeList_ = n;
}

void IntervalMerger::addIntegrated(std::uint32_t pixel, float depthIn, float depthOut, const Rgba& c) {
    ++counters.segments;
    // Segments mostly arrive front to back (the projector queue is ordered so), so search from the back for
    // the last interval that starts no later than this segment.
    std::int32_t before = tail_[pixel];
    while (before >= 0 && nodes_[before].depthIn > depthIn) before = nodes_[before].prev;
    const std::int32_t after = before >= 0 ? nodes_[before].next : head_[pixel];
    const bool joinFront = before >= 0 && nodes_[before].depthOut == depthIn;
    const bool joinBack = after >= 0 && nodes_[after].depthIn == depthOut;
    if (joinFront && joinBack) {
        Node& f = nodes_[before];
        const Node& b = nodes_[after];
        f.color = over(over(f.color, c), b.color);
        f.depthOut = b.depthOut;
        f.next = b.next;
        if (b.next >= 0)
            nodes_[b.next].prev = before;
        else
            tail_[pixel] = before;
        release(after);
        ++counters.mergedOnArrival;
        return;
    }
    if (joinFront) {
        Node& f = nodes_[before];
        f.color = over(f.color, c);
        f.depthOut = depthOut;
        ++counters.mergedOnArrival;
        return;
    }
    if (joinBack) {
        Node& b = nodes_[after];
        b.color = over(c, b.color);
        b.depthIn = depthIn;
        ++counters.mergedOnArrival;
        return;
    }
    if ((before >= 0 && nodes_[before].depthOut > depthIn) || (after >= 0 && nodes_[after].depthIn < depthOut))
        ++counters.overlaps;  // kept in order of entry depth; the composite is then an approximation
    const std::int32_t n = allocate();
    Node& node = nodes_[n];
    node.depthIn = depthIn;
    node.depthOut = depthOut;
    node.color = c;
    node.prev = before;
    node.next = after;
    if (before >= 0)
        nodes_[before].next = n;
    else
        head_[pixel] = n;
    if (after >= 0)
        nodes_[after].prev = n;
    else
        tail_[pixel] = n;
}

Rgba IntervalMerger::composite(std::uint32_t pixel) const {
    Rgba acc;
    for (std::int32_t n = head_[pixel]; n >= 0; n = nodes_[n].next) acc = over(acc, nodes_[n].color);
    return acc;
}

std::size_t IntervalMerger::intervalCount(std::uint32_t pixel) const {
    std::size_t k = 0;
    for (std::int32_t n = head_[pixel]; n >= 0; n = nodes_[n].next) ++k;
    return k;
}

} // namespace ugvr
