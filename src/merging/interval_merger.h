#pragma once
// A merger's per-pixel state (paper 3.3, "merge segments early"): for each pixel it owns, disjoint depth
// intervals sorted by depth, each already composited (premultiplied colour, opacity). A new segment is
// integrated and joined to the intervals it touches (bit-identical depths, see the projector), so contiguous
// runs collapse into one interval as they arrive and memory follows the live intervals, not the segments.
//
// Layout: segments mostly arrive front to back, and when not, usually one step out of order (the ray's next
// tetrahedron but one arrives before the next). So each pixel keeps its two deepest intervals inline; only
// intervals in front of those go to a doubly linked list in a node pool. The merger is bound by memory
// access to this per-pixel state, so what the common cases need lives in one dense 32-byte record per pixel
// (the deepest interval's depths and colour and the exit depth of the one in front of it: a segment that
// continues the deepest interval, or ends where it begins, touches only that), the rest in a second array
// touched on the slower paths. On ONERA M6's close-up (blocks in visibility order) 72 % of the segments take
// those two cases; another 13 % continue the interval in front while a gap behind it is still open (blocks'
// jagged boundaries), which is the third inline case, touching the second array's colour.
// Single-threaded by design: one merger owns each image area; the runtime serialises access.
#include <atomic>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "ugvr/image.h"
#include "merging/integrate.h"
#include "projection/ray_segment.h"
#include "ugvr/transfer_function.h"

namespace ugvr {

struct MergerCounters {
    std::uint64_t segments = 0;
    std::uint64_t mergedOnArrival = 0;    // segments that joined an existing interval at once
    std::uint64_t overlaps = 0;           // segments overlapping an interval (overlapping cells in the mesh)
    std::uint64_t liveIntervals = 0;      // intervals now, inline or in the list
    std::uint64_t peakLiveIntervals = 0;
    std::uint64_t listNodes = 0;          // of which in the overflow list
    std::uint64_t terminated = 0;         // segments dropped behind an opaque interval (early ray termination)
};

// Early ray termination: an interval whose opacity reaches this leaves a transmittance below 1/1024 to everything
// behind it, whatever else arrives in front later (more in front only attenuates more). So all that lies behind
// it can change the pixel by less than 1/1024 in any channel, and is dropped unseen.
inline constexpr float kOpaqueAlpha = 1.0f - 1.0f / 1024.0f;

class IntervalMerger {
public:
    // `pixels`: number of local pixel slots this merger owns (segments carry local indices). With
    // `earlyTermination`, segments behind an opaque interval (kOpaqueAlpha) are dropped.
    void beginFrame(std::size_t pixels, const TransferFunction* tf, bool earlyTermination = false);

    void add(RaySegment segment) {
        if (behindOpaque(segment.pixel, segment.depthIn)) {
            ++counters.terminated;
            return;
        }
        if (hasSurfaces_) clipToSurface(segment);
        const float length = segment.depthOut - segment.depthIn;
        const Rgba c = integrateSegment(*tf_, segment.scalarIn, segment.scalarOut, length, pieceHint_);
        addIntegrated(segment.pixel, segment.depthIn, segment.depthOut, c);
    }
    // A buffer's segments: integrated in batches (integrateSegments), then merged one by one.
    // `mayMeetOpaque` false: the caller knows that no segment lies in a pixel that was opaque when it was made
    // (image bands: OcclusionHint), so none is tested against opaque depths.
    void addBuffer(const RaySegment* segments, std::size_t count, bool mayMeetOpaque = true);

    // Inserts an already integrated interval.
    void addIntegrated(std::uint32_t pixel, float depthIn, float depthOut, const Rgba& c) {
        ++counters.segments;
        const std::uint64_t slowBefore = slowArrivals_;
        insertIntegrated(pixel, depthIn, depthOut, c);
        counters.mergedOnArrival += slowArrivals_ == slowBefore;
    }

    // Front-to-back composite of one local pixel's intervals.
    [[nodiscard]] Rgba composite(std::uint32_t pixel) const;
    [[nodiscard]] std::size_t intervalCount(std::uint32_t pixel) const;

