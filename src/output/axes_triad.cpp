// The axes triad (axes_triad.h).
#include "output/axes_triad.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "output/legend.h"

namespace ugvr {

draw::Rect axesTriadBox(int width, int height) {
    const LegendStyle st = legendStyle(width, height);
    const int side = std::max(40, static_cast<int>(std::lround(0.16 * std::min(width, height))));
    return {st.margin, height - st.margin - side, st.margin + side, height - st.margin};
}

void drawAxesTriad(Image8& image, const View& view, TextRenderer& text) {
    const LegendStyle st = legendStyle(image.width, image.height);
    const draw::Rect box = axesTriadBox(image.width, image.height);
    const double cx = (box.x0 + box.x1) / 2.0, cy = (box.y0 + box.y1) / 2.0;
    // The arrows and their labels fit the box: the label's centre at most half a label in from its edge.
    const double length = box.width() / 2.0 - st.labelPx * 0.9;
    const std::array<Vec3, 3> axes = {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
    const std::array<draw::Color, 3> colors = {draw::Color{0.92, 0.26, 0.24}, draw::Color{0.30, 0.78, 0.30},
                                               draw::Color{0.35, 0.55, 1.0}};
    const char* names[3] = {"X", "Y", "Z"};
    // Farthest first, so that the axis pointing at the eye is drawn over the others.
    std::array<int, 3> order = {0, 1, 2};
    std::sort(order.begin(), order.end(), [&](int a, int b) { return dot(axes[a], view.forward) > dot(axes[b], view.forward); });
    for (int i : order) {
        const double dx = dot(axes[i], view.right), dy = -dot(axes[i], view.up);  // rows grow downwards
        const double tx = cx + length * dx, ty = cy + length * dy;
        const double width = std::max(1.5, 1.5 * st.line);
        draw::line(image, cx, cy, tx, ty, width, colors[i]);
        const double len = std::hypot(dx, dy);
        if (len > 0.2) {  // an arrowhead only where the axis is not seen end-on
            const double ux = dx / len, uy = dy / len, head = std::min(0.3 * length * len, 0.35 * st.labelPx + 3);
            for (double side : {-1.0, 1.0})
                draw::line(image, tx, ty, tx - head * (ux - 0.5 * side * uy), ty - head * (uy + 0.5 * side * ux), width, colors[i]);
        }
        const TextExtent e = text.measure(names[i], st.labelPx);
        const double lx = cx + (length + 0.6 * st.labelPx) * dx, ly = cy + (length + 0.6 * st.labelPx) * dy;
        text.draw(image, names[i], st.labelPx, static_cast<int>(std::lround(lx - (e.ink.x0 + e.ink.x1) / 2.0)),
                  static_cast<int>(std::lround(ly - (e.ink.y0 + e.ink.y1) / 2.0)), colors[i]);
    }
}

} // namespace ugvr
