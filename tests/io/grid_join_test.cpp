// joinGrids: the parts of a .pvtu / .pvd step (or CGNS zones) into one grid, each part's indices offset by the
// points and connectivity before it, copied in parallel into arrays sized once.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "io/grid_join.h"

namespace ugvr::test {
namespace {

// Part k: k + 1 points (x = 10 k + i), then k tetrahedra-like cells of 4 vertices (type 10) over its points
// (indices i % points), a 2-component point array and a 1-component cell array whose values name the part.
RawGrid part(int k) {
    RawGrid g;
    g.source = "part";
    g.source += std::to_string(k);
    const int points = k == 2 ? 0 : k + 1, cells = k == 2 ? 0 : k;  // part 2 is empty
    g.offsets = {0};
    DataArray pd{"p", 2, {}}, cd{"c", 1, {}};
    for (int i = 0; i < points; ++i) {
        g.points.insert(g.points.end(), {10.0 * k + i, 0, 0});
        pd.values.insert(pd.values.end(), {100.0 * k + i, -1.0 * k});
    }
    for (int c = 0; c < cells; ++c) {
        for (int v = 0; v < 4; ++v) g.connectivity.push_back((c + v) % points);
        g.offsets.push_back(static_cast<std::int64_t>(g.connectivity.size()));
        g.types.push_back(kVtkTetra);
        cd.values.push_back(1000.0 * k + c);
    }
    g.pointData = {pd};
    g.cellData = {cd};
    g.pieces = 1;
    g.warnings = {std::to_string(k)};
    return g;
}

TEST(GridJoin, PartsAreOffsetByWhatComesBeforeThem) {
    for (const int parts : {1, 3, 7}) {
        SCOPED_TRACE(parts);
        std::vector<RawGrid> in;
        RawGrid expected;
        expected.offsets = {0};
        expected.pointData = {{"p", 2, {}}};
        expected.cellData = {{"c", 1, {}}};
        for (int k = 0; k < parts; ++k) {
            in.push_back(part(k));
            const RawGrid& q = in.back();
            const auto pointBase = static_cast<std::int64_t>(expected.pointCount());
            const std::int64_t connBase = expected.offsets.back();
            expected.points.insert(expected.points.end(), q.points.begin(), q.points.end());
            for (const std::int64_t v : q.connectivity) expected.connectivity.push_back(v + pointBase);
            for (std::size_t i = 1; i < q.offsets.size(); ++i) expected.offsets.push_back(q.offsets[i] + connBase);
            expected.types.insert(expected.types.end(), q.types.begin(), q.types.end());
            auto& pv = expected.pointData[0].values;
            pv.insert(pv.end(), q.pointData[0].values.begin(), q.pointData[0].values.end());
            auto& cv = expected.cellData[0].values;
            cv.insert(cv.end(), q.cellData[0].values.begin(), q.cellData[0].values.end());
            expected.warnings.push_back(std::to_string(k));
        }
        const RawGrid g = io::joinGrids(std::move(in));
        EXPECT_EQ(g.source, "part0");
        EXPECT_EQ(g.pieces, static_cast<std::size_t>(parts));
        EXPECT_EQ(g.points, expected.points);
        EXPECT_EQ(g.connectivity, expected.connectivity);
        EXPECT_EQ(g.offsets, expected.offsets);
        EXPECT_EQ(g.types, expected.types);
        ASSERT_EQ(g.pointData.size(), 1u);
        EXPECT_EQ(g.pointData[0].name, "p");
        EXPECT_EQ(g.pointData[0].components, 2);
        EXPECT_EQ(g.pointData[0].values, expected.pointData[0].values);
        ASSERT_EQ(g.cellData.size(), 1u);
        EXPECT_EQ(g.cellData[0].values, expected.cellData[0].values);
        EXPECT_EQ(g.warnings, expected.warnings);
    }
}

// Arrays big enough to be populated on several threads (resizeLarge's threshold) join to the same values.
TEST(GridJoin, LargePartsJoinWhole) {
    std::vector<RawGrid> in(3);
    std::size_t points = 0;
    for (std::size_t k = 0; k < in.size(); ++k) {
        RawGrid& g = in[k];
        const std::size_t n = (std::size_t{3} << 20) + k;  // 72 MB of coordinates a part
        g.points.resize(3 * n);
        for (std::size_t i = 0; i < g.points.size(); ++i) g.points[i] = static_cast<double>(points * 3 + i);
        g.offsets = {0, 4};
        g.connectivity = {0, 1, 2, static_cast<std::int64_t>(n - 1)};
        g.types = {kVtkTetra};
        points += n;
    }
    const RawGrid g = io::joinGrids(std::move(in));
    ASSERT_EQ(g.points.size(), 3 * points);
    for (std::size_t i = 0; i < g.points.size(); ++i) {
        if (g.points[i] != static_cast<double>(i)) FAIL() << "coordinate " << i << " is " << g.points[i];
    }
    const std::size_t n0 = std::size_t{3} << 20;
    EXPECT_EQ(g.connectivity, (std::vector<VertexIndex>{0, 1, 2, static_cast<VertexIndex>(n0 - 1),
                                                         static_cast<VertexIndex>(n0), static_cast<VertexIndex>(n0 + 1),
                                                         static_cast<VertexIndex>(n0 + 2), static_cast<VertexIndex>(2 * n0),
                                                         static_cast<VertexIndex>(2 * n0 + 1), static_cast<VertexIndex>(2 * n0 + 2),
                                                         static_cast<VertexIndex>(2 * n0 + 3), static_cast<VertexIndex>(3 * n0 + 2)}));
    EXPECT_EQ(g.offsets, (std::vector<std::int64_t>{0, 4, 8, 12}));
}

} // namespace
} // namespace ugvr::test
