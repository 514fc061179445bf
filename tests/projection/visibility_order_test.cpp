// The per-view visibility order of a block's tetrahedra (VisibilitySorter, MPVO over the block's face
// adjacency): in a convex mesh every ray must then meet the tetrahedra front to back, so that each segment
// begins exactly where the ray's previous one ended. The block tree's centroid order, for contrast, does not.
#include <algorithm>
#include <map>

#include <gtest/gtest.h>

#include "projection/tet_projector.h"
#include "test_meshes.h"
#include "partition/cell_blocks.h"

namespace ugvr {
namespace {

TetMesh jitteredBox(int n, std::function<bool(int, int, int)> omit = {}) {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = n;
    spec.jitter = 0.15;
    spec.shuffle = true;
    spec.omitCell = std::move(omit);
    return test::boxGridMesh(spec, [](double x, double y, double z) { return x - y + 0.5 * z; });
}

// Blocks of 16-bit local indices (their faces linked through a sort) and, for n = 41 in one block, of 32-bit ones
// (through a hash table).
TEST(BlockAdjacency, LinksEverySharedFaceBothWays) {
    for (const int n : {5, 41}) {
        const TetMesh mesh = jitteredBox(n);
        for (int levels : {0, 3}) {
            if (n == 41 && levels > 0) continue;
            const Partition partition = buildPartition(mesh, levels);
            if (n == 41) {
                ASSERT_TRUE(partition.blocks().at(0).wideIndices());
            }
            std::size_t boundary = 0;
            for (const CellBlock& b : partition.blocks()) {
                ASSERT_EQ(b.faceNeighbor.size(), 4 * b.tetCount());
                auto vertex = [&](std::size_t t, int k) -> std::uint32_t {
                    const std::size_t i = 4 * t + static_cast<std::size_t>(k);
                    return b.wideIndices() ? b.tetVertices32[i] : b.tetVertices16[i];
                };
                for (std::size_t slot = 0; slot < b.faceNeighbor.size(); ++slot) {
                    const std::int32_t across = b.faceNeighbor[slot];
                    if (across < 0) {
                        ++boundary;
                        continue;
                    }
                    ASSERT_EQ(b.faceNeighbor[static_cast<std::size_t>(across)], static_cast<std::int32_t>(slot));
                    const std::size_t t = slot / 4, u = static_cast<std::size_t>(across) / 4;
                    const int f = static_cast<int>(slot % 4), g = across % 4;
                    ASSERT_NE(t, u);
                    std::vector<std::uint32_t> a, c;
                    for (int k = 0; k < 4; ++k) {
                        if (k != f) a.push_back(vertex(t, k));
                        if (k != g) c.push_back(vertex(u, k));
                    }
                    EXPECT_EQ(a, c) << "slot " << slot;  // the same three vertices, in the same (ascending) order
                }
            }
            // One block: only the box's 6 n^2 squares, two triangles each, lie on the boundary. More blocks: more
            // (the faces between blocks, linked as remote faces).
            if (levels == 0)
                EXPECT_EQ(boundary, static_cast<std::size_t>(12 * n * n));
            else
                EXPECT_GT(boundary, static_cast<std::size_t>(12 * n * n));
        }
    }
}

TEST(BlockAdjacency, LinksFacesBetweenBlocksBothWays) {
    const int n = 5;
    const TetMesh mesh = jitteredBox(n);
    const Partition partition = buildPartition(mesh, 3);
    const auto& blocks = partition.blocks();
    ASSERT_GT(blocks.size(), 4u);
    std::size_t boundary = 0, remote = 0;
    for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
        const CellBlock& b = blocks[bi];
        // A face's three vertices by their coordinates: the blocks number vertices each their own way.
        auto corners = [](const CellBlock& block, std::size_t slot) {
            std::vector<std::array<double, 3>> c;
            for (int k = 0; k < 4; ++k)
                if (k != static_cast<int>(slot % 4)) {
                    const std::size_t v = block.tetVertices16[4 * (slot / 4) + static_cast<std::size_t>(k)];
                    c.push_back({block.x[v], block.y[v], block.z[v]});
                }
            return c;
        };
        for (std::size_t slot = 0; slot < b.faceNeighbor.size(); ++slot) {
            const std::int32_t across = b.faceNeighbor[slot];
            if (across == -1) ++boundary;
            if (across >= -1) continue;
            ++remote;
            const CellBlock::RemoteFace& r = b.remoteFaces.at(static_cast<std::size_t>(-2 - across));
            ASSERT_NE(static_cast<std::size_t>(r.block), bi);
            const CellBlock& o = blocks.at(static_cast<std::size_t>(r.block));
            const std::int32_t back = o.faceNeighbor.at(static_cast<std::size_t>(r.slot));
            ASSERT_LE(back, -2);
            const CellBlock::RemoteFace& rb = o.remoteFaces.at(static_cast<std::size_t>(-2 - back));
            EXPECT_EQ(static_cast<std::size_t>(rb.block), bi);
            EXPECT_EQ(static_cast<std::size_t>(rb.slot), slot);
            EXPECT_EQ(corners(b, slot), corners(o, static_cast<std::size_t>(r.slot)));  // the same face, same order
        }
    }
    EXPECT_EQ(boundary, static_cast<std::size_t>(12 * n * n)) << "only the box's own boundary is left unlinked";
    EXPECT_GT(remote, 0u);
}

TEST(BlockAdjacency, AFaceHeldByThreeTetrahedraLinksNone) {
    // Overlapping cells: three tetrahedra on the triangle 0 1 2 (apexes 3, 4 and 5, the last two on the same
    // side), and a fourth beside them sharing the face 0 1 3 with the first only.
    TetMesh mesh;
    mesh.x = {0, 1, 0, 0.2, 0.2, 0.3, 1.0};
    mesh.y = {0, 0, 1, 0.2, 0.2, 0.3, 1.0};
    mesh.z = {0, 0, 0, 1.0, -1.0, -0.5, 1.0};
    mesh.scalars.assign(mesh.x.size(), 0.0);
    auto positive = [&](std::array<std::int32_t, 4> t) {
        auto d = [&](int i, int j) { return std::array<double, 3>{mesh.x[t[j]] - mesh.x[t[i]], mesh.y[t[j]] - mesh.y[t[i]], mesh.z[t[j]] - mesh.z[t[i]]}; };
        const auto a = d(0, 1), b = d(0, 2), c = d(0, 3);
        const double det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
        if (det < 0) std::swap(t[2], t[3]);
        return t;
    };
    mesh.tets = {positive({0, 1, 2, 3}), positive({0, 1, 2, 4}), positive({0, 1, 2, 5}), positive({0, 1, 3, 6})};
    const Partition partition = buildPartition(mesh, 0);
    ASSERT_EQ(partition.blocks().size(), 1u);
    const CellBlock& b = partition.blocks()[0];
    // The one link: the face 0 1 3 between the first and the fourth tetrahedron (in the block's order).
    int links = 0;
    for (std::size_t slot = 0; slot < b.faceNeighbor.size(); ++slot)
        if (b.faceNeighbor[slot] >= 0) {
            ++links;
            EXPECT_EQ(b.faceNeighbor[static_cast<std::size_t>(b.faceNeighbor[slot])], static_cast<std::int32_t>(slot));
            std::vector<int> face;
            for (int k = 0; k < 4; ++k)
                if (k != static_cast<int>(slot % 4)) face.push_back(b.tetVertices16[4 * (slot / 4) + static_cast<std::size_t>(k)]);
            EXPECT_EQ(face, (std::vector<int>{0, 1, 3})) << "local ids follow the global ones here";
        }
    EXPECT_EQ(links, 2) << "one face, linked both ways; the triangle 0 1 2 held by three links none";
}

// A SegmentConsumer (through StagedSink).
struct ChainSink {
    int width;
    std::map<std::uint32_t, std::vector<RaySegment>> byPixel;  // in arrival order
    void take(int, int, const RaySegment& s) { byPixel[s.pixel].push_back(s); }
    bool mayHide() const { return false; }
    bool hidden(int, int, int, int, float) const { return false; }
    // Pixels where some segment does not begin where the one before it (in arrival order) ended.
    [[nodiscard]] int outOfOrder() const {
        int bad = 0;
        for (const auto& [pixel, segs] : byPixel)
            for (std::size_t i = 1; i < segs.size(); ++i)
                if (segs[i].depthIn != segs[i - 1].depthOut) {
                    ++bad;
                    break;
                }
        return bad;
    }
};

// Projects one block holding the whole mesh in visibility order (sorted) or in its tree's order.
ChainSink project(const TetMesh& mesh, const View& view, bool sorted) {
    const Partition partition = buildPartition(mesh, 0);
    const ProjectionSetup setup = makeProjectionSetup(view, 10.0);
    const CellBlock& block = partition.blocks().at(0);
    TetProjector projector;
    ChainSink sink{view.width, {}};
    const std::uint32_t* order = sorted ? projector.sortBlock(block, view) : nullptr;
    if (order) {  // a permutation of the block's tetrahedra
        std::vector<std::uint32_t> seen(order, order + block.tetCount());
        std::sort(seen.begin(), seen.end());
        for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], i);
    }
    StagedSink<ChainSink> staged(sink, view.width);
    projector.projectBlock(block, setup, staged, order);
    EXPECT_EQ(projector.counters.anomalies, 0u);
    return sink;
}