    // Early ray termination: whether anything at or beyond `depth` along the pixel's ray lies behind an opaque
    // interval (always false without earlyTermination or before any interval became opaque).
    [[nodiscard]] bool behindOpaque(std::uint32_t pixel, float depth) const {
        return anyOpaque_ && depth >= hot_[pixel].opaqueFrom;
    }
    // Opaque surfaces (after beginFrame, and after publishOpacity if asked for): nothing at or beyond `depth` along
    // the local pixel's ray is seen, so segments from there on are dropped and one that reaches past it is cut
    // there (its scalar interpolated linearly, as the model's scalar is along a segment). Early ray termination
    // or not, and published like an opaque interval, so that what lies behind the surface is not even projected.
    void setSurfaceDepth(std::uint32_t pixel, float depth);

    // Whether some pixel has an opaque interval this frame (behindOpaque can be true).
    [[nodiscard]] bool anyOpaque() const { return anyOpaque_; }
    // Whether the volume itself made some pixel opaque (not only a surface set by setSurfaceDepth).
    [[nodiscard]] bool anyVolumeOpaque() const { return volumeOpaque_; }

    // Early ray termination seen from other threads: from now until the next beginFrame, every pixel's
    // opaqueFrom is also stored (relaxed) into depths[pixel] when it moves nearer, and `any` set, so that
    // projector threads can skip what lies behind (the runtime's RoutingSink). The caller sets them to +inf and
    // false first.
    void publishOpacity(std::atomic<float>* depths, std::atomic<bool>* any) {
        published_ = depths;
        publishedAny_ = any;
    }

    MergerCounters counters;

private:
    // Slot 1 is the deepest interval (in Hot), slot 0 the one in front of it (its exit depth in Hot, the rest in
    // Cold), the list holds the rest (in front of slot 0). An empty slot has in = +inf, out = -inf, which no
    // depth can touch. Slot 0 is empty only when the list is, and slot 1 only when slot 0 is.
    struct Hot {
        float in1, out1, out0;
        float opaqueFrom;  // the exit depth of the nearest interval known to be opaque, +inf while none is
        Rgba color1;
    };
    struct Cold {
        float in0;
        Rgba color0;
        std::int32_t head, tail;
    };
    struct Node {
        float depthIn, depthOut;
        Rgba color;
        std::int32_t prev, next;
    };
    static_assert(sizeof(Hot) == 32 && sizeof(Cold) == 28 && sizeof(Node) == 32);

