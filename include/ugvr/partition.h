#pragma once
// Preprocessing (paper 3.3): a k-d tree over cell centroids whose leaves are cell blocks, the projectors' job
// unit. Each block is self-contained: its own compact copy of the vertices it uses (positions, scalars) and
// local vertex indices, structure-of-arrays, so that a projector touches only the block's memory.
#include <array>
#include <cstdint>
#include <vector>

#include "ugvr/tet_mesh.h"
#include "ugvr/view.h"

namespace ugvr {

// A node of a block's own small k-d tree over its tetrahedra (stored in that tree's order), so that a projector
// can visit them front to back: segments then reach the mergers mostly in depth order along every ray and
// join the interval at the back at once.
struct BlockNode {
    float split = 0;
    std::int8_t axis = -1;      // -1: leaf
    std::uint32_t begin = 0, end = 0;  // tetrahedra [begin, end) of the block
    std::int32_t child[2] = {-1, -1};
    std::int32_t chunk = -1;  // the chunk (see kChunkTets) this node lies in: its index in CellBlock::chunkBounds
};

struct CellBlock {
    // Vertices, in increasing order of their global id: so comparing local ids compares global ids, and every
    // block orders a shared face's vertices the same way (the projector's canonical order relies on it).
    std::vector<double> x, y, z;
    std::vector<float> pointScalar;  // one per vertex (point data), empty for cell data
    // Tetrahedra: four local vertex ids each, sorted ascending. 16-bit where the block has < 65536 vertices.
    std::vector<std::uint16_t> tetVertices16;
    std::vector<std::uint32_t> tetVertices32;
    // 1 where the sorted order is negatively oriented (det(v1 - v0, v2 - v0, v3 - v0) < 0).
    std::vector<std::uint8_t> negative;
    std::vector<float> cellScalar;   // one per tetrahedron (cell data), empty for point data
    // Face adjacency inside the block, for the per-view visibility order (VisibilitySorter): per tetrahedron
    // and face f (the face opposite its vertex f), 4 x the neighbour's index + the neighbour's face, or -1 where
    // the face lies on the block's boundary.
    std::vector<std::int32_t> faceNeighbor;
    std::vector<BlockNode> tree;     // tree[0] is the root
    // Per chunk of the tree (a largest subtree of at most kChunkTets tetrahedra), its tetrahedra's bounds: what
    // image-space bands use to skip the parts of a block outside their rows.
    std::vector<Bounds> chunkBounds;
    Bounds bounds;
    float scalarMin = 0, scalarMax = 0;

    [[nodiscard]] bool wideIndices() const { return !tetVertices32.empty(); }
    [[nodiscard]] std::size_t tetCount() const { return negative.size(); }
    [[nodiscard]] std::size_t vertexCount() const { return x.size(); }
    [[nodiscard]] std::size_t bytes() const;
};

struct KdNode {
    int axis = -1;        // -1: leaf
    double split = 0;
    int child[2] = {-1, -1};
    int block = -1;       // leaf: index into blocks (or -1 when empty)
};

struct PartitionStats {
    std::size_t blocks = 0;            // non-empty blocks
    std::size_t uniqueVertices = 0;    // vertices used by the mesh's tetrahedra
    std::size_t blockVertices = 0;     // sum over blocks (shared vertices counted once per block)
    double vertexDuplicationPct = 0;   // (blockVertices - uniqueVertices) / uniqueVertices
    std::size_t globalBytes = 0;       // a global layout: vertex array, 4 x int32 vertices and 4 x int32
                                       // face neighbours per tetrahedron
    std::size_t blockBytes = 0;        // sum of CellBlock::bytes()
    double storageOverheadPct = 0;     // (blockBytes - globalBytes) / globalBytes
    std::size_t minBlockTets = 0, maxBlockTets = 0;
};

class Partition {
public:
    [[nodiscard]] const std::vector<CellBlock>& blocks() const { return blocks_; }
    [[nodiscard]] const std::vector<KdNode>& nodes() const { return nodes_; }
    [[nodiscard]] int levels() const { return levels_; }
    [[nodiscard]] bool cellData() const { return cellData_; }
    [[nodiscard]] const PartitionStats& stats() const { return stats_; }

