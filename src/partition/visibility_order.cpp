// Per-view visibility order of a block's tetrahedra (Williams' meshed polyhedra visibility order, MPVO).
#include <bit>

#include "ugvr/partition.h"

namespace ugvr {

void VisibilitySorter::sort(const CellBlock& block, const View& view, std::vector<std::uint32_t>& order) {
    const std::size_t nt = block.tetCount();
    frontToBackOrder(block, view, treeOrder_);
    if (block.faceNeighbor.size() != 4 * nt) {  // no adjacency: the tree order
        order = treeOrder_;
        return;
    }
    pending_.assign(nt, 0);
    successors_.assign(nt, 0);
    const double ex = view.eye.x, ey = view.eye.y, ez = view.eye.z;
    const double fx = view.forward.x, fy = view.forward.y, fz = view.forward.z;
    const bool parallel = view.parallel;
    const bool wide = block.wideIndices();
    const double* X = block.x.data();
    const double* Y = block.y.data();
    const double* Z = block.z.data();
    // Each interior face once (from the side with the smaller slot): which of its two tetrahedra the eye sees
    // first is which side of the face's plane the eye is on.
    for (std::size_t t = 0; t < nt; ++t) {
        std::uint32_t v[4];
        for (int k = 0; k < 4; ++k) v[k] = wide ? block.tetVertices32[4 * t + k] : block.tetVertices16[4 * t + k];
        for (int f = 0; f < 4; ++f) {
            const std::int32_t slot = static_cast<std::int32_t>(4 * t + static_cast<std::size_t>(f));
            const std::int32_t across = block.faceNeighbor[static_cast<std::size_t>(slot)];
            if (across < slot) continue;  // boundary (-1), or seen from the neighbour
            const std::uint32_t a = v[f == 0 ? 1 : 0], b = v[f <= 1 ? 2 : 1], c = v[f <= 2 ? 3 : 2], d = v[f];
            const double ax = X[a], ay = Y[a], az = Z[a];
            const double ux = X[b] - ax, uy = Y[b] - ay, uz = Z[b] - az;
            const double wx = X[c] - ax, wy = Y[c] - ay, wz = Z[c] - az;
            const double nx = uy * wz - uz * wy, ny = uz * wx - ux * wz, nz = ux * wy - uy * wx;
            const double eyeSide = parallel ? -(nx * fx + ny * fy + nz * fz) : nx * (ex - ax) + ny * (ey - ay) + nz * (ez - az);
            const double ownSide = nx * (X[d] - ax) + ny * (Y[d] - ay) + nz * (Z[d] - az);
            const std::uint32_t u = static_cast<std::uint32_t>(across) >> 2;
            // The eye on t's side: t first. (Selects rather than branches: the answer is a coin toss.)
            const bool tFirst = (eyeSide > 0) == (ownSide > 0);
            const std::uint32_t first = tFirst ? static_cast<std::uint32_t>(t) : u;
            const std::uint32_t second = tFirst ? u : static_cast<std::uint32_t>(t);
            const int firstFace = tFirst ? f : (across & 3);
            successors_[first] |= static_cast<std::uint8_t>(1u << firstFace);
            ++pending_[second];
        }
    }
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

} // namespace ugvr