// The views the convex-mesh order tests look from: outside in perspective, parallel, and the eye inside.
struct NamedView {
    const char* what;
    View view;
};
std::vector<NamedView> convexMeshViews() {
    return {
        {"perspective", makeView(test::lookAt({2.6, -3.1, 2.2}, {0, 0, 0}, {0, 0, 1}, 45), 96, 80)},
        {"parallel", makeView(test::lookAt({-3, 2, 1.5}, {0, 0, 0}, {0, 0, 1}, 30, 1.6), 90, 70)},
        {"eye inside", makeView(test::lookAt({0.31, -0.42, 0.17}, {0.5, 0.4, 0.3}, {0, 0, 1}, 70), 80, 64)},
    };
}

TEST(VisibilitySorter, RaysMeetTheTetrahedraOfAConvexMeshFrontToBack) {
    const TetMesh mesh = jitteredBox(7);
    const std::vector<NamedView> views = convexMeshViews();
    for (const auto& v : views) {
        const ChainSink sorted = project(mesh, v.view, true);
        EXPECT_GT(sorted.byPixel.size(), 1000u) << v.what;
        EXPECT_EQ(sorted.outOfOrder(), 0) << v.what;
        // The same segments as in the tree's order, which is not front to back along every ray.
        const ChainSink tree = project(mesh, v.view, false);
        EXPECT_EQ(tree.byPixel.size(), sorted.byPixel.size()) << v.what;
        EXPECT_GT(tree.outOfOrder(), 0) << v.what;
    }
}

