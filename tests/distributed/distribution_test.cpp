// The arithmetic of the distributed renderer that needs no MPI: who gets which cells, the regions' visibility
// order, the sub-meshes, and the radix-k compositing schedule.
#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "test_meshes.h"
#include "distributed/distribution.h"
#include "ugvr/distributed.h"
#include "ugvr/view.h"

namespace ugvr {
namespace {

TetMesh jitteredCube(int n, std::uint32_t seed = 3) {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = n;
    spec.jitter = 0.2;
    spec.shuffle = true;
    spec.seed = seed;
    return test::boxGridMesh(spec, [](double x, double y, double z) { return 0.3 * x - 0.2 * y + 0.1 * z; });
}

std::array<double, 3> centroid(const TetMesh& m, std::size_t t) {
    std::array<double, 3> c{0, 0, 0};
    for (std::int32_t v : m.tets[t]) {
        c[0] += 0.25 * m.x[v];
        c[1] += 0.25 * m.y[v];
        c[2] += 0.25 * m.z[v];
    }
    return c;
}

bool inBox(const Bounds& b, const std::array<double, 3>& p) {
    for (int a = 0; a < 3; ++a)
        if (p[a] < b.lo[a] || p[a] > b.hi[a]) return false;
    return true;
}

TEST(DistributedPartition, RoundRobinGivesEveryCellToExactlyOneRank) {
    const TetMesh mesh = jitteredCube(8);  // 3072 tets
    for (int ranks : {1, 2, 3, 5, 8}) {
        const dist::Assignment a = dist::assignRoundRobin(mesh, ranks, 100);
        ASSERT_EQ(a.tets.size(), std::size_t(ranks));
        std::vector<int> seen(mesh.tetCount(), 0);
        for (const auto& list : a.tets) {
            EXPECT_TRUE(std::is_sorted(list.begin(), list.end()));
            for (std::int32_t t : list) ++seen[static_cast<std::size_t>(t)];
            // Blocks of at most 100 cells dealt in turn: every rank within a few blocks of the mean.
            EXPECT_NEAR(double(list.size()), double(mesh.tetCount()) / ranks, 200.0) << ranks << " ranks";
        }
        EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), std::ptrdiff_t(mesh.tetCount()));
    }
}

TEST(DistributedPartition, TinyMeshLeavesRanksEmpty) {
    const TetMesh mesh = jitteredCube(1);  // 6 tets, one block
    const dist::Assignment a = dist::assignRoundRobin(mesh, 4, 1024);
    EXPECT_EQ(a.tets[0].size(), 6u);
    for (int r = 1; r < 4; ++r) EXPECT_TRUE(a.tets[static_cast<std::size_t>(r)].empty());
    const dist::Assignment s = dist::assignSpatial(mesh, 8, true);  // more regions than cells
    std::size_t total = 0;
    for (const auto& l : s.tets) total += l.size();
    EXPECT_GE(total, 6u);
    EXPECT_EQ(s.regions.boxes.size(), 8u);
}

