// buildTetMesh: validation (indices, coordinates, values), degenerate and inverted tetrahedra, field selection,
// cell data per tetrahedron, the report and its warnings; describeGrid.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "test_support.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr::test {
namespace {

// Points: the unit tetrahedron's corners, then `extra`.
RawGrid tets(const std::vector<std::array<std::int64_t, 4>>& cells, std::vector<double> extra = {}) {
    RawGrid g;
    g.source = "mem.vtu";
    g.points = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    g.points.insert(g.points.end(), extra.begin(), extra.end());
    g.offsets = {0};
    for (const auto& c : cells) {
        g.connectivity.insert(g.connectivity.end(), c.begin(), c.end());
        g.offsets.push_back(static_cast<std::int64_t>(g.connectivity.size()));
        g.types.push_back(kVtkTetra);
    }
    return g;
}

double det(const TetMesh& m, const std::array<std::int32_t, 4>& t) {
    const double ux = m.x[t[1]] - m.x[t[0]], uy = m.y[t[1]] - m.y[t[0]], uz = m.z[t[1]] - m.z[t[0]];
    const double vx = m.x[t[2]] - m.x[t[0]], vy = m.y[t[2]] - m.y[t[0]], vz = m.z[t[2]] - m.z[t[0]];
    const double wx = m.x[t[3]] - m.x[t[0]], wy = m.y[t[3]] - m.y[t[0]], wz = m.z[t[3]] - m.z[t[0]];
    return ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx);
}

TEST(MeshBuild, InvertedTetrahedraAreReoriented) {
    const TetMesh m = buildTetMesh(tets({{0, 1, 2, 3}, {0, 2, 1, 3}}), {});
    ASSERT_EQ(m.tetCount(), 2u);
    EXPECT_EQ(m.report.invertedFixed, 1u);
    for (const auto& t : m.tets) EXPECT_GT(det(m, t), 0);
    ASSERT_EQ(m.report.warnings.size(), 2u);  // and: no data arrays, the field is 0
    EXPECT_NE(m.report.warnings[1].find("re-oriented 1 inverted"), std::string::npos);
}

TEST(MeshBuild, DegenerateThresholdIsScaleAware) {
    // Point 4: nearly in the plane z = 0 (|6V| = 1e-13 for edges ~1: dropped). Points 5..8: a tetrahedron of
    // size 1e-4 (|6V| = 1e-12, L^3 = 2.8e-12: kept). Points 9..12: a sliver 1e-8 thick over a unit triangle (kept:
    // its |6V| = 1e-8 is 1e4 times the threshold).
    const RawGrid g = tets({{0, 1, 2, 4}, {5, 6, 7, 8}, {9, 10, 11, 12}, {0, 1, 1, 3}},
                           {0.3, 0.3, 1e-13, 0, 0, 0, 1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 1e-4, 5, 5, 5, 6, 5, 5, 5, 6, 5, 5.3, 5.3,
                            5 + 1e-8});
    const TetMesh m = buildTetMesh(g, {});
    EXPECT_EQ(m.report.degenerateDropped, 2u);  // the flat one and the one with a repeated vertex
    EXPECT_EQ(m.tetCount(), 2u);
    EXPECT_EQ(m.report.tetsOut, 2u);
    // Bounds cover the points the tetrahedra use (5..12), not the unused unit corners.
    EXPECT_EQ(m.bounds.lo[0], 0);
    EXPECT_EQ(m.bounds.hi[0], 6);
    ASSERT_FALSE(m.report.warnings.empty());
    EXPECT_NE(m.report.warnings.back().find("dropped 2 degenerate"), std::string::npos) << m.report.warnings.back();
}

TEST(MeshBuild, BoundsCoverOnlyUsedPoints) {
    const TetMesh m = buildTetMesh(tets({{0, 1, 2, 3}}, {100, -100, 50}), {});
    EXPECT_EQ(m.pointCount(), 5u);  // unused points stay in the arrays
    EXPECT_EQ(m.bounds.lo, (std::array<double, 3>{0, 0, 0}));
    EXPECT_EQ(m.bounds.hi, (std::array<double, 3>{1, 1, 1}));
}

