// The merger on its own: whatever the arrival order, contiguous segments collapse into one interval per
// contiguous run, and the composite equals compositing the segments in depth order.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "merging/interval_merger.h"

namespace ugvr {
namespace {

struct Piece {
    std::uint32_t pixel;
    float d0, d1;
    Rgba c;
};

// Per pixel: `runs` contiguous runs of `length` segments separated by gaps.
std::vector<Piece> makePieces(int pixels, int runs, int length, std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0.01f, 0.2f);
    std::vector<Piece> out;
    for (int p = 0; p < pixels; ++p) {
        float d = u(rng);
        for (int r = 0; r < runs; ++r) {
            for (int k = 0; k < length; ++k) {
                const float d1 = d + u(rng);
                const float a = u(rng);
                out.push_back({static_cast<std::uint32_t>(p), d, d1, Rgba{a * 0.5f, a * 0.3f, a * 0.9f, a}});
                d = d1;
            }
            d += u(rng);  // a gap: the next run does not touch this one
        }
    }
    return out;
}

Rgba sequential(const std::vector<Piece>& pieces, std::uint32_t pixel) {
    std::vector<Piece> mine;
    for (const auto& p : pieces)
        if (p.pixel == pixel) mine.push_back(p);
    std::sort(mine.begin(), mine.end(), [](const Piece& a, const Piece& b) { return a.d0 < b.d0; });
    Rgba acc;
    for (const auto& p : mine) acc = over(acc, p.c);
    return acc;
}

void checkOrder(const char* name, std::vector<Piece> pieces, int pixels, int runs) {
    IntervalMerger m;
    m.beginFrame(pixels, nullptr);
    for (const auto& p : pieces) m.addIntegrated(p.pixel, p.d0, p.d1, p.c);
    for (int p = 0; p < pixels; ++p) {
        EXPECT_EQ(m.intervalCount(p), static_cast<std::size_t>(runs)) << name << " pixel " << p;
        const Rgba got = m.composite(p), want = sequential(pieces, p);
        EXPECT_NEAR(got.r, want.r, 1e-5) << name;
        EXPECT_NEAR(got.a, want.a, 1e-5) << name;
    }
    EXPECT_EQ(m.counters.overlaps, 0u) << name;
    EXPECT_EQ(m.counters.segments, pieces.size()) << name;
}

TEST(IntervalMerger, AnyArrivalOrderGivesTheDepthOrderComposite) {
    std::mt19937 rng(11);
    const int pixels = 50, runs = 3, length = 12;
    std::vector<Piece> pieces = makePieces(pixels, runs, length, rng);
    checkOrder("front to back", pieces, pixels, runs);
    std::vector<Piece> back = pieces;
    std::reverse(back.begin(), back.end());
    checkOrder("back to front", back, pixels, runs);
    for (int trial = 0; trial < 5; ++trial) {
        std::shuffle(pieces.begin(), pieces.end(), rng);
        checkOrder("shuffled", pieces, pixels, runs);
    }
}

TEST(IntervalMerger, FrontToBackArrivalMergesEverySegmentButTheFirstOfARun) {
    std::mt19937 rng(5);
    const std::vector<Piece> pieces = makePieces(20, 2, 30, rng);
    IntervalMerger m;
    m.beginFrame(20, nullptr);
    for (const auto& p : pieces) m.addIntegrated(p.pixel, p.d0, p.d1, p.c);
    EXPECT_EQ(m.counters.mergedOnArrival, pieces.size() - 20 * 2);
    EXPECT_EQ(m.counters.peakLiveIntervals, 20u * 2);
}

TEST(IntervalMerger, OverlapsAreCountedNotCrashed) {
    IntervalMerger m;
    m.beginFrame(1, nullptr);
    m.addIntegrated(0, 1.0f, 2.0f, Rgba{0.1f, 0.1f, 0.1f, 0.1f});
    m.addIntegrated(0, 1.5f, 2.5f, Rgba{0.1f, 0.1f, 0.1f, 0.1f});
    m.addIntegrated(0, 0.5f, 1.2f, Rgba{0.1f, 0.1f, 0.1f, 0.1f});
    EXPECT_GE(m.counters.overlaps, 1u);
    EXPECT_EQ(m.intervalCount(0), 3u);
    EXPECT_NEAR(m.composite(0).a, 1 - 0.9 * 0.9 * 0.9, 1e-6);
}

} // namespace
} // namespace ugvr