TEST(DistributedPartition, SpatialRegionsAreBalancedAndHoldTheirCells) {
    const TetMesh mesh = jitteredCube(8);
    for (int ranks : {1, 2, 3, 5, 6, 7, 8}) {
        const dist::Assignment ex = dist::assignSpatial(mesh, ranks, false);
        const dist::Assignment ov = dist::assignSpatial(mesh, ranks, true);
        std::vector<int> seen(mesh.tetCount(), 0);
        for (int r = 0; r < ranks; ++r) {
            const auto& list = ex.tets[static_cast<std::size_t>(r)];
            EXPECT_NEAR(double(list.size()), double(mesh.tetCount()) / ranks, 2.0) << ranks << " ranks, rank " << r;
            const Bounds& box = ex.regions.boxes[static_cast<std::size_t>(r)];
            const std::set<std::int32_t> overlapping(ov.tets[static_cast<std::size_t>(r)].begin(), ov.tets[static_cast<std::size_t>(r)].end());
            for (std::int32_t t : list) {
                ++seen[static_cast<std::size_t>(t)];
                EXPECT_TRUE(inBox(box, centroid(mesh, static_cast<std::size_t>(t))));
                EXPECT_TRUE(overlapping.count(t)) << "the overlapping share must include the exclusive one";
            }
        }
        EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), std::ptrdiff_t(mesh.tetCount()));
        // Every cell that reaches into a region is in that region's overlapping share.
        for (std::size_t t = 0; t < mesh.tetCount(); ++t)
            for (int r = 0; r < ranks; ++r) {
                const Bounds& box = ov.regions.boxes[static_cast<std::size_t>(r)];
                bool meets = true;
                for (int a = 0; a < 3; ++a) {
                    double lo = INFINITY, hi = -INFINITY;
                    for (std::int32_t v : mesh.tets[t]) {
                        const double p = a == 0 ? mesh.x[v] : (a == 1 ? mesh.y[v] : mesh.z[v]);
                        lo = std::min(lo, p);
                        hi = std::max(hi, p);
                    }
                    meets = meets && hi >= box.lo[a] && lo <= box.hi[a];
                }
                if (!meets) continue;
                const auto& l = ov.tets[static_cast<std::size_t>(r)];
                EXPECT_TRUE(std::binary_search(l.begin(), l.end(), static_cast<std::int32_t>(t)));
            }
    }
}

// Along any ray from the eye the regions must be met in the order frontToBack gives.
TEST(DistributedPartition, RegionOrderIsTheOrderRaysMeetThem) {
    const TetMesh mesh = jitteredCube(6);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int ranks : {2, 3, 5, 8}) {
        const dist::Assignment a = dist::assignSpatial(mesh, ranks, true);
        for (int trial = 0; trial < 20; ++trial) {
            // Eyes outside and inside the cube, perspective and parallel.
            const double reach = trial % 3 == 0 ? 0.7 : 3.5;
            const Vec3 eye{reach * u(rng), reach * u(rng), reach * u(rng) + (trial % 3 == 0 ? 0 : 0.1)};
            const bool parallel = trial % 4 == 1;
            const View view = makeView(test::lookAt(eye, {0.05, -0.02, 0.01}, {0, 0, 1}, 50, parallel ? 1.2 : 0), 24, 20);
            const std::vector<int> order = a.regions.frontToBack(view);
            ASSERT_EQ(order.size(), std::size_t(ranks));
            std::vector<int> position(static_cast<std::size_t>(ranks));
            for (int p = 0; p < ranks; ++p) position[static_cast<std::size_t>(order[static_cast<std::size_t>(p)])] = p;
            for (int j = 0; j < view.height; j += 3)
                for (int i = 0; i < view.width; i += 3) {
                    Vec3 o, d;
                    view.pixelRay(i, j, o, d);
                    int last = -1;
                    for (double t = 0; t < 12; t += 0.01) {
                        const Vec3 p = o + t * d;
                        for (int r = 0; r < ranks; ++r) {
                            const Bounds& b = a.regions.boxes[static_cast<std::size_t>(r)];
                            bool inside = true;
                            for (int ax = 0; ax < 3; ++ax) inside = inside && p[ax] > b.lo[ax] && p[ax] < b.hi[ax];
                            if (!inside) continue;
                            EXPECT_GE(position[static_cast<std::size_t>(r)], last) << ranks << " ranks, trial " << trial;
                            last = std::max(last, position[static_cast<std::size_t>(r)]);
                        }
                    }
                }
        }
    }
}

