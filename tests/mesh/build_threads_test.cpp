// buildTetMesh on several threads (mesh/mesh_internal.h's BuildOptions): the same TetMesh, array for array and
// byte for byte, as on one thread in one range, whatever the thread count and range width; and the same error,
// the one of the lowest bad cell, when bad cells lie in several ranges.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "mesh/mesh_internal.h"
#include "test_support.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr::test {
namespace {

using detail::BuildOptions;

template <class T>
void expectSameArray(const std::vector<T>& a, const std::vector<T>& b, const char* what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    EXPECT_TRUE(a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0) << what << " differ";
}

void expectSameMesh(const TetMesh& a, const TetMesh& b) {
    expectSameArray(a.tets, b.tets, "tets");
    expectSameArray(a.tetCells, b.tetCells, "tetCells");
    expectSameArray(a.addedPointCells, b.addedPointCells, "addedPointCells");
    expectSameArray(a.x, b.x, "x");
    expectSameArray(a.y, b.y, "y");
    expectSameArray(a.z, b.z, "z");
    expectSameArray(a.scalars, b.scalars, "scalars");
    EXPECT_EQ(a.association, b.association);
    EXPECT_EQ(a.fieldName, b.fieldName);
    EXPECT_EQ(std::memcmp(&a.scalarMin, &b.scalarMin, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&a.scalarMax, &b.scalarMax, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&a.bounds, &b.bounds, sizeof(Bounds)), 0);
    const MeshReport &r = a.report, &s = b.report;
    EXPECT_EQ(r.pointsIn, s.pointsIn);
    EXPECT_EQ(r.cellsIn, s.cellsIn);
    EXPECT_EQ(r.tetsOut, s.tetsOut);
    EXPECT_EQ(r.cellsByType, s.cellsByType);
    EXPECT_EQ(r.skippedByType, s.skippedByType);
    EXPECT_EQ(r.skippedCells, s.skippedCells);
    EXPECT_EQ(r.degenerateDropped, s.degenerateDropped);
    EXPECT_EQ(r.invertedFixed, s.invertedFixed);
    EXPECT_EQ(r.addedPoints, s.addedPoints);
    EXPECT_EQ(r.warnings, s.warnings);
}

TetMesh build(const RawGrid& g, const FieldSelection* field, unsigned threads, std::size_t cellsPerRange) {
    return detail::buildTetMeshImpl(g, field, BuildOptions{threads, cellsPerRange});
}

// The reference: one thread, every cell in one range.
TetMesh serial(const RawGrid& g, const FieldSelection* field) {
    return build(g, field, 1, std::numeric_limits<std::size_t>::max());
}

// Cells of every kind the build splits, and one it skips, on random points: inverted cells, repeated vertices
// (some giving hexahedra a centre point), flat tetrahedra on points of one plane; a point field, a cell field
// and a vector field (its magnitude).
RawGrid mixedGrid(unsigned seed, std::size_t cells) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    RawGrid g;
    g.source = "mixed.vtu";
    const int np = 200, flat = 20;  // points 0..flat-1 lie in the plane z = 0.5
    for (int i = 0; i < np; ++i) g.points.insert(g.points.end(), {u(rng), u(rng), i < flat ? 0.5 : u(rng)});
    std::uniform_int_distribution<int> anyPoint(0, np - 1), flatPoint(0, flat - 1), pick(0, 99);
    const std::uint8_t types[] = {kVtkTetra, kVtkTetra, kVtkPyramid, kVtkWedge, kVtkHexahedron, kVtkVoxel, 5 /*triangle*/};
    const int sizes[] = {4, 4, 5, 6, 8, 8, 3};
    g.offsets = {0};
    for (std::size_t c = 0; c < cells; ++c) {
        const int k = static_cast<int>(rng() % 7);
        const bool onPlane = k <= 1 && pick(rng) < 10;
        std::vector<std::int64_t> ids;
        for (int v = 0; v < sizes[k]; ++v) ids.push_back(onPlane ? flatPoint(rng) : anyPoint(rng));
        if (pick(rng) < 8) ids[static_cast<std::size_t>(sizes[k] - 1)] = ids[0];  // a repeated vertex
        g.connectivity.insert(g.connectivity.end(), ids.begin(), ids.end());
        g.offsets.push_back(static_cast<std::int64_t>(g.connectivity.size()));
        g.types.push_back(types[k]);
    }
    DataArray p{"p", 1, {}}, q{"q", 1, {}}, v{"v", 3, {}};
    for (int i = 0; i < np; ++i) p.values.push_back(u(rng) * 10 - 5);
    for (std::size_t c = 0; c < cells; ++c) q.values.push_back(u(rng));
    for (int i = 0; i < 3 * np; ++i) v.values.push_back(u(rng));
    g.pointData = {p, v};
    g.cellData = {q};
    return g;
}

TEST(MeshBuildThreads, MixedCellsGiveTheSerialMesh) {
    const RawGrid g = mixedGrid(7, 3000);
    for (const FieldSelection& field : {FieldSelection{"p", -1}, FieldSelection{"q", -1}, FieldSelection{"v", -1}}) {
        SCOPED_TRACE(field.name);
        const TetMesh ref = serial(g, &field);
        // What the grid is there for: every path of the build taken.
        ASSERT_GT(ref.report.invertedFixed, 0u);
        ASSERT_GT(ref.report.degenerateDropped, 0u);
        ASSERT_GT(ref.report.addedPoints, 0u);
        ASSERT_GT(ref.report.skippedCells, 0u);
        ASSERT_FALSE(ref.tetCells.empty());
        for (const unsigned threads : {1u, 2u, 3u, 8u}) {
            for (const std::size_t width : {std::size_t{1}, std::size_t{7}, std::size_t{256}}) {
                SCOPED_TRACE(std::to_string(threads) + " threads, " + std::to_string(width) + " cells a range");
                expectSameMesh(build(g, &field, threads, width), ref);
            }
        }
    }
}

