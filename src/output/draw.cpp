// Pixel operations for the annotations (draw.h).
#include "output/draw.h"

#include <cmath>

namespace ugvr::draw {
namespace {
unsigned char toByte(double v) { return static_cast<unsigned char>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }
} // namespace

Rect unite(const Rect& a, const Rect& b) {
    if (a.empty()) return b;
    if (b.empty()) return a;
    return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

long long overlapArea(const Rect& a, const Rect& b) {
    const long long w = std::min(a.x1, b.x1) - std::max(a.x0, b.x0);
    const long long h = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
    return w > 0 && h > 0 ? w * h : 0;
}

void blend(Image8& image, int x, int y, const Color& color, double coverage) {
    if (x < 0 || y < 0 || x >= image.width || y >= image.height || !(coverage > 0)) return;
    coverage = std::min(coverage, 1.0);
    unsigned char* p = image.pixel(x, y);
    if (image.channels == 4) {
        // "over" on un-premultiplied colour: A' = c + A (1 - c), C' = (c C_text + A (1 - c) C) / A'.
        const double a = p[3] / 255.0;
        const double outA = coverage + a * (1 - coverage);
        for (int k = 0; k < 3; ++k) p[k] = toByte((coverage * color[k] + a * (1 - coverage) * (p[k] / 255.0)) / outA);
        p[3] = toByte(outA);
        return;
    }
    for (int k = 0; k < 3; ++k) p[k] = toByte(coverage * color[k] + (1 - coverage) * (p[k] / 255.0));
}

void fill(Image8& image, const Rect& r, const Color& color) {
    const int x0 = std::max(r.x0, 0), x1 = std::min(r.x1, image.width);
    const int y0 = std::max(r.y0, 0), y1 = std::min(r.y1, image.height);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            unsigned char* p = image.pixel(x, y);
            for (int k = 0; k < 3; ++k) p[k] = toByte(color[k]);
            if (image.channels == 4) p[3] = 255;
        }
}

void outline(Image8& image, const Rect& r, int t, const Color& color) {
    fill(image, {r.x0 - t, r.y0 - t, r.x1 + t, r.y0}, color);
    fill(image, {r.x0 - t, r.y1, r.x1 + t, r.y1 + t}, color);
    fill(image, {r.x0 - t, r.y0, r.x0, r.y1}, color);
    fill(image, {r.x1, r.y0, r.x1 + t, r.y1}, color);
}

// Coverage from the distance of each pixel centre to the segment: 1 within half the width, falling to 0 over
// one pixel beyond.
void line(Image8& image, double xa, double ya, double xb, double yb, double width, const Color& color) {
    const double half = width / 2;
    const int x0 = static_cast<int>(std::floor(std::min(xa, xb) - half - 1)), x1 = static_cast<int>(std::ceil(std::max(xa, xb) + half + 1));
    const int y0 = static_cast<int>(std::floor(std::min(ya, yb) - half - 1)), y1 = static_cast<int>(std::ceil(std::max(ya, yb) + half + 1));
    const double dx = xb - xa, dy = yb - ya, len2 = dx * dx + dy * dy;
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            const double px = x + 0.5 - xa, py = y + 0.5 - ya;
            const double t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
            const double d = std::hypot(px - t * dx, py - t * dy);
            blend(image, x, y, color, std::clamp(half + 0.5 - d, 0.0, 1.0));
        }
}

Color contrastingColor(const Color& background) {
    const double luminance = 0.2126 * background[0] + 0.7152 * background[1] + 0.0722 * background[2];
    return luminance > 0.45 ? Color{0, 0, 0} : Color{1, 1, 1};
}

} // namespace ugvr::draw
