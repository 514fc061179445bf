#include "projection/occlusion_tiles.h"

#include <algorithm>

namespace ugvr {

void OcclusionTiles::build(int row0, int row1, int width, const float* depth, int hitRow0, int hitRow1, int hitCol0,
                           int hitCol1) {
    row0_ = row0, width_ = width, depth_ = depth;
    tileCols_ = (width + kSize - 1) >> kShift;
    const std::size_t tiles = static_cast<std::size_t>(tileCols_) * static_cast<std::size_t>(((row1 - row0) >> kShift) + 1);
    nearest_.assign(tiles, kNone);
    farthest_.assign(tiles, kNone);
    hitRow0 = std::max(hitRow0, row0), hitRow1 = std::min(hitRow1, row1);
    if (hitRow0 > hitRow1 || hitCol0 > hitCol1) return;
    // Whole tiles around the hits, so that a tile's farthest depth has seen all of its pixels (+inf where none).
    const int r0 = row0 + (((hitRow0 - row0) >> kShift) << kShift);
    const int r1 = std::min(row1, row0 + ((((hitRow1 - row0) >> kShift) + 1) << kShift) - 1);
    const int c0 = (hitCol0 >> kShift) << kShift, c1 = std::min(width - 1, (((hitCol1 >> kShift) + 1) << kShift) - 1);
    for (int tr = (r0 - row0) >> kShift; tr <= (r1 - row0) >> kShift; ++tr)
        for (int tc = c0 >> kShift; tc <= c1 >> kShift; ++tc) farthest_[static_cast<std::size_t>(tr) * tileCols_ + tc] = -kNone;
    for (int row = r0; row <= r1; ++row) {
        const float* line = depth + static_cast<std::size_t>(row) * width;
        const std::size_t tileRow = static_cast<std::size_t>((row - row0) >> kShift) * tileCols_;
        for (int col = c0; col <= c1; ++col) {
            const std::size_t t = tileRow + static_cast<std::size_t>(col >> kShift);
            nearest_[t] = std::min(nearest_[t], line[col]);
            farthest_[t] = std::max(farthest_[t], line[col]);
        }
    }
}

namespace {
// A window this small (most tetrahedra's boxes) is tested pixel by pixel: fewer reads than its tiles' set-up.
constexpr int kFewPixels = 16;
bool few(int r0, int r1, int c0, int c1) { return (r1 - r0 + 1) * (c1 - c0 + 1) <= kFewPixels; }
} // namespace

bool OcclusionTiles::anyAtOrBefore(int r0, int r1, int c0, int c1, double depth) const {
    if (few(r0, r1, c0, c1)) {
        for (int row = r0; row <= r1; ++row) {
            const float* line = depth_ + static_cast<std::size_t>(row) * width_;
            for (int col = c0; col <= c1; ++col)
                if (!(depth < line[col])) return true;
        }
        return false;
    }
    for (int tr = (r0 - row0_) >> kShift; tr <= (r1 - row0_) >> kShift; ++tr)
        for (int tc = c0 >> kShift; tc <= c1 >> kShift; ++tc)
            if (!(depth < nearest_[static_cast<std::size_t>(tr) * tileCols_ + tc])) return true;
    return false;
}

bool OcclusionTiles::hide(int r0, int r1, int c0, int c1, float depth) const {
    if (few(r0, r1, c0, c1)) return allAtOrBefore(r0, r1, c0, c1, depth);
    for (int tr = (r0 - row0_) >> kShift; tr <= (r1 - row0_) >> kShift; ++tr)
        for (int tc = c0 >> kShift; tc <= c1 >> kShift; ++tc) {
            if (farthest_[static_cast<std::size_t>(tr) * tileCols_ + tc] <= depth) continue;
            // The window's pixels in this tile decide.
            const int tileRow0 = row0_ + (tr << kShift), tileCol0 = tc << kShift;
            if (!allAtOrBefore(std::max(r0, tileRow0), std::min(r1, tileRow0 + kSize - 1), std::max(c0, tileCol0),
                               std::min(c1, tileCol0 + kSize - 1), depth))
                return false;
        }
    return true;
}

bool OcclusionTiles::allAtOrBefore(int r0, int r1, int c0, int c1, float depth) const {
    for (int row = r0; row <= r1; ++row) {
        const float* line = depth_ + static_cast<std::size_t>(row) * width_;
        for (int col = c0; col <= c1; ++col)
            if (!(line[col] <= depth)) return false;
    }
    return true;
}

} // namespace ugvr