TEST(MeshBuild, EmptyMeshIsLegalWithAWarning) {
    const TetMesh m = buildTetMesh(tets({{0, 1, 2, 2}}), {});
    EXPECT_EQ(m.tetCount(), 0u);
    EXPECT_EQ(m.scalarMin, 0);
    EXPECT_EQ(m.scalarMax, 0);
    ASSERT_FALSE(m.report.warnings.empty());
    EXPECT_NE(m.report.warnings.back().find("the mesh is empty"), std::string::npos);
}

TEST(MeshBuild, IndexErrorsNameCellVertexAndRange) {
    const std::string e = inputErrorOf([] { buildTetMesh(tets({{0, 1, 2, 3}, {0, 1, 2, 9}}), {}); });
    EXPECT_EQ(e, "mem.vtu: cell 1 (tetra), vertex 3 (connectivity entry 7): index 9 is out of range (4 points)");
    EXPECT_NE(inputErrorOf([] { buildTetMesh(tets({{0, -1, 2, 3}}), {}); }).find("index -1 is out of range"), std::string::npos);
}

TEST(MeshBuild, StructureErrors) {
    RawGrid g = tets({{0, 1, 2, 3}});
    g.types[0] = 99;
    EXPECT_NE(inputErrorOf([&] { buildTetMesh(g, {}); }).find("cell type 99"), std::string::npos);
    g.types[0] = kVtkHexahedron;
    EXPECT_NE(inputErrorOf([&] { buildTetMesh(g, {}); }).find("(hexahedron) has 4 vertices, expected 8"), std::string::npos);
    g = tets({{0, 1, 2, 3}, {0, 1, 2, 3}});
    g.offsets[1] = 9;
    EXPECT_NE(inputErrorOf([&] { buildTetMesh(g, {}); }).find("offsets decrease"), std::string::npos);
    g = tets({{0, 1, 2, 3}});
    g.offsets.pop_back();
    EXPECT_NE(inputErrorOf([&] { buildTetMesh(g, {}); }).find("offsets array has 1 entries, expected 2"), std::string::npos);
    g = tets({{0, 1, 2, 3}});
    g.points.push_back(1);
    EXPECT_NE(inputErrorOf([&] { buildTetMesh(g, {}); }).find("not a multiple of 3"), std::string::npos);
}

TEST(MeshBuild, NonFiniteValues) {
    RawGrid g = tets({{0, 1, 2, 3}}, {7, 7, 7});
    g.points[7] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NE(inputErrorOf([&] { buildTetMesh(g, {}); }).find("point 2 has a non-finite coordinate (nan)"), std::string::npos);
    g = tets({{0, 1, 2, 3}}, {7, 7, 7});
    g.pointData.push_back({"s", 1, {0, 1, std::numeric_limits<double>::infinity(), 3, 4}});
    g.pointData.push_back({"t", 1, {0, 1, 2, 3, std::numeric_limits<double>::quiet_NaN()}});
    g.pointData.push_back({"u", 1, {0, std::numeric_limits<double>::quiet_NaN(), 2, 3, 4}});
    EXPECT_EQ(inputErrorOf([&] { buildTetMesh(g, {"s", -1}); }),
              "mem.vtu: point data array 's': tuple 2 (point 2) is inf: the rendered field must be finite");
    // A NaN on a point no tetrahedron uses, or in another array, does not matter.
    EXPECT_EQ(buildTetMesh(g, {"t", -1}).scalarMax, 3);
    EXPECT_NE(inputErrorOf([&] { buildTetMesh(g, {"u", -1}); }).find("tuple 1"), std::string::npos);
    g.cellData.push_back({"c", 1, {std::numeric_limits<double>::quiet_NaN()}});
    EXPECT_NE(inputErrorOf([&] { buildTetMesh(g, {"c", -1}); }).find("cell data array 'c': tuple 0 (cell 0) is nan"), std::string::npos);
}