    // addIntegrated without the counts (addBuffer counts a batch at once): what did not join an interval in one of
    // the inline cases went through addSlow, which counts itself in slowArrivals_ (and its own merges), so the
    // inline cases count nothing: a count per segment, even summed in a local, was spilled to the stack under
    // this loop's register pressure, an increment through memory a segment.
    void insertIntegrated(std::uint32_t pixel, float depthIn, float depthOut, const Rgba& c) {
        Hot& h = hot_[pixel];
        if (h.out1 == depthIn) {  // the common case: the segment continues the deepest interval
            continueDeepest(pixel, h, depthOut, c);
            return;
        }
        if (h.in1 == depthOut) {  // it ends where the deepest interval begins (arrived one step early)
            h.color1 = over(c, h.color1);
            h.in1 = depthIn;
            if (h.out0 == depthIn) absorbSlot0(pixel);  // and closes the gap to the interval in front
            if (h.color1.a >= kCumulativeCheckAlpha) checkOpacity(pixel, h);
            return;
        }
        if (h.out0 == depthIn) {  // it continues the interval in front (a gap behind it still open)
            if (depthOut > h.in1) ++counters.overlaps;  // overlapping cells, as addSlow counts them
            Cold& p = cold_[pixel];
            p.color0 = over(p.color0, c);
            h.out0 = depthOut;
            noteOpacity(h, p.color0.a, h.out0);
            if (p.color0.a >= kCumulativeCheckAlpha || h.color1.a >= kCumulativeCheckAlpha) noteCumulativeOpacity(pixel);
            return;
        }
        addSlow(pixel, depthIn, depthOut, c);
    }
    // The first case's work (addBuffer's loop spells its test out): the segment joins the deepest interval.
    void continueDeepest(std::uint32_t pixel, Hot& h, float depthOut, const Rgba& c) {
        h.color1 = over(h.color1, c);
        h.out1 = depthOut;
        if (h.color1.a >= kCumulativeCheckAlpha) [[unlikely]]
            checkOpacity(pixel, h);
    }
    // The deepest interval's opacity reached kCumulativeCheckAlpha, below kOpaqueAlpha, so that the common,
    // translucent case tests one number: early ray termination's opaque test, and the cumulative one.
    void checkOpacity(std::uint32_t pixel, Hot& h) {
        noteOpacity(h, h.color1.a, h.out1);
        if (h.color1.a >= kCumulativeCheckAlpha && h.out0 != kEmptyOut) noteCumulativeOpacity(pixel);
    }
    void absorbSlot0(std::uint32_t pixel);  // slot 1 now begins where slot 0 ends: join them
    void addSlow(std::uint32_t pixel, float depthIn, float depthOut, const Rgba& c);
    void addSlowCases(std::uint32_t pixel, float depthIn, float depthOut, const Rgba& c);
    void insertInList(Cold& p, float depthIn, float depthOut, const Rgba& c);
    void pushListTail(Cold& p, float depthIn, float depthOut, const Rgba& c);
    void refillSlot0(Hot& h, Cold& p);  // slot 0 emptied: take the list's last interval, if any
    std::int32_t unlinkTail(Cold& p);   // takes the list's last node off the list (read it, then release it)
    std::int32_t allocate();
    void release(std::int32_t n);
    // The stronger test: the first depth at which the intervals from the front, composited, reach the limit
    // (more in front only attenuates more, so what lies behind stays hidden whatever arrives later). Asked
    // where an interval behind a gap has gained opacity, and after the slow paths; a walk over the pixel's
    // intervals, so only once some interval is dense enough to matter (kCumulativeCheckAlpha).
    void noteCumulativeOpacity(std::uint32_t pixel);
    static constexpr float kCumulativeCheckAlpha = 0.5f;
    static_assert(kCumulativeCheckAlpha <= kOpaqueAlpha, "checkOpacity is asked only from kCumulativeCheckAlpha on");
    // An empty slot's depths: in = +inf, out = -inf, which no depth can touch.
    static constexpr float kEmptyIn = std::numeric_limits<float>::infinity();
    static constexpr float kEmptyOut = -std::numeric_limits<float>::infinity();
    // An interval ending at `out` has reached opacity `alpha`.
    void noteOpacity(Hot& h, float alpha, float out) {
        if (alpha >= opaqueAlpha_ && out < h.opaqueFrom) {
            h.opaqueFrom = out;
            anyOpaque_ = true;
            volumeOpaque_ = true;
            if (published_) {
                published_[&h - hot_.data()].store(out, std::memory_order_relaxed);
                publishedAny_->store(true, std::memory_order_relaxed);
            }
        }
    }
    // A segment in front of the pixel's opaque depth (behindOpaque is false) ends before its surface but where it
    // reaches past that depth, which is never farther than the surface: the common case reads nothing more.
    void clipToSurface(RaySegment& g) const {
        if (!(g.depthOut > hot_[g.pixel].opaqueFrom)) [[likely]]
            return;
        const float bound = surfaceDepth_[g.pixel];
        if (g.depthOut > bound) {
            g.scalarOut = g.scalarIn + (g.scalarOut - g.scalarIn) * ((bound - g.depthIn) / (g.depthOut - g.depthIn));
            g.depthOut = bound;
        }
    }
    // addBuffer's filter with surfaces: drops what lies behind, cuts what reaches past (into `kept`, `n` updated);
    // returns the segments to merge, `batch` itself when none needed either.
    const RaySegment* keepInFront(const RaySegment* batch, std::size_t& n, RaySegment* kept) const;
    void gained() {
        if (++counters.liveIntervals > counters.peakLiveIntervals) counters.peakLiveIntervals = counters.liveIntervals;
    }

    const TransferFunction* tf_ = nullptr;
    std::optional<IntegrationTables> tables_;  // tf_'s, for addBuffer
    int pieceHint_ = 0;  // the last segment's transfer-function piece (see integrateSegment)
    float opaqueAlpha_ = 2;  // kOpaqueAlpha with early ray termination, else beyond reach
    bool anyOpaque_ = false;
    bool hasSurfaces_ = false;
    bool volumeOpaque_ = false;  // anyVolumeOpaque
    std::vector<float> surfaceDepth_;  // per pixel, +inf where no surface (setSurfaceDepth)
    std::uint64_t slowArrivals_ = 0;  // segments that went through addSlow (all frames): see insertIntegrated
    std::vector<Hot> hot_;
    std::vector<Cold> cold_;
    std::vector<Node> nodes_;  // grows to the peak of listed intervals once, then is reused frame after frame
    std::int32_t freeList_ = -1;
    std::size_t used_ = 0;
    std::atomic<float>* published_ = nullptr;  // publishOpacity
    std::atomic<bool>* publishedAny_ = nullptr;
};

} // namespace ugvr
