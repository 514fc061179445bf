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

TEST(IntervalMerger, EarlyTerminationMarksOnlyWhatLiesBehindAnOpaqueInterval) {
    for (bool on : {false, true}) {
        IntervalMerger m;
        m.beginFrame(2, nullptr, on);
        m.addIntegrated(0, 1.0f, 2.0f, Rgba{0.5f, 0.5f, 0.5f, 0.9f});
        EXPECT_FALSE(m.behindOpaque(0, 2.0f)) << "0.9 is not opaque";
        m.addIntegrated(0, 2.0f, 3.0f, Rgba{0.5f, 0.5f, 0.5f, 0.9999f});  // continues it: 1 - 0.1 * 0.0001
        EXPECT_EQ(m.behindOpaque(0, 3.0f), on);
        EXPECT_EQ(m.behindOpaque(0, 7.0f), on);
        EXPECT_FALSE(m.behindOpaque(0, 2.999f)) << "in front of the opaque interval's end";
        EXPECT_FALSE(m.behindOpaque(1, 100.0f)) << "another pixel";
        EXPECT_EQ(m.anyOpaque(), on);
        // What arrives in front is still merged.
        m.addIntegrated(0, 0.5f, 1.0f, Rgba{0.1f, 0.1f, 0.1f, 0.2f});
        EXPECT_EQ(m.intervalCount(0), 1u);
    }
    // A single opaque segment behind a gap, and one in the slot in front of the deepest interval.
    IntervalMerger m;
    m.beginFrame(1, nullptr, true);
    m.addIntegrated(0, 5.0f, 6.0f, Rgba{0.1f, 0.1f, 0.1f, 0.1f});
    m.addIntegrated(0, 1.0f, 2.0f, Rgba{0.1f, 0.1f, 0.1f, 0.1f});
    EXPECT_FALSE(m.behindOpaque(0, 5.5f));
    m.addIntegrated(0, 2.0f, 3.0f, Rgba{0.9f, 0.9f, 0.9f, 0.9995f});  // joins the interval in front: opaque
    EXPECT_TRUE(m.behindOpaque(0, 3.0f));
    EXPECT_FALSE(m.behindOpaque(0, 2.5f));
}

TEST(IntervalMerger, EarlyTerminationCompositesTheIntervalsInFrontAcrossGaps) {
    // No interval is opaque on its own, but together they are: 1 - 0.03^2 = 0.9991 >= kOpaqueAlpha. Whatever
    // lies behind the second one is hidden, whichever arrives first and by whichever path it grows.
    const Rgba dense{0.5f, 0.5f, 0.5f, 0.97f}, half{0.3f, 0.3f, 0.3f, 0.5f}, rest{0.5f, 0.5f, 0.5f, 0.94f};
    auto check = [](const IntervalMerger& m, const char* what) {
        EXPECT_TRUE(m.behindOpaque(0, 4.0f)) << what;
        EXPECT_TRUE(m.behindOpaque(0, 9.0f)) << what;
        EXPECT_FALSE(m.behindOpaque(0, 3.9f)) << what << ": inside the second interval";
        EXPECT_FALSE(m.behindOpaque(0, 2.5f)) << what << ": in the gap";
    };
    for (bool on : {true, false}) {
        IntervalMerger front, back, growDeepest, growFront;
        for (IntervalMerger* m : {&front, &back, &growDeepest, &growFront}) m->beginFrame(1, nullptr, on);
        front.addIntegrated(0, 1.0f, 2.0f, dense);  // the front one first: the second opens a new deepest
        front.addIntegrated(0, 3.0f, 4.0f, dense);
        back.addIntegrated(0, 3.0f, 4.0f, dense);  // the back one first: the second goes in front of it
        back.addIntegrated(0, 1.0f, 2.0f, dense);
        growDeepest.addIntegrated(0, 1.0f, 2.0f, dense);  // the deepest interval reaches 0.97 by continuing
        growDeepest.addIntegrated(0, 3.0f, 3.5f, half);
        EXPECT_FALSE(growDeepest.behindOpaque(0, 4.0f)) << "1 - 0.03 x 0.5 is not opaque";
        growDeepest.addIntegrated(0, 3.5f, 4.0f, rest);
        growFront.addIntegrated(0, 3.0f, 4.0f, dense);  // the interval in front reaches 0.97 by continuing
        growFront.addIntegrated(0, 1.0f, 1.5f, half);
        growFront.addIntegrated(0, 1.5f, 2.0f, rest);
        if (on) {
            check(front, "front first");
            check(back, "back first");
            check(growDeepest, "growing the deepest");
            check(growFront, "growing the one in front");
        } else {
            EXPECT_FALSE(front.behindOpaque(0, 9.0f) || back.behindOpaque(0, 9.0f) ||
                         growDeepest.behindOpaque(0, 9.0f) || growFront.behindOpaque(0, 9.0f))
                << "without early termination";
        }
    }
    // Intervals in the list: three of 0.9 leave 0.001 > 1/1024 (not opaque), a fourth hides what lies behind.
    IntervalMerger m;
    m.beginFrame(1, nullptr, true);
    for (float d : {7.0f, 5.0f, 3.0f}) m.addIntegrated(0, d, d + 1, Rgba{0.4f, 0.4f, 0.4f, 0.9f});  // back to front
    EXPECT_FALSE(m.behindOpaque(0, 9.0f));
    m.addIntegrated(0, 1.0f, 2.0f, Rgba{0.4f, 0.4f, 0.4f, 0.9f});
    EXPECT_EQ(m.intervalCount(0), 4u);
    EXPECT_TRUE(m.behindOpaque(0, 8.0f));
    EXPECT_FALSE(m.behindOpaque(0, 7.5f));
}