TEST(MeshBuild, NanValuesKeptWhenAsked) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    RawGrid g = tets({{0, 1, 2, 3}, {1, 2, 3, 4}}, {1, 1, 1});
    g.pointData.push_back({"s", 1, {1, nan, 3, 4, 5}});
    g.pointData.push_back({"i", 1, {1, 2, std::numeric_limits<double>::infinity(), 4, 5}});
    g.cellData.push_back({"c", 1, {nan, 20}});
    // By default an error naming the file, the array and the first NaN, with the way out.
    const std::string e = inputErrorOf([&] { buildTetMesh(g, {"s", -1}); });
    EXPECT_NE(e.find("mem.vtu: point data array 's': tuple 1 (point 1) is nan"), std::string::npos) << e;
    EXPECT_NE(e.find("--nan-color"), std::string::npos) << e;
    // Kept: the NaN stays, the range is the finite values'.
    const TetMesh m = buildTetMesh(g, {"s", -1, true});
    EXPECT_TRUE(std::isnan(m.scalars[1]));
    EXPECT_EQ(m.scalarMin, 1);
    EXPECT_EQ(m.scalarMax, 5);
    const TetMesh c = buildTetMesh(g, {"c", -1, true});
    EXPECT_TRUE(std::isnan(c.scalars[0]));
    EXPECT_EQ(c.scalarMin, 20);
    EXPECT_EQ(c.scalarMax, 20);
    // Infinities stay errors, and a field of NaN only has the range [0, 0].
    EXPECT_NE(inputErrorOf([&] { buildTetMesh(g, {"i", -1, true}); }).find("is inf"), std::string::npos);
    g.cellData[0].values = {nan, nan};
    const TetMesh allNan = buildTetMesh(g, {"c", -1, true});
    EXPECT_EQ(allNan.scalarMin, 0);
    EXPECT_EQ(allNan.scalarMax, 0);
}

RawGrid withArrays() {
    RawGrid g = tets({{0, 1, 2, 3}, {1, 2, 3, 4}}, {1, 1, 1});
    g.pointData.push_back({"s", 1, {1, 2, 3, 4, 5}});
    g.pointData.push_back({"v", 3, {3, 4, 0, 0, 0, 0, 1, 2, 2, 0, 0, -2, 6, 8, 0}});
    g.pointData.push_back({"both", 1, {9, 9, 9, 9, 9}});
    g.cellData.push_back({"c", 1, {10, 20}});
    g.cellData.push_back({"both", 1, {-1, -2}});
    g.cellData.push_back({"cv", 2, {3, 4, 0, 1}});
    g.activePointScalars = "v";
    return g;
}

TEST(MeshBuild, UnknownFieldListsTheArrays) {
    EXPECT_EQ(inputErrorOf([] { buildTetMesh(withArrays(), {"q", -1}); }),
              "mem.vtu: no point or cell data array named 'q'; the file has point data: 's', 'v' (3 components), 'both'; "
              "cell data: 'c', 'both', 'cv' (2 components)");
}

TEST(MeshBuild, ComponentsAndMagnitude) {
    const RawGrid g = withArrays();
    TetMesh m = buildTetMesh(g, {"v", -1});
    EXPECT_EQ(m.association, FieldAssociation::Point);
    EXPECT_EQ(m.fieldName, "v");
    EXPECT_EQ(m.scalars, (std::vector<double>{5, 0, 3, 2, 10}));
    EXPECT_EQ(m.scalarMin, 0);
    EXPECT_EQ(m.scalarMax, 10);
    m = buildTetMesh(g, {"v", 1});
    EXPECT_EQ(m.scalars, (std::vector<double>{4, 0, 2, 0, 8}));
    EXPECT_EQ(buildTetMesh(g, {"s", 0}).scalars, (std::vector<double>{1, 2, 3, 4, 5}));
    EXPECT_NE(inputErrorOf([&] { buildTetMesh(g, {"v", 3}); }).find("'v' has 3 components (0..2): component 3 is out of range"),
              std::string::npos);
    EXPECT_NE(inputErrorOf([&] { buildTetMesh(g, {"s", 1}); }).find("component 1 is out of range"), std::string::npos);
}

