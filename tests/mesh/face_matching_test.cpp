// Boundary face matching on all cores (mesh/face_matching.h) against a plain serial count of every face: the same
// faces, in the same order, with the same tetrahedra, whatever the thread count, range width and scratch size.
#include <algorithm>
#include <map>
#include <numbers>

#include <gtest/gtest.h>

#include "mesh/face_matching.h"
#include "test_meshes.h"
#include "test_support.h"
#include "ugvr/mesh_io.h"
#include "ugvr/surface.h"

namespace ugvr {
namespace {

using detail::MatchedFace;

// Every face (sorted vertex triple) with the tetrahedra holding it, in a map; those held once, in its order.
std::vector<MatchedFace> serialBoundary(const TetMesh& mesh) {
    std::map<std::array<std::int32_t, 3>, std::vector<std::uint32_t>> holders;
    for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
        std::array<std::int32_t, 4> v = mesh.tets[t];
        std::sort(v.begin(), v.end());
        for (int skip = 0; skip < 4; ++skip) {
            std::array<std::int32_t, 3> f{};
            for (int k = 0, n = 0; k < 4; ++k)
                if (k != skip) f[n++] = v[k];
            holders[f].push_back(static_cast<std::uint32_t>(t));
        }
    }
    std::vector<MatchedFace> out;
    for (const auto& [f, tets] : holders)
        if (tets.size() == 1) out.push_back({f, tets[0]});
    return out;
}

// `scratch` bytes: 1 puts every range in its own wave (the tetrahedra streamed once for each), 0 the default.
void expectMatchesSerial(const TetMesh& mesh, std::initializer_list<std::size_t> scratches = {1, 4096, 0}) {
    const std::vector<MatchedFace> expected = serialBoundary(mesh);
    for (const unsigned threads : {1u, 2u, 3u, 7u})
        for (const unsigned bits : {0u, 3u, 10u})
            for (const std::size_t scratch : scratches) {
                SCOPED_TRACE(testing::Message() << threads << " threads, 2^" << bits << " vertices a range, scratch "
                                                << scratch);
                const auto got = detail::matchBoundaryFaces(mesh, {threads, scratch, bits});
                ASSERT_EQ(got.size(), expected.size());
                for (std::size_t i = 0; i < got.size(); ++i) {
                    ASSERT_EQ(got[i].v, expected[i].v) << "face " << i;
                    ASSERT_EQ(got[i].tet, expected[i].tet) << "face " << i;
                }
            }
}

// A mesh of the given tetrahedra on points with arbitrary coordinates (the matching reads only the ids).
TetMesh meshOf(std::size_t points, std::vector<std::array<std::int32_t, 4>> tets) {
    TetMesh mesh;
    for (std::size_t p = 0; p < points; ++p) {
        mesh.x.push_back(static_cast<double>(p));
        mesh.y.push_back(static_cast<double>(p * p % 7));
        mesh.z.push_back(static_cast<double>(p % 3));
    }
    mesh.tets = std::move(tets);
    mesh.scalars.assign(points, 0.0);
    return mesh;
}

TEST(FaceMatching, ABoxWithACavityAndANotchMatchesTheSerialCount) {
    test::BoxGridSpec spec;
    spec.nx = 6, spec.ny = 5, spec.nz = 4;
    spec.shuffle = true;
    spec.omitCell = [](int i, int j, int k) { return (i >= 2 && i < 4 && j >= 2 && j < 4 && k >= 1 && k < 3) || (i + j + k == 0); };
    const TetMesh mesh = test::boxGridMesh(spec, [](double x, double, double) { return x; });
    expectMatchesSerial(mesh);
    // Shared faces are left out: two triangles a square of the outer sides, the notch's and the cavity's.
    EXPECT_EQ(serialBoundary(mesh).size(), 2u * (2 * (6 * 5 + 5 * 4 + 6 * 4) + 2 * (2 * 2 + 2 * 2 + 2 * 2)));
}

// Three tetrahedra on one face (a non-manifold mesh): that face is neither interior nor boundary and is not
// listed; the three tetrahedra's other faces are boundary faces, and a fourth tetrahedron glued to one of them
// shares it normally. Vertex orders are scrambled, and the ids are not those of the tetrahedra's order.
TEST(FaceMatching, AFaceOfThreeTetrahedraIsNotABoundaryFace) {
    const TetMesh mesh = meshOf(8, {{7, 2, 5, 0}, {5, 7, 2, 4}, {2, 1, 7, 5}, {0, 6, 5, 2}, {3, 6, 0, 5}});
    expectMatchesSerial(mesh);
    const auto faces = detail::matchBoundaryFaces(mesh);
    for (const MatchedFace& f : faces) EXPECT_NE(f.v, (std::array<std::int32_t, 3>{2, 5, 7}));
    // 5 x 4 face slots: 257 three times, 025 and 056 twice each; the other 13 once.
    EXPECT_EQ(faces.size(), 13u);
    const SurfaceMesh boundary = extractBoundary(mesh, BoundaryFaces::All);
    EXPECT_EQ(boundary.triangleCount(), 13u);
}

// A vertex shared by a hundred tetrahedra (a double fan around an axis), smallest id or largest: its bucket holds
// hundreds of faces, where the matcher hashes before it sorts.
TEST(FaceMatching, AHighValenceVertexMatchesTheSerialCount) {
    constexpr int kRing = 50;
    for (const bool centreFirst : {true, false}) {
        SCOPED_TRACE(centreFirst ? "centre 0" : "centre last");
        const std::int32_t centre = centreFirst ? 0 : kRing + 2;
        const std::int32_t base = centreFirst ? 1 : 0;  // ring i is base + i, the two apexes base + kRing, + 1
        std::vector<std::array<std::int32_t, 4>> tets;
        for (int i = 0; i < kRing; ++i) {
            const std::int32_t a = base + i, b = base + (i + 1) % kRing;
            tets.push_back({centre, base + kRing, a, b});
            tets.push_back({b, centre, a, base + kRing + 1});
        }
        expectMatchesSerial(meshOf(kRing + 3, tets));
        EXPECT_EQ(serialBoundary(meshOf(kRing + 3, tets)).size(), 2u * kRing);  // the outer cone faces
    }
}

TEST(FaceMatching, OneraM6MatchesTheSerialCount) {
    const auto path = test::bundledDataDir() / "onera-m6-small.vtu";
    const TetMesh mesh = buildTetMesh(readGrid(path.string()), FieldSelection{"Cp", -1});
    expectMatchesSerial(mesh, {std::size_t{64} << 10, 0});  // waves of 64 KiB: a few dozen
}

TEST(FaceMatching, AnEmptyMeshHasNoFaces) {
    EXPECT_TRUE(detail::matchBoundaryFaces(TetMesh{}).empty());
    EXPECT_TRUE(detail::matchBoundaryFaces(meshOf(4, {}), {3, 0, 0}).empty());
}

} // namespace
} // namespace ugvr
