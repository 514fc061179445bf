// A time step's field on a kept mesh: meshField + replaceField give the scalars, association and range that
// buildTetMesh gives the step's grid (cell data through split, skipped and dropped cells; point data at added
// cell centres, voxels included), Partition::setField gives the blocks a partition built on that mesh has, and
// sameGeometry tells a moved point or another cell apart.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "partition/cell_blocks.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"
#include "ugvr/partition.h"

namespace ugvr::test {
namespace {

// VTK voxel vertex i is hexahedron vertex kVoxelOrder[i].
constexpr int kVoxelOrder[8] = {0, 1, 3, 2, 4, 5, 7, 6};

// A 3 x 2 x 2 grid of points holding: a hexahedron with a repeated vertex (split around an added centre), a voxel
// with a repeated vertex (the same, in voxel order), a wedge, a tetrahedron, a degenerate tetrahedron (dropped) and
// a triangle (skipped): so that tetrahedra are not their cells' indices and added points carry point values.
// Point data "p" and cell data "c", from `seed`.
RawGrid mixedGrid(double seed) {
    RawGrid g;
    g.source = "mixed.vtu";
    for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 3; ++x) {
                g.points.push_back(x + 0.01 * y);
                g.points.push_back(y + 0.02 * z);
                g.points.push_back(z + 0.03 * x);
            }
    auto id = [](int x, int y, int z) { return static_cast<std::int64_t>(x + 3 * y + 6 * z); };
    auto cell = [&](VtkCellType type, std::vector<std::int64_t> ids) {
        g.connectivity.insert(g.connectivity.end(), ids.begin(), ids.end());
        if (g.offsets.empty()) g.offsets.push_back(0);
        g.offsets.push_back(static_cast<std::int64_t>(g.connectivity.size()));
        g.types.push_back(type);
    };
    cell(kVtkTriangle, {id(0, 0, 0), id(1, 0, 0), id(0, 1, 0)});
    cell(kVtkHexahedron, {id(0, 0, 0), id(1, 0, 0), id(1, 1, 0), id(0, 1, 0), id(0, 0, 1), id(1, 0, 1), id(1, 1, 1), id(1, 1, 1)});
    cell(kVtkTetra, {id(0, 0, 0), id(0, 0, 0), id(1, 0, 0), id(0, 1, 1)});  // degenerate: dropped
    cell(kVtkVoxel, {id(1, 0, 0), id(2, 0, 0), id(1, 1, 0), id(2, 1, 0), id(1, 0, 1), id(2, 0, 1), id(1, 1, 1), id(1, 1, 1)});
    cell(kVtkWedge, {id(1, 0, 0), id(2, 0, 0), id(2, 1, 0), id(1, 0, 1), id(2, 0, 1), id(2, 1, 1)});
    cell(kVtkTetra, {id(2, 0, 0), id(2, 1, 0), id(1, 1, 0), id(2, 1, 1)});
    // A hexahedron whose local vertices 0 and 3 share a point (its split needs an added centre), and the same cell as
    // a voxel, each on 8 points of its own.
    const double local[8][3] = {{0, 0.5, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0.5, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const std::int64_t collapsed[8] = {0, 1, 2, 0, 5, 4, 6, 7};
    for (const VtkCellType type : {kVtkHexahedron, kVtkVoxel}) {
        const auto base = static_cast<std::int64_t>(g.pointCount());
        const double shift = type == kVtkHexahedron ? 5 : 8;
        g.points.resize(g.points.size() + 24);
        for (int v = 0; v < 8; ++v)
            for (int k = 0; k < 3; ++k)
                g.points[3 * static_cast<std::size_t>(base + collapsed[v]) + static_cast<std::size_t>(k)] = local[v][k] + (k == 0 ? shift : 0);
        std::vector<std::int64_t> ids(8);
        for (std::size_t i = 0; i < 8; ++i)
            ids[i] = base + collapsed[type == kVtkHexahedron ? i : static_cast<std::size_t>(kVoxelOrder[i])];
        cell(type, ids);
    }
    DataArray p{"p", 1, {}}, c{"c", 1, {}};
    for (std::size_t i = 0; i < g.pointCount(); ++i) p.values.push_back(std::sin(seed * 1.7 + 0.9 * static_cast<double>(i)) / 3.0);
    for (std::size_t i = 0; i < g.cellCount(); ++i) c.values.push_back(std::cos(seed + 1.3 * static_cast<double>(i)) / 7.0);
    g.pointData.push_back(p);
    g.cellData.push_back(c);
    return g;
}

void expectSameField(const TetMesh& replaced, const TetMesh& built) {
    EXPECT_EQ(replaced.association, built.association);
    EXPECT_EQ(replaced.fieldName, built.fieldName);
    EXPECT_EQ(replaced.scalars, built.scalars);  // bit for bit: the same sums in the same order
    EXPECT_EQ(replaced.scalarMin, built.scalarMin);
    EXPECT_EQ(replaced.scalarMax, built.scalarMax);
}

TEST(ReplaceField, TheBuildersFieldOnAKeptMesh) {
    const RawGrid first = mixedGrid(1), later = mixedGrid(2);
    for (const char* name : {"p", "c"})
        for (const char* from : {"p", "c"}) {  // also from a field of the other association
            TetMesh mesh = buildTetMesh(first, FieldSelection{from});
            ASSERT_EQ(mesh.report.addedPoints, 2u) << "the collapsed hexahedron and voxel";
            ASSERT_FALSE(mesh.tetCells.empty()) << "the tetrahedra are not their cells' indices here";
            const TetMesh built = buildTetMesh(later, FieldSelection{name});
            ASSERT_EQ(built.scalars.size(), std::string(name) == "p" ? built.pointCount() : built.tetCount());
            replaceField(mesh, meshField(mesh, later, FieldSelection{name}));
            SCOPED_TRACE(std::string(from) + " -> " + name);
            expectSameField(mesh, built);
            EXPECT_EQ(mesh.tets, built.tets);
        }
}

// A step read without its points and cells (a series reader's kept geometry): its arrays alone, with the points
// and cells of the grid the mesh was built from, give the same field as the step's whole grid.
TEST(ReplaceField, ArraysWithoutTheirGeometryTakeTheKeptOnes) {
    const RawGrid first = mixedGrid(1), later = mixedGrid(2);
    RawGrid arrays;
    arrays.source = "later.vtu";
    arrays.pointData = later.pointData;
    arrays.cellData = later.cellData;
    for (const char* name : {"p", "c"}) {
        TetMesh mesh = buildTetMesh(first, FieldSelection{"p"});
        const TetMesh built = buildTetMesh(later, FieldSelection{name});
        replaceField(mesh, meshField(mesh, first, arrays, FieldSelection{name}));
        SCOPED_TRACE(name);
        expectSameField(mesh, built);
    }
    // The arrays are checked against the kept geometry's counts, and messages name the arrays' file.
    const TetMesh mesh = buildTetMesh(first, FieldSelection{"p"});
    RawGrid shorter = arrays;
    shorter.pointData[0].values.pop_back();
    try {
        (void)meshField(mesh, first, shorter, FieldSelection{"p"});
        ADD_FAILURE() << "a point array one value short must be refused";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("later.vtu"), std::string::npos) << e.what();
    }
}

TEST(ReplaceField, ValuesAreCheckedAsTheBuilderChecksThem) {
    const RawGrid first = mixedGrid(1);
    RawGrid later = mixedGrid(2);
    later.pointData[0].values[4] = INFINITY;
    const TetMesh mesh = buildTetMesh(first, FieldSelection{"p"});
    EXPECT_THROW((void)meshField(mesh, later, FieldSelection{"p"}), InputError);
    EXPECT_THROW((void)meshField(mesh, later, FieldSelection{"nope"}), InputError);
    RawGrid fewer = later;
    fewer.points.resize(fewer.points.size() - 3);
    EXPECT_THROW((void)meshField(mesh, fewer, FieldSelection{"c"}), std::logic_error);
}

TEST(ReplaceField, SameGeometryComparesPointsAndCellsBitForBit) {
    const RawGrid a = mixedGrid(1);
    EXPECT_TRUE(sameGeometry(a, mixedGrid(2))) << "other fields, the same points and cells";
    RawGrid moved = a;
    moved.points[5] = std::nextafter(moved.points[5], 10.0);
    EXPECT_FALSE(sameGeometry(a, moved));
    RawGrid renumbered = a;
    std::swap(renumbered.connectivity[3], renumbered.connectivity[4]);
    EXPECT_FALSE(sameGeometry(a, renumbered));
    RawGrid retyped = a;
    retyped.types[0] = kVtkQuad;
    EXPECT_FALSE(sameGeometry(a, retyped));
    RawGrid fewer = a;
    fewer.types.pop_back();
    fewer.offsets.pop_back();
    EXPECT_FALSE(sameGeometry(a, fewer));
}

// A tetrahedral box of n^3 cubes (six tetrahedra each), point data "p" and cell data "c" from `seed`: enough
// tetrahedra for several blocks.
RawGrid box(int n, double seed) {
    RawGrid g;
    g.source = "box.vtu";
    const int m = n + 1;
    for (int z = 0; z < m; ++z)
        for (int y = 0; y < m; ++y)
            for (int x = 0; x < m; ++x) g.points.insert(g.points.end(), {double(x), double(y), double(z)});
    auto id = [m](int x, int y, int z) { return static_cast<std::int64_t>(x + m * (y + m * z)); };
    g.offsets.push_back(0);
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const std::int64_t h[8] = {id(x, y, z),         id(x + 1, y, z),         id(x + 1, y + 1, z),
                                           id(x, y + 1, z),     id(x, y, z + 1),         id(x + 1, y, z + 1),
                                           id(x + 1, y + 1, z + 1), id(x, y + 1, z + 1)};
                g.connectivity.insert(g.connectivity.end(), h, h + 8);
                g.offsets.push_back(static_cast<std::int64_t>(g.connectivity.size()));
                g.types.push_back(kVtkHexahedron);
            }
    DataArray p{"p", 1, {}}, c{"c", 1, {}};
    for (std::size_t i = 0; i < g.pointCount(); ++i) p.values.push_back(std::sin(seed + 0.37 * static_cast<double>(i)));
    for (std::size_t i = 0; i < g.cellCount(); ++i) c.values.push_back(std::cos(seed * 2 + 0.11 * static_cast<double>(i)));
    g.pointData.push_back(p);
    g.cellData.push_back(c);
    return g;
}

TEST(PartitionSetField, TheBlocksOfAPartitionBuiltOnTheNewField) {
    const RawGrid first = box(6, 1), later = box(6, 2);
    for (const char* name : {"p", "c"})
        for (const char* from : {"p", "c"}) {
            SCOPED_TRACE(std::string(from) + " -> " + name);
            TetMesh mesh = buildTetMesh(first, FieldSelection{from});
            Partition partition = buildPartition(mesh, 3, {.replaceableField = true});
            ASSERT_TRUE(partition.fieldReplaceable());
            replaceField(mesh, meshField(mesh, later, FieldSelection{name}));
            partition.setField(mesh);
            const Partition built = buildPartition(buildTetMesh(later, FieldSelection{name}), 3);
            EXPECT_EQ(partition.cellData(), built.cellData());
            ASSERT_EQ(partition.blockCount(), built.blockCount());
            ASSERT_GT(built.blockCount(), 4u);
            for (std::size_t b = 0; b < built.blockCount(); ++b) {
                const CellBlock& got = partition.blocks()[b];
                const CellBlock& want = built.blocks()[b];
                EXPECT_EQ(got.pointScalar, want.pointScalar) << "block " << b;
                EXPECT_EQ(got.cellScalar, want.cellScalar) << "block " << b;
                EXPECT_EQ(got.scalarMin, want.scalarMin) << "block " << b;
                EXPECT_EQ(got.scalarMax, want.scalarMax) << "block " << b;
                EXPECT_EQ(got.x, want.x) << "block " << b;
            }
        }
}

TEST(PartitionSetField, RefusedWithoutTheSources) {
    TetMesh mesh = buildTetMesh(box(2, 1), FieldSelection{"p"});
    Partition partition = buildPartition(mesh, 1);
    EXPECT_FALSE(partition.fieldReplaceable());
    EXPECT_THROW(partition.setField(mesh), std::logic_error);
}

} // namespace
} // namespace ugvr::test
