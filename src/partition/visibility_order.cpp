// Per-view visibility order of a block's tetrahedra (Williams' meshed polyhedra visibility order, MPVO), and
// across blocks.
#include <algorithm>
#include <bit>

#include "ugvr/partition.h"

namespace ugvr {

namespace {

// For every face between two of the block's tetrahedra, and every face to another block's where
// `remoteTakesPart(block)`: which of the two the eye sees first, which is which side of the face's plane the eye
// is on. pending[t] counts the neighbours that must come before t, successors[t] bit f that the neighbour across
// face f comes after it. A face inside the block is looked at once (from the side with the smaller slot); a
// face to another block from each side, each setting only its own tetrahedron's counts: both sides compute the
// plane from the same three vertices in the same (ascending) order, so they agree on the eye's side.
template <class Count, class RemoteTakesPart>
void constrainByFaces(const CellBlock& block, const View& view, Count* pending, std::uint8_t* successors,
                      RemoteTakesPart remoteTakesPart) {
    const std::size_t nt = block.tetCount();
    const double ex = view.eye.x, ey = view.eye.y, ez = view.eye.z;
    const double fx = view.forward.x, fy = view.forward.y, fz = view.forward.z;
    const bool parallel = view.parallel;
    const bool wide = block.wideIndices();
    const double* X = block.x.data();
    const double* Y = block.y.data();
    const double* Z = block.z.data();
    for (std::size_t t = 0; t < nt; ++t) {
        std::uint32_t v[4];
        for (int k = 0; k < 4; ++k) v[k] = wide ? block.tetVertices32[4 * t + k] : block.tetVertices16[4 * t + k];
        for (int f = 0; f < 4; ++f) {
            const std::int32_t slot = static_cast<std::int32_t>(4 * t + static_cast<std::size_t>(f));
            const std::int32_t across = block.faceNeighbor[static_cast<std::size_t>(slot)];
            if (across == -1 || (across >= 0 && across < slot)) continue;  // the mesh's boundary, or seen from the neighbour
            const bool remote = across < -1;
            if (remote && !remoteTakesPart(block.remoteFaces[static_cast<std::size_t>(-2 - across)].block)) continue;
            const std::uint32_t a = v[f == 0 ? 1 : 0], b = v[f <= 1 ? 2 : 1], c = v[f <= 2 ? 3 : 2];
            const double ax = X[a], ay = Y[a], az = Z[a];
            const double ux = X[b] - ax, uy = Y[b] - ay, uz = Z[b] - az;
            const double wx = X[c] - ax, wy = Y[c] - ay, wz = Z[c] - az;
            const double nx = uy * wz - uz * wy, ny = uz * wx - ux * wz, nz = ux * wy - uy * wx;
            const double eyeSide = parallel ? -(nx * fx + ny * fy + nz * fz) : nx * (ex - ax) + ny * (ey - ay) + nz * (ez - az);
            // t's own fourth vertex is on the normal's side for faces 1 and 3 of a positively oriented
            // tetrahedron (the sorted order's parity; the mesh's cells are positively oriented), on the other for
            // faces 0 and 2: no arithmetic needed.
            const bool ownSide = ((f & 1) != 0) != (block.negative[t] != 0);
            // The eye on t's side: t first. (Selects rather than branches: the answer is a coin toss.)
            const bool tFirst = (eyeSide > 0) == ownSide;
            if (remote) {
                successors[t] |= static_cast<std::uint8_t>(tFirst ? 1u << f : 0u);
                pending[t] = static_cast<Count>(pending[t] + (tFirst ? 0 : 1));
                continue;
            }
            const std::uint32_t u = static_cast<std::uint32_t>(across) >> 2;
            const std::uint32_t first = tFirst ? static_cast<std::uint32_t>(t) : u;
            const std::uint32_t second = tFirst ? u : static_cast<std::uint32_t>(t);
            const int firstFace = tFirst ? f : (across & 3);
            successors[first] |= static_cast<std::uint8_t>(1u << firstFace);
            ++pending[second];
        }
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
    pending_.assign(nt, 0);
    successors_.assign(nt, 0);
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
        successors_.resize(first_[blocks]);
        pending_.resize(first_[blocks]);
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
    std::fill(pending, pending + nt, std::int8_t{0});
    std::fill(successors, successors + nt, std::uint8_t{0});
    if (block.faceNeighbor.size() == 4 * nt)
        constrainByFaces(block, view, pending, successors,
                         [&](std::int32_t other) { return (*takes_)[static_cast<std::size_t>(other)] != 0; });
    // The block's sources in tree order: its own counts are final (other blocks' prepare touches only theirs).
    s.order.resize(nt);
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