// All blocks of a partition in the order across blocks, projected run by run into one sink.
ChainSink projectAcrossBlocks(const TetMesh& mesh, int levels, const View& view) {
    const Partition partition = buildPartition(mesh, levels);
    const ProjectionSetup setup = makeProjectionSetup(view, 10.0);
    const std::vector<std::uint8_t> takes(partition.blocks().size(), 1);
    CrossBlockOrder order;
    order.beginFrame(partition, takes);
    for (std::size_t b = 0; b < partition.blocks().size(); ++b) order.prepare(partition, static_cast<int>(b), view);
    const std::vector<OrderRun> runs = order.order(partition.frontToBack(view));
    EXPECT_LE(runs.size(), CrossBlockOrder::maxRuns(partition, takes));
    // The runs cover every tetrahedron of every block once.
    std::vector<std::vector<int>> seen(partition.blocks().size());
    for (std::size_t b = 0; b < seen.size(); ++b) seen[b].assign(partition.blocks()[b].tetCount(), 0);
    TetProjector projector;
    ChainSink sink{view.width, {}};
    std::vector<ProjectedVertices> vertices(partition.blocks().size());
    for (std::size_t b = 0; b < vertices.size(); ++b) transformBlock(partition.blocks()[b], setup, vertices[b]);
    for (const OrderRun& run : runs) {
        EXPECT_FALSE(run.whole);
        EXPECT_LT(run.begin, run.end);
        const std::uint32_t* list = order.blockOrder(run.block).data() + run.begin;
        for (std::uint32_t i = 0; i < run.end - run.begin; ++i) ++seen[static_cast<std::size_t>(run.block)].at(list[i]);
        StagedSink<ChainSink> staged(sink, view.width);
        projector.projectList(partition.blocks()[static_cast<std::size_t>(run.block)],
                              vertices[static_cast<std::size_t>(run.block)], list, run.end - run.begin, setup, staged);
    }
    for (const auto& s : seen)
        for (int c : s) EXPECT_EQ(c, 1);
    return sink;
}

// Block by block, each in its own visibility order, in the k-d tree's front-to-back order of the blocks.
ChainSink projectBlockwise(const TetMesh& mesh, int levels, const View& view) {
    const Partition partition = buildPartition(mesh, levels);
    const ProjectionSetup setup = makeProjectionSetup(view, 10.0);
    TetProjector projector;
    ChainSink sink{view.width, {}};
    for (int b : partition.frontToBack(view)) {
        const CellBlock& block = partition.blocks()[static_cast<std::size_t>(b)];
        StagedSink<ChainSink> staged(sink, view.width);
        projector.projectBlock(block, setup, staged, projector.sortBlock(block, view));
    }
    return sink;
}