// A tetrahedral grid whose cells are their own tetrahedra (TetMesh::tetCells stays empty) but for flat ones,
// one of them in the middle: the mapping from tetrahedra to cells then appears.
TEST(MeshBuildThreads, OneTetrahedronACellKeepsTheSerialCellMap) {
    RawGrid g;
    g.source = "tets.vtu";
    g.points = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 0};
    g.offsets = {0};
    for (int c = 0; c < 100; ++c) {
        const bool flat = c == 57 || c == 99;  // 0, 1, 2, 4 lie in z = 0
        g.connectivity.insert(g.connectivity.end(), {0, 1, 2, flat ? 4 : 3});
        g.offsets.push_back(static_cast<std::int64_t>(g.connectivity.size()));
        g.types.push_back(kVtkTetra);
    }
    // Only the last one flat: tetrahedron t is still cell t, so no map; the one in the middle: a map.
    for (const bool middle : {false, true}) {
        SCOPED_TRACE(middle ? "flat cells 57 and 99" : "flat cell 99");
        RawGrid h = g;
        if (!middle) h.connectivity[4 * 57 + 3] = 3;
        const TetMesh ref = serial(h, nullptr);
        EXPECT_EQ(ref.tetCells.empty(), !middle);
        for (const std::size_t width : {std::size_t{1}, std::size_t{10}, std::size_t{64}}) expectSameMesh(build(h, nullptr, 3, width), ref);
    }
}

TEST(MeshBuildThreads, OneraM6GivesTheSerialMesh) {
    const auto path = sharedDataDir() / "onera-m6" / "onera-m6.vtu";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
    const RawGrid g = readGrid(path.string());
    const FieldSelection field{"Cp", -1};
    const TetMesh ref = serial(g, &field);
    ASSERT_GT(ref.tetCount(), 100000u);
    expectSameMesh(build(g, &field, 4, 0), ref);
    expectSameMesh(build(g, &field, 3, 1000), ref);
}

std::string errorOf(const RawGrid& g, const FieldSelection* field, unsigned threads, std::size_t width) {
    try {
        build(g, field, threads, width);
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

// Bad cells in two ranges (a range is 100 cells): the lower cell's error, whatever the order the threads take
// the ranges in; an error only the writing pass finds (a refused cell value) against one the counting pass finds
// (an index out of range), both ways round.
TEST(MeshBuildThreads, TheLowestBadCellsErrorWins) {
    const RawGrid good = mixedGrid(11, 1000);
    const FieldSelection cellField{"q", -1};
    auto badIndex = [](RawGrid& g, std::size_t cell) { g.connectivity[static_cast<std::size_t>(g.offsets[cell])] = 1000000; };
    auto badValue = [](RawGrid& g, std::size_t cell) { g.cellData[0].values[cell] = std::numeric_limits<double>::infinity(); };
    // The cells chosen must give tetrahedra for a refused value to be seen: a tetrahedron cell that is not flat.
    const TetMesh ref = serial(good, &cellField);
    auto givesTets = [&](std::size_t cell) {
        for (const std::uint32_t c : ref.tetCells)
            if (c == cell) return true;
        return false;
    };
    std::size_t early = 150, late = 820;
    while (!givesTets(early)) ++early;
    while (!givesTets(late)) ++late;
    const std::vector<std::pair<std::string, std::pair<decltype(+badIndex), decltype(+badIndex)>>> cases{
        {"index, index", {+badIndex, +badIndex}},
        {"value, value", {+badValue, +badValue}},
        {"index, value", {+badIndex, +badValue}},
        {"value, index", {+badValue, +badIndex}}};
    for (const auto& [name, bad] : cases) {
        SCOPED_TRACE(name);
        RawGrid g = good, only = good;
        bad.first(g, early);
        bad.second(g, late);
        bad.first(only, early);
        const std::string expected = errorOf(only, &cellField, 1, std::numeric_limits<std::size_t>::max());
        ASSERT_NE(expected.find("cell " + std::to_string(early)), std::string::npos) << expected;
        EXPECT_EQ(errorOf(g, &cellField, 1, std::numeric_limits<std::size_t>::max()), expected);
        for (const unsigned threads : {1u, 2u, 4u}) EXPECT_EQ(errorOf(g, &cellField, threads, 100), expected) << threads << " threads";
    }
}

// Non-finite coordinates in two ranges of points: the lower point's error.
TEST(MeshBuildThreads, TheLowestBadPointsErrorWins) {
    RawGrid g = mixedGrid(3, 10);
    g.points.resize(3 * 300000, 0.25);  // more points than one range of them holds
    g.points[3 * 250000 + 1] = std::numeric_limits<double>::quiet_NaN();
    g.points[3 * 70000 + 2] = std::numeric_limits<double>::infinity();
    g.pointData.clear();
    const std::string e = errorOf(g, nullptr, 4, 0);
    EXPECT_NE(e.find("point 70000 has a non-finite coordinate (inf)"), std::string::npos) << e;
    EXPECT_EQ(errorOf(g, nullptr, 1, 0), e);
}

} // namespace
} // namespace ugvr::test
