#pragma once
// The cell blocks of a Partition: each block is self-contained, its own compact copy of the vertices it uses
// (positions, scalars) and local vertex indices, structure-of-arrays, so that a projector touches only the
// block's memory; and the per-view orders of its tetrahedra.
#include <array>
#include <bit>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "common/huge_page_allocator.h"
#include "ugvr/isa.h"
#include "ugvr/partition.h"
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

// Their arrays are on huge pages (common/huge_page_allocator.h): a 26 M-tetrahedron mesh's blocks hold 1.2 GB
// in 8192 blocks, built on all threads, which would otherwise be faulted in 4 KB at a time.
struct CellBlock {
    // Vertices, in increasing order of their global id: so comparing local ids compares global ids, and every
    // block orders a shared face's vertices the same way (the projector's canonical order relies on it).
    HugePageVector<double> x, y, z;
    HugePageVector<float> pointScalar;  // one per vertex (point data), empty for cell data
    // Tetrahedra: four local vertex ids each, sorted ascending. 16-bit where the block has < 65536 vertices.
    HugePageVector<std::uint16_t> tetVertices16;
    HugePageVector<std::uint32_t> tetVertices32;
    // 1 where the sorted order is negatively oriented (det(v1 - v0, v2 - v0, v3 - v0) < 0).
    HugePageVector<std::uint8_t> negative;
    HugePageVector<float> cellScalar;   // one per tetrahedron (cell data), empty for point data
    // Face adjacency, for the per-view visibility order (VisibilitySorter, CrossBlockOrder): per tetrahedron
    // and face f (the face opposite its vertex f), 4 x the neighbour's index + the neighbour's face inside the
    // block; -2 - k where the neighbour is another block's, remoteFaces[k]; -1 on the mesh's boundary (or where
    // more than two tetrahedra hold the face).
    HugePageVector<std::int32_t> faceNeighbor;
    struct RemoteFace {
        std::int32_t block, slot;  // the other block, and 4 x its tetrahedron + face
    };
    HugePageVector<RemoteFace> remoteFaces;
    HugePageVector<BlockNode> tree;     // tree[0] is the root
    // Per chunk of the tree (a largest subtree of at most kChunkTets tetrahedra), its tetrahedra's bounds: what
    // image-space bands use to skip the parts of a block outside their rows.
    HugePageVector<Bounds> chunkBounds;
    Bounds bounds;
    float scalarMin = 0, scalarMax = 0;

    [[nodiscard]] bool wideIndices() const { return !tetVertices32.empty(); }
    [[nodiscard]] std::size_t tetCount() const { return negative.size(); }
    [[nodiscard]] std::size_t vertexCount() const { return x.size(); }
    [[nodiscard]] std::size_t bytes() const;
};

// Where a block's copies of the field came from (Partition::setField): the mesh's index of each of its vertices
// and of each of its tetrahedra, in the block's order.
struct BlockFieldSource {
    std::vector<std::int32_t> vertices, tets;
};

