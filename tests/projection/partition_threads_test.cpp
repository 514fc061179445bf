// buildPartition on several threads must build the partition one thread builds, to the last bit: the same k-d
// tree, the same blocks (vertices, tetrahedra in the same order, face links within and across blocks, trees and
// chunks), so that images do not depend on the thread count.
#include <gtest/gtest.h>

#include "partition/cell_blocks.h"
#include "test_meshes.h"

namespace ugvr {
namespace {

void expectSameBounds(const Bounds& a, const Bounds& b) {
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(a.lo[k], b.lo[k]);
        EXPECT_EQ(a.hi[k], b.hi[k]);
    }
}

void expectSameBlock(const CellBlock& a, const CellBlock& b, std::size_t index) {
    SCOPED_TRACE("block " + std::to_string(index));
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.z, b.z);
    EXPECT_EQ(a.pointScalar, b.pointScalar);
    EXPECT_EQ(a.cellScalar, b.cellScalar);
    EXPECT_EQ(a.tetVertices16, b.tetVertices16);
    EXPECT_EQ(a.tetVertices32, b.tetVertices32);
    EXPECT_EQ(a.negative, b.negative);
    EXPECT_EQ(a.faceNeighbor, b.faceNeighbor);
    ASSERT_EQ(a.remoteFaces.size(), b.remoteFaces.size());
    for (std::size_t i = 0; i < a.remoteFaces.size(); ++i) {
        EXPECT_EQ(a.remoteFaces[i].block, b.remoteFaces[i].block);
        EXPECT_EQ(a.remoteFaces[i].slot, b.remoteFaces[i].slot);
    }
    ASSERT_EQ(a.tree.size(), b.tree.size());
    for (std::size_t i = 0; i < a.tree.size(); ++i) {
        const BlockNode &m = a.tree[i], &n = b.tree[i];
        EXPECT_EQ(m.split, n.split);
        EXPECT_EQ(m.axis, n.axis);
        EXPECT_EQ(m.begin, n.begin);
        EXPECT_EQ(m.end, n.end);
        EXPECT_EQ(m.child[0], n.child[0]);
        EXPECT_EQ(m.child[1], n.child[1]);
        EXPECT_EQ(m.chunk, n.chunk);
    }
    ASSERT_EQ(a.chunkBounds.size(), b.chunkBounds.size());
    for (std::size_t i = 0; i < a.chunkBounds.size(); ++i) expectSameBounds(a.chunkBounds[i], b.chunkBounds[i]);
    expectSameBounds(a.bounds, b.bounds);
    EXPECT_EQ(a.scalarMin, b.scalarMin);
    EXPECT_EQ(a.scalarMax, b.scalarMax);
}

void expectSamePartition(const Partition& a, const Partition& b) {
    ASSERT_EQ(a.nodes().size(), b.nodes().size());
    for (std::size_t i = 0; i < a.nodes().size(); ++i) {
        const KdNode &m = a.nodes()[i], &n = b.nodes()[i];
        EXPECT_EQ(m.axis, n.axis);
        EXPECT_EQ(m.split, n.split);
        EXPECT_EQ(m.child[0], n.child[0]);
        EXPECT_EQ(m.child[1], n.child[1]);
        EXPECT_EQ(m.block, n.block);
    }
    ASSERT_EQ(a.blockCount(), b.blockCount());
    for (std::size_t i = 0; i < a.blockCount(); ++i) expectSameBlock(a.blocks()[i], b.blocks()[i], i);
}

// Large enough that every stage splits its work (the centroids, the top levels, the blocks, the faces between
// blocks: over a hundred thousand open faces at 10 levels), jittered and shuffled so that medians have ties to
// break and global vertex ids are not in spatial order.
TEST(PartitionThreads, OneAndSeveralThreadsBuildTheSamePartition) {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 32;
    spec.jitter = 0.2;
    spec.shuffle = true;
    const TetMesh mesh = test::boxGridMesh(spec, [](double x, double y, double z) { return x * y - z; });
    ASSERT_EQ(mesh.tetCount(), 6u * 32 * 32 * 32);
    // 2 levels: blocks of more than 65535 vertices (32-bit local ids); 10: many small blocks.
    for (int levels : {2, 10}) {
        SCOPED_TRACE("levels " + std::to_string(levels));
        const Partition one = buildPartition(mesh, levels, {.threads = 1});
        ASSERT_EQ(one.blockCount(), std::size_t{1} << levels);
        std::size_t remote = 0;
        for (const CellBlock& b : one.blocks()) remote += b.remoteFaces.size();
        EXPECT_GT(remote, 0u);  // faces between blocks, linked both ways
        for (unsigned threads : {2u, 3u, 7u}) {
            SCOPED_TRACE("threads " + std::to_string(threads));
            expectSamePartition(one, buildPartition(mesh, levels, {.threads = threads}));
        }
    }
}

TEST(PartitionThreads, CellDataBuildsTheSamePartitionOnSeveralThreads) {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 24;
    spec.jitter = 0.2;
    spec.shuffle = true;
    TetMesh mesh = test::boxGridMesh(spec, [](double x, double, double) { return x; });
    mesh.association = FieldAssociation::Cell;
    mesh.scalars.resize(mesh.tetCount());
    for (std::size_t t = 0; t < mesh.tetCount(); ++t) mesh.scalars[t] = static_cast<double>(t % 97);
    const Partition one = buildPartition(mesh, 6, {.threads = 1});
    EXPECT_FALSE(one.blocks().front().cellScalar.empty());
    expectSamePartition(one, buildPartition(mesh, 6, {.threads = 2}));
}

} // namespace
} // namespace ugvr
