#include "ugvr/transfer_function.h"

#include <algorithm>
#include <limits>

#include "ugvr/error.h"

namespace ugvr {
namespace {

// A piecewise-linear function given by control points (sorted, possibly with equal abscissae for a jump),
// constant beyond its ends. `side` < 0 takes the limit from below at a jump, > 0 from above.
template <class Point, class Value>
Value evalPiecewise(const std::vector<Point>& pts, double s, int side, Value (*value)(const Point&)) {
    if (s < pts.front().s || (side < 0 && s == pts.front().s)) return value(pts.front());
    if (s > pts.back().s || (side > 0 && s == pts.back().s)) return value(pts.back());
    // First point with abscissa > s (from above) or >= s (from below).
    auto it = side > 0 ? std::upper_bound(pts.begin(), pts.end(), s, [](double v, const Point& p) { return v < p.s; })
                       : std::lower_bound(pts.begin(), pts.end(), s, [](const Point& p, double v) { return p.s < v; });
    if (it == pts.end()) return value(pts.back());
    if (it == pts.begin()) return value(pts.front());
    const Point& hi = *it;
    const Point& lo = *(it - 1);
    if (hi.s == lo.s) return value(side > 0 ? hi : lo);
    const double w = (s - lo.s) / (hi.s - lo.s);
    Value a = value(lo), b = value(hi);
    return a + (b - a) * w;
}

struct Rgb {
    std::array<double, 3> c;
    Rgb operator+(const Rgb& o) const { return {{c[0] + o.c[0], c[1] + o.c[1], c[2] + o.c[2]}}; }
    Rgb operator-(const Rgb& o) const { return {{c[0] - o.c[0], c[1] - o.c[1], c[2] - o.c[2]}}; }
    Rgb operator*(double w) const { return {{c[0] * w, c[1] * w, c[2] * w}}; }
};
Rgb colorOf(const ColorPoint& p) { return {p.rgb}; }
double alphaOf(const OpacityPoint& p) { return p.a; }

} // namespace

TransferFunction::TransferFunction(const TransferFunctionSpec& spec) {
    // A scene whose colormap was never applied (resolveColormap) has no colour points yet.
    if (spec.color.empty() || spec.opacity.empty())
        throw InputError("the transfer function needs colour and opacity points (a scene's colormap gives them once "
                         "resolveColormap has applied it)");
    for (const auto& p : spec.color) s_.push_back(p.s);
    for (const auto& p : spec.opacity) s_.push_back(p.s);
    std::sort(s_.begin(), s_.end());
    s_.erase(std::unique(s_.begin(), s_.end()), s_.end());

    const double invUnit = 1.0 / spec.unitDistance;
    auto colorAt = [&](double s, int side) { return evalPiecewise<ColorPoint, Rgb>(spec.color, s, side, colorOf).c; };
    auto tauAt = [&](double s, int side) {
        return evalPiecewise<OpacityPoint, double>(spec.opacity, s, side, alphaOf) * invUnit;
    };

    const int n = static_cast<int>(s_.size());
    pieces_.resize(n + 1);
    // Below the first and above the last breakpoint both functions are constant.
    pieces_[0].s0 = s_[0];
    pieces_[0].rgb0 = colorAt(s_[0], -1);
    pieces_[0].tau0 = tauAt(s_[0], -1);
    pieces_[n].s0 = s_[n - 1];
    pieces_[n].rgb0 = colorAt(s_[n - 1], +1);
    pieces_[n].tau0 = tauAt(s_[n - 1], +1);
    for (int k = 1; k < n; ++k) {
        const double lo = s_[k - 1], hi = s_[k];
        Linear& p = pieces_[k];
        p.s0 = lo;
        p.rgb0 = colorAt(lo, +1);
        const auto rgbHi = colorAt(hi, -1);
        p.tau0 = tauAt(lo, +1);
        const double tauHi = tauAt(hi, -1);
        const double inv = 1.0 / (hi - lo);
        for (int c = 0; c < 3; ++c) p.drgb[c] = (rgbHi[c] - p.rgb0[c]) * inv;
        p.dtau = (tauHi - p.tau0) * inv;
    }
    pieceLo_.assign(n + 1, -std::numeric_limits<double>::infinity());
    pieceHi_.assign(n + 1, std::numeric_limits<double>::infinity());
    for (int k = 0; k < n; ++k) {
        pieceHi_[k] = s_[k];
        pieceLo_[k + 1] = s_[k];
    }
    // Lookup grid: fine enough that most cells hold at most one breakpoint.
    const std::size_t cells = std::clamp<std::size_t>(16 * s_.size(), 16, 4096);
    const double range = s_.back() - s_.front();
    gridScale_ = range > 0 ? cells / range : 0;
    gridStart_.resize(cells);
    for (std::size_t c = 0; c < cells; ++c) {
        // Half a cell to the left of the cell's left end, so that rounding in pieceOf never starts too high.
        const double left = s_.front() + (static_cast<double>(c) - 0.5) * (range / cells);
        gridStart_[c] = static_cast<int>(std::upper_bound(s_.begin(), s_.end(), left) - s_.begin());
    }
}


double TransferFunction::maxTau(double lo, double hi) const {
    if (lo > hi) std::swap(lo, hi);
    const int k0 = pieceOf(lo), k1 = pieceOf(hi);
    std::array<double, 3> rgb;
    double t, best = 0;
    evaluate(k0, lo, rgb, t);
    best = std::max(best, t);
    evaluate(k1, hi, rgb, t);
    best = std::max(best, t);
    for (int k = k0; k < k1; ++k) {  // breakpoints strictly inside, from both sides
        evaluate(k, s_[k], rgb, t);
        best = std::max(best, t);
        evaluate(k + 1, s_[k], rgb, t);
        best = std::max(best, t);
    }
    return best;
}

} // namespace ugvr
