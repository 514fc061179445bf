// See grid_join.h.
#include "io/grid_join.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <thread>
#include <tuple>
#include <unordered_map>

#include "common/on_workers.h"
#include "io/io_common.h"
#include "io/sized_together.h"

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

namespace {

// Where part p's values start in the joined arrays.
struct PartStart {
    std::size_t point = 0, conn = 0, cell = 0;
};

// Copies one part into its place in the joined arrays (sized already), its connectivity offset by the points
// before it and its offsets by the connectivity before it, then frees the part.
void copyPart(RawGrid& q, const PartStart& at, RawGrid& g) {
    std::copy(q.points.begin(), q.points.end(), g.points.begin() + static_cast<std::ptrdiff_t>(3 * at.point));
    const auto pointBase = static_cast<std::int64_t>(at.point);
    VertexIndex* conn = g.connectivity.data() + at.conn;  // the joined points are within kMaxPoints: no overflow
    for (std::size_t i = 0; i < q.connectivity.size(); ++i) conn[i] = static_cast<VertexIndex>(q.connectivity[i] + pointBase);
    const auto connBase = static_cast<std::int64_t>(at.conn);
    std::int64_t* offsets = g.offsets.data() + at.cell;
    for (std::size_t i = 1; i < q.offsets.size(); ++i) offsets[i] = q.offsets[i] + connBase;
    std::copy(q.types.begin(), q.types.end(), g.types.begin() + static_cast<std::ptrdiff_t>(at.cell));
    for (std::size_t i = 0; i < g.pointData.size() && i < q.pointData.size(); ++i) {
        const auto c = static_cast<std::size_t>(g.pointData[i].components);
        std::copy(q.pointData[i].values.begin(), q.pointData[i].values.end(),
                  g.pointData[i].values.begin() + static_cast<std::ptrdiff_t>(c * at.point));
    }
    for (std::size_t i = 0; i < g.cellData.size() && i < q.cellData.size(); ++i) {
        const auto c = static_cast<std::size_t>(g.cellData[i].components);
        std::copy(q.cellData[i].values.begin(), q.cellData[i].values.end(),
                  g.cellData[i].values.begin() + static_cast<std::ptrdiff_t>(c * at.cell));
    }
    q.points = {}, q.connectivity = {}, q.offsets = {}, q.types = {}, q.pointData = {}, q.cellData = {};
}

} // namespace

RawGrid joinGrids(std::vector<RawGrid>&& parts) {
    if (parts.empty()) return {};
    if (parts.size() == 1) return std::move(parts[0]);
    std::vector<PartStart> starts(parts.size() + 1);
    for (std::size_t p = 0; p < parts.size(); ++p) {
        starts[p + 1] = {starts[p].point + parts[p].pointCount(), starts[p].conn + parts[p].connectivity.size(),
                         starts[p].cell + parts[p].types.size()};
    }
    const PartStart total = starts.back();
    if (const std::string beyond = beyondIndexLimits(total.point, total.cell); !beyond.empty()) {
        throw errorInFile(parts[0].source, "the " + std::to_string(parts.size()) + " grids together: " + beyond);
    }
    RawGrid g;
    g.source = parts[0].source;
    g.activePointScalars = parts[0].activePointScalars;
    g.activeCellScalars = parts[0].activeCellScalars;
    g.pieces = 0;
    // Every joined array is sized once (its memory populated on all cores), then the parts are copied into
    // their places in parallel: no array grows, none is copied twice.
    SizedTogether sized;
    sized.add(g.points, 3 * total.point);
    sized.add(g.connectivity, total.conn);
    sized.add(g.offsets, total.cell + 1);
    sized.add(g.types, total.cell);
    for (auto [from, into, count] : {std::tuple{&parts[0].pointData, &g.pointData, total.point},
                                     std::tuple{&parts[0].cellData, &g.cellData, total.cell}}) {
        into->reserve(from->size());  // no reallocation: `sized` holds references to the arrays' vectors
        for (const DataArray& a : *from) {
            into->push_back({a.name, a.components, {}});
            sized.add(into->back().values, static_cast<std::size_t>(a.components) * count);
        }
    }
    sized.sizeAll(std::max(1u, std::thread::hardware_concurrency()));
    g.offsets[0] = 0;
    for (RawGrid& q : parts) {
        g.pieces += q.pieces;
        for (auto& w : q.warnings) g.warnings.push_back(std::move(w));
    }
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
        for (std::size_t p = next++; p < parts.size(); p = next++) copyPart(parts[p], starts[p], g);
    };
    const unsigned threads = static_cast<unsigned>(std::min<std::size_t>(parts.size(), std::max(1u, std::thread::hardware_concurrency())));
    onAvailableThreads(threads, worker);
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
    for (VertexIndex& v : grid.connectivity) {
        if (v >= 0 && static_cast<std::size_t>(v) < n) v = static_cast<VertexIndex>(newIndex[static_cast<std::size_t>(v)]);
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
