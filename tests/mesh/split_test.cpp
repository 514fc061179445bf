// Conforming splitting of hexahedra, voxels, wedges and pyramids: the tables tile the reference cells, the
// min-vertex rule never needs a Steiner point, and meshes split into tetrahedra have no cracks (every interior
// triangle shared by exactly two tetrahedra, every boundary triangle used once) and keep their volume.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "../io/mesh_fixtures.h"
#include "mesh/cell_split.h"
#include "ugvr/mesh_io.h"

namespace ugvr::test {
namespace {

using detail::SplitKind;
using detail::SplitRule;

using Vec = std::array<double, 3>;

double det(const Vec& a, const Vec& b, const Vec& c, const Vec& d) {
    const Vec u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]},
        w{d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
}

using Face = std::array<std::int64_t, 3>;
Face sortedFace(std::int64_t a, std::int64_t b, std::int64_t c) {
    Face f{a, b, c};
    std::sort(f.begin(), f.end());
    return f;
}

// ------------------------------------------------------------------------------------------ the tables

TEST(MeshSplit, TablesTileTheReferenceCells) {
    const std::pair<SplitKind, double> kinds[] = {{SplitKind::Pyramid, 1.0 / 3}, {SplitKind::Wedge, 0.5}, {SplitKind::Hexahedron, 1.0}};
    for (const auto& [kind, volume] : kinds) {
        const SplitRule& r = detail::splitRule(kind);
        ASSERT_EQ(r.cases.size(), 1u << r.quadCount);
        std::vector<Vec> p(r.reference.begin(), r.reference.begin() + r.vertices);
        Vec centre{0, 0, 0};
        for (const auto& q : p) {
            for (int k = 0; k < 3; ++k) centre[k] += q[k] / r.vertices;
        }
        p.push_back(centre);
        for (unsigned pattern = 0; pattern < r.cases.size(); ++pattern) {
            SCOPED_TRACE("kind " + std::to_string(int(kind)) + " pattern " + std::to_string(pattern));
            const auto& sc = r.cases[pattern];
            double sum = 0;
            std::map<Face, int> faces;
            for (int t = 0; t < sc.tetCount; ++t) {
                const auto& tt = sc.tets[t];
                const double d = det(p[tt[0]], p[tt[1]], p[tt[2]], p[tt[3]]);
                EXPECT_GT(d, 1e-9);
                sum += d / 6;
                for (const auto& f : {sortedFace(tt[0], tt[1], tt[2]), sortedFace(tt[0], tt[1], tt[3]),
                                      sortedFace(tt[0], tt[2], tt[3]), sortedFace(tt[1], tt[2], tt[3])}) {
                    ++faces[f];
                }
            }
            EXPECT_NEAR(sum, volume, 1e-12);
            // The faces used once are exactly the cell's triangulated boundary for this pattern.
            std::set<Face> boundary;
            for (int t = 0; t < r.triangleCount; ++t) boundary.insert(sortedFace(r.triangles[t][0], r.triangles[t][1], r.triangles[t][2]));
            for (int q = 0; q < r.quadCount; ++q) {
                const auto& f = r.quads[q];
                if (pattern & (1u << q)) {
                    boundary.insert(sortedFace(f[1], f[2], f[3]));
                    boundary.insert(sortedFace(f[1], f[3], f[0]));
                } else {
                    boundary.insert(sortedFace(f[0], f[1], f[2]));
                    boundary.insert(sortedFace(f[0], f[2], f[3]));
                }
            }
            std::set<Face> once;
            for (const auto& [f, n] : faces) {
                EXPECT_LE(n, 2);
                if (n == 1) once.insert(f);
            }
            EXPECT_EQ(once, boundary);
        }
    }
}

TEST(MeshSplit, MinVertexRuleNeedsNoSteinerPoint) {
    // Dompierre et al.: with the min-vertex diagonals, every hexahedron splits into 5 or 6 tetrahedra and every
    // prism into 3, whatever the order of the global ids.
    const SplitRule& hex = detail::splitRule(SplitKind::Hexahedron);
    std::array<std::int64_t, 8> ids{};
    std::iota(ids.begin(), ids.end(), 0);
    std::map<int, int> counts;
    do {
        const auto& sc = hex.cases[detail::splitPattern(hex, ids.data())];
        ASSERT_FALSE(sc.needsCentre);
        ++counts[sc.tetCount];
    } while (std::next_permutation(ids.begin(), ids.end()));
    EXPECT_EQ(counts.size(), 2u);
    EXPECT_GT(counts[5], 0);
    EXPECT_GT(counts[6], 0);
    const SplitRule& wedge = detail::splitRule(SplitKind::Wedge);
    std::array<std::int64_t, 6> w{};
    std::iota(w.begin(), w.end(), 0);
    do {
        const auto& sc = wedge.cases[detail::splitPattern(wedge, w.data())];
        ASSERT_FALSE(sc.needsCentre);
        ASSERT_EQ(sc.tetCount, 3);
    } while (std::next_permutation(w.begin(), w.end()));
    // The twisted prisms (all three quads cut "the same way round") are the ones that need the centre.
    int twisted = 0;
    for (const auto& sc : wedge.cases) twisted += sc.needsCentre;
    EXPECT_EQ(twisted, 2);
}

TEST(MeshSplit, QuadFacesAreCutThroughTheirSmallestId) {
    // One hexahedron (and one wedge) with shuffled ids: on each quadrilateral face, the endpoints of the diagonal
    // through the face's smallest id share a tetrahedron, those of the other diagonal do not.
    const std::array<std::array<int, 4>, 6> hexFaces{{{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
    const std::array<std::array<int, 4>, 3> wedgeFaces{{{0, 3, 4, 1}, {0, 2, 5, 3}, {1, 4, 5, 2}}};
    const std::vector<double> cube{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
    const std::vector<double> prism{0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 1, 1, 1, 0, 1};
    std::mt19937 rng(42);
    for (int round = 0; round < 200; ++round) {
        const bool hex = round % 2 == 0;
        const int n = hex ? 8 : 6;
        std::vector<std::int64_t> ids(n);
        std::iota(ids.begin(), ids.end(), 0);
        std::shuffle(ids.begin(), ids.end(), rng);
        RawGrid g;
        g.points.assign(3 * static_cast<std::size_t>(n), 0);
        for (int v = 0; v < n; ++v) {
            for (int k = 0; k < 3; ++k) g.points[3 * static_cast<std::size_t>(ids[v]) + k] = (hex ? cube : prism)[3 * v + k];
        }
        g.connectivity.assign(ids.begin(), ids.end());
        g.offsets = {0, n};
        g.types = {static_cast<std::uint8_t>(hex ? kVtkHexahedron : kVtkWedge)};
        const TetMesh m = buildTetMesh(g, {});
        ASSERT_EQ(m.report.invertedFixed, 0u);
        auto together = [&](std::int64_t a, std::int64_t b) {
            for (const auto& t : m.tets) {
                if (std::count(t.begin(), t.end(), a) && std::count(t.begin(), t.end(), b)) return true;
            }
            return false;
        };
        const int nf = hex ? 6 : 3;
        for (int f = 0; f < nf; ++f) {
            const auto& q = hex ? hexFaces[f] : wedgeFaces[f];
            const std::int64_t a = ids[q[0]], b = ids[q[1]], c = ids[q[2]], d = ids[q[3]];
            const bool throughAC = std::min(a, c) < std::min(b, d);
            EXPECT_EQ(together(a, c), throughAC) << "face " << f;
            EXPECT_EQ(together(b, d), !throughAC) << "face " << f;
        }
    }
}

// ------------------------------------------------------------------------------------------ meshes

struct Check {
    double volume = 0;
    std::size_t interiorFaces = 0, boundaryFaces = 0;
};

// Every face of the tetrahedra: a face on the box boundary used once, any other exactly twice.
Check checkConforming(const TetMesh& m, const Vec& lo, const Vec& hi) {
    Check c;
    std::map<Face, int> faces;
    for (const auto& t : m.tets) {
        const Vec p[4] = {{m.x[t[0]], m.y[t[0]], m.z[t[0]]}, {m.x[t[1]], m.y[t[1]], m.z[t[1]]},
                          {m.x[t[2]], m.y[t[2]], m.z[t[2]]}, {m.x[t[3]], m.y[t[3]], m.z[t[3]]}};
        const double d = det(p[0], p[1], p[2], p[3]);
        EXPECT_GT(d, 0);
        c.volume += d / 6;
        ++faces[sortedFace(t[0], t[1], t[2])];
        ++faces[sortedFace(t[0], t[1], t[3])];
        ++faces[sortedFace(t[0], t[2], t[3])];
        ++faces[sortedFace(t[1], t[2], t[3])];
    }
    auto onBoundary = [&](const Face& f) {
        for (int k = 0; k < 3; ++k) {
            for (const double plane : {lo[k], hi[k]}) {
                bool all = true;
                for (auto v : f) {
                    const double coord = k == 0 ? m.x[v] : k == 1 ? m.y[v] : m.z[v];
                    all &= std::abs(coord - plane) < 1e-12;
                }
                if (all) return true;
            }
        }
        return false;
    };
    std::size_t cracks = 0;
    for (const auto& [f, n] : faces) {
        if (onBoundary(f)) {
            ++c.boundaryFaces;
            if (n != 1) ++cracks;
        } else {
            ++c.interiorFaces;
            if (n != 2) ++cracks;
        }
    }
    EXPECT_EQ(cracks, 0u) << "faces used the wrong number of times (cracks or overlaps)";
    return c;
}

// A structured grid of nx * ny * nz unit-ish cubes; interior points jittered, point ids shuffled.
struct Lattice {
    int nx, ny, nz;
    std::vector<std::int64_t> id;  // lattice index -> global id
    RawGrid grid;
    Lattice(int x, int y, int z, unsigned seed, double jitter) : nx(x), ny(y), nz(z) {
        const int n = (nx + 1) * (ny + 1) * (nz + 1);
        id.resize(n);
        std::iota(id.begin(), id.end(), 0);
        std::mt19937 rng(seed);
        std::shuffle(id.begin(), id.end(), rng);
        std::uniform_real_distribution<double> u(-jitter, jitter);
        grid.points.assign(3 * static_cast<std::size_t>(n), 0);
        for (int k = 0; k <= nz; ++k) {
            for (int j = 0; j <= ny; ++j) {
                for (int i = 0; i <= nx; ++i) {
                    const bool inner = i > 0 && i < nx && j > 0 && j < ny && k > 0 && k < nz;
                    const auto g = static_cast<std::size_t>(at(i, j, k));
                    grid.points[3 * g] = i + (inner ? u(rng) : 0);
                    grid.points[3 * g + 1] = j + (inner ? u(rng) : 0);
                    grid.points[3 * g + 2] = k + (inner ? u(rng) : 0);
                }
            }
        }
        grid.offsets.push_back(0);
    }
    [[nodiscard]] std::int64_t at(int i, int j, int k) const { return id[static_cast<std::size_t>(i + (nx + 1) * (j + (ny + 1) * k))]; }
    // VTK hexahedron order of cube (i, j, k).
    [[nodiscard]] std::array<std::int64_t, 8> hex(int i, int j, int k) const {
        return {at(i, j, k),         at(i + 1, j, k),         at(i + 1, j + 1, k),     at(i, j + 1, k),
                at(i, j, k + 1),     at(i + 1, j, k + 1),     at(i + 1, j + 1, k + 1), at(i, j + 1, k + 1)};
    }
    void add(std::uint8_t type, std::initializer_list<std::int64_t> ids) { add(type, std::vector<std::int64_t>(ids)); }
    void add(std::uint8_t type, const std::vector<std::int64_t>& ids) {
        grid.connectivity.insert(grid.connectivity.end(), ids.begin(), ids.end());
        grid.offsets.push_back(static_cast<std::int64_t>(grid.connectivity.size()));
        grid.types.push_back(type);
    }
    std::int64_t addPoint(double x, double y, double z) {
        grid.points.insert(grid.points.end(), {x, y, z});
        return static_cast<std::int64_t>(grid.pointCount() - 1);
    }
};

// The 24 rotations of the cube as permutations of the VTK hexahedron's vertices: any of them lists the same
// hexahedron with the same orientation.
std::vector<std::array<int, 8>> cubeRotations() {
    const Vec corner[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    std::vector<std::array<int, 8>> out;
    const int axes[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (const auto& ax : axes) {
        for (int signs = 0; signs < 8; ++signs) {
            // p' = R p on the unit cube centred at 0.5: permutation ax with reflections `signs`.
            std::array<int, 8> perm{};
            for (int v = 0; v < 8; ++v) {
                Vec q{};
                for (int k = 0; k < 3; ++k) {
                    const double c = corner[v][ax[k]];
                    q[k] = (signs >> k) & 1 ? 1 - c : c;
                }
                for (int w = 0; w < 8; ++w) {
                    if (corner[w] == q) perm[v] = w;
                }
            }
            // Keep proper rotations only (positive orientation).
            if (det(corner[perm[0]], corner[perm[1]], corner[perm[3]], corner[perm[4]]) > 0) out.push_back(perm);
        }
    }
    return out;
}

TEST(MeshSplit, ShuffledHexGridIsConforming) {
    const auto rotations = cubeRotations();
    ASSERT_EQ(rotations.size(), 24u);
    for (unsigned seed = 1; seed <= 12; ++seed) {
        SCOPED_TRACE("seed " + std::to_string(seed));
        Lattice L(4, 3, 2, seed, 0.15);
        std::mt19937 rng(seed * 7919);
        for (int k = 0; k < L.nz; ++k) {
            for (int j = 0; j < L.ny; ++j) {
                for (int i = 0; i < L.nx; ++i) {
                    const auto h = L.hex(i, j, k);
                    const auto& rot = rotations[rng() % rotations.size()];  // list it from another corner
                    std::vector<std::int64_t> ids(8);
                    for (int v = 0; v < 8; ++v) ids[v] = h[rot[v]];
                    L.add(kVtkHexahedron, ids);
                }
            }
        }
        const TetMesh m = buildTetMesh(L.grid, {});
        EXPECT_EQ(m.report.invertedFixed, 0u);
        EXPECT_EQ(m.report.degenerateDropped, 0u);
        EXPECT_EQ(m.report.addedPoints, 0u);
        EXPECT_GE(m.tetCount(), 5u * 24);
        EXPECT_LE(m.tetCount(), 6u * 24);
        const Check c = checkConforming(m, {0, 0, 0}, {4, 3, 2});
        EXPECT_NEAR(c.volume, 24.0, 1e-12);
        EXPECT_EQ(c.boundaryFaces, 2u * 2 * (4 * 3 + 3 * 2 + 4 * 2));  // two triangles per boundary quad
    }
}

TEST(MeshSplit, VoxelsSplitLikeTheSameHexahedra) {
    Lattice L(3, 2, 2, 5, 0.0);
    RawGrid voxels = L.grid;
    for (int k = 0; k < L.nz; ++k) {
        for (int j = 0; j < L.ny; ++j) {
            for (int i = 0; i < L.nx; ++i) {
                const auto h = L.hex(i, j, k);
                L.add(kVtkHexahedron, {h.begin(), h.end()});
                // VTK voxel order: x fastest, then y, then z.
                voxels.connectivity.insert(voxels.connectivity.end(), {h[0], h[1], h[3], h[2], h[4], h[5], h[7], h[6]});
                voxels.offsets.push_back(static_cast<std::int64_t>(voxels.connectivity.size()));
                voxels.types.push_back(kVtkVoxel);
            }
        }
    }
    const TetMesh a = buildTetMesh(L.grid, {});
    const TetMesh b = buildTetMesh(voxels, {});
    EXPECT_EQ(b.report.invertedFixed, 0u);
    const Check c = checkConforming(b, {0, 0, 0}, {3, 2, 2});
    EXPECT_NEAR(c.volume, 12.0, 1e-12);
    auto asSets = [](const TetMesh& m) {
        std::set<std::array<std::int32_t, 4>> s;
        for (auto t : m.tets) {
            std::sort(t.begin(), t.end());
            s.insert(t);
        }
        return s;
    };
    EXPECT_EQ(asSets(a), asSets(b));
}

// Hexahedra, wedges (cube halves), pyramids (cube sixths around its centre) and tetrahedra (pyramids halved by
// the min-vertex diagonal of their base) in one conforming mesh.
TEST(MeshSplit, MixedHexWedgePyramidTetGridIsConforming) {
    for (unsigned seed = 1; seed <= 8; ++seed) {
        SCOPED_TRACE("seed " + std::to_string(seed));
        Lattice L(4, 4, 3, seed, 0.0);
        std::size_t tetCells = 0;
        for (int k = 0; k < L.nz; ++k) {
            for (int j = 0; j < L.ny; ++j) {
                for (int i = 0; i < L.nx; ++i) {
                    const auto h = L.hex(i, j, k);
                    const int kind = (i + 2 * j) % 3;
                    if (kind == 0) {
                        L.add(kVtkHexahedron, {h.begin(), h.end()});
                    } else if (kind == 1) {
                        // Two wedges on the bottom diagonal 0-2 (the same in the whole column, so the triangles
                        // of stacked cubes match). VTK order: (0, 1, 2) turns clockwise seen from its top face.
                        L.add(kVtkWedge, {h[0], h[2], h[1], h[4], h[6], h[5]});
                        L.add(kVtkWedge, {h[0], h[3], h[2], h[4], h[7], h[6]});
                    } else {
                        const std::int64_t c = L.addPoint(i + 0.5, j + 0.5, k + 0.5);
                        // Cube faces, outward; a pyramid's base turns the other way (its normal points at the apex).
                        const std::array<std::array<int, 4>, 6> faces{{{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                                       {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
                        for (int f = 0; f < 6; ++f) {
                            const auto& q = faces[f];
                            const std::int64_t b[4] = {h[q[0]], h[q[3]], h[q[2]], h[q[1]]};
                            if ((f + k) % 3 == 0) {
                                // Two tetrahedra on the base diagonal through its smallest id.
                                const int m = static_cast<int>(std::min_element(b, b + 4) - b);
                                const std::int64_t a0 = b[m], a1 = b[(m + 1) % 4], a2 = b[(m + 2) % 4], a3 = b[(m + 3) % 4];
                                L.add(kVtkTetra, {a0, a1, a2, c});
                                L.add(kVtkTetra, {a0, a2, a3, c});
                                tetCells += 2;
                            } else {
                                L.add(kVtkPyramid, {b[0], b[1], b[2], b[3], c});
                            }
                        }
                    }
                }
            }
        }
        ASSERT_GT(tetCells, 0u);
        const TetMesh m = buildTetMesh(L.grid, {});
        EXPECT_EQ(m.report.invertedFixed, 0u);
        EXPECT_EQ(m.report.degenerateDropped, 0u);
        EXPECT_EQ(m.report.skippedCells, 0u);
        EXPECT_TRUE(m.report.cellsByType.count(kVtkWedge) && m.report.cellsByType.count(kVtkPyramid) &&
                    m.report.cellsByType.count(kVtkHexahedron) && m.report.cellsByType.count(kVtkTetra));
        const Check c = checkConforming(m, {0, 0, 0}, {4, 4, 3});
        EXPECT_NEAR(c.volume, 48.0, 1e-12);
    }
}

TEST(MeshSplit, VtkCellTypeSourceMeshes) {
    // vtkCellTypeSource's own cells filling [0, 2]^3: VTK's orientation conventions, VTK's conformity.
    for (const char* f : {"celltypes-hexahedron.vtu", "celltypes-wedge.vtu", "celltypes-pyramid.vtu", "celltypes-tetra.vtu"}) {
        SCOPED_TRACE(f);
        const RawGrid g = readGrid((meshFixturesDir() / f).string());
        const TetMesh m = buildTetMesh(g, {});
        EXPECT_EQ(m.report.invertedFixed, 0u);
        EXPECT_EQ(m.report.degenerateDropped, 0u);
        const Check c = checkConforming(m, {0, 0, 0}, {2, 2, 2});
        EXPECT_NEAR(c.volume, 8.0, 1e-12);
    }
}

TEST(MeshSplit, MixedFixtureKeepsVtkVolumes) {
    // The mixed fixture's hexahedron, voxel, wedge, pyramid and tetrahedra: total volume as VTK's
    // vtkCellSizeFilter computes it, nothing inverted.
    const RawGrid g = readGrid((meshFixturesDir() / "mixed-appended-raw-zlib-u64.vtu").string());
    const auto vols = expectedJson().at("mixedCellVolumes").get<std::vector<double>>();
    double expected = 0;
    for (std::size_t c = 0; c < g.cellCount(); ++c) {
        if (g.types[c] >= kVtkTetra && g.types[c] <= kVtkPyramid) expected += vols[c];
    }
    const TetMesh m = buildTetMesh(g, {"temperature", -1});
    double v = 0;
    for (const auto& t : m.tets) {
        v += det({m.x[t[0]], m.y[t[0]], m.z[t[0]]}, {m.x[t[1]], m.y[t[1]], m.z[t[1]]}, {m.x[t[2]], m.y[t[2]], m.z[t[2]]},
                 {m.x[t[3]], m.y[t[3]], m.z[t[3]]}) / 6;
    }
    EXPECT_NEAR(v, expected, 1e-12);
    EXPECT_NEAR(expected, 1 + 1 + 0.5 + 0.5 / 3 + 2 * 1.25 / 6, 1e-12);
    EXPECT_EQ(m.report.invertedFixed, 0u);
    EXPECT_EQ(m.report.skippedCells, 4u);
}

TEST(MeshSplit, CollapsedHexahedronGetsACentrePoint) {
    // Local vertices 0 and 3 share a point: the diagonal pattern then has no split on the cell's own vertices.
    RawGrid g;
    const Vec local[8] = {{0, 0.5, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0.5, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const std::int64_t ids[8] = {0, 1, 2, 0, 5, 4, 6, 7};
    g.points.assign(3 * 8, 0);
    for (int v = 0; v < 8; ++v) {
        for (int k = 0; k < 3; ++k) g.points[3 * static_cast<std::size_t>(ids[v]) + static_cast<std::size_t>(k)] = local[v][k];
    }
    g.connectivity.assign(ids, ids + 8);
    g.offsets = {0, 8};
    g.types = {kVtkHexahedron};
    g.pointData.push_back({"s", 1, {0, 1, 2, 3, 4, 5, 6, 7}});
    const SplitRule& hex = detail::splitRule(SplitKind::Hexahedron);
    ASSERT_TRUE(hex.cases[detail::splitPattern(hex, ids)].needsCentre);
    const TetMesh m = buildTetMesh(g, {"s", -1});
    EXPECT_EQ(m.report.addedPoints, 1u);
    ASSERT_EQ(m.pointCount(), 9u);
    Vec mean{0, 0, 0};
    double s = 0;
    for (int v = 0; v < 8; ++v) {
        for (int k = 0; k < 3; ++k) mean[k] += local[v][k] / 8;
        s += static_cast<double>(ids[v]) / 8;
    }
    EXPECT_DOUBLE_EQ(m.x[8], mean[0]);
    EXPECT_DOUBLE_EQ(m.y[8], mean[1]);
    EXPECT_DOUBLE_EQ(m.z[8], mean[2]);
    EXPECT_DOUBLE_EQ(m.scalars[8], s);
    EXPECT_EQ(m.tetCount() + m.report.degenerateDropped, 12u);
    EXPECT_GT(m.report.degenerateDropped, 0u);
    for (const auto& t : m.tets) EXPECT_TRUE(t[0] == 8 || t[1] == 8 || t[2] == 8 || t[3] == 8);
}

} // namespace
} // namespace ugvr::test