TEST(IntervalMerger, EarlyTerminationChangesTheCompositeByLessThanItsBound) {
    // Dense, nearly opaque pieces in every arrival order: dropping what behindOpaque marks (as addBuffer does)
    // must stay within 1/1024 of the composite of everything, in every channel.
    std::mt19937 rng(23);
    const int pixels = 40;
    std::vector<Piece> pieces;
    std::uniform_real_distribution<float> u(0.05f, 0.3f), alpha(0.05f, 0.6f);
    for (int p = 0; p < pixels; ++p) {
        float d = u(rng);
        for (int k = 0; k < 60; ++k) {
            const float d1 = d + u(rng);
            const float a = alpha(rng);
            pieces.push_back({static_cast<std::uint32_t>(p), d, d1, Rgba{a * 0.7f, a * 0.2f, a, a}});
            d = k % 25 == 24 ? d1 + u(rng) : d1;  // gaps now and then
        }
    }
    std::uint64_t dropped = 0;
    for (int trial = 0; trial < 4; ++trial) {
        if (trial == 1) std::reverse(pieces.begin(), pieces.end());
        if (trial >= 2) std::shuffle(pieces.begin(), pieces.end(), rng);
        IntervalMerger m;
        m.beginFrame(pixels, nullptr, true);
        for (const auto& p : pieces)
            if (m.behindOpaque(p.pixel, p.d0))
                ++dropped;
            else
                m.addIntegrated(p.pixel, p.d0, p.d1, p.c);
        for (int p = 0; p < pixels; ++p) {
            const Rgba got = m.composite(p), want = sequential(pieces, p);
            EXPECT_NEAR(got.r, want.r, 1.0 / 1024 + 1e-5) << "trial " << trial << " pixel " << p;
            EXPECT_NEAR(got.g, want.g, 1.0 / 1024 + 1e-5);
            EXPECT_NEAR(got.b, want.b, 1.0 / 1024 + 1e-5);
            EXPECT_NEAR(got.a, want.a, 1.0 / 1024 + 1e-5);
        }
    }
    EXPECT_GT(dropped, pieces.size() / 2) << "arriving front to back, most of each ray lies behind its opaque front";
}

} // namespace
} // namespace ugvr