// Per-piece loading with the composite strategy builds the regions from centroids alone (every rank the same
// sample): from all of them it is assignSpatial's split, and from every 7th the regions still tile the mesh,
// each cell going to every region its bounding box meets.
TEST(DistributedPartition, RegionsFromCentroidsAreTheSpatialSplit) {
    const TetMesh mesh = jitteredCube(7);
    for (const int ranks : {1, 2, 3, 5}) {
        const dist::Assignment a = dist::assignSpatial(mesh, ranks, true);
        std::vector<double> c[3], s[3];
        for (std::size_t t = 0; t < mesh.tetCount(); ++t)
            for (int ax = 0; ax < 3; ++ax) {
                c[ax].push_back(centroid(mesh, t)[static_cast<std::size_t>(ax)]);
                if (t % 7 == 0) s[ax].push_back(c[ax].back());
            }
        const dist::RegionTree all = dist::regionsOfCentroids(c[0], c[1], c[2], ranks, mesh.bounds);
        ASSERT_EQ(all.nodes.size(), a.regions.nodes.size()) << ranks;
        for (std::size_t n = 0; n < all.nodes.size(); ++n) {
            EXPECT_EQ(all.nodes[n].axis, a.regions.nodes[n].axis);
            EXPECT_EQ(all.nodes[n].split, a.regions.nodes[n].split);
            EXPECT_EQ(all.nodes[n].rank, a.regions.nodes[n].rank);
        }
        const dist::RegionTree sampled = dist::regionsOfCentroids(s[0], s[1], s[2], ranks, mesh.bounds);
        std::vector<int> meets;
        std::size_t held = 0;
        for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
            dist::regionsMeetingCell(sampled, mesh, t, meets);
            ASSERT_FALSE(meets.empty()) << t;
            held += meets.size();
            EXPECT_TRUE(std::any_of(meets.begin(), meets.end(), [&](int r) {
                return inBox(sampled.boxes[static_cast<std::size_t>(r)], centroid(mesh, t));
            })) << "cell " << t << " misses the region of its centroid";
        }
        if (ranks > 1) {
            EXPECT_GT(held, mesh.tetCount());  // cells across the planes are held on both sides
        }
    }
}

TEST(DistributedPartition, SubMeshKeepsTheGlobalVertexOrder) {
    const TetMesh mesh = jitteredCube(4);
    const dist::Assignment a = dist::assignRoundRobin(mesh, 3, 20);
    for (const auto& list : a.tets) {
        const TetMesh part = dist::extractTets(mesh, list);
        ASSERT_EQ(part.tetCount(), list.size());
        EXPECT_EQ(part.scalarMin, mesh.scalarMin);
        EXPECT_EQ(part.scalarMax, mesh.scalarMax);
        // Local ids must compare as the global ones do: the projector's canonical order depends on it.
        for (std::size_t i = 0; i < list.size(); ++i)
            for (int k = 0; k < 4; ++k)
                for (int l = 0; l < 4; ++l) {
                    const auto& g = mesh.tets[static_cast<std::size_t>(list[i])];
                    EXPECT_EQ(part.tets[i][k] < part.tets[i][l], g[k] < g[l]);
                    EXPECT_EQ(part.x[part.tets[i][k]], mesh.x[g[k]]);
                    EXPECT_EQ(part.scalars[part.tets[i][k]], mesh.scalars[g[k]]);
                }
    }
}

TEST(DistributedPartition, PiecesGoToRanksContiguouslyEachOnce) {
    for (std::size_t pieces = 0; pieces <= 9; ++pieces)
        for (int ranks = 1; ranks <= 12; ++ranks) {
            std::size_t next = 0, most = 0, least = pieces;
            for (int r = 0; r < ranks; ++r) {
                const dist::PieceRange p = dist::piecesOfRank(pieces, ranks, r);
                EXPECT_EQ(p.first, next) << pieces << " pieces, " << ranks << " ranks, rank " << r;
                EXPECT_LE(p.first, p.end);
                next = p.end;
                most = std::max(most, p.end - p.first);
                least = std::min(least, p.end - p.first);
            }
            EXPECT_EQ(next, pieces);
            EXPECT_LE(most - std::min(least, most), 1u) << pieces << " pieces, " << ranks << " ranks";
        }
    // More ranks than pieces: each piece on its own rank, the others without.
    EXPECT_EQ(dist::piecesOfRank(2, 4, 0).end - dist::piecesOfRank(2, 4, 0).first, 0u);
    EXPECT_EQ(dist::piecesOfRank(2, 4, 1).first, 0u);
    EXPECT_EQ(dist::piecesOfRank(2, 4, 1).end, 1u);
}

