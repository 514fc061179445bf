// Sampling of curved interpolation into piecewise-linear nodes: each interval between two nodes is split in
// halves until the chord between the ends of every piece is within kSampleTolerance of the curve at the
// piece's probes (seven, evenly spread), or the piece is 2^-kMaxDepth of the interval.
#include "colormap_sampling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "ugvr/error.h"

namespace ugvr {
namespace {

constexpr int kMaxDepth = 10;
constexpr std::size_t kMaxSampledNodes = 1u << 20;  // per map: beyond, the preset is refused

void checkSize(std::size_t n) {
    if (n > kMaxSampledNodes)
        throw InputError("following the curve within 1/255 takes more than " + std::to_string(kMaxSampledNodes) +
                         " nodes; use fewer nodes");
}
constexpr int kProbes = 8;  // probes at j/kProbes of the piece, 0 < j < kProbes

template <std::size_t N>
using Value = std::array<double, N>;

template <std::size_t N>
double chordError(const Value<N>& a, const Value<N>& b, const Value<N>& exact, double w) {
    double e = 0;
    for (std::size_t c = 0; c < N; ++c) e = std::max(e, std::abs(a[c] + (b[c] - a[c]) * w - exact[c]));
    return e;
}

// Appends the right ends of the pieces of [t0, t1] (the caller has the left end), as (t, value).
template <std::size_t N, class F>
void refine(const F& f, double t0, const Value<N>& v0, double t1, const Value<N>& v1, int depth,
            std::vector<std::pair<double, Value<N>>>& out) {
    bool fine = depth >= kMaxDepth;
    for (int j = 1; j < kProbes && !fine; ++j) {
        const double w = static_cast<double>(j) / kProbes;
        if (chordError(v0, v1, f(t0 + (t1 - t0) * w), w) > kSampleTolerance) break;
        if (j == kProbes - 1) fine = true;
    }
    if (fine) {
        out.push_back({t1, v1});
        return;
    }
    const double tm = 0.5 * (t0 + t1);
    const Value<N> vm = f(tm);
    refine(f, t0, v0, tm, vm, depth + 1, out);
    refine(f, tm, vm, t1, v1, depth + 1, out);
}

// The pieces of [0, 1] for f, first split at `splits` (fractions where f bends sharply), as (t, value) with
// t = 0 left out.
template <std::size_t N, class F>
std::vector<std::pair<double, Value<N>>> samplePieces(const F& f, std::vector<double> splits) {
    splits.push_back(1.0);
    std::vector<std::pair<double, Value<N>>> out;
    double t0 = 0;
    Value<N> v0 = f(0.0);
    for (double t1 : splits) {
        if (!(t1 > t0)) continue;
        const Value<N> v1 = f(t1);
        refine(f, t0, v0, t1, v1, 0, out);
        t0 = t1;
        v0 = v1;
    }
    return out;
}

} // namespace

std::vector<ColorPoint> sampleColorNodes(const std::vector<ColorPoint>& nodes, colorspace::Space space, bool hsvWrap) {
    std::vector<ColorPoint> out{nodes.front()};
    for (std::size_t i = 1; i < nodes.size(); ++i) {
        const ColorPoint& a = nodes[i - 1];
        const ColorPoint& b = nodes[i];
        if (space == colorspace::Space::Step) {  // b's colour right after a: a jump at a.s
            out.push_back({a.s, b.rgb});
            out.push_back(b);
            continue;
        }
        auto f = [&](double t) { return t >= 1 ? b.rgb : t <= 0 ? a.rgb : colorspace::interpolate(space, a.rgb, b.rgb, t, hsvWrap); };
        // A diverging map may pass through white half way, with a kink there.
        const std::vector<double> splits = space == colorspace::Space::Diverging ? std::vector<double>{0.5} : std::vector<double>{};
        for (const auto& [t, rgb] : samplePieces<3>(f, splits))
            out.push_back({t >= 1 ? b.s : a.s + (b.s - a.s) * t, rgb});
        checkSize(out.size());
    }
    return out;
}

double interpolateOpacity(const OpacityNode& a, const OpacityNode& b, double t) {
    const double mid = std::clamp(a.midpoint, 1e-5, 1 - 1e-5);
    // The midpoint moves where the curve passes half way between the two values.
    double s = t < mid ? 0.5 * t / mid : 0.5 + 0.5 * (t - mid) / (1 - mid);
    if (a.sharpness > 0.99) return s < 0.5 ? a.alpha : b.alpha;  // a step (VTK 9.3+ lost this case by a slip)
    if (a.sharpness < 0.01) return (1 - s) * a.alpha + s * b.alpha;
    // Sharper: s pushed towards the ends, then a Hermite curve whose end slopes fall with the sharpness.
    if (s < 0.5)
        s = 0.5 * std::pow(2 * s, 1 + 10 * a.sharpness);
    else if (s > 0.5)
        s = 1 - 0.5 * std::pow(2 * (1 - s), 1 + 10 * a.sharpness);
    const double ss = s * s, sss = ss * s;
    const double h1 = 2 * sss - 3 * ss + 1, h2 = -2 * sss + 3 * ss, h3 = sss - 2 * ss + s, h4 = sss - ss;
    const double slope = (1 - a.sharpness) * (b.alpha - a.alpha);
    const double v = h1 * a.alpha + h2 * b.alpha + (h3 + h4) * slope;
    return std::clamp(v, std::min(a.alpha, b.alpha), std::max(a.alpha, b.alpha));
}

std::vector<OpacityPoint> sampleOpacityNodes(const std::vector<OpacityNode>& nodes) {
    std::vector<OpacityPoint> out{{nodes.front().x, nodes.front().alpha}};
    for (std::size_t i = 1; i < nodes.size(); ++i) {
        const OpacityNode& a = nodes[i - 1];
        const OpacityNode& b = nodes[i];
        if (a.sharpness < 0.01 && a.midpoint == 0.5) {  // linear: the two nodes are the curve
            out.push_back({b.x, b.alpha});
            continue;
        }
        const double mid = std::clamp(a.midpoint, 1e-5, 1 - 1e-5);
        if (a.sharpness > 0.99) {  // a step at the midpoint: a jump
            const double at = a.x + (b.x - a.x) * mid;
            out.push_back({at, a.alpha});
            out.push_back({at, b.alpha});
            out.push_back({b.x, b.alpha});
            continue;
        }
        auto f = [&](double t) { return Value<1>{t >= 1 ? b.alpha : interpolateOpacity(a, b, t)}; };
        // The curve bends at the midpoint (for sharpness 0 it is two straight lines meeting there).
        for (const auto& [t, v] : samplePieces<1>(f, {mid}))
            out.push_back({t >= 1 ? b.x : a.x + (b.x - a.x) * t, v[0]});
        checkSize(out.size());
    }
    return out;
}

} // namespace ugvr
