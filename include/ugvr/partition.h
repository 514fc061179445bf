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
struct BlockFieldSource;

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

// How buildPartition works. `threads`: how many threads build it (0: all cores); the partition is the same whatever
// the count. `replaceableField`: the partition also keeps, per block, the mesh's index of each vertex and
// tetrahedron it copied (4 bytes each), so that setField can replace the field without building the blocks again.
struct PartitionOptions {
    unsigned threads = 0;
    bool replaceableField = false;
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

    // Whether setField may be called: built with replaceableField.
    [[nodiscard]] bool fieldReplaceable() const { return replaceable_; }
    // Replaces the field everywhere the blocks copy it (per-vertex or per-tetrahedron scalars, the blocks' scalar
    // ranges) with `mesh`'s: a mesh of the same points and tetrahedra as the one the partition was built from, with
    // another field (a later time step), of either association. The k-d tree, the blocks' geometry, trees and faces
    // are kept. Throws std::logic_error for a partition not built with replaceableField or a mesh of other counts.
    void setField(const TetMesh& mesh);

private:
    friend Partition buildPartition(const TetMesh& mesh, int levels, const PartitionOptions& options);
    std::vector<KdNode> nodes_;
    std::vector<CellBlock> blocks_;
    std::vector<BlockFieldSource> sources_;  // with replaceableField: per block, where its copies came from
    int levels_ = 0;
    bool cellData_ = false;
    bool replaceable_ = false;
    std::size_t meshPoints_ = 0, meshTets_ = 0;  // of the mesh built from, for setField's check
    PartitionStats stats_;
};

// About 4,000 cells per block, the paper's best: round(log2(tets / 4000)), at least 0.
int defaultKdLevels(std::size_t tets);
// The deepest k-d tree buildPartition builds (2^20 blocks).
inline constexpr int kMaxKdLevels = 20;
Partition buildPartition(const TetMesh& mesh, int levels, const PartitionOptions& options = {});

} // namespace ugvr
