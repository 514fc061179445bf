// Boundary and wall extraction: the faces of exactly one tetrahedron, and of those the ones not lying in a plane of
// the bounding box (docs/scene-format.md, "surfaces").
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "test_meshes.h"
#include "test_support.h"
#include "ugvr/mesh_io.h"
#include "ugvr/surface.h"

namespace ugvr {
namespace {

test::LinearField someField() {
    test::LinearField f;
    f.gradient = {0.3, -0.2, 0.5};
    return f;
}

// A 6^3 box of shuffled cells with an enclosed 2 x 2 x 2 cavity and one open corner notch of one cell.
TetMesh cavityAndNotchMesh() {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 6;
    spec.shuffle = true;
    spec.omitCell = [](int i, int j, int k) {
        return (i >= 2 && i < 4 && j >= 2 && j < 4 && k >= 2 && k < 4) || (i == 0 && j == 0 && k == 0);
    };
    return test::boxGridMesh(spec, someField());
}

TEST(BoundaryFaces, ACubeHasTwoTrianglesPerSquareOfItsSides) {
    for (const bool shuffle : {false, true}) {
        test::BoxGridSpec spec;
        spec.nx = 3, spec.ny = 4, spec.nz = 5;
        spec.shuffle = shuffle;
        const TetMesh mesh = test::boxGridMesh(spec, someField());
        const SurfaceMesh boundary = extractBoundary(mesh, BoundaryFaces::All);
        EXPECT_EQ(boundary.triangleCount(), 2u * 2 * (3 * 4 + 4 * 5 + 3 * 5));
        // Every face of the box lies in a plane of its bounding box: no walls.
        EXPECT_EQ(extractBoundary(mesh, BoundaryFaces::Walls).triangleCount(), 0u);
        // No face twice.
        std::set<std::array<std::int32_t, 3>> seen;
        for (auto t : boundary.triangles) {
            std::sort(t.begin(), t.end());
            EXPECT_TRUE(seen.insert(t).second);
        }
    }
}

TEST(BoundaryFaces, WallsAreTheCavitysAndTheCornerNotchsFaces) {
    const TetMesh mesh = cavityAndNotchMesh();
    const SurfaceMesh walls = extractBoundary(mesh, BoundaryFaces::Walls);
    // Cavity: 6 sides of 2 x 2 squares; notch: its 3 inner squares. Two triangles a square.
    EXPECT_EQ(walls.triangleCount(), 2u * (6 * 4 + 3));
    // Only the points the walls use (the cavity's 26, the notch's 7), each with the field's value there.
    EXPECT_EQ(walls.pointCount(), 26u + 7u);
    ASSERT_EQ(walls.pointScalars.size(), walls.pointCount());
    for (std::size_t p = 0; p < walls.pointCount(); ++p)
        EXPECT_NEAR(walls.pointScalars[p], someField()(walls.x[p], walls.y[p], walls.z[p]), 1e-12);
    EXPECT_EQ(walls.origin, "walls");
    // Boundary: the six outer sides less the notch's three outer squares, plus the walls.
    EXPECT_EQ(extractBoundary(mesh, BoundaryFaces::All).triangleCount(), 2u * (6 * 36 - 3) + walls.triangleCount());
    const BoundaryCounts counts = countBoundaryFaces(mesh);
    EXPECT_EQ(counts.boundary, 2u * (6 * 36 - 3) + walls.triangleCount());
    EXPECT_EQ(counts.walls, walls.triangleCount());
}

TEST(BoundaryFaces, CellDataGivesEachWallItsCellsValue) {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 3;
    spec.omitCell = [](int i, int j, int k) { return i == 1 && j == 1 && k == 1; };
    TetMesh mesh = test::boxGridMesh(spec, someField());
    mesh.association = FieldAssociation::Cell;
    mesh.scalars.resize(mesh.tetCount());
    for (std::size_t t = 0; t < mesh.tetCount(); ++t) mesh.scalars[t] = static_cast<double>(t);
    const SurfaceMesh walls = extractBoundary(mesh, BoundaryFaces::Walls);
    ASSERT_EQ(walls.triangleCount(), 12u);
    ASSERT_EQ(walls.triangleScalars.size(), 12u);
    EXPECT_TRUE(walls.pointScalars.empty());
    // Each wall's value is that of the one tetrahedron having all three of its vertices.
    for (std::size_t w = 0; w < walls.triangleCount(); ++w) {
        const std::size_t t = static_cast<std::size_t>(walls.triangleScalars[w]);
        const auto& tet = mesh.tets[t];
        for (const std::int32_t v : walls.triangles[w]) {
            bool found = false;
            for (const std::int32_t u : tet)
                found = found || (mesh.x[u] == walls.x[v] && mesh.y[u] == walls.y[v] && mesh.z[u] == walls.z[v]);
            EXPECT_TRUE(found);
        }
    }
}

// On the ONERA M6 mesh the walls are the wing and nothing else: not the far field, not the y = 0 symmetry plane.
TEST(BoundaryFaces, OneraWallsAreTheWing) {
    const auto path = test::bundledDataDir() / "onera-m6-small.vtu";
    const TetMesh mesh = buildTetMesh(readGrid(path.string()), FieldSelection{"Cp", -1});
    const SurfaceMesh walls = extractBoundary(mesh, BoundaryFaces::Walls);
    const SurfaceMesh boundary = extractBoundary(mesh, BoundaryFaces::All);
    ASSERT_GT(walls.triangleCount(), 1000u);
    EXPECT_LT(walls.triangleCount(), boundary.triangleCount());
    // The wing: root chord about 0.81, semi-span about 1.5, thin; the far field is many chords away.
    Bounds wing{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
    for (const auto& t : walls.triangles)
        for (const std::int32_t v : t) {
            const double p[3] = {walls.x[v], walls.y[v], walls.z[v]};
            for (int a = 0; a < 3; ++a) {
                wing.lo[a] = std::min(wing.lo[a], p[a]);
                wing.hi[a] = std::max(wing.hi[a], p[a]);
            }
        }
    EXPECT_LT(wing.hi[0] - wing.lo[0], 1.5);
    EXPECT_LT(wing.hi[1] - wing.lo[1], 1.6);
    EXPECT_LT(wing.hi[2] - wing.lo[2], 0.2);
    EXPECT_GT(mesh.bounds.hi[0] - mesh.bounds.lo[0], 5.0);
    // Closed but for the root, which lies in the symmetry plane: every edge is shared by two walls except the
    // root's, whose vertices all lie at y = 0.
    std::map<std::pair<std::int32_t, std::int32_t>, int> edges;
    for (auto t : walls.triangles) {
        std::sort(t.begin(), t.end());
        ++edges[{t[0], t[1]}], ++edges[{t[1], t[2]}], ++edges[{t[0], t[2]}];
    }
    for (const auto& [e, n] : edges) {
        if (n == 2) continue;
        EXPECT_EQ(n, 1);
        EXPECT_NEAR(walls.y[e.first], mesh.bounds.lo[1], 1e-9);
        EXPECT_NEAR(walls.y[e.second], mesh.bounds.lo[1], 1e-9);
    }
}

void expectSameSurface(const SurfaceMesh& a, const SurfaceMesh& b) {
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.z, b.z);
    EXPECT_EQ(a.triangles, b.triangles);
    EXPECT_EQ(a.pointScalars, b.pointScalars);
    EXPECT_EQ(a.triangleScalars, b.triangleScalars);
    EXPECT_EQ(a.fieldName, b.fieldName);
    EXPECT_EQ(a.origin, b.origin);
}

// The walls filtered from the boundary (what the render command does, matching the faces once for the scene's
// check and the surfaces) are the walls extractBoundary matches itself, to the bit: points, order, field.
TEST(BoundaryFaces, WallsOfTheBoundaryAreTheWallsExtracted) {
    {
        SCOPED_TRACE("cavity and notch, point data, shuffled");
        const TetMesh mesh = cavityAndNotchMesh();
        const SurfaceMesh walls = wallsOf(extractBoundary(mesh, BoundaryFaces::All), mesh.bounds);
        ASSERT_EQ(walls.triangleCount(), 2u * (6 * 4 + 3));
        expectSameSurface(walls, extractBoundary(mesh, BoundaryFaces::Walls));
    }
    {
        SCOPED_TRACE("cell data");
        test::BoxGridSpec spec;
        spec.nx = spec.ny = spec.nz = 3;
        spec.omitCell = [](int i, int j, int k) { return i == 1 && j == 1 && k == 1; };
        TetMesh mesh = test::boxGridMesh(spec, someField());
        mesh.association = FieldAssociation::Cell;
        mesh.scalars.resize(mesh.tetCount());
        for (std::size_t t = 0; t < mesh.tetCount(); ++t) mesh.scalars[t] = static_cast<double>(t);
        const SurfaceMesh walls = wallsOf(extractBoundary(mesh, BoundaryFaces::All), mesh.bounds);
        ASSERT_EQ(walls.triangleScalars.size(), 12u);
        expectSameSurface(walls, extractBoundary(mesh, BoundaryFaces::Walls));
    }
    {
        SCOPED_TRACE("ONERA M6 (small)");
        const auto path = test::bundledDataDir() / "onera-m6-small.vtu";
        const TetMesh mesh = buildTetMesh(readGrid(path.string()), FieldSelection{"Cp", -1});
        const SurfaceMesh walls = wallsOf(extractBoundary(mesh, BoundaryFaces::All), mesh.bounds);
        ASSERT_GT(walls.triangleCount(), 1000u);
        expectSameSurface(walls, extractBoundary(mesh, BoundaryFaces::Walls));
    }
}

// A time step on a kept mesh: the boundary's field refreshed from another field (point data, then cell data) is
// the boundary extracted from the mesh with that field, and the same faces and points.
TEST(BoundaryFaces, ARefreshedFieldIsTheBoundaryExtractedWithIt) {
    TetMesh mesh = cavityAndNotchMesh();
    BoundaryFieldSource source;
    SurfaceMesh boundary = extractBoundary(mesh, BoundaryFaces::All, source);
    const std::vector<double> before = boundary.pointScalars;
    for (std::size_t p = 0; p < mesh.pointCount(); ++p) mesh.scalars[p] = std::sin(static_cast<double>(p)) * 7;
    mesh.fieldName = "other";
    refreshBoundaryField(boundary, source, mesh);
    SurfaceMesh expected = extractBoundary(mesh, BoundaryFaces::All);
    EXPECT_NE(boundary.pointScalars, before) << "the field changed";
    EXPECT_EQ(boundary.pointScalars, expected.pointScalars);
    EXPECT_TRUE(boundary.triangleScalars.empty());
    EXPECT_EQ(boundary.triangles, expected.triangles);
    EXPECT_EQ(boundary.x, expected.x);
    EXPECT_EQ(boundary.fieldName, "other");
    mesh.association = FieldAssociation::Cell;
    mesh.scalars.resize(mesh.tetCount());
    for (std::size_t t = 0; t < mesh.tetCount(); ++t) mesh.scalars[t] = static_cast<double>(t % 17);
    refreshBoundaryField(boundary, source, mesh);
    expected = extractBoundary(mesh, BoundaryFaces::All);
    EXPECT_EQ(boundary.triangleScalars, expected.triangleScalars);
    EXPECT_TRUE(boundary.pointScalars.empty());
    // The walls taken from the refreshed boundary are the walls extracted.
    EXPECT_EQ(wallsOf(boundary, mesh.bounds).triangleScalars, extractBoundary(mesh, BoundaryFaces::Walls).triangleScalars);
}

TEST(BoundaryFaces, ARefreshFromAnotherMeshIsALogicError) {
    const TetMesh mesh = cavityAndNotchMesh();
    BoundaryFieldSource source;
    SurfaceMesh boundary = extractBoundary(mesh, BoundaryFaces::All, source);
    source.points.pop_back();
    EXPECT_THROW(refreshBoundaryField(boundary, source, mesh), std::logic_error);
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 2;
    const TetMesh small = test::boxGridMesh(spec, someField());
    BoundaryFieldSource fine;
    SurfaceMesh b = extractBoundary(mesh, BoundaryFaces::All, fine);
    EXPECT_THROW(refreshBoundaryField(b, fine, small), std::logic_error);
}

} // namespace
} // namespace ugvr
