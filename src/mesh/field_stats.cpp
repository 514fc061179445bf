// Histograms and quantiles of a field (include/ugvr/field_stats.h).
#include "ugvr/field_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "ugvr/vec3.h"

namespace ugvr {

int FieldHistogram::modeBin() const {
    return weights.empty() ? -1 : static_cast<int>(std::max_element(weights.begin(), weights.end()) - weights.begin());
}

FieldHistogram fieldHistogram(std::span<const double> values, int bins, double lo, double hi, std::span<const double> weights) {
    FieldHistogram h;
    h.lo = lo;
    h.hi = hi;
    if (!(hi > lo)) bins = 1;
    h.weights.assign(static_cast<std::size_t>(std::max(bins, 1)), 0.0);
    // A span such as -1e308 .. 1e308 overflows: measured in halves (exact) then. The bin index is clamped before
    // the cast, NaN (a subnormal span) included.
    const bool halves = !std::isfinite(hi - lo);
    const double scale = hi > lo ? bins / (halves ? hi / 2 - lo / 2 : hi - lo) : 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
        const double v = values[i];
        if (!std::isfinite(v) || v < lo || v > hi) continue;
        const double t = (halves ? v / 2 - lo / 2 : v - lo) * scale;
        const int k = t >= h.bins() - 1 ? h.bins() - 1 : t > 0 ? static_cast<int>(t) : 0;
        const double w = weights.empty() ? 1.0 : weights[i];
        h.weights[static_cast<std::size_t>(k)] += w;
        h.total += w;
    }
    return h;
}

FieldHistogram fieldHistogram(std::span<const double> values, int bins, std::span<const double> weights) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double v : values) {
        if (!std::isfinite(v)) continue;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    if (!(lo <= hi)) lo = hi = 0;
    return fieldHistogram(values, bins, lo, hi, weights);
}

std::vector<double> fieldQuantiles(std::span<const double> values, std::span<const double> probabilities) {
    std::vector<double> finite;
    finite.reserve(values.size());
    for (double v : values)
        if (std::isfinite(v)) finite.push_back(v);
    std::vector<double> out;
    for (double p : probabilities) {
        if (finite.empty()) {
            out.push_back(std::numeric_limits<double>::quiet_NaN());
            continue;
        }
        const double rank = std::ceil(std::clamp(p, 0.0, 1.0) * static_cast<double>(finite.size()));
        const auto k = static_cast<std::size_t>(std::max(rank, 1.0)) - 1;
        std::nth_element(finite.begin(), finite.begin() + static_cast<std::ptrdiff_t>(k), finite.end());
        out.push_back(finite[k]);
    }
    return out;
}

std::vector<double> fieldVolumeWeights(const TetMesh& mesh) {
    std::vector<double> w(mesh.scalars.size(), 0.0);
    const bool perPoint = mesh.association == FieldAssociation::Point;
    for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
        const auto& v = mesh.tets[t];
        auto p = [&](int k) { return Vec3{mesh.x[v[k]], mesh.y[v[k]], mesh.z[v[k]]}; };
        const Vec3 a = p(0);
        const double volume = std::abs(dot(p(1) - a, cross(p(2) - a, p(3) - a))) / 6;
        if (perPoint) {
            for (int k = 0; k < 4; ++k) w[static_cast<std::size_t>(v[k])] += volume / 4;
        } else if (t < w.size()) {
            w[t] = volume;
        }
    }
    return w;
}

std::string histogramText(const FieldHistogram& h, int barWidth, const std::string& indent) {
    std::string out;
    double fullest = 0;
    for (double w : h.weights) fullest = std::max(fullest, w);
    for (int k = 0; k < h.bins(); ++k) {
        const double w = h.weights[static_cast<std::size_t>(k)];
        // A bin that holds anything shows at least one mark, so that thin tails stay visible.
        const int marks = fullest > 0 ? std::max(w > 0 ? 1 : 0, static_cast<int>(std::lround(barWidth * w / fullest))) : 0;
        char range[64];
        std::snprintf(range, sizeof range, "%12.6g .. %-12.6g", h.lo + k * h.binWidth(), h.lo + (k + 1) * h.binWidth());
        char share[16];
        std::snprintf(share, sizeof share, "%6.2f %%", h.total > 0 ? 100 * w / h.total : 0.0);
        out += indent + range + " |" + std::string(static_cast<std::size_t>(marks), '#') +
               std::string(static_cast<std::size_t>(barWidth - marks), ' ') + "| " + share + "\n";
    }
    return out;
}

} // namespace ugvr
