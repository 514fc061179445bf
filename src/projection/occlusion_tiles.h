#pragma once
// Opaque surfaces' depths over an image band in tiles of 8 x 8 pixels, for the projector's occlusion tests
// (OcclusionHint): per tile the nearest surface depth (what a tetrahedron must reach before its segments can meet
// a surface) and the farthest where every pixel of the tile has a surface (behind it, everything is hidden), so
// that a large window is tested on a few tiles instead of every pixel. Where a tile
// decides nothing, and in small windows, the pixels' own surface depths do. Surfaces only: the volume's own
// opacity is the merger's to test.
#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

namespace ugvr {

class OcclusionTiles {
public:
    static constexpr int kShift = 3;  // 8 x 8 pixels
    static constexpr int kSize = 1 << kShift;

    // The band's image rows [row0, row1] of an image `width` wide, whose surface depth per pixel (row * width +
    // column, +inf where no surface) is `depth` (kept, not copied: it must stay unchanged while the tiles are
    // used), with every surface pixel inside rows [hitRow0, hitRow1] and columns [hitCol0, hitCol1].
    void build(int row0, int row1, int width, const float* depth, int hitRow0, int hitRow1, int hitCol0, int hitCol1);
    // The surface depth at a pixel of the band (+inf where none).
    [[nodiscard]] float depthAt(int row, int col) const { return depth_[static_cast<std::size_t>(row) * width_ + col]; }
    // Whether a surface may lie at or before `depth` in rows [r0, r1], columns [c0, c1] (inside the band): never
    // false where one does; exact in a small window, tile by tile (the tiles it meets) in a large one.
    [[nodiscard]] bool anyAtOrBefore(int r0, int r1, int c0, int c1, double depth) const;
    // Whether every pixel of rows [r0, r1], columns [c0, c1] (inside the band) has a surface at or before `depth`:
    // then nothing from `depth` on is seen there (the merger's behindOpaque for the surfaces' depths).
    // Both out of line: the projector's kernel asks them for few tetrahedra (after a test of one pixel inline) and
    // keeps its registers.
    [[nodiscard]] bool hide(int r0, int r1, int c0, int c1, float depth) const;

private:
    [[nodiscard]] bool allAtOrBefore(int r0, int r1, int c0, int c1, float depth) const;  // pixel by pixel

    static constexpr float kNone = std::numeric_limits<float>::infinity();
    int row0_ = 0, width_ = 0, tileCols_ = 0;
    const float* depth_ = nullptr;
    std::vector<float> nearest_, farthest_;
};

} // namespace ugvr