TEST(DistributedComposite, RadixFactorsMultiplyToTheRankCount) {
    EXPECT_EQ(dist::radixFactors(1), std::vector<int>{});
    EXPECT_EQ(dist::radixFactors(8), (std::vector<int>{2, 2, 2}));
    EXPECT_EQ(dist::radixFactors(6), (std::vector<int>{2, 3}));
    EXPECT_EQ(dist::radixFactors(7), std::vector<int>{7});
    for (int p = 1; p <= 64; ++p) {
        int prod = 1;
        for (int k : dist::radixFactors(p)) prod *= k;
        EXPECT_EQ(prod, p);
    }
}

// A symbolic run of the schedule: every pixel of a held piece records which run of positions it is the
// composite of; compositing pieces that are not adjacent runs in order would be wrong.
TEST(DistributedComposite, RadixKCompositesEveryPixelOverAllPositionsInOrder) {
    struct Run {
        int first = 0, last = -1;
    };
    for (int ranks = 1; ranks <= 12; ++ranks)
        for (std::size_t pixels : {std::size_t{0}, std::size_t{1}, std::size_t{5}, std::size_t{97}}) {
            std::vector<std::vector<Run>> img(static_cast<std::size_t>(ranks), std::vector<Run>(pixels));
            std::vector<dist::PixelRange> held(static_cast<std::size_t>(ranks), dist::PixelRange{0, pixels});
            for (int p = 0; p < ranks; ++p)
                for (auto& r : img[static_cast<std::size_t>(p)]) r = {p, p};
            int stride = 1;
            for (int k : dist::radixFactors(ranks)) {
                auto next = img;
                std::vector<dist::PixelRange> nextHeld = held;
                for (int p = 0; p < ranks; ++p) {
                    const int digit = (p / stride) % k, base = p - digit * stride;
                    const dist::PixelRange h = held[static_cast<std::size_t>(p)];
                    const std::size_t n = h.end - h.begin;
                    const dist::PixelRange mine{h.begin + n * digit / k, h.begin + n * (digit + 1) / k};
                    for (int j = 0; j < k; ++j) {
                        const dist::PixelRange ph = held[static_cast<std::size_t>(base + j * stride)];
                        ASSERT_EQ(ph.begin, h.begin);
                        ASSERT_EQ(ph.end, h.end);
                    }
                    for (std::size_t i = mine.begin; i < mine.end; ++i) {
                        Run acc = img[static_cast<std::size_t>(base)][i];
                        for (int j = 1; j < k; ++j) {
                            const Run& b = img[static_cast<std::size_t>(base + j * stride)][i];
                            ASSERT_EQ(acc.last + 1, b.first) << "non-adjacent runs composited";
                            acc.last = b.last;
                        }
                        next[static_cast<std::size_t>(p)][i] = acc;
                    }
                    nextHeld[static_cast<std::size_t>(p)] = mine;
                }
                img = std::move(next);
                held = std::move(nextHeld);
                stride *= k;
            }
            std::vector<int> cover(pixels, 0);
            for (int p = 0; p < ranks; ++p) {
                const dist::PixelRange r = dist::radixFinalRange(ranks, p, pixels);
                EXPECT_EQ(r.begin, held[static_cast<std::size_t>(p)].begin);
                EXPECT_EQ(r.end, held[static_cast<std::size_t>(p)].end);
                for (std::size_t i = r.begin; i < r.end; ++i) {
                    ++cover[i];
                    EXPECT_EQ(img[static_cast<std::size_t>(p)][i].first, 0);
                    EXPECT_EQ(img[static_cast<std::size_t>(p)][i].last, ranks - 1);
                }
            }
            EXPECT_EQ(std::count(cover.begin(), cover.end(), 1), std::ptrdiff_t(pixels));
        }
}

} // namespace
} // namespace ugvr