TEST(MeshBuild, CellDataStaysPerTetrahedron) {
    const RawGrid g = withArrays();
    TetMesh m = buildTetMesh(g, {"c", -1});
    EXPECT_EQ(m.association, FieldAssociation::Cell);
    EXPECT_EQ(m.scalars, (std::vector<double>{10, 20}));
    EXPECT_EQ(m.scalarMin, 10);
    EXPECT_EQ(m.scalarMax, 20);
    m = buildTetMesh(g, {"cv", -1});
    EXPECT_EQ(m.scalars, (std::vector<double>{5, 1}));
    // Point data first when both have the name.
    m = buildTetMesh(g, {"both", -1});
    EXPECT_EQ(m.association, FieldAssociation::Point);
    EXPECT_EQ(m.scalarMax, 9);
}

TEST(MeshBuild, SplitCellsGiveEachTetrahedronTheCellValue) {
    RawGrid g;
    g.source = "hex.vtu";
    g.points = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1, 2, 0, 0, 2, 1, 0, 2, 0, 1, 2, 1, 1};
    g.connectivity = {0, 1, 2, 3, 4, 5, 6, 7, 1, 8, 9, 5, 10, 11};
    g.offsets = {0, 8, 14};
    g.types = {kVtkHexahedron, kVtkWedge};
    // (the wedge 1 8 9 / 5 10 11 in VTK order: 1 (1,0,0), 8 (2,0,0), 9 (2,1,0) turns counter-clockwise seen from
    // +z, so VTK would call it inverted: its three tetrahedra are re-oriented)
    g.cellData.push_back({"m", 1, {3, 7}});
    const TetMesh m = buildTetMesh(g, {"m", -1});
    ASSERT_EQ(m.scalars.size(), m.tetCount());
    std::size_t threes = 0, sevens = 0;
    for (double v : m.scalars) (v == 3 ? threes : sevens)++;
    EXPECT_GE(threes, 5u);
    EXPECT_EQ(sevens, 3u);
    EXPECT_EQ(m.report.invertedFixed, 3u);
    EXPECT_EQ(m.report.cellsByType.at(kVtkHexahedron), 1u);
    EXPECT_EQ(m.report.cellsByType.at(kVtkWedge), 1u);
}

TEST(MeshBuild, DefaultFieldIsTheActiveScalars) {
    RawGrid g = withArrays();
    EXPECT_EQ(buildTetMesh(g, {}).fieldName, "v");
    g.activePointScalars.clear();
    EXPECT_EQ(buildTetMesh(g, {}).fieldName, "s");
    g.pointData.clear();
    TetMesh m = buildTetMesh(g, {});
    EXPECT_EQ(m.fieldName, "c");
    EXPECT_EQ(m.association, FieldAssociation::Cell);
    g.cellData.clear();
    m = buildTetMesh(g, {});
    EXPECT_EQ(m.fieldName, "");
    EXPECT_EQ(m.scalars, std::vector<double>(5, 0.0));
    ASSERT_FALSE(m.report.warnings.empty());
    EXPECT_NE(m.report.warnings[0].find("no point or cell data"), std::string::npos);
}

TEST(MeshBuild, ArrayLengthMustMatch) {
    RawGrid g = tets({{0, 1, 2, 3}});
    g.pointData.push_back({"s", 1, {1, 2, 3}});
    EXPECT_NE(inputErrorOf([&] { buildTetMesh(g, {"s", -1}); }).find("has 3 values, expected 4 points x 1 components"),
              std::string::npos);
}

