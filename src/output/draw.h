#pragma once
// Pixel operations on a finished 8-bit frame for the annotations: opaque rectangles and coverage-weighted
// blending. Colours in 0..1. In an RGBA frame whatever is drawn is composited over the pixel ("over"), so that
// fully covered pixels become opaque (A = 1).
#include <algorithm>
#include <array>

#include "ugvr/image.h"

namespace ugvr::draw {

using Color = std::array<double, 3>;

// A pixel rectangle, half-open: columns x0..x1-1, rows y0..y1-1.
struct Rect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    [[nodiscard]] int width() const { return x1 - x0; }
    [[nodiscard]] int height() const { return y1 - y0; }
    [[nodiscard]] bool empty() const { return x1 <= x0 || y1 <= y0; }
    [[nodiscard]] bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
    [[nodiscard]] Rect grown(int by) const { return {x0 - by, y0 - by, x1 + by, y1 + by}; }
    [[nodiscard]] Rect translated(int dx, int dy) const { return {x0 + dx, y0 + dy, x1 + dx, y1 + dy}; }
};
Rect unite(const Rect& a, const Rect& b);  // the smallest rectangle holding both (an empty one is ignored)
long long overlapArea(const Rect& a, const Rect& b);

// Blends `color` into pixel (x, y) with weight `coverage` in 0..1; outside the frame: nothing.
void blend(Image8& image, int x, int y, const Color& color, double coverage);
// Fills the rectangle (clipped to the frame) with an opaque colour.
void fill(Image8& image, const Rect& r, const Color& color);
// A frame `thickness` pixels wide drawn around the outside of `r`.
void outline(Image8& image, const Rect& r, int thickness, const Color& color);
// An antialiased line of the given width between two points in pixel coordinates (pixel centres at +0.5).
void line(Image8& image, double xa, double ya, double xb, double yb, double width, const Color& color);

// Black or white, whichever stands out more against `background` (by its relative luminance).
Color contrastingColor(const Color& background);

} // namespace ugvr::draw
