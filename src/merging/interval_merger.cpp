#include "merging/interval_merger.h"

#include <algorithm>
#include <bit>
#include <limits>
#include <type_traits>

namespace ugvr {

namespace {
inline bool empty(float in, float out) { return in > out; }
} // namespace

void IntervalMerger::beginFrame(std::size_t pixels, const TransferFunction* tf, bool earlyTermination) {
    tf_ = tf;
    // Each frame: a transfer function may have changed in place. (None for a merger fed integrated intervals.)
    if (tf)
        tables_.emplace(*tf);
    else
        tables_.reset();
    pieceHint_ = 0;
    opaqueAlpha_ = earlyTermination ? kOpaqueAlpha : 2.0f;
    anyOpaque_ = false;
    volumeOpaque_ = false;
    hasSurfaces_ = false;
    hot_.assign(pixels, Hot{kEmptyIn, kEmptyOut, kEmptyOut, kEmptyIn, Rgba{}});
    cold_.assign(pixels, Cold{kEmptyIn, Rgba{}, -1, -1});
    freeList_ = -1;
    used_ = 0;
    published_ = nullptr;
    publishedAny_ = nullptr;
    counters = MergerCounters{};
}

void IntervalMerger::addBuffer(const RaySegment* segments, std::size_t count, bool mayMeetOpaque) {
    constexpr std::size_t kBatch = 512, kPrefetchAhead = 16;
    // integrateSegments writes every colour asked for: room without Rgba's zero initialisation (an 8 KiB memset
    // each call, 2.5 % of the close-up's instructions).
    alignas(Rgba) unsigned char colorRoom[kBatch * sizeof(Rgba)];
    Rgba* const colors = reinterpret_cast<Rgba*>(colorRoom);
    RaySegment kept[kBatch];
    for (std::size_t base = 0; base < count; base += kBatch) {
        std::size_t n = std::min(kBatch, count - base);
        const RaySegment* batch = segments + base;
        if (mayMeetOpaque && hasSurfaces_) {
            const std::size_t before = n;
            batch = keepInFront(batch, n, kept);
            counters.terminated += before - n;
        } else if (mayMeetOpaque && anyOpaque_) {  // early ray termination: what lies behind an opaque interval is not integrated
            std::size_t k = 0;
            for (std::size_t i = 0; i < n; ++i) {
                kept[k] = batch[i];
                k += !behindOpaque(batch[i].pixel, batch[i].depthIn);
            }
            counters.terminated += n - k;
            n = k;
            batch = kept;
        }
        integrateSegments(*tables_, batch, n, colors, pieceHint_);
        std::size_t late = 0;  // behind an opacity that this batch itself reached: dropped as they come
        const std::uint64_t slowBefore = slowArrivals_;
        // insertIntegrated's first case (99 % of the segments on a close-up in visibility order) spelled out, through
        // a local base of the records: at the loop's head, where the other cases' calls join it, the member's
        // pointer was loaded again for every segment. The depths compared as bits (one integer comparison where
        // the float one took two branches, for the unordered case): equal bits are equal depths, and what only
        // compares equal as floats (+0 and -0) goes on to insertIntegrated, which compares them as floats.
        // Whether a segment is dropped (early ray termination) is decided on the state just before it, as add()
        // does, not on the state at the batch's start: so the image does not depend on where buffers and batches
        // begin (a pipeline's buffers are cut where a projector found the pool dry). A caller that says no segment
        // can meet an opaque pixel (`mayMeetOpaque` false: image bands, whose buffers end at fixed points) is not
        // tested.
        Hot* const hot = hot_.data();
        auto merge = [&](std::size_t i, auto testOpaque) {
            const RaySegment& g = batch[i];
            Hot& h = hot[g.pixel];
            if (std::bit_cast<std::uint32_t>(h.out1) == std::bit_cast<std::uint32_t>(g.depthIn) &&
                (!testOpaque || g.depthIn < h.opaqueFrom)) [[likely]] {
                continueDeepest(g.pixel, h, g.depthOut, colors[i]);
                return;
            }
            if (testOpaque && g.depthIn >= h.opaqueFrom) {
                ++late;
                return;
            }
            insertIntegrated(g.pixel, g.depthIn, g.depthOut, colors[i]);
        };
        // A band of a large image holds megabytes of per-pixel state: ask for the record a few segments ahead
        // (onera-m6-large's close-up at 1024 x 1024 about 3 % faster, 400 x 400 unchanged); the batch's last
        // ones in a loop of their own, so that the others test nothing for it.
        auto mergeAll = [&](auto testOpaque) {
            const std::size_t ahead = n > kPrefetchAhead ? n - kPrefetchAhead : 0;
            std::size_t i = 0;
            for (; i < ahead; ++i) {
                __builtin_prefetch(&hot[batch[i + kPrefetchAhead].pixel], 1);
                merge(i, testOpaque);
            }
            for (; i < n; ++i) merge(i, testOpaque);
        };
        if (mayMeetOpaque)
            mergeAll(std::true_type{});
        else
            mergeAll(std::false_type{});
        counters.segments += n - late;
        counters.terminated += late;
        counters.mergedOnArrival += n - late - (slowArrivals_ - slowBefore);
    }
}

void IntervalMerger::setSurfaceDepth(std::uint32_t pixel, float depth) {
    if (!hasSurfaces_) {
        surfaceDepth_.assign(hot_.size(), std::numeric_limits<float>::infinity());
        hasSurfaces_ = true;
    }
    surfaceDepth_[pixel] = depth;
    Hot& h = hot_[pixel];
    if (depth < h.opaqueFrom) {
        h.opaqueFrom = depth;
        anyOpaque_ = true;
        if (published_) {
            published_[pixel].store(depth, std::memory_order_relaxed);
            publishedAny_->store(true, std::memory_order_relaxed);
        }
    }
}

const RaySegment* IntervalMerger::keepInFront(const RaySegment* batch, std::size_t& n, RaySegment* kept) const {
    // Usually nothing in a batch reaches a surface: one comparison a segment finds that out without a copy (a
    // segment ending at or before its pixel's opaque depth lies wholly in front of it and of the surface).
    const Hot* const hot = hot_.data();
    std::size_t first = 0;
    while (first < n && batch[first].depthOut <= hot[batch[first].pixel].opaqueFrom) ++first;
    if (first == n) return batch;
    std::copy(batch, batch + first, kept);
    std::size_t k = first;
    for (std::size_t i = first; i < n; ++i) {
        if (behindOpaque(batch[i].pixel, batch[i].depthIn)) continue;
        kept[k] = batch[i];
        clipToSurface(kept[k]);
        ++k;
    }
    n = k;
    return kept;
}

std::int32_t IntervalMerger::allocate() {
    ++counters.listNodes;
    if (freeList_ >= 0) {
        const std::int32_t n = freeList_;
        freeList_ = nodes_[n].next;
        return n;
    }
    if (used_ == nodes_.size()) nodes_.resize(nodes_.empty() ? 4096 : nodes_.size() * 2);
    return static_cast<std::int32_t>(used_++);
}

void IntervalMerger::release(std::int32_t n) {
    --counters.listNodes;
    nodes_[n].next = freeList_;
    freeList_ = n;
}

void IntervalMerger::pushListTail(Cold& p, float depthIn, float depthOut, const Rgba& c) {
    const std::int32_t n = allocate();
    Node& node = nodes_[n];
    node.depthIn = depthIn;
    node.depthOut = depthOut;
    node.color = c;
    node.prev = p.tail;
    node.next = -1;
    if (p.tail >= 0)
        nodes_[p.tail].next = n;
    else
        p.head = n;
    p.tail = n;
}

std::int32_t IntervalMerger::unlinkTail(Cold& p) {
    const std::int32_t n = p.tail;
    p.tail = nodes_[n].prev;
    if (p.tail >= 0)
        nodes_[p.tail].next = -1;
    else
        p.head = -1;
    return n;
}

void IntervalMerger::refillSlot0(Hot& h, Cold& p) {
    if (p.tail < 0) {
        p.in0 = kEmptyIn;
        h.out0 = kEmptyOut;
        return;
    }
    const std::int32_t n = unlinkTail(p);
    p.in0 = nodes_[n].depthIn;
    h.out0 = nodes_[n].depthOut;
    p.color0 = nodes_[n].color;
    release(n);
}

void IntervalMerger::absorbSlot0(std::uint32_t pixel) {
    Hot& h = hot_[pixel];
    Cold& p = cold_[pixel];
    h.color1 = over(p.color0, h.color1);
    h.in1 = p.in0;
    --counters.liveIntervals;
    refillSlot0(h, p);
}

void IntervalMerger::noteCumulativeOpacity(std::uint32_t pixel) {
    if (opaqueAlpha_ > 1) return;  // no early ray termination
    Hot& h = hot_[pixel];
    const Cold& p = cold_[pixel];
    float transmittance = 1;
    const float limit = 1 - opaqueAlpha_;
    auto reaches = [&](float alpha, float out) {
        transmittance *= 1 - alpha;
        if (transmittance > limit) return false;
        noteOpacity(h, 1.0f, out);
        return true;
    };
    for (std::int32_t n = p.head; n >= 0; n = nodes_[n].next)
        if (nodes_[n].depthOut >= h.opaqueFrom || reaches(nodes_[n].color.a, nodes_[n].depthOut)) return;
    if (!empty(p.in0, h.out0) && (h.out0 >= h.opaqueFrom || reaches(p.color0.a, h.out0))) return;
    if (!empty(h.in1, h.out1) && h.out1 < h.opaqueFrom) reaches(h.color1.a, h.out1);
}

void IntervalMerger::addSlow(std::uint32_t pixel, float depthIn, float depthOut, const Rgba& c) {
    ++slowArrivals_;
    addSlowCases(pixel, depthIn, depthOut, c);
    if (c.a >= kCumulativeCheckAlpha || hot_[pixel].color1.a >= kCumulativeCheckAlpha) noteCumulativeOpacity(pixel);
}

void IntervalMerger::addSlowCases(std::uint32_t pixel, float depthIn, float depthOut, const Rgba& c) {
    Hot& h = hot_[pixel];
    Cold& p = cold_[pixel];
    noteOpacity(h, c.a, depthOut);  // a single segment may be opaque on its own
    if (empty(h.in1, h.out1)) {  // the pixel's first interval
        h.in1 = depthIn;
        h.out1 = depthOut;
        h.color1 = c;
        gained();
        return;
    }
    if (depthIn > h.out1) {
        // Behind the deepest interval, with a gap: everything moves one place to the front.
        if (!empty(p.in0, h.out0)) pushListTail(p, p.in0, h.out0, p.color0);
        p.in0 = h.in1;
        h.out0 = h.out1;
        p.color0 = h.color1;
        h.in1 = depthIn;
        h.out1 = depthOut;
        h.color1 = c;
        gained();
        return;
    }
    // (Ending exactly where the deepest interval begins is addIntegrated's second case.)
    if (depthOut > h.in1) ++counters.overlaps;  // overlapping cells: kept in order of entry depth
    // In front of the deepest interval, not touching it: the same game one place further front.
    if (empty(p.in0, h.out0)) {
        p.in0 = depthIn;
        h.out0 = depthOut;
        p.color0 = c;
        gained();
        return;
    }
    // (Continuing slot 0, h.out0 == depthIn, is addIntegrated's third case.)
    if (depthIn > h.out0) {  // between slot 0 and slot 1, touching neither
        pushListTail(p, p.in0, h.out0, p.color0);
        p.in0 = depthIn;
        h.out0 = depthOut;
        p.color0 = c;
        gained();
        return;
    }
    if (depthOut == p.in0) {
        p.color0 = over(c, p.color0);
        p.in0 = depthIn;
        ++counters.mergedOnArrival;
        if (p.tail >= 0 && nodes_[p.tail].depthOut == depthIn) {
            const std::int32_t n = unlinkTail(p);
            p.color0 = over(nodes_[n].color, p.color0);
            p.in0 = nodes_[n].depthIn;
            release(n);
            --counters.liveIntervals;
        }
        noteOpacity(h, p.color0.a, h.out0);
        return;
    }
    if (depthOut > p.in0) ++counters.overlaps;
    insertInList(p, depthIn, depthOut, c);
}

void IntervalMerger::insertInList(Cold& p, float depthIn, float depthOut, const Rgba& c) {
    // In front of slot 0: among the listed intervals, the last one beginning at or before the segment. On the wing
    // close-up over half of the searches in lists of two or more end at the front interval, where a search from
    // the back walks the whole list (a node a cache miss), so the front is asked first.
    std::int32_t before;
    const std::int32_t second = p.head < 0 ? -1 : nodes_[p.head].next;
    if (second >= 0 && nodes_[second].depthIn > depthIn) {
        before = nodes_[p.head].depthIn > depthIn ? -1 : p.head;
    } else {
        before = p.tail;
        while (before >= 0 && nodes_[before].depthIn > depthIn) before = nodes_[before].prev;
    }
    const std::int32_t after = before >= 0 ? nodes_[before].next : p.head;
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
            p.tail = before;
        release(after);
        --counters.liveIntervals;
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
    gained();
    Node& node = nodes_[n];
    node.depthIn = depthIn;
    node.depthOut = depthOut;
    node.color = c;
    node.prev = before;
    node.next = after;
    if (before >= 0)
        nodes_[before].next = n;
    else
        p.head = n;
    if (after >= 0)
        nodes_[after].prev = n;
    else
        p.tail = n;
}

Rgba IntervalMerger::composite(std::uint32_t pixel) const {
    const Hot& h = hot_[pixel];
    const Cold& p = cold_[pixel];
    Rgba acc;
    for (std::int32_t n = p.head; n >= 0; n = nodes_[n].next) acc = over(acc, nodes_[n].color);
    if (!empty(p.in0, h.out0)) acc = over(acc, p.color0);
    if (!empty(h.in1, h.out1)) acc = over(acc, h.color1);
    return acc;
}

std::size_t IntervalMerger::intervalCount(std::uint32_t pixel) const {
    const Hot& h = hot_[pixel];
    const Cold& p = cold_[pixel];
    std::size_t k = 0;
    if (!empty(p.in0, h.out0)) ++k;
    if (!empty(h.in1, h.out1)) ++k;
    for (std::int32_t n = p.head; n >= 0; n = nodes_[n].next) ++k;
    return k;
}

} // namespace ugvr