TEST(CrossBlockOrder, RaysMeetTheTetrahedraOfAConvexMeshFrontToBackAcrossBlocks) {
    const TetMesh mesh = jitteredBox(7);
    const std::vector<NamedView> views = convexMeshViews();
    for (const auto& v : views) {
        const ChainSink across = projectAcrossBlocks(mesh, 4, v.view);
        EXPECT_GT(across.byPixel.size(), 1000u) << v.what;
        EXPECT_EQ(across.outOfOrder(), 0) << v.what;
        // Block by block, rays that cross from block to block do not.
        const ChainSink blockwise = projectBlockwise(mesh, 4, v.view);
        EXPECT_EQ(blockwise.byPixel.size(), across.byPixel.size()) << v.what;
        EXPECT_GT(blockwise.outOfOrder(), 0) << v.what;
    }
}

TEST(CrossBlockOrder, NonConvexMeshKeepsEveryTetrahedron) {
    // Rays leave the mesh at the cavity and enter it again, where no face constrains the order (and cycles may
    // arise): every tetrahedron is still projected exactly once (projectAcrossBlocks checks), and fewer rays
    // arrive out of order than block by block.
    const TetMesh mesh = jitteredBox(7, [](int i, int j, int k) { return i >= 2 && i <= 4 && j >= 2 && j <= 4 && k >= 1; });
    const View view = makeView(test::lookAt({2.6, -3.1, 2.2}, {0, 0, 0}, {0, 0, 1}, 45), 96, 80);
    const ChainSink across = projectAcrossBlocks(mesh, 4, view), blockwise = projectBlockwise(mesh, 4, view);
    std::size_t a = 0, b = 0;
    for (const auto& [p, s] : across.byPixel) a += s.size();
    for (const auto& [p, s] : blockwise.byPixel) b += s.size();
    EXPECT_EQ(a, b);
    EXPECT_LT(across.outOfOrder(), blockwise.outOfOrder());
}

// Two blocks of one tetrahedron each (the corner tetrahedron of the unit cube), linked by hand across face 0
// (x + y + z = 1), the eye beyond that face: each sees the eye on the other's side, so each waits for the other.
Partition twoLinkedBlocks() {
    auto corner = [] {
        CellBlock b;
        b.x = {0, 1, 0, 0};
        b.y = {0, 0, 1, 0};
        b.z = {0, 0, 0, 1};
        b.tetVertices16 = {0, 1, 2, 3};
        b.negative = {0};
        b.faceNeighbor = {-2, -1, -1, -1};
        return b;
    };
    std::vector<CellBlock> blocks{corner(), corner()};
    blocks[0].remoteFaces = {{1, 0}};
    blocks[1].remoteFaces = {{0, 0}};
    return Partition(std::move(blocks));
}

// twoLinkedBlocks ordered for a view from (2, 2, 2), block 1 the nearer: the blocks in `takes` prepared, then
// the pass.
struct TwoBlockPass {
    Partition partition = twoLinkedBlocks();
    std::vector<std::uint8_t> takes;
    CrossBlockOrder order;
    std::vector<OrderRun> runs;
    explicit TwoBlockPass(std::vector<std::uint8_t> taking) : takes(std::move(taking)) {
        const View view = makeView(test::lookAt({2, 2, 2}, {0, 0, 0}, {0, 0, 1}, 30), 16, 16);
        order.beginFrame(partition, takes);
        for (int b = 0; b < 2; ++b)
            if (takes[static_cast<std::size_t>(b)]) order.prepare(partition, b, view);
        runs = order.order({1, 0});
    }
};

TEST(CrossBlockOrder, BreaksACycleBetweenBlocks) {
    // No tetrahedron is free to go first: the pass must still return both, each once, the nearer block's first.
    const TwoBlockPass pass({1, 1});
    const std::vector<OrderRun>& runs = pass.runs;
    ASSERT_EQ(runs.size(), 2u);
    EXPECT_EQ(runs[0].block, 1);
    EXPECT_EQ(runs[1].block, 0);
    for (const OrderRun& r : runs) {
        EXPECT_FALSE(r.whole);
        EXPECT_EQ(r.begin, 0u);
        EXPECT_EQ(r.end, 1u);
    }
}

