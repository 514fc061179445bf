// Per-view visibility order of a block's tetrahedra (Williams' meshed polyhedra visibility order, MPVO), and
// across blocks.
#include <algorithm>
#include <bit>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include "partition/cell_blocks.h"

namespace ugvr {

namespace {

// Bit f set: the eye lies on the positive side of face f's plane, the face's vertices a < b < c (kFaceVertex's
// order: the face opposite vertex f) and the normal (b - a) x (c - a). Parallel projection: the side the view
// looks from. Every tetrahedron holding the face computes it from the same three vertices in the same order
// (blocks number their vertices in global order), so all get the same bits: the four faces in the lanes of one
// vector where the processor has AVX2, each lane the scalar expression's operations in the same order.
inline unsigned eyeAboveFaces(const double* X, const double* Y, const double* Z, const std::uint32_t v[4],
                              const double eye[3], const double forward[3], bool parallel) {
#if defined(__AVX2__)
    const __m256d x4 = _mm256_setr_pd(X[v[0]], X[v[1]], X[v[2]], X[v[3]]);
    const __m256d y4 = _mm256_setr_pd(Y[v[0]], Y[v[1]], Y[v[2]], Y[v[3]]);
    const __m256d z4 = _mm256_setr_pd(Z[v[0]], Z[v[1]], Z[v[2]], Z[v[3]]);
    // Lane f: a = v[f == 0 ? 1 : 0], b = v[f <= 1 ? 2 : 1], c = v[f <= 2 ? 3 : 2].
    auto vertexA = [](__m256d q) { return _mm256_permute4x64_pd(q, _MM_SHUFFLE(0, 0, 0, 1)); };
    auto vertexB = [](__m256d q) { return _mm256_permute4x64_pd(q, _MM_SHUFFLE(1, 1, 2, 2)); };
    auto vertexC = [](__m256d q) { return _mm256_permute4x64_pd(q, _MM_SHUFFLE(2, 3, 3, 3)); };
    const __m256d ax = vertexA(x4), ay = vertexA(y4), az = vertexA(z4);
    const __m256d ux = _mm256_sub_pd(vertexB(x4), ax), uy = _mm256_sub_pd(vertexB(y4), ay), uz = _mm256_sub_pd(vertexB(z4), az);
    const __m256d wx = _mm256_sub_pd(vertexC(x4), ax), wy = _mm256_sub_pd(vertexC(y4), ay), wz = _mm256_sub_pd(vertexC(z4), az);
    const __m256d nx = _mm256_sub_pd(_mm256_mul_pd(uy, wz), _mm256_mul_pd(uz, wy));
    const __m256d ny = _mm256_sub_pd(_mm256_mul_pd(uz, wx), _mm256_mul_pd(ux, wz));
    const __m256d nz = _mm256_sub_pd(_mm256_mul_pd(ux, wy), _mm256_mul_pd(uy, wx));
    __m256d side;
    if (parallel) {  // -(n . forward)
        const __m256d dot = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx, _mm256_set1_pd(forward[0])),
                                                        _mm256_mul_pd(ny, _mm256_set1_pd(forward[1]))),
                                          _mm256_mul_pd(nz, _mm256_set1_pd(forward[2])));
        side = _mm256_xor_pd(dot, _mm256_set1_pd(-0.0));
    } else {  // n . (eye - a)
        side = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx, _mm256_sub_pd(_mm256_set1_pd(eye[0]), ax)),
                                           _mm256_mul_pd(ny, _mm256_sub_pd(_mm256_set1_pd(eye[1]), ay))),
                             _mm256_mul_pd(nz, _mm256_sub_pd(_mm256_set1_pd(eye[2]), az)));
    }
    return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(side, _mm256_setzero_pd(), _CMP_GT_OQ)));
#else
    unsigned above = 0;
    for (int f = 0; f < 4; ++f) {
        const std::uint32_t a = v[f == 0 ? 1 : 0], b = v[f <= 1 ? 2 : 1], c = v[f <= 2 ? 3 : 2];
        const double ax = X[a], ay = Y[a], az = Z[a];
        const double ux = X[b] - ax, uy = Y[b] - ay, uz = Z[b] - az;
        const double wx = X[c] - ax, wy = Y[c] - ay, wz = Z[c] - az;
        const double nx = uy * wz - uz * wy, ny = uz * wx - ux * wz, nz = ux * wy - uy * wx;
        const double side = parallel ? -((nx * forward[0] + ny * forward[1]) + nz * forward[2])
                                     : (nx * (eye[0] - ax) + ny * (eye[1] - ay)) + nz * (eye[2] - az);
        above |= static_cast<unsigned>(side > 0) << f;
    }
    return above;
#endif
}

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
    const double eye[3] = {view.eye.x, view.eye.y, view.eye.z};
    const double forward[3] = {view.forward.x, view.forward.y, view.forward.z};
    const bool parallel = view.parallel;
    const bool wide = block.wideIndices();
    const double* X = block.x.data();
    const double* Y = block.y.data();
    const double* Z = block.z.data();
    const std::int32_t* neighbor = block.faceNeighbor.data();
    for (std::size_t t = 0; t < nt; ++t) {
        std::uint32_t v[4];
        for (int k = 0; k < 4; ++k) v[k] = wide ? block.tetVertices32[4 * t + k] : block.tetVertices16[4 * t + k];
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
        const unsigned first = ~(eyeAboveFaces(X, Y, Z, v, eye, forward, parallel) ^ ownSide) & linked;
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
