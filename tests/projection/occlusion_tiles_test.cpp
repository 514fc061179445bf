// The surfaces' occlusion tiles against the plain per-pixel answers they stand for: for every window of a band
// whose surface depths mix covered and open pixels, whole and partial tiles, hide() is true exactly when every
// pixel of the window has a surface at or before the depth, and anyAtOrBefore() is true whenever one has (exactly
// then in small windows; in large ones it may be true for a surface in a tile the window only partly covers).
#include <algorithm>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "projection/occlusion_tiles.h"

namespace ugvr {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

struct Band {
    int width, height, row0, row1;
    std::vector<float> depth;  // the whole image's, +inf where no surface
};

// Surfaces over a disc and a covered rectangle (whole tiles and ragged edges), depths from 1 to 3; the band's hits
// bounded as SurfaceRaster::renderRows reports them.
Band makeBand(int width, int height, int row0, int row1) {
    Band b{width, height, row0, row1, std::vector<float>(static_cast<std::size_t>(width) * height, kInf)};
    for (int r = 0; r < height; ++r)
        for (int c = 0; c < width; ++c) {
            const double dx = c - 0.6 * width, dy = r - 0.5 * height;
            const bool disc = dx * dx + dy * dy < 0.09 * width * width, rect = c >= 3 && c < 21 && r >= 5 && r < 29;
            if (disc || rect) b.depth[static_cast<std::size_t>(r) * width + c] = 1.0f + 2.0f * float(c + r) / float(width + height);
        }
    return b;
}

void hitBounds(const Band& b, int& r0, int& r1, int& c0, int& c1) {
    r0 = b.height, r1 = -1, c0 = b.width, c1 = -1;
    for (int r = b.row0; r <= b.row1; ++r)
        for (int c = 0; c < b.width; ++c)
            if (b.depth[static_cast<std::size_t>(r) * b.width + c] < kInf)
                r0 = std::min(r0, r), r1 = std::max(r1, r), c0 = std::min(c0, c), c1 = std::max(c1, c);
}

TEST(OcclusionTiles, AgreeWithEveryPixelOfTheWindow) {
    for (const auto& [row0, row1] : {std::pair{0, 49}, std::pair{3, 40}, std::pair{17, 23}, std::pair{50, 69}}) {
        const Band b = makeBand(70, 70, row0, row1);
        int hr0, hr1, hc0, hc1;
        hitBounds(b, hr0, hr1, hc0, hc1);
        OcclusionTiles tiles;
        tiles.build(row0, row1, b.width, b.depth.data(), hr0, hr1, hc0, hc1);
        std::mt19937 rng(7 + row0);
        int hidden = 0, shown = 0, met = 0;
        for (int k = 0; k < 20000; ++k) {
            int r0 = std::uniform_int_distribution<int>(row0, row1)(rng), c0 = std::uniform_int_distribution<int>(0, b.width - 1)(rng);
            const int span = k % 3 == 0 ? 40 : 5;
            const int r1 = std::min(row1, r0 + std::uniform_int_distribution<int>(0, span)(rng));
            const int c1 = std::min(b.width - 1, c0 + std::uniform_int_distribution<int>(0, span)(rng));
            const float depth = std::uniform_real_distribution<float>(0.5f, 3.5f)(rng);
            bool all = true, any = false;
            for (int r = r0; r <= r1; ++r)
                for (int c = c0; c <= c1; ++c) {
                    const float d = b.depth[static_cast<std::size_t>(r) * b.width + c];
                    all = all && d <= depth;
                    any = any || d <= depth;
                }
            ASSERT_EQ(tiles.hide(r0, r1, c0, c1, depth), all) << "rows " << r0 << ".." << r1 << " cols " << c0 << ".." << c1;
            // Never false where a pixel's surface is at or before the depth; exact in small windows (pixel by pixel).
            const bool small = (r1 - r0 + 1) * (c1 - c0 + 1) <= 16;
            if (any || small) {
                ASSERT_EQ(tiles.anyAtOrBefore(r0, r1, c0, c1, depth), any) << "rows " << r0 << ".." << r1 << " cols " << c0 << ".." << c1;
            }
            hidden += all, shown += !all, met += any;
        }
        if (hr0 <= hr1) {  // both answers seen, over large windows too
            EXPECT_GT(hidden, 100);
            EXPECT_GT(met, hidden);
        }
        EXPECT_GT(shown, 100);
    }
}

TEST(OcclusionTiles, ABandWithoutSurfacesHidesNothing) {
    const Band b{40, 16, 0, 15, std::vector<float>(40 * 16, kInf)};
    OcclusionTiles tiles;
    tiles.build(0, 15, 40, b.depth.data(), 16, -1, 40, -1);
    EXPECT_FALSE(tiles.hide(0, 15, 0, 39, 1e30f));
    EXPECT_FALSE(tiles.anyAtOrBefore(0, 15, 0, 39, 1e30));
}

} // namespace
} // namespace ugvr