TEST(CrossBlockOrder, ABlockNotTakingPartComesWholeAndConstrainsNothing) {
    // Block 1 out: its face constrains nothing, so block 0's tetrahedron is free; block 1, the nearer, comes
    // first as one whole run.
    const TwoBlockPass pass({1, 0});
    const std::vector<OrderRun>& runs = pass.runs;
    ASSERT_EQ(runs.size(), 2u);
    EXPECT_EQ(runs[0].block, 1);
    EXPECT_TRUE(runs[0].whole);
    EXPECT_EQ(runs[1].block, 0);
    EXPECT_FALSE(runs[1].whole);
    EXPECT_EQ(runs[1].end - runs[1].begin, 1u);
    const std::span<const std::uint32_t> order = pass.order.blockOrder(0);
    EXPECT_EQ(std::vector<std::uint32_t>(order.begin(), order.end()), (std::vector<std::uint32_t>{0}));
}

TEST(VisibilitySorter, BlockWithWideIndices) {
    // More than 65,535 vertices in one block: 32-bit local indices, the same adjacency and order.
    const TetMesh mesh = jitteredBox(41);
    const Partition partition = buildPartition(mesh, 0);
    ASSERT_TRUE(partition.blocks().at(0).wideIndices());
    const ChainSink sorted = project(mesh, makeView(test::lookAt({2.6, -3.1, 2.2}, {0, 0, 0}, {0, 0, 1}, 45), 48, 40), true);
    EXPECT_GT(sorted.byPixel.size(), 500u);
    EXPECT_EQ(sorted.outOfOrder(), 0);
}

TEST(VisibilitySorter, NonConvexMeshKeepsEveryTetrahedron) {
    // A cavity: rays leave the mesh and enter it again, where the order may not follow them (only cost, no
    // error), but every tetrahedron is still projected exactly once.
    const TetMesh mesh = jitteredBox(7, [](int i, int j, int k) { return i >= 2 && i <= 4 && j >= 2 && j <= 4 && k >= 1; });
    const View view = makeView(test::lookAt({2.6, -3.1, 2.2}, {0, 0, 0}, {0, 0, 1}, 45), 96, 80);
    const ChainSink sorted = project(mesh, view, true), tree = project(mesh, view, false);
    std::size_t a = 0, b = 0;
    for (const auto& [p, s] : sorted.byPixel) a += s.size();
    for (const auto& [p, s] : tree.byPixel) b += s.size();
    EXPECT_EQ(a, b);
    EXPECT_LT(sorted.outOfOrder(), tree.outOfOrder());
}

TEST(VisibilitySorter, BreaksACycleInTreeOrder) {
    // Three tetrahedra in a row along x, seen from far down -x, linked (by hand) so that each must come after
    // another. Each tetrahedron decides its own faces: seen from there, the eye is on its own side of faces 0
    // (x + y + z = 1), 2 (y = 0) and 3 (z = 0), on the far side of face 1 (x = 0). So a face 0 linked to another's
    // face 1 puts the first before the second, as both sides agree: A before C, C before B, B before A. No
    // tetrahedron is free to go first; the sorter must still return all three, starting with the first in tree
    // order (A), then following the constraints (C, then B).
    CellBlock block;
    for (int k = 0; k < 3; ++k) {
        const double dx = 3.0 * k;
        const double px[4] = {0, 1, 0, 0}, py[4] = {0, 0, 1, 0}, pz[4] = {0, 0, 0, 1};
        for (int v = 0; v < 4; ++v) {
            block.x.push_back(px[v] + dx);
            block.y.push_back(py[v]);
            block.z.push_back(pz[v]);
            block.tetVertices16.push_back(static_cast<std::uint16_t>(4 * k + v));
        }
        block.negative.push_back(0);
    }
    BlockNode leaf;
    leaf.begin = 0;
    leaf.end = 3;
    block.tree.push_back(leaf);
    block.faceNeighbor.assign(12, -1);
    auto link = [&](int a, int b) {
        block.faceNeighbor[static_cast<std::size_t>(a)] = b;
        block.faceNeighbor[static_cast<std::size_t>(b)] = a;
    };
    link(0, 9);  // A face 0 - C face 1: A first
    link(8, 5);  // C face 0 - B face 1: C first
    link(4, 1);  // B face 0 - A face 1: B first
    const View view = makeView(test::lookAt({-10, 0.2, 0.2}, {0, 0.2, 0.2}, {0, 0, 1}, 30), 16, 16);
    VisibilitySorter sorter;
    std::vector<std::uint32_t> order;
    sorter.sort(block, view, order);
    EXPECT_EQ(order, (std::vector<std::uint32_t>{0, 2, 1}));
    // Without adjacency: the tree's order.
    block.faceNeighbor.clear();
    sorter.sort(block, view, order);
    EXPECT_EQ(order, (std::vector<std::uint32_t>{0, 1, 2}));
}

} // namespace
} // namespace ugvr
