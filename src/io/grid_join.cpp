// See grid_join.h.
#include "io/grid_join.h"

#include <cstdint>
#include <cstring>
#include <unordered_map>

#include "io/io_common.h"

namespace ugvr::io {

std::string signatureList(const std::vector<ArraySignature>& arrays) {
    if (arrays.empty()) return "none";
    std::string s;
    for (const auto& a : arrays) {
        if (!s.empty()) s += ", ";
        s += "'" + a.name + "' (" + std::to_string(a.components) + " x " + a.type + ")";
    }
    return s;
}

RawGrid joinGrids(std::vector<RawGrid>&& parts) {
    if (parts.empty()) return {};
    RawGrid g = std::move(parts[0]);
    std::size_t points = g.points.size(), conn = g.connectivity.size(), cells = g.types.size();
    for (std::size_t p = 1; p < parts.size(); ++p) {
        points += parts[p].points.size();
        conn += parts[p].connectivity.size();
        cells += parts[p].types.size();
    }
    g.points.reserve(points);
    g.connectivity.reserve(conn);
    g.offsets.reserve(cells + 1);
    g.types.reserve(cells);
    for (std::size_t p = 1; p < parts.size(); ++p) {
        RawGrid& q = parts[p];
        const auto pointBase = static_cast<std::int64_t>(g.pointCount());
        const std::int64_t connBase = g.offsets.back();
        g.points.insert(g.points.end(), q.points.begin(), q.points.end());
        for (const std::int64_t v : q.connectivity) g.connectivity.push_back(v + pointBase);
        for (std::size_t i = 1; i < q.offsets.size(); ++i) g.offsets.push_back(q.offsets[i] + connBase);
        g.types.insert(g.types.end(), q.types.begin(), q.types.end());
        for (std::size_t i = 0; i < g.pointData.size() && i < q.pointData.size(); ++i) {
            auto& v = g.pointData[i].values;
            v.insert(v.end(), q.pointData[i].values.begin(), q.pointData[i].values.end());
        }
        for (std::size_t i = 0; i < g.cellData.size() && i < q.cellData.size(); ++i) {
            auto& v = g.cellData[i].values;
            v.insert(v.end(), q.cellData[i].values.begin(), q.cellData[i].values.end());
        }
        g.pieces += q.pieces;
        for (auto& w : q.warnings) g.warnings.push_back(std::move(w));
        q = RawGrid{};  // frees the part as soon as it is copied
    }
    return g;
}

namespace {

struct PointKey {
    std::uint64_t x, y, z;
    bool operator==(const PointKey&) const = default;
};
struct PointKeyHash {
    std::size_t operator()(const PointKey& k) const {
        std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
        h ^= (k.y + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2));
        h ^= (k.z + 0x94D049BB133111EBull + (h << 6) + (h >> 2));
        return static_cast<std::size_t>(h);
    }
};

std::uint64_t bitsOf(double v) {
    if (v == 0) v = 0;  // -0 and 0 are the same point
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    return b;
}

} // namespace

std::size_t mergeEqualPoints(RawGrid& grid) {
    const std::size_t n = grid.pointCount();
    std::unordered_map<PointKey, std::int64_t, PointKeyHash> first;
    first.reserve(n);
    std::vector<std::int64_t> newIndex(n);
    std::vector<std::size_t> kept;
    kept.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const PointKey key{bitsOf(grid.points[3 * i]), bitsOf(grid.points[3 * i + 1]), bitsOf(grid.points[3 * i + 2])};
        const auto [it, inserted] = first.try_emplace(key, static_cast<std::int64_t>(kept.size()));
        if (inserted) kept.push_back(i);
        newIndex[i] = it->second;
    }
    if (kept.size() == n) return 0;
    for (std::int64_t& v : grid.connectivity) {
        if (v >= 0 && static_cast<std::size_t>(v) < n) v = newIndex[static_cast<std::size_t>(v)];
    }
    std::vector<double> points(3 * kept.size());
    for (std::size_t k = 0; k < kept.size(); ++k) std::memcpy(&points[3 * k], &grid.points[3 * kept[k]], 3 * sizeof(double));
    grid.points = std::move(points);
    for (DataArray& a : grid.pointData) {
        const auto c = static_cast<std::size_t>(a.components);
        std::vector<double> values(c * kept.size());
        for (std::size_t k = 0; k < kept.size(); ++k) {
            std::memcpy(&values[c * k], &a.values[c * kept[k]], c * sizeof(double));
        }
        a.values = std::move(values);
    }
    return n - kept.size();
}

} // namespace ugvr::io
