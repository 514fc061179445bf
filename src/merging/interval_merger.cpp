#include "merging/interval_merger.h"

#include <limits>

namespace ugvr {

namespace {
constexpr float kEmptyIn = std::numeric_limits<float>::infinity();
constexpr float kEmptyOut = -std::numeric_limits<float>::infinity();
} // namespace

void IntervalMerger::beginFrame(std::size_t pixels, const TransferFunction* tf) {
    tf_ = tf;
    open_.assign(pixels, Open{kEmptyIn, kEmptyOut, Rgba{}, -1, -1});
    freeList_ = -1;
    used_ = 0;
    counters = MergerCounters{};
}

std::int32_t IntervalMerger::allocate() {
    ++counters.liveIntervals;
    notePeak();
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

void IntervalMerger::addSlow(Open& o, float depthIn, float depthOut, const Rgba& c) {
    if (o.depthIn > o.depthOut) {  // the pixel's first interval
        o.depthIn = depthIn;
        o.depthOut = depthOut;
        o.color = c;
        ++counters.openIntervals;
        notePeak();
        return;
    }
    if (depthIn > o.depthOut) {
        // Behind the open interval, with a gap: the open interval is closed and the segment opens a new one.
        const std::int32_t n = allocate();
        Node& node = nodes_[n];
        node.depthIn = o.depthIn;
        node.depthOut = o.depthOut;
        node.color = o.color;
        node.prev = o.tail;
        node.next = -1;
        if (o.tail >= 0)
            nodes_[o.tail].next = n;
        else
            o.head = n;
        o.tail = n;
        o.depthIn = depthIn;
        o.depthOut = depthOut;
        o.color = c;
        return;
    }
    if (depthOut == o.depthIn) {
        // Just in front of the open interval: prepend, and absorb the closed interval it may now touch.
        o.color = over(c, o.color);
        o.depthIn = depthIn;
        ++counters.mergedOnArrival;
        if (o.tail >= 0 && nodes_[o.tail].depthOut == depthIn) {
            const std::int32_t n = o.tail;
            o.color = over(nodes_[n].color, o.color);
            o.depthIn = nodes_[n].depthIn;
            o.tail = nodes_[n].prev;
            if (o.tail >= 0)
                nodes_[o.tail].next = -1;
            else
                o.head = -1;
            release(n);
        }
        return;
    }
    if (depthOut > o.depthIn) ++counters.overlaps;  // overlapping cells: kept in order of entry depth
    insertClosed(o, depthIn, depthOut, c);
}

void IntervalMerger::insertClosed(Open& o, float depthIn, float depthOut, const Rgba& c) {
    // In front of the open interval: among the closed ones, searching from the back.
    std::int32_t before = o.tail;
    while (before >= 0 && nodes_[before].depthIn > depthIn) before = nodes_[before].prev;
    const std::int32_t after = before >= 0 ? nodes_[before].next : o.head;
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
            o.tail = before;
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
        ++counters.overlaps;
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
        o.head = n;
    if (after >= 0)
        nodes_[after].prev = n;
    else
        o.tail = n;
}

Rgba IntervalMerger::composite(std::uint32_t pixel) const {
    const Open& o = open_[pixel];
    Rgba acc;
    for (std::int32_t n = o.head; n >= 0; n = nodes_[n].next) acc = over(acc, nodes_[n].color);
    if (o.depthIn <= o.depthOut) acc = over(acc, o.color);
    return acc;
}

std::size_t IntervalMerger::intervalCount(std::uint32_t pixel) const {
    const Open& o = open_[pixel];
    std::size_t k = o.depthIn <= o.depthOut ? 1 : 0;
    for (std::int32_t n = o.head; n >= 0; n = nodes_[n].next) ++k;
    return k;
}

} // namespace ugvr