TEST(MeshBuild, SkippedCellsSummarisedInOneLine) {
    RawGrid g = tets({{0, 1, 2, 3}});
    for (int i = 0; i < 5; ++i) {
        g.connectivity.insert(g.connectivity.end(), {0, 1, 2});
        g.offsets.push_back(static_cast<std::int64_t>(g.connectivity.size()));
        g.types.push_back(kVtkTriangle);
    }
    for (int i = 0; i < 115; ++i) {
        g.connectivity.insert(g.connectivity.end(), {0, 1, 2, 3, 0, 1, 2, 3, 0, 1});
        g.offsets.push_back(static_cast<std::int64_t>(g.connectivity.size()));
        g.types.push_back(24);
    }
    g.pointData.push_back({"s", 1, {1, 2, 3, 4}});
    const TetMesh m = buildTetMesh(g, {});
    EXPECT_EQ(m.report.cellsIn, 121u);
    EXPECT_EQ(m.report.skippedCells, 120u);
    EXPECT_EQ(m.report.skippedByType.at(kVtkTriangle), 5u);
    EXPECT_EQ(m.report.skippedByType.at(24), 115u);
    ASSERT_EQ(m.report.warnings.size(), 1u);
    EXPECT_EQ(m.report.warnings[0], "mem.vtu: skipped 120 cells of unsupported types: 5 triangle, 115 quadratic tetra");
}

TEST(MeshBuild, CellTypeNames) {
    EXPECT_EQ(cellTypeName(10), "tetra");
    EXPECT_EQ(cellTypeName(12), "hexahedron");
    EXPECT_EQ(cellTypeName(42), "polyhedron");
    EXPECT_EQ(cellTypeName(71), "Lagrange tetrahedron");
    EXPECT_EQ(cellTypeName(25), "quadratic hexahedron");
    EXPECT_EQ(cellTypeName(200), "type 200");
}

TEST(MeshDescribe, CountsWithThousandsSeparators) {
    for (const auto& [n, text] : std::vector<std::pair<std::size_t, std::string>>{
             {7, "7"}, {16, "16"}, {999, "999"}, {1000, "1,000"}, {12345, "12,345"}, {604674, "604,674"}, {1234567, "1,234,567"}}) {
        RawGrid g;
        g.points.assign(3 * n, 0.0);
        g.offsets = {0};
        const std::string d = describeGrid(g);
        EXPECT_NE(d.find("points       " + text + "\n"), std::string::npos) << n << ":\n" << d;
    }
}

TEST(MeshDescribe, ListsCountsArraysRangesAndDrops) {
    RawGrid g = withArrays();
    g.connectivity.insert(g.connectivity.end(), {0, 1, 2, 1, 2, 2, 0});
    g.offsets.insert(g.offsets.end(), {11, 15});
    g.types.insert(g.types.end(), {kVtkTriangle, kVtkTetra});
    for (auto* a : {&g.cellData[0], &g.cellData[1]}) a->values.insert(a->values.end(), {0, 0});
    g.cellData[2].values.insert(g.cellData[2].values.end(), {0, 0, 0, 0});
    g.pointData[0].values[4] = std::numeric_limits<double>::quiet_NaN();
    const std::string d = describeGrid(g);
    for (const char* s : {"file         mem.vtu", "points       5", "cells        4", "3  tetra (10)", "1  triangle (5)",
                          "'s'", "1 component", "1 .. 4  (1 non-finite)", "'v'*", "3 components  magnitude 0 .. 10",
                          "[1]       0 .. 8", "'cv'", "tetrahedra   2 after splitting and validation",
                          "1  cells skipped (unsupported types)", "1  degenerate tetrahedra dropped", "bounds       x  0 .. 1"}) {
        EXPECT_NE(d.find(s), std::string::npos) << "'" << s << "' not in:\n" << d;
    }
    g.connectivity[1] = 77;
    EXPECT_NE(describeGrid(g).find("index 77 is out of range"), std::string::npos);
}

} // namespace
} // namespace ugvr::test
