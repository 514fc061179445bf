// Tick values and labels (ticks.h).
#include "output/ticks.h"

#include <cmath>
#include <cstdio>

namespace ugvr {
namespace {
// The nice number closest to x: 1, 2, 5 or 10 times a power of ten.
double niceNumber(double x) {
    const double e = std::floor(std::log10(x));
    const double f = x / std::pow(10.0, e);
    return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * std::pow(10.0, e);
}
} // namespace

std::vector<double> niceTicks(double lo, double hi, int count) {
    std::vector<double> ticks;
    if (!(hi > lo) || !std::isfinite(hi - lo) || count < 2) return ticks;
    const double step = niceNumber((hi - lo) / (count - 1));
    const double eps = step * 1e-6;
    for (double k = std::ceil((lo - eps) / step);; ++k) {
        double v = k * step;
        if (v > hi + eps) break;
        if (std::fabs(v) < eps) v = 0;
        ticks.push_back(v);
        if (ticks.size() > 1000) break;  // cannot happen for count <= 20; a guard against rounding surprises
    }
    return ticks;
}

std::string formatLabel(const std::string& format, double value) {
    char small[64];
    const int n = std::snprintf(small, sizeof small, format.c_str(), value);
    if (n < 0) return {};
    if (n < static_cast<int>(sizeof small)) return small;
    std::string big(static_cast<std::size_t>(n) + 1, '\0');
    std::snprintf(big.data(), big.size(), format.c_str(), value);
    big.resize(static_cast<std::size_t>(n));
    return big;
}

} // namespace ugvr
