// The colour legend (legend.h): layout in pixels, placement beside the volume, drawing.
#include "output/legend.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "output/ticks.h"

namespace ugvr {
namespace {
using draw::Rect;
using Position = LegendSpec::Position;

int scaled(double fraction, int s, int least) { return std::max(least, static_cast<int>(std::lround(fraction * s))); }

// The bar's range: the transfer function's breakpoints (a single one gets a unit-wide range around it).
void barRange(const TransferFunction& tf, double& lo, double& hi) {
    lo = tf.breakpoint(0);
    hi = tf.breakpoint(tf.breakpointCount() - 1);
    if (!(hi > lo)) {
        lo -= 0.5;
        hi += 0.5;
    }
}

LegendLabel makeLabel(TextRenderer& text, const std::string& s, double value, int px) {
    LegendLabel l;
    l.text = s;
    l.value = value;
    l.box = text.measure(s, px).box();
    return l;
}

void moveLabel(LegendLabel& l, int x, int baseline) {
    l.box = l.box.translated(x - l.x, baseline - l.baseline);
    l.x = x;
    l.baseline = baseline;
}

bool overlapsAny(const Rect& r, const std::vector<LegendLabel>& labels, int spacing) {
    return std::any_of(labels.begin(), labels.end(), [&](const LegendLabel& l) { return draw::overlapArea(r.grown(spacing), l.box) > 0; });
}

// The range's ends, then the nice values in between whose labels keep clear of those already there.
std::vector<LegendLabel> tickLabels(const LegendSpec& spec, const LegendLayout& L, TextRenderer& text,
                                    const std::function<void(LegendLabel&)>& place) {
    std::vector<LegendLabel> kept;
    for (double v : {L.lo, L.hi}) {
        kept.push_back(makeLabel(text, formatLabel(spec.format, v), v, L.style.labelPx));
        place(kept.back());
    }
    for (double v : niceTicks(L.lo, L.hi, spec.ticks)) {
        LegendLabel l = makeLabel(text, formatLabel(spec.format, v), v, L.style.labelPx);
        place(l);
        if (!overlapsAny(l.box, kept, L.style.gap)) kept.push_back(l);
    }
    std::sort(kept.begin(), kept.end(), [](const LegendLabel& a, const LegendLabel& b) { return a.value < b.value; });
    return kept;
}

void translate(LegendLayout& L, int dx, int dy) {
    L.bar = L.bar.translated(dx, dy);
    L.panel = L.panel.translated(dx, dy);
    L.box = L.box.translated(dx, dy);
    moveLabel(L.title, L.title.x + dx, L.title.baseline + dy);
    for (LegendLabel& l : L.ticks) moveLabel(l, l.x + dx, l.baseline + dy);
}

// Where along the bar value v lies, in continuous pixel coordinates (rows from the top, columns from the left).
double barCoordinate(const LegendLayout& L, double v) {
    const double t = (v - L.lo) / (L.hi - L.lo);
    return L.vertical ? L.bar.y1 - t * L.bar.height() : L.bar.x0 + t * L.bar.width();
}

Rect tickRect(const LegendLayout& L, double v) {
    const int c = static_cast<int>(std::lround(barCoordinate(L, v) - L.style.line / 2.0));
    const int t = L.style.line, n = L.style.tick + t;
    if (!L.vertical) return {c, L.bar.y1, c + t, L.bar.y1 + n};
    return L.side == Position::Left ? Rect{L.bar.x0 - n, c, L.bar.x0, c + t} : Rect{L.bar.x1, c, L.bar.x1 + n, c + t};
}

// The border's outside: bar and panel with the frame around them.
Rect framed(const LegendLayout& L) { return draw::unite(L.bar, L.panel).grown(L.style.line); }

} // namespace

LegendStyle legendStyle(int width, int height) {
    const int s = std::min(width, height);
    LegendStyle st;
    st.labelPx = scaled(0.03, s, 11);
    st.titlePx = std::max(12, static_cast<int>(std::lround(st.labelPx * 1.2)));
    st.bar = scaled(0.032, s, 8);
    st.panel = scaled(0.04, s, 10);
    st.margin = scaled(0.04, s, 6);
    st.tick = scaled(0.01, s, 3);
    st.line = scaled(0.002, s, 1);
    st.gap = scaled(0.01, s, 3);
    st.length = 0.5;
    return st;
}

double LegendLayout::valueAt(int k) const {
    const int n = vertical ? bar.height() : bar.width();
    return lo + (k + 0.5) / n * (hi - lo);
}

LegendLayout layoutLegend(const LegendSpec& spec, const TransferFunction& tf, const std::string& title, int width,
                          int height, Position side, LegendAlign align, TextRenderer& text) {
    LegendLayout L;
    L.style = legendStyle(width, height);
    const LegendStyle& st = L.style;
    L.side = side == Position::Auto ? Position::Right : side;
    L.align = align;
    L.vertical = L.side == Position::Right || L.side == Position::Left;
    barRange(tf, L.lo, L.hi);
    const int t = st.line;
    const int capHeight = text.measure("0", st.labelPx).ink.height();
    // Built with the frame's top-left inside corner near (0, 0), then moved into place.
    if (L.vertical) {
        const int length = std::max(2 * st.labelPx, static_cast<int>(std::lround(st.length * height)));
        // Right: panel, separator, bar, ticks, labels; left: the mirror image.
        const bool right = L.side == Position::Right;
        L.panel = right ? Rect{0, 0, st.panel, length} : Rect{st.bar + t, 0, st.bar + t + st.panel, length};
        L.bar = right ? Rect{st.panel + t, 0, st.panel + t + st.bar, length} : Rect{0, 0, st.bar, length};
        const int labelX = right ? L.bar.x1 + t + st.tick + st.gap : L.bar.x0 - t - st.tick - st.gap;
        L.ticks = tickLabels(spec, L, text, [&](LegendLabel& l) {
            moveLabel(l, right ? labelX - l.box.x0 : labelX - l.box.x1, static_cast<int>(std::lround(barCoordinate(L, l.value) + capHeight / 2.0)));
        });
    } else {
        const int length = std::max(4 * st.labelPx, static_cast<int>(std::lround(st.length * width)));
        // Top to bottom: panel (the opacity rises upwards, away from the bar), separator, bar, ticks, labels.
        L.panel = {0, 0, length, st.panel};
        L.bar = {0, st.panel + t, length, st.panel + t + st.bar};
        const int labelTop = L.bar.y1 + t + st.tick + st.gap;
        L.ticks = tickLabels(spec, L, text, [&](LegendLabel& l) {
            moveLabel(l, static_cast<int>(std::lround(barCoordinate(L, l.value) - (l.box.x0 + l.box.x1) / 2.0)), labelTop + capHeight);
        });
    }
    const Rect frame = framed(L);
    L.title = makeLabel(text, title, 0, st.titlePx);
    const TextExtent te = text.measure(title, st.titlePx);
    moveLabel(L.title, static_cast<int>(std::lround((frame.x0 + frame.x1) / 2.0 - te.advance / 2.0)), frame.y0 - st.gap - te.descent);
    L.box = frame;
    for (const LegendLabel& l : L.ticks) L.box = draw::unite(L.box, l.box);
    for (double v : {L.lo, L.hi}) L.box = draw::unite(L.box, tickRect(L, v));
    if (!title.empty()) L.box = draw::unite(L.box, L.title.box);
    L.box = L.box.grown(1);

    // Into place: against the side's edge, and along it as `align` says.
    int dx = 0, dy = 0;
    const Rect& b = L.box;
    auto along = [&](int lo, int hi, int extent) {
        return align == LegendAlign::Start ? st.margin - lo
               : align == LegendAlign::End ? extent - st.margin - hi
                                           : (extent - (hi - lo)) / 2 - lo;
    };
    switch (L.side) {
    case Position::Right: dx = width - st.margin - b.x1, dy = along(b.y0, b.y1, height); break;
    case Position::Left: dx = st.margin - b.x0, dy = along(b.y0, b.y1, height); break;
    case Position::Bottom: dy = height - st.margin - b.y1, dx = along(b.x0, b.x1, width); break;
    default: dy = st.margin - b.y0, dx = along(b.x0, b.x1, width); break;
    }
    translate(L, dx, dy);
    return L;
}

LegendLayout placeLegend(const LegendSpec& spec, const TransferFunction& tf, const std::string& title, int width,
                         int height, const LegendAvoid& avoid, TextRenderer& text) {
    std::vector<Position> sides = {spec.position};
    if (spec.position == Position::Auto) sides = {Position::Right, Position::Left, Position::Bottom, Position::Top};
    LegendLayout best;
    using Cost = std::tuple<long long, long long, long long>;  // other annotations, rendered pixels, mesh box
    Cost bestCost{-1, 0, 0};
    for (Position side : sides)
        for (LegendAlign align : {LegendAlign::Center, LegendAlign::Start, LegendAlign::End}) {
            LegendLayout L = layoutLegend(spec, tf, title, width, height, side, align, text);
            long long others = 0;
            for (const Rect& r : avoid.keepOff) others += draw::overlapArea(L.box, r);
            const long long mesh = draw::overlapArea(L.box, avoid.meshBox);
            if (others == 0 && mesh == 0) return L;
            // Hiding a few rendered pixels (haze at an edge) is worth keeping the preferred side for.
            long long rendered = avoid.rendered ? avoid.rendered(L.box) : 0;
            if (rendered * 100 <= static_cast<long long>(L.box.width()) * L.box.height()) rendered = 0;
            const Cost cost{others, rendered, mesh};
            if (std::get<0>(bestCost) < 0 || cost < bestCost) {
                best = std::move(L);
                bestCost = cost;
            }
        }
    return best;
}

void drawLegend(Image8& image, const LegendLayout& L, const TransferFunction& tf, double unitDistance,
                const draw::Color& ink, const draw::Color& background, TextRenderer& text) {
    const LegendStyle& st = L.style;
    auto colorAt = [&](double v, double& opacity) {
        std::array<double, 3> rgb;
        double tau;
        tf.evaluate(tf.pieceOf(v), v, rgb, tau);
        opacity = tau * unitDistance;
        return rgb;
    };
    // The curve is scaled to its largest value, which lies at a breakpoint (from either side).
    double top = 0;
    for (int k = 0; k < tf.breakpointCount(); ++k)
        for (int piece : {k, k + 1}) {
            std::array<double, 3> rgb;
            double tau;
            tf.evaluate(piece, tf.breakpoint(k), rgb, tau);
            top = std::max(top, tau * unitDistance);
        }
    draw::Color panelBg;
    for (int c = 0; c < 3; ++c) panelBg[c] = background[c] + 0.12 * (ink[c] - background[c]);
    draw::fill(image, L.panel, panelBg);

    const int n = L.vertical ? L.bar.height() : L.bar.width();
    const int depth = L.vertical ? L.panel.width() : L.panel.height();
    // Panel coordinates: `along` the bar's direction, `out` from the bar's side of the panel.
    auto panelPoint = [&](double along, double out, double& x, double& y) {
        if (!L.vertical) {
            x = L.panel.x0 + along, y = L.panel.y1 - out;
        } else {
            y = L.panel.y1 - along;
            x = L.side == Position::Left ? L.panel.x0 + out : L.panel.x1 - out;
        }
    };
    std::vector<double> curve(n);
    for (int k = 0; k < n; ++k) {
        double opacity;
        const std::array<double, 3> rgb = colorAt(L.valueAt(k), opacity);
        const Rect line = L.vertical ? Rect{L.bar.x0, L.bar.y1 - 1 - k, L.bar.x1, L.bar.y1 - k}
                                     : Rect{L.bar.x0 + k, L.bar.y0, L.bar.x0 + k + 1, L.bar.y1};
        draw::fill(image, line, rgb);
        curve[k] = top > 0 ? std::clamp(opacity / top, 0.0, 1.0) * depth : 0.0;
        const int full = static_cast<int>(curve[k]);
        for (int d = 0; d <= full && d < depth; ++d) {
            double x, y;
            panelPoint(k + 0.5, d + 0.5, x, y);
            draw::blend(image, static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y)), rgb, d < full ? 1.0 : curve[k] - full);
        }
    }
    for (int k = 1; k < n; ++k) {
        double xa, ya, xb, yb;
        panelPoint(k - 0.5, curve[k - 1], xa, ya);
        panelPoint(k + 0.5, curve[k], xb, yb);
        draw::line(image, xa, ya, xb, yb, st.line, ink);
    }
    // Frame, separator and ticks over the curve's antialiased edges.
    draw::outline(image, draw::unite(L.bar, L.panel), st.line, ink);
    const Rect sep = !L.vertical ? Rect{L.bar.x0, L.bar.y0 - st.line, L.bar.x1, L.bar.y0}
                     : L.side == Position::Left ? Rect{L.bar.x1, L.bar.y0, L.bar.x1 + st.line, L.bar.y1}
                                                : Rect{L.bar.x0 - st.line, L.bar.y0, L.bar.x0, L.bar.y1};
    draw::fill(image, sep, ink);
    for (const LegendLabel& l : L.ticks) draw::fill(image, tickRect(L, l.value), ink);
    for (const LegendLabel& l : L.ticks) text.draw(image, l.text, st.labelPx, l.x, l.baseline, ink);
    if (!L.title.text.empty()) text.draw(image, L.title.text, st.titlePx, L.title.x, L.title.baseline, ink);
}

} // namespace ugvr