struct KdNode {
    int axis = -1;        // -1: leaf
    double split = 0;
    int child[2] = {-1, -1};
    int block = -1;       // leaf: index into blocks (or -1 when empty)
};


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
// A leaf's tetrahedra listed at `out`, which has room for kBlockLeafTets more: a leaf of the block tree holds at most
// that many (Builder::buildBlockTree), and as many stores are made whatever its count, so that no loop exit depends
// on it (a mispredicted branch a leaf, for leaves of 6 or 7). Returns the list's new end.
inline std::uint32_t* listLeaf(std::uint32_t* out, const BlockNode& leaf) {
    const std::uint32_t count = leaf.end - leaf.begin;
    if (count > kBlockLeafTets) [[unlikely]] {
        for (std::uint32_t t = leaf.begin; t < leaf.end; ++t) *out++ = t;
        return out;
    }
    for (std::uint32_t k = 0; k < kBlockLeafTets; ++k) out[k] = leaf.begin + k;
    return out + count;
}
// The same order as a list of the block's tetrahedron indices, into `order` (resized to the block's count).
inline void frontToBackOrder(const CellBlock& block, const View& view, std::vector<std::uint32_t>& order) {
    // Written through a pointer, not push_back: per tetrahedron a capacity check and a store of the size
    // cost more than the store itself (5 ns a tetrahedron, 4 % of a full-view frame).
    const std::size_t n = block.tree.empty() ? 0 : block.tetCount();
    order.resize(n + kBlockLeafTets);  // listLeaf's room after the last leaf
    std::uint32_t* out = order.data();
    visitFrontToBack(block, view, [&](const BlockNode& leaf) { out = listLeaf(out, leaf); });
    order.resize(n);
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

// A per-view visibility order of a block's tetrahedra (Williams' MPVO over the block's face adjacency): a
// tetrahedron comes after every neighbour that lies between it and the eye across a shared face, so that along
// every ray through the block segments are generated front to back, and reach the merger already in order
// (each one continuing the interval at the back). Where a ray leaves the block and enters it again, or the
// mesh has visibility cycles, the order falls back to the block's k-d tree order for what is left: any order
// is correct, this one only makes merging cheaper. Scratch memory is kept from block to block.
// Per tetrahedron of the block, bit f set where the eye lies on the positive side of face f's plane (the face's
// vertices in ascending order): what the visibility orders decide by, compiled per instruction set
// (eye_sides.inl), every kernel with the scalar one's bits.
using EyeSidesKernel = void (*)(const CellBlock& block, const View& view, std::uint8_t* sides);
EyeSidesKernel eyeSidesKernel(Isa isa);

class VisibilitySorter {
public:
    // The block's tetrahedron indices in visibility order, into `order` (resized to the block's count).
    void sort(const CellBlock& block, const View& view, std::vector<std::uint32_t>& order);

private:
    std::vector<std::int32_t> pending_;      // per tetrahedron: neighbours still to come before it, -1 once queued
    std::vector<std::uint8_t> successors_;   // per tetrahedron: bit f set when the neighbour across f comes after
    std::vector<std::uint32_t> treeOrder_;   // the k-d tree order, for the sources and the fallback
};

// A per-view visibility order across blocks, for projectors that walk every block of the frame in turn (the
// image-space bands). Block by block, the order above leaves every ray that crosses from one block into the next
// out of order where the blocks' boundaries interleave (a k-d leaf's tetrahedra, assigned by centroid, stick
// out of its box): the far block's first tetrahedra along the ray arrive after the near block's last ones
// behind them, and the merger takes its slow paths. Here the faces between blocks constrain the order too, and
// one pass interleaves the blocks: it projects from the nearest block with tetrahedra ready, for as long as it
// has any, so the order stays in long runs of one block (its projector's working set). As above, any order
// is correct; cycles fall back to tree order.
//
// Per frame: prepare(b) for each taking block (any threads, one block per call), then order() on one thread.
struct OrderRun {
    std::int32_t block;
    std::uint32_t begin, end;  // blockOrder(block)[begin, end); whole: a block not taking part, in its own order
    bool whole;
};
class CrossBlockOrder {
public:
    // `takes[b]`: block b is visible and ordered by visibility this frame (the others are projected whole, in
    // their own order, when the pass reaches them; their faces constrain nothing).
    void beginFrame(const Partition& partition, const std::vector<std::uint8_t>& takes);
    void prepare(const Partition& partition, int block, const View& view);
    // The runs, in order, for `jobs` (the visible blocks, front to back): emit(run) for each. A run, once emitted,
    // is final, and so is its part of blockOrder(run.block) (so that other threads may project it while the
    // pass goes on).
    template <class Emit>
    void order(const std::vector<int>& jobs, Emit emit);
    [[nodiscard]] std::vector<OrderRun> order(const std::vector<int>& jobs) {
        std::vector<OrderRun> runs;
        order(jobs, [&](const OrderRun& run) { runs.push_back(run); });
        return runs;
    }
    // An upper bound on the runs of a frame: every run holds a tetrahedron, or is a block not taking part.
    [[nodiscard]] static std::size_t maxRuns(const Partition& partition, const std::vector<std::uint8_t>& takes);
    [[nodiscard]] std::span<const std::uint32_t> blockOrder(int block) const {
        const BlockState& s = state_[static_cast<std::size_t>(block)];
        return {s.order.data(), s.count};
    }

private:
    // What the pass reads is laid out by global tetrahedron (first_[b] + the block's index): per tetrahedron
    // its four neighbours' global indices (the partition's, built once), which of them come after it this frame
    // (a byte of bits) and how many must still come before it (a byte: at most four), so that a tetrahedron
    // costs one record and two bytes, not its block's face table and state; prepare writes the two bytes in
    // place.
    struct BlockState {
        std::vector<std::uint32_t> treeOrder;
        // The block's order, doubling as its queue: [head, tail) ready. One slot more than the block's count
        // tetrahedra, so that the pass may write a neighbour there before it knows whether it is ready.
        std::vector<std::uint32_t> order;
        std::size_t count = 0, head = 0, tail = 0, cursor = 0;  // cursor: into treeOrder, for the cycle fallback
    };
    static constexpr std::size_t kPrefetchAhead = 8;
    const std::vector<std::uint8_t>* takes_ = nullptr;
    const Partition* partition_ = nullptr;  // the one first_, blockOf_ and the records were laid out for
    std::vector<BlockState> state_;
    std::vector<std::uint8_t> emitted_;  // per block not taking part: its run is out
    std::vector<std::uint32_t> first_;   // per block its first global index (and one past the last)
    // Laid out once per partition, 22 bytes a tetrahedron: on huge pages (common/huge_page_allocator.h).
    HugePageVector<std::uint32_t> blockOf_; // per global index its block
    HugePageVector<std::int32_t> neighbors_;  // per global index and face: the neighbour's global index, -1 for none
    HugePageVector<std::uint8_t> successors_; // per global index: bit f set when the neighbour across f comes after
    HugePageVector<std::int8_t> pending_;     // <= 0 once queued
    std::vector<std::uint64_t> withWork_;  // order's: bit j set while jobs[j] has work
    std::vector<std::uint32_t> jobOf_;     // order's: per block its position in the jobs
};

template <class Emit>
void CrossBlockOrder::order(const std::vector<int>& jobs, Emit emit) {
    const std::vector<std::uint8_t>& takes = *takes_;
    // Which jobs have work (tetrahedra ready, or a block not taking part not yet emitted), a bit each by position,
    // so that the nearest is found a word at a time: the pass hops between blocks every few dozen tetrahedra, and a
    // walk along the jobs to the next one with work was a third of its time on onera-m6-large's close-up.
    const std::size_t words = (jobs.size() + 63) / 64;
    withWork_.assign(words, 0);
    jobOf_.resize(state_.size());
    auto mark = [&](std::size_t block, bool work) {
        const std::size_t j = jobOf_[block];
        const std::uint64_t bit = std::uint64_t{1} << (j & 63);
        withWork_[j >> 6] = work ? withWork_[j >> 6] | bit : withWork_[j >> 6] & ~bit;
    };
    for (std::size_t j = 0; j < jobs.size(); ++j) {
        const auto b = static_cast<std::size_t>(jobs[j]);
        jobOf_[b] = static_cast<std::uint32_t>(j);
        mark(b, takes[b] ? state_[b].head < state_[b].tail : !emitted_[b]);
    }
    auto push = [&](std::uint32_t g) {
        const std::uint32_t b = blockOf_[g];
        BlockState& s = state_[b];
        s.order[s.tail++] = g - first_[b];
        pending_[g] = -1;
        mark(b, true);
    };
    auto finished = [&](int b) {
        const BlockState& s = state_[static_cast<std::size_t>(b)];
        return takes[static_cast<std::size_t>(b)] ? s.head == s.count : emitted_[static_cast<std::size_t>(b)] != 0;
    };
    std::size_t first = 0;  // jobs[0, first) are finished
    for (;;) {
        while (first < jobs.size() && finished(jobs[first])) ++first;
        if (first == jobs.size()) break;
        // The nearest block with work: tetrahedra ready, or a block not taking part not yet emitted.
        int pick = -1;
        for (std::size_t w = first >> 6; w < words; ++w) {
            const std::uint64_t bits = withWork_[w] & (w == first >> 6 ? ~std::uint64_t{0} << (first & 63) : ~std::uint64_t{0});
            if (bits != 0) {
                pick = jobs[w * 64 + static_cast<std::size_t>(std::countr_zero(bits))];
                break;
            }
        }
        if (pick < 0) {  // every block waits on another: a cycle; the nearest block's next tetrahedron in tree order
            pick = jobs[first];
            BlockState& s = state_[static_cast<std::size_t>(pick)];
            const std::uint32_t base = first_[static_cast<std::size_t>(pick)];
            while (pending_[base + s.treeOrder[s.cursor]] <= 0) ++s.cursor;
            push(base + s.treeOrder[s.cursor]);
        }
        const auto p = static_cast<std::size_t>(pick);
        if (!takes[p]) {
            emitted_[p] = 1;
            mark(p, false);
            emit(OrderRun{pick, 0, 0, true});
            continue;
        }
        BlockState& s = state_[p];
        const std::uint32_t base = first_[p];
        const auto count = static_cast<std::uint32_t>(s.count);
        // The block's queue in locals (a push to another block's goes through its state, never this one's).
        std::uint32_t* const queue = s.order.data();
        std::int8_t* const pending = pending_.data();
        const auto begin = static_cast<std::uint32_t>(s.head);
        std::size_t head = s.head, tail = s.tail;
        while (head < tail) {
            // The queue is known ahead: fetch a coming tetrahedron's record (they lie anywhere in the block).
            if (head + kPrefetchAhead < tail) __builtin_prefetch(&neighbors_[4 * std::size_t{base + queue[head + kPrefetchAhead]}]);
            const std::uint32_t g = base + queue[head++];
            const unsigned bits = successors_[g];
            const std::int32_t* const across = &neighbors_[4 * std::size_t{g}];
            // All four faces, without a branch on which come after g or are ready: a face whose neighbour does
            // not come after g names g itself, already queued, which a decrement leaves queued (<= 0, and
            // far from the int8's end: a tetrahedron is counted down at most eight times); a neighbour that
            // becomes ready (1 -> 0) is written to the queue's next slot, which the tail then takes. (The
            // outcomes are a coin toss per face; the branches cost more than the work.) Its record is fetched
            // now: it is ready soon, and the queue is too short to look ahead in.
            for (unsigned f = 0; f < 4; ++f) {
                const std::uint32_t u = (bits >> f) & 1u ? static_cast<std::uint32_t>(across[f]) : g;
                if (u - base < count) [[likely]] {
                    const std::int8_t c = pending[u];
                    pending[u] = static_cast<std::int8_t>(c - 1);
                    queue[tail] = u - base;
                    tail += c == 1 ? 1 : 0;
                    __builtin_prefetch(&neighbors_[4 * std::size_t{u}]);
                } else if (pending[u] > 0 && --pending[u] == 0) {  // another block's
                    push(u);
                }
            }
        }
        s.head = head;
        s.tail = tail;
        mark(p, false);
        emit(OrderRun{pick, begin, static_cast<std::uint32_t>(head), false});
    }
}

} // namespace ugvr
