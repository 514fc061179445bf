#pragma once
// Preprocessing (paper 3.3): a k-d tree over cell centroids whose leaves are cell blocks, the projectors' job
// unit. The blocks themselves (their layout, trees and orders) are internal (src/partition/cell_blocks.h).
#include <cstddef>
#include <vector>

#include "ugvr/tet_mesh.h"
#include "ugvr/view.h"

namespace ugvr {

struct CellBlock;
struct KdNode;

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
    Partition();
    // Blocks assembled elsewhere, without a k-d tree over them (frontToBack lists none): for tests and tools.
    explicit Partition(std::vector<CellBlock> blocks);
    Partition(Partition&&) noexcept;
    Partition& operator=(Partition&&) noexcept;
    Partition(const Partition&);
    Partition& operator=(const Partition&);
    ~Partition();
    [[nodiscard]] std::size_t blockCount() const;
    [[nodiscard]] const std::vector<CellBlock>& blocks() const { return blocks_; }
    [[nodiscard]] const std::vector<KdNode>& nodes() const { return nodes_; }
    [[nodiscard]] int levels() const { return levels_; }
    [[nodiscard]] bool cellData() const { return cellData_; }
    [[nodiscard]] const PartitionStats& stats() const { return stats_; }

    // Non-empty block indices in front-to-back order of the k-d tree for this view.
    [[nodiscard]] std::vector<int> frontToBack(const View& view) const;

private:
    friend Partition buildPartition(const TetMesh& mesh, int levels, unsigned threads);
    std::vector<KdNode> nodes_;
    std::vector<CellBlock> blocks_;
    int levels_ = 0;
    bool cellData_ = false;
    PartitionStats stats_;
};

// About 4,000 cells per block, the paper's best: round(log2(tets / 4000)), at least 0.
int defaultKdLevels(std::size_t tets);
// The deepest k-d tree buildPartition builds (2^20 blocks).
inline constexpr int kMaxKdLevels = 20;
// Built on `threads` threads (0: all cores); the partition is the same whatever the count.
Partition buildPartition(const TetMesh& mesh, int levels, unsigned threads = 0);

} // namespace ugvr