    // Non-empty block indices in front-to-back order of the k-d tree for this view.
    [[nodiscard]] std::vector<int> frontToBack(const View& view) const;

private:
    friend Partition buildPartition(const TetMesh& mesh, int levels);
    std::vector<KdNode> nodes_;
    std::vector<CellBlock> blocks_;
    int levels_ = 0;
    bool cellData_ = false;
    PartitionStats stats_;
};

// About 4,000 cells per block, the paper's best: round(log2(tets / 4000)), at least 0.
int defaultKdLevels(std::size_t tets);
// Tetrahedra per leaf of a block's own tree.
inline constexpr std::size_t kBlockLeafTets = 8;
// At most this many tetrahedra per chunk (BlockNode::chunk): small enough that a chunk's footprint is tight,
// large enough that testing it costs little against projecting its tetrahedra.
inline constexpr std::size_t kChunkTets = 128;

// Calls visit(leaf) for the leaves of the block's tree, nearest first (the leaf's tetrahedra: [begin, end)).
template <class Visit>
void visitFrontToBack(const CellBlock& block, const View& view, Visit&& visit) {
    if (block.tree.empty()) return;
    std::int32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const BlockNode& n = block.tree[stack[--top]];
        if (n.axis < 0) {
            visit(n);
            continue;
        }
        const bool lowerFirst = view.parallel ? view.forward[n.axis] > 0 : view.eye[n.axis] < n.split;
        stack[top++] = n.child[lowerFirst ? 1 : 0];
        stack[top++] = n.child[lowerFirst ? 0 : 1];
    }
}
// The same order as a list of the block's tetrahedron indices, into `order` (resized to the block's count).
inline void frontToBackOrder(const CellBlock& block, const View& view, std::vector<std::uint32_t>& order) {
    // Written through a pointer, not push_back: per tetrahedron a capacity check and a store of the size
    // cost more than the store itself (5 ns a tetrahedron, 4 % of a full-view frame).
    order.resize(block.tree.empty() ? 0 : block.tetCount());
    std::uint32_t* out = order.data();
    visitFrontToBack(block, view, [&](const BlockNode& leaf) {
        for (std::uint32_t t = leaf.begin; t < leaf.end; ++t) *out++ = t;
    });
}
// Where each chunk lies in that order: order[begin, end) are the tetrahedra of chunkBounds[chunk].
struct OrderChunk {
    std::uint32_t begin, end;
    std::int32_t chunk;
};
// frontToBackOrder's order, and its chunks in that order (they cover it: the root's subtree is cut into chunks;
// none for a block whose tree has no chunks).
void frontToBackChunks(const CellBlock& block, const View& view, std::vector<std::uint32_t>& order,
                       std::vector<OrderChunk>& chunks);
inline constexpr int kMaxKdLevels = 20;

// A per-view visibility order of a block's tetrahedra (Williams' MPVO over the block's face adjacency): a
// tetrahedron comes after every neighbour that lies between it and the eye across a shared face, so that along
// every ray through the block segments are generated front to back, and reach the merger already in order
// (each one continuing the interval at the back). Where a ray leaves the block and enters it again, or the
// mesh has visibility cycles, the order falls back to the block's k-d tree order for what is left: any order
// is correct, this one only makes merging cheaper. Scratch memory is kept from block to block.
class VisibilitySorter {
public:
    // The block's tetrahedron indices in visibility order, into `order` (resized to the block's count).
    void sort(const CellBlock& block, const View& view, std::vector<std::uint32_t>& order);

private:
    std::vector<std::int32_t> pending_;      // per tetrahedron: neighbours still to come before it, -1 once queued
    std::vector<std::uint8_t> successors_;   // per tetrahedron: bit f set when the neighbour across f comes after
    std::vector<std::uint32_t> treeOrder_;   // the k-d tree order, for the sources and the fallback
};

Partition buildPartition(const TetMesh& mesh, int levels);

} // namespace ugvr
