// Per-view visibility order of a block's tetrahedra (Williams' meshed polyhedra visibility order, MPVO), and
// across blocks.
#include <algorithm>
#include <bit>

#include <stdexcept>
#include <string>

#include "partition/cell_blocks.h"
#include "ugvr/isa.h"

namespace ugvr {

namespace scalar {
void eyeSidesOfBlock(const CellBlock& block, const View& view, std::uint8_t* sides);
}
#if UGVR_KERNELS_AVX2
namespace avx2 {
void eyeSidesOfBlock(const CellBlock& block, const View& view, std::uint8_t* sides);
}
#endif

// The AVX-512 processors take the AVX2 kernel (one tetrahedron's four faces fill its vector).
EyeSidesKernel eyeSidesKernel(Isa isa) {
    switch (isa) {
    case Isa::Scalar: return scalar::eyeSidesOfBlock;
#if UGVR_KERNELS_AVX2
    case Isa::Avx2:
    case Isa::Avx512: return avx2::eyeSidesOfBlock;
#endif
    default: break;
    }
    throw std::logic_error(std::string("visibility kernel for ") + isaName(isa) + " not compiled in");
}

namespace {

// For every face between two of the block's tetrahedra, and every face to another block's where
// `remoteTakesPart(block)`: which of the two the eye sees first, which is which side of the face's plane the eye
// is on. pending[t] counts the neighbours that must come before t, successors[t] bit f that the neighbour across
// face f comes after it. Each tetrahedron decides its own four faces and writes only its own two counts (so the
// loop needs no scattered writes, and no per-face branch on which side looks at a face): both tetrahedra of a
// face get the same bits from eyeAboveFaces, and their fourth vertices lie on opposite sides of it, so exactly
// one of them comes first.
template <class Count, class RemoteTakesPart>
void constrainByFaces(const CellBlock& block, const View& view, Count* pending, std::uint8_t* successors,
                      RemoteTakesPart remoteTakesPart) {
    const std::size_t nt = block.tetCount();
    // First the eye's side of every face (a kernel per instruction set), into `successors`, which the loop below
    // then overwrites tetrahedron by tetrahedron.
    eyeSidesKernel(activeIsa())(block, view, successors);
    const std::int32_t* neighbor = block.faceNeighbor.data();
    for (std::size_t t = 0; t < nt; ++t) {
        // The faces with a neighbour that takes part: inside the block, or another block's where it takes part.
        unsigned linked = 0;
        for (int f = 0; f < 4; ++f) {
            const std::int32_t across = neighbor[4 * t + static_cast<std::size_t>(f)];
            bool takes = across >= 0;
            if (across < -1) [[unlikely]]
                takes = remoteTakesPart(block.remoteFaces[static_cast<std::size_t>(-2 - across)].block);
            linked |= static_cast<unsigned>(takes) << f;
        }
        // t's own fourth vertex is on the normal's side for faces 1 and 3 of a positively oriented tetrahedron
        // (the sorted order's parity; the mesh's cells are positively oriented), on the other for faces 0 and 2.
        const unsigned ownSide = block.negative[t] ? 0b0101u : 0b1010u;
        // The eye on t's side of a face: t first.
        const unsigned first = ~(unsigned{successors[t]} ^ ownSide) & linked;
        successors[t] = static_cast<std::uint8_t>(first);
        pending[t] = static_cast<Count>(std::popcount(linked & ~first));
    }
}

} // namespace

void VisibilitySorter::sort(const CellBlock& block, const View& view, std::vector<std::uint32_t>& order) {
    const std::size_t nt = block.tetCount();
    frontToBackOrder(block, view, treeOrder_);
    if (block.faceNeighbor.size() != 4 * nt) {  // no adjacency: the tree order
        order = treeOrder_;
        return;
    }
    pending_.resize(nt);
    successors_.resize(nt);
    constrainByFaces(block, view, pending_.data(), successors_.data(), [](std::int32_t) { return false; });
    // Kahn's algorithm, `order` doubling as the queue; sources in tree order.
    order.resize(nt);
    std::size_t queued = 0, cursor = 0;
    for (std::uint32_t t : treeOrder_)
        if (pending_[t] == 0) {
            order[queued++] = t;
            pending_[t] = -1;
        }
    for (std::size_t head = 0; head < nt; ++head) {
        if (head == queued) {  // a visibility cycle: take the next tetrahedron in tree order
            while (pending_[treeOrder_[cursor]] < 0) ++cursor;
            order[queued++] = treeOrder_[cursor];
            pending_[treeOrder_[cursor]] = -1;
        }
        const std::uint32_t t = order[head];
        for (unsigned bits = successors_[t]; bits != 0; bits &= bits - 1) {
            const std::size_t f = static_cast<std::size_t>(std::countr_zero(bits));
            const std::uint32_t u = static_cast<std::uint32_t>(block.faceNeighbor[4 * t + f]) >> 2;
            if (pending_[u] > 0 && --pending_[u] == 0) {
                order[queued++] = u;
                pending_[u] = -1;
            }
        }
    }
}

void CrossBlockOrder::beginFrame(const Partition& partition, const std::vector<std::uint8_t>& takes) {
    takes_ = &takes;
    const std::size_t blocks = partition.blocks().size();
    state_.resize(blocks);
    emitted_.assign(blocks, 0);
    if (partition_ != &partition) {  // the partition's layout, once
        partition_ = &partition;
        first_.assign(blocks + 1, 0);
        for (std::size_t b = 0; b < blocks; ++b)
            first_[b + 1] = first_[b] + static_cast<std::uint32_t>(partition.blocks()[b].tetCount());
        blockOf_.resize(first_[blocks]);
        for (std::size_t b = 0; b < blocks; ++b)
            std::fill(blockOf_.begin() + first_[b], blockOf_.begin() + first_[b + 1], static_cast<std::uint32_t>(b));
        // Each face's neighbour as a global index, inside a block or across to another (the partition's
        // layout: the same every frame).
        neighbors_.assign(4 * std::size_t{first_[blocks]}, -1);
        for (std::size_t b = 0; b < blocks; ++b) {
            const CellBlock& block = partition.blocks()[b];
            if (block.faceNeighbor.size() != 4 * block.tetCount()) continue;
            for (std::size_t slot = 0; slot < block.faceNeighbor.size(); ++slot) {
                const std::int32_t across = block.faceNeighbor[slot];
                std::int32_t global = -1;
                if (across >= 0) {
                    global = static_cast<std::int32_t>(first_[b] + (static_cast<std::uint32_t>(across) >> 2));
                } else if (across < -1) {
                    const CellBlock::RemoteFace& r = block.remoteFaces[static_cast<std::size_t>(-2 - across)];
                    global = static_cast<std::int32_t>(first_[static_cast<std::size_t>(r.block)] +
                                                       (static_cast<std::uint32_t>(r.slot) >> 2));
                }
                neighbors_[4 * std::size_t{first_[b]} + slot] = global;
            }
        }
        successors_.assign(first_[blocks], 0);  // the allocator default-initialises: zeroed as before
        pending_.assign(first_[blocks], 0);
    }
}

void CrossBlockOrder::prepare(const Partition& partition, int blockIndex, const View& view) {
    const CellBlock& block = partition.blocks()[static_cast<std::size_t>(blockIndex)];
    BlockState& s = state_[static_cast<std::size_t>(blockIndex)];
    const std::size_t nt = block.tetCount();
    const std::uint32_t base = first_[static_cast<std::size_t>(blockIndex)];
    frontToBackOrder(block, view, s.treeOrder);
    if (s.treeOrder.size() != nt) {  // no tree: index order
        s.treeOrder.resize(nt);
        for (std::size_t t = 0; t < nt; ++t) s.treeOrder[t] = static_cast<std::uint32_t>(t);
    }
    // The constraints, straight into the global records (the block's range is this call's alone).
    std::int8_t* const pending = pending_.data() + base;
    std::uint8_t* const successors = successors_.data() + base;
    if (block.faceNeighbor.size() != 4 * nt) {
        std::fill(pending, pending + nt, std::int8_t{0});
        std::fill(successors, successors + nt, std::uint8_t{0});
    } else
        constrainByFaces(block, view, pending, successors,
                         [&](std::int32_t other) { return (*takes_)[static_cast<std::size_t>(other)] != 0; });
    // The block's sources in tree order: its own counts are final (other blocks' prepare touches only theirs).
    s.order.resize(nt + 1);
    s.count = nt;
    s.head = s.tail = s.cursor = 0;
    for (const std::uint32_t t : s.treeOrder)
        if (pending_[base + t] == 0) {
            s.order[s.tail++] = t;
            pending_[base + t] = -1;
        }
}

std::size_t CrossBlockOrder::maxRuns(const Partition& partition, const std::vector<std::uint8_t>& takes) {
    const std::size_t blocks = partition.blocks().size();
    std::size_t n = blocks;
    for (std::size_t b = 0; b < blocks; ++b)
        if (takes[b]) n += partition.blocks()[b].tetCount();
    return n;
}

} // namespace ugvr
