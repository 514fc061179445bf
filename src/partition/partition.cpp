// k-d tree over cell centroids and the self-contained cell blocks at its leaves (paper 3.3).
#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <numeric>
#include <stdexcept>
#include <thread>

#include "partition/cell_blocks.h"
#include "partition/median_split.h"
#include "common/huge_page_allocator.h"
#include "common/on_workers.h"
#include "ugvr/partition.h"

namespace ugvr {

Partition::Partition() = default;
Partition::Partition(std::vector<CellBlock> blocks) : blocks_(std::move(blocks)) {}
Partition::Partition(Partition&&) noexcept = default;
Partition& Partition::operator=(Partition&&) noexcept = default;
Partition::Partition(const Partition&) = default;
Partition& Partition::operator=(const Partition&) = default;
Partition::~Partition() = default;
std::size_t Partition::blockCount() const { return blocks_.size(); }

std::size_t CellBlock::bytes() const {
    return x.size() * 3 * sizeof(double) + pointScalar.size() * sizeof(float) +
           tetVertices16.size() * sizeof(std::uint16_t) + tetVertices32.size() * sizeof(std::uint32_t) +
           negative.size() + cellScalar.size() * sizeof(float) + faceNeighbor.size() * sizeof(std::int32_t) +
           remoteFaces.size() * sizeof(RemoteFace);
}

int defaultKdLevels(std::size_t tets) {
    if (tets <= 4000) return 0;
    const int levels = static_cast<int>(std::lround(std::log2(static_cast<double>(tets) / 4000.0)));
    return std::clamp(levels, 0, kMaxKdLevels);
}

namespace {

// The nodes of a block tree over n tetrahedra (Builder::buildBlockTree's halving).
std::size_t blockTreeNodes(std::size_t n) {
    return n <= kBlockLeafTets ? 1 : 1 + blockTreeNodes(n / 2) + blockTreeNodes(n - n / 2);
}

class Builder {
public:
    Builder(const TetMesh& mesh, int levels, unsigned threads, bool keepSources);
    std::vector<KdNode> nodes;
    std::vector<CellBlock> blocks;
    std::vector<BlockFieldSource> sources;  // with keepSources, per block

private:
    // A face in linkFaces' hash table: its three local vertex ids, ascending, and 4 x tetrahedron + face of the
    // first tetrahedron seen with it (kFree: an empty entry; kShared: held by more than two).
    struct FaceEntry {
        std::uint32_t a, b, c;
        std::int32_t slot;
    };
    struct Scratch {
        std::vector<std::int32_t> localOf;  // global vertex -> local id, -1 elsewhere
        std::vector<std::int32_t> vertices;
        std::vector<std::array<std::int32_t, 4>> tets;  // the block's tetrahedra's global vertex ids, in order
        std::vector<FaceEntry> faces;
        std::vector<std::uint64_t> keys, sorted;  // linkFacesBySort's
    };
    static void linkFaces(CellBlock& block, Scratch& scratch);
    static bool linkFacesBySort(CellBlock& block, Scratch& scratch);
    // A face a block left unlinked: its three global vertex ids, ascending, and its slot in the block.
    struct OpenFace {
        std::int32_t a, b, c, slot;
    };
    std::vector<std::vector<OpenFace>> openFaces_;  // per block, collected by makeBlock for linkBlocks
    void collectOpenFaces(const CellBlock& block, const std::vector<std::int32_t>& globalOf, std::vector<OpenFace>& out) const;
    void linkBlocks();
    void releaseOpenFaces();
    static void boundChunks(CellBlock& block, std::int32_t node);
    // The top tree's median splits, level by level, the ranges of a level split on all cores (they are
    // disjoint); build() then assembles the nodes from them. The same splits as one recursion would make.
    void splitLevels();
    int build(std::size_t lo, std::size_t hi, int depth, std::size_t slot);
    struct Split {
        int axis = -1;  // -1: no split (a leaf)
        double split = 0;
    };
    std::vector<std::vector<Split>> splits_;  // per level, per slot (slot i's children are 2i and 2i + 1)
    void makeBlock(std::size_t lo, std::size_t hi, CellBlock& block, Scratch& scratch, std::vector<OpenFace>& open,
                   BlockFieldSource* source) const;
    // Median split of order_[lo, hi) along the longest axis of the centroids' box (medianSplit, on `workers`);
    // returns the axis and the split value, and leaves order_ partitioned at the middle.
    int splitRange(std::size_t lo, std::size_t hi, double& split, unsigned workers = 1);
    std::int32_t buildBlockTree(std::size_t lo, std::size_t hi, std::size_t base, HugePageVector<BlockNode>& tree);

    // At most threads_, at least 1 and at most `jobs` workers.
    [[nodiscard]] unsigned workersFor(std::size_t jobs) const {
        return static_cast<unsigned>(std::clamp<std::size_t>(jobs, 1, threads_));
    }

    const TetMesh& mesh_;
    int levels_;
    unsigned threads_;
    // The tetrahedra in tree order, each with its centroid (through an index the centroids were read at random:
    // a quarter of the preprocessing of a 3.3 M-tetrahedron mesh).
    HugePageVector<Centroid> order_;  // first written by the centroids' workers
    struct Leaf {
        std::size_t lo, hi;
    };
    std::vector<Leaf> leaves_;  // one per block, in block order
};

Builder::Builder(const TetMesh& mesh, int levels, unsigned threads, bool keepSources)
    : mesh_(mesh), levels_(levels), threads_(threads) {
    const std::size_t n = mesh.tetCount();
    order_.resize(n);
    // The centroids on all cores, each thread a contiguous range (the same values in any split).
    const unsigned centroidWorkers = workersFor(n / 65536);
    auto centroids = [&](std::size_t lo, std::size_t hi) {
        for (std::size_t t = lo; t < hi; ++t) {
            const auto& v = mesh.tets[t];
            order_[t] = {{static_cast<float>(0.25 * (mesh.x[v[0]] + mesh.x[v[1]] + mesh.x[v[2]] + mesh.x[v[3]])),
                          static_cast<float>(0.25 * (mesh.y[v[0]] + mesh.y[v[1]] + mesh.y[v[2]] + mesh.y[v[3]])),
                          static_cast<float>(0.25 * (mesh.z[v[0]] + mesh.z[v[1]] + mesh.z[v[2]] + mesh.z[v[3]]))},
                         static_cast<std::int32_t>(t)};
        }
    };
    onWorkers(centroidWorkers, [&](unsigned w) { centroids(n * w / centroidWorkers, n * (w + 1) / centroidWorkers); });
    splitLevels();
    build(0, n, 0, 0);

    // The blocks are independent: build them on all cores, each worker with its own scratch.
    blocks.resize(leaves_.size());
    if (keepSources) sources.resize(leaves_.size());
    openFaces_.resize(leaves_.size());
    std::atomic<std::size_t> next{0};
    onWorkers(workersFor(leaves_.size()), [&](unsigned) {
        Scratch scratch;
        scratch.localOf.assign(mesh_.pointCount(), -1);
        for (std::size_t b; (b = next.fetch_add(1)) < leaves_.size();) {
            // The block's own tree orders its tetrahedra within order_[lo, hi), a range no other worker touches.
            blocks[b].tree.reserve(blockTreeNodes(leaves_[b].hi - leaves_[b].lo));  // not grown by doubling
            buildBlockTree(leaves_[b].lo, leaves_[b].hi, leaves_[b].lo, blocks[b].tree);
            makeBlock(leaves_[b].lo, leaves_[b].hi, blocks[b], scratch, openFaces_[b], keepSources ? &sources[b] : nullptr);
            boundChunks(blocks[b], 0);
        }
    });
    decltype(order_)().swap(order_);  // the blocks hold what it ordered: 16 bytes a tetrahedron, not kept
    linkBlocks();
}

void Builder::linkBlocks() {
    // The faces the blocks left unlinked (their boundaries, collected by makeBlock), joined by their three global
    // vertex ids as linkFaces does inside a block: a face two blocks hold links them (remoteFaces), one held by
    // more links none. The open faces are numbered across blocks; the hash tables hold only those numbers (4 bytes
    // an entry) and `partner` each face's other holder, so that linking costs about 16 bytes an open face on top of
    // the faces themselves (a table of whole records cost 60-110).
    const std::size_t nb = openFaces_.size();
    std::vector<std::size_t> first(nb + 1, 0);  // open face numbers: block b's are [first[b], first[b + 1])
    for (std::size_t b = 0; b < nb; ++b) first[b + 1] = first[b] + openFaces_[b].size();
    const std::size_t open = first[nb];
    if (nb < 2 || open == 0) return releaseOpenFaces();
    if (open >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
        throw std::length_error("too many faces between cell blocks");
    }
    auto blockOf = [&](std::size_t i) {
        return static_cast<std::size_t>(std::upper_bound(first.begin(), first.end(), i) - first.begin()) - 1;
    };
    auto face = [&](std::size_t i, std::size_t b) -> const OpenFace& { return openFaces_[b][i - first[b]]; };
    auto hashOf = [](const OpenFace& f) {
        return (std::uint64_t(std::uint32_t(f.a)) * 0x9E3779B97F4A7C15ull) ^
               (std::uint64_t(std::uint32_t(f.b)) * 0xC2B2AE3D27D4EB4Full) ^
               (std::uint64_t(std::uint32_t(f.c)) * 0x165667B19E3779F9ull);
    };
    constexpr std::int32_t kNone = -1, kShared = -2;
    HugePageVector<std::int32_t> partner(open, kNone);
    // The faces are cut into shards by their hash's top bits, a shard a worker, each with its own table: every
    // holder of a face lands in one shard, met there in increasing number as in one pass over all, so the links
    // do not depend on the shard count. Each worker reads all faces and takes its shard's.
    const unsigned shards = workersFor(open / 16384);
    onWorkers(shards, [&](unsigned shard) {
        std::size_t size = 16;
        while (size * shards < 2 * open) size *= 2;
        constexpr std::uint32_t kEmpty = ~0u;
        HugePageVector<std::uint32_t> table(size, kEmpty);
        const std::size_t mask = size - 1;
        for (std::size_t b = 0; b < nb; ++b)
            for (std::size_t i = first[b]; i < first[b + 1]; ++i) {
                const OpenFace& f = face(i, b);
                const std::uint64_t h = hashOf(f);
                if ((h >> 32) * shards >> 32 != shard) continue;
                for (std::size_t k = (h ^ (h >> 29)) & mask;; k = (k + 1) & mask) {
                    if (table[k] == kEmpty) {
                        table[k] = static_cast<std::uint32_t>(i);
                        break;
                    }
                    const std::size_t j = table[k];
                    const OpenFace& g = face(j, blockOf(j));
                    if (g.a != f.a || g.b != f.b || g.c != f.c) continue;
                    const std::int32_t p = partner[j];
                    if (p == kNone) {  // the second holder
                        partner[j] = static_cast<std::int32_t>(i);
                        partner[i] = static_cast<std::int32_t>(j);
                    } else {           // a third or more: the face links none
                        if (p != kShared) partner[static_cast<std::size_t>(p)] = kShared;
                        partner[j] = partner[i] = kShared;
                    }
                    break;
                }
            }
    });
    // Each block writes its own links: the blocks on all workers.
    std::atomic<std::size_t> next{0};
    onWorkers(workersFor(nb / 64), [&](unsigned) {
        for (std::size_t b; (b = next.fetch_add(1)) < nb;) {
            // Sized once (at most, for the rare pair inside one block): a vector grown by doubling would leave
            // its old buffers as holes in the blocks' chunks.
            blocks[b].remoteFaces.reserve(static_cast<std::size_t>(
                std::count_if(partner.begin() + first[b], partner.begin() + first[b + 1], [](std::int32_t p) { return p >= 0; })));
            for (std::size_t i = first[b]; i < first[b + 1]; ++i) {
                const std::int32_t p = partner[i];
                if (p < 0) continue;
                const std::size_t ob = blockOf(static_cast<std::size_t>(p));
                if (ob == b) continue;  // two holders in one block: left unlinked there (a third holds it too)
                CellBlock& block = blocks[b];
                block.faceNeighbor[static_cast<std::size_t>(face(i, b).slot)] =
                    -2 - static_cast<std::int32_t>(block.remoteFaces.size());
                block.remoteFaces.push_back({static_cast<std::int32_t>(ob), face(static_cast<std::size_t>(p), ob).slot});
            }
        }
    });
    releaseOpenFaces();
}

void Builder::releaseOpenFaces() {
    openFaces_.clear();
    openFaces_.shrink_to_fit();
}

void Builder::splitLevels() {
    struct Range {
        std::size_t lo, hi;
    };
    std::vector<Range> level{{0, order_.size()}}, next;
    splits_.assign(static_cast<std::size_t>(levels_), {});
    for (int depth = 0; depth < levels_; ++depth) {
        std::vector<Split>& plan = splits_[depth];
        plan.assign(level.size(), Split{});
        if (level.size() < 2 * threads_) {  // few ranges: each split on all cores in turn
            for (std::size_t i = 0; i < level.size(); ++i)
                if (level[i].hi - level[i].lo >= 2) plan[i].axis = splitRange(level[i].lo, level[i].hi, plan[i].split, threads_);
        } else {                            // many: a range a worker
            std::atomic<std::size_t> nextSlot{0};
            onWorkers(workersFor(level.size()), [&](unsigned) {
                for (std::size_t i; (i = nextSlot.fetch_add(1)) < level.size();)
                    if (level[i].hi - level[i].lo >= 2) plan[i].axis = splitRange(level[i].lo, level[i].hi, plan[i].split);
            });
        }
        next.resize(2 * level.size());
        for (std::size_t i = 0; i < level.size(); ++i) {
            const Range r = level[i];
            const std::size_t mid = plan[i].axis >= 0 ? r.lo + (r.hi - r.lo) / 2 : r.lo;
            next[2 * i] = {r.lo, plan[i].axis >= 0 ? mid : r.lo};
            next[2 * i + 1] = {mid, plan[i].axis >= 0 ? r.hi : r.lo};
        }
        level.swap(next);
    }
}

int Builder::build(std::size_t lo, std::size_t hi, int depth, std::size_t slot) {
    const int index = static_cast<int>(nodes.size());
    nodes.emplace_back();
    if (depth == levels_ || hi - lo < 2) {
        if (hi > lo) {
            nodes[index].block = static_cast<int>(leaves_.size());
            leaves_.push_back({lo, hi});
        }
        return index;
    }
    const Split& s = splits_[depth][slot];
    const std::size_t mid = lo + (hi - lo) / 2;
    const int left = build(lo, mid, depth + 1, 2 * slot);
    const int right = build(mid, hi, depth + 1, 2 * slot + 1);
    KdNode& node = nodes[index];
    node.axis = s.axis;
    node.split = s.split;
    node.child[0] = left;
    node.child[1] = right;
    return index;
}

std::int32_t Builder::buildBlockTree(std::size_t lo, std::size_t hi, std::size_t base, HugePageVector<BlockNode>& tree) {
    const auto index = static_cast<std::int32_t>(tree.size());
    tree.emplace_back();
    tree[index].begin = static_cast<std::uint32_t>(lo - base);
    tree[index].end = static_cast<std::uint32_t>(hi - base);
    if (hi - lo <= kBlockLeafTets) return index;
    double split;
    const int axis = splitRange(lo, hi, split);
    const std::size_t mid = lo + (hi - lo) / 2;
    const std::int32_t left = buildBlockTree(lo, mid, base, tree);
    const std::int32_t right = buildBlockTree(mid, hi, base, tree);
    BlockNode& node = tree[index];
    node.axis = static_cast<std::int8_t>(axis);
    node.split = static_cast<float>(split);
    node.child[0] = left;
    node.child[1] = right;
    return index;
}

void Builder::boundChunks(CellBlock& block, std::int32_t node) {
    BlockNode& n = block.tree[node];
    if (n.end - n.begin > kChunkTets && n.axis >= 0) {
        const std::int32_t left = n.child[0], right = n.child[1];
        boundChunks(block, left);
        boundChunks(block, right);
        return;
    }
    Bounds b;
    b.lo = {INFINITY, INFINITY, INFINITY};
    b.hi = {-INFINITY, -INFINITY, -INFINITY};
    for (std::uint32_t t = n.begin; t < n.end; ++t)
        for (int k = 0; k < 4; ++k) {
            const std::size_t v = block.wideIndices() ? block.tetVertices32[4 * t + k] : block.tetVertices16[4 * t + k];
            const double p[3] = {block.x[v], block.y[v], block.z[v]};
            for (int a = 0; a < 3; ++a) {
                b.lo[a] = std::min(b.lo[a], p[a]);
                b.hi[a] = std::max(b.hi[a], p[a]);
            }
        }
    // Every node of the subtree is marked with the chunk, so that its leaves tell frontToBackChunks.
    const auto chunk = static_cast<std::int32_t>(block.chunkBounds.size());
    block.chunkBounds.push_back(b);
    auto mark = [&](auto&& self, std::int32_t i) -> void {
        BlockNode& m = block.tree[i];
        m.chunk = chunk;
        if (m.axis >= 0) {
            self(self, m.child[0]);
            self(self, m.child[1]);
        }
    };
    mark(mark, node);
}

int Builder::splitRange(std::size_t lo, std::size_t hi, double& split, unsigned workers) {
    const MedianSplit s = medianSplit(order_.data() + lo, hi - lo, workers);
    split = s.split;
    return s.axis;
}

void Builder::makeBlock(std::size_t lo, std::size_t hi, CellBlock& block, Scratch& scratch, std::vector<OpenFace>& open,
                        BlockFieldSource* source) const {
    // Local vertices in increasing global order.
    std::vector<std::int32_t>& verts = scratch.vertices;
    std::vector<std::int32_t>& localOf = scratch.localOf;
    // Each vertex collected once (marked -2 in localOf until it gets its local id), then sorted: sorting all
    // four per tetrahedron and dropping repeats sorted five times as many.
    // The tetrahedra are read from the mesh (at random) once, into scratch.tets.
    std::vector<std::array<std::int32_t, 4>>& tets = scratch.tets;
    tets.resize(hi - lo);
    verts.clear();
    // The mesh's tetrahedra and the vertices' marks are read at random: fetched some tetrahedra ahead.
    constexpr std::size_t kAheadTets = 16, kAheadVertices = 8;
    auto meshTet = [&](std::size_t i) -> const std::array<std::int32_t, 4>& { return mesh_.tets[static_cast<std::size_t>(order_[i].tet)]; };
    for (std::size_t i = lo; i < std::min(hi, lo + kAheadTets); ++i) __builtin_prefetch(&meshTet(i));
    for (std::size_t i = lo; i < std::min(hi, lo + kAheadVertices); ++i) tets[i - lo] = meshTet(i);
    for (std::size_t i = lo; i < hi; ++i) {
        if (i + kAheadTets < hi) __builtin_prefetch(&meshTet(i + kAheadTets));
        if (i + kAheadVertices < hi) {
            std::array<std::int32_t, 4>& ahead = tets[i + kAheadVertices - lo];
            ahead = meshTet(i + kAheadVertices);
            for (std::int32_t v : ahead) __builtin_prefetch(&localOf[static_cast<std::size_t>(v)], 1);
        }
        for (std::int32_t v : tets[i - lo])
            if (localOf[v] == -1) {
                localOf[v] = -2;
                verts.push_back(v);
            }
    }
    std::sort(verts.begin(), verts.end());
    const std::size_t nv = verts.size();
    const bool point = mesh_.association == FieldAssociation::Point;
    block.x.resize(nv);
    block.y.resize(nv);
    block.z.resize(nv);
    if (point) block.pointScalar.resize(nv);
    Bounds b{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    float smin = INFINITY, smax = -INFINITY;
    for (std::size_t l = 0; l < nv; ++l) {
        const std::int32_t g = verts[l];
        localOf[g] = static_cast<std::int32_t>(l);
        block.x[l] = mesh_.x[g];
        block.y[l] = mesh_.y[g];
        block.z[l] = mesh_.z[g];
        const double p[3] = {block.x[l], block.y[l], block.z[l]};
        for (int a = 0; a < 3; ++a) {
            b.lo[a] = std::min(b.lo[a], p[a]);
            b.hi[a] = std::max(b.hi[a], p[a]);
        }
        if (point) {
            block.pointScalar[l] = static_cast<float>(mesh_.scalars[g]);
            smin = std::min(smin, block.pointScalar[l]);
            smax = std::max(smax, block.pointScalar[l]);
        }
    }
    block.bounds = b;

    const std::size_t nt = hi - lo;
    const bool wide = nv > 65535;
    if (wide)
        block.tetVertices32.resize(4 * nt);
    else
        block.tetVertices16.resize(4 * nt);
    block.negative.resize(nt);
    if (!point) block.cellScalar.resize(nt);
    for (std::size_t i = 0; i < nt; ++i) {
        std::uint32_t v[4];
        for (int k = 0; k < 4; ++k) v[k] = static_cast<std::uint32_t>(localOf[tets[i][k]]);
        // Sort the four ids, tracking the permutation's parity: the mesh's order is positively oriented.
        bool odd = false;
        for (int i1 = 1; i1 < 4; ++i1)
            for (int j = i1; j > 0 && v[j - 1] > v[j]; --j) {
                std::swap(v[j - 1], v[j]);
                odd = !odd;
            }
        block.negative[i] = odd ? 1 : 0;
        for (int k = 0; k < 4; ++k) {
            if (wide)
                block.tetVertices32[4 * i + k] = v[k];
            else
                block.tetVertices16[4 * i + k] = static_cast<std::uint16_t>(v[k]);
        }
        if (!point) {
            block.cellScalar[i] = static_cast<float>(mesh_.scalars[static_cast<std::size_t>(order_[lo + i].tet)]);
            smin = std::min(smin, block.cellScalar[i]);
            smax = std::max(smax, block.cellScalar[i]);
        }
    }
    block.scalarMin = smin;
    block.scalarMax = smax;
    if (source) {
        source->vertices = verts;
        source->tets.resize(nt);
        for (std::size_t i = 0; i < nt; ++i) source->tets[i] = order_[lo + i].tet;
    }
    for (std::int32_t g : verts) localOf[g] = -1;
    linkFaces(block, scratch);
    collectOpenFaces(block, verts, open);
}

void Builder::collectOpenFaces(const CellBlock& block, const std::vector<std::int32_t>& globalOf,
                               std::vector<OpenFace>& out) const {
    out.clear();
    out.reserve(static_cast<std::size_t>(std::count(block.faceNeighbor.begin(), block.faceNeighbor.end(), -1)));
    for (std::size_t t = 0; t < block.tetCount(); ++t)
        for (int f = 0; f < 4; ++f) {
            const std::size_t slot = 4 * t + static_cast<std::size_t>(f);
            if (block.faceNeighbor[slot] != -1) continue;
            std::int32_t w[3];
            for (int k = 0, j = 0; k < 4; ++k)
                if (k != f) {
                    const std::size_t local = block.wideIndices() ? block.tetVertices32[4 * t + static_cast<std::size_t>(k)]
                                                                  : block.tetVertices16[4 * t + static_cast<std::size_t>(k)];
                    w[j++] = globalOf[local];  // local ids ascend with global ones: w stays ascending
                }
            out.push_back({w[0], w[1], w[2], static_cast<std::int32_t>(slot)});
        }
}

// Every face as one integer (its three local vertex ids, ascending, in `bits` bits each, then its slot),
// radix-sorted: a face's holders are then neighbours, and a face two hold links them. The same links as the
// hash table's (none for a face held by more than two), without its unpredictable probes. False (nothing done)
// when the integer would not fit in 64 bits (blocks of wide indices).
bool Builder::linkFacesBySort(CellBlock& block, Scratch& scratch) {
    const std::size_t nt = block.tetCount(), faces = 4 * nt, nv = block.vertexCount();
    if (block.wideIndices() || nt == 0) return false;
    const int bits = std::max(1, static_cast<int>(std::bit_width(nv - 1)));
    const int slotBits = std::max(1, static_cast<int>(std::bit_width(faces - 1)));
    const int total = 3 * bits + slotBits;
    if (total > 64) return false;
    std::vector<std::uint64_t>& keys = scratch.keys;
    std::vector<std::uint64_t>& sorted = scratch.sorted;
    keys.resize(faces);
    sorted.resize(faces);
    const std::uint16_t* tv = block.tetVertices16.data();
    for (std::size_t t = 0; t < nt; ++t) {
        const std::uint64_t v0 = tv[4 * t], v1 = tv[4 * t + 1], v2 = tv[4 * t + 2], v3 = tv[4 * t + 3];
        const std::uint64_t slot = 4 * t;
        // Face f is the one opposite vertex f; the ids stay ascending.
        keys[4 * t] = ((((v1 << bits | v2) << bits) | v3) << slotBits) | slot;
        keys[4 * t + 1] = ((((v0 << bits | v2) << bits) | v3) << slotBits) | (slot + 1);
        keys[4 * t + 2] = ((((v0 << bits | v1) << bits) | v3) << slotBits) | (slot + 2);
        keys[4 * t + 3] = ((((v0 << bits | v1) << bits) | v2) << slotBits) | (slot + 3);
    }
    // Least significant digit first over the face's bits; the slot's bits need no sorting (each face's slots
    // are distinct and only their grouping matters), so the digits start above them.
    constexpr int kDigit = 11;
    const int digits = (3 * bits + kDigit - 1) / kDigit;
    std::array<std::uint32_t, std::size_t{1} << kDigit> count;
    for (int d = 0; d < digits; ++d) {
        const int shift = slotBits + d * kDigit;
        count.fill(0);
        for (std::uint64_t k : keys) ++count[(k >> shift) & ((1u << kDigit) - 1)];
        std::uint32_t at = 0;
        for (std::uint32_t& c : count) {
            const std::uint32_t n = c;
            c = at;
            at += n;
        }
        for (std::uint64_t k : keys) sorted[count[(k >> shift) & ((1u << kDigit) - 1)]++] = k;
        keys.swap(sorted);
    }
    block.faceNeighbor.assign(faces, -1);
    const std::uint64_t slotMask = (std::uint64_t{1} << slotBits) - 1;
    for (std::size_t i = 0; i + 1 < faces;) {
        const std::uint64_t face = keys[i] >> slotBits;
        std::size_t j = i + 1;
        while (j < faces && keys[j] >> slotBits == face) ++j;
        if (j - i == 2) {
            const auto a = static_cast<std::int32_t>(keys[i] & slotMask), b = static_cast<std::int32_t>(keys[i + 1] & slotMask);
            block.faceNeighbor[static_cast<std::size_t>(a)] = b;
            block.faceNeighbor[static_cast<std::size_t>(b)] = a;
        }
        i = j;
    }
    return true;
}

void Builder::linkFaces(CellBlock& block, Scratch& scratch) {
    if (linkFacesBySort(block, scratch)) return;
    // Two tetrahedra share a face when they have the same three (sorted, local) vertex ids. Where the sort
    // cannot take them (a face does not fit 64 bits), each face is looked up in an open-addressing hash table,
    // where the first holder leaves it and the second links to it. A face held by more than two (overlapping
    // cells) links none.
    constexpr std::int32_t kFree = -1, kShared = -2;
    const std::size_t nt = block.tetCount();
    // More entries than faces (4 x tets, most of them twice: the table about half full); the links do not
    // depend on its size, and a small table is cleared and probed in cache.
    std::size_t size = 16;
    while (size <= 4 * nt) size *= 2;
    std::vector<FaceEntry>& table = scratch.faces;
    table.assign(size, FaceEntry{0, 0, 0, kFree});
    const std::size_t mask = size - 1;
    block.faceNeighbor.assign(4 * nt, -1);
    for (std::size_t t = 0; t < nt; ++t) {
        std::uint32_t v[4];
        for (int k = 0; k < 4; ++k)
            v[k] = block.wideIndices() ? block.tetVertices32[4 * t + k] : block.tetVertices16[4 * t + k];
        for (int f = 0; f < 4; ++f) {
            std::uint32_t w[3];
            for (int k = 0, j = 0; k < 4; ++k)
                if (k != f) w[j++] = v[k];
            const std::int32_t slot = static_cast<std::int32_t>(4 * t + f);
            std::uint64_t h = (std::uint64_t{w[0]} * 0x9E3779B97F4A7C15ull) ^ (std::uint64_t{w[1]} * 0xC2B2AE3D27D4EB4Full) ^
                              (std::uint64_t{w[2]} * 0x165667B19E3779F9ull);
            for (std::size_t i = (h ^ (h >> 29)) & mask;; i = (i + 1) & mask) {
                FaceEntry& e = table[i];
                if (e.slot == kFree) {
                    e = {w[0], w[1], w[2], slot};
                    break;
                }
                if (e.a != w[0] || e.b != w[1] || e.c != w[2]) continue;
                if (e.slot == kShared) break;
                const std::int32_t other = block.faceNeighbor[static_cast<std::size_t>(e.slot)];
                if (other < 0) {  // the second holder: link the pair
                    block.faceNeighbor[static_cast<std::size_t>(e.slot)] = slot;
                    block.faceNeighbor[static_cast<std::size_t>(slot)] = e.slot;
                } else {          // a third: the face links none
                    block.faceNeighbor[static_cast<std::size_t>(e.slot)] = -1;
                    block.faceNeighbor[static_cast<std::size_t>(other)] = -1;
                    e.slot = kShared;
                }
                break;
            }
        }
    }
}

} // namespace

Partition buildPartition(const TetMesh& mesh, int levels, const PartitionOptions& options) {
    const bool replaceableField = options.replaceableField;
    const unsigned threads = options.threads > 0 ? options.threads : std::max(1u, std::thread::hardware_concurrency());
    Partition p;
    p.levels_ = std::clamp(levels, 0, kMaxKdLevels);
    p.cellData_ = mesh.association == FieldAssociation::Cell;
    p.replaceable_ = replaceableField;
    p.meshPoints_ = mesh.pointCount();
    p.meshTets_ = mesh.tetCount();
    if (mesh.tetCount() > 0) {
        Builder builder(mesh, p.levels_, threads, replaceableField);
        p.nodes_ = std::move(builder.nodes);
        p.blocks_ = std::move(builder.blocks);
        p.sources_ = std::move(builder.sources);
    }

    PartitionStats& s = p.stats_;
    s.blocks = p.blocks_.size();
    std::vector<char> used(mesh.pointCount(), 0);
    for (const auto& t : mesh.tets)
        for (std::int32_t v : t) used[v] = 1;
    s.uniqueVertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), 1));
    s.minBlockTets = s.blocks ? SIZE_MAX : 0;
    for (const CellBlock& b : p.blocks_) {
        s.blockVertices += b.vertexCount();
        s.blockBytes += b.bytes();
        s.minBlockTets = std::min(s.minBlockTets, b.tetCount());
        s.maxBlockTets = std::max(s.maxBlockTets, b.tetCount());
    }
    const std::size_t scalarBytes = sizeof(float);
    s.globalBytes = s.uniqueVertices * (3 * sizeof(double) + (p.cellData_ ? 0 : scalarBytes)) +
                    mesh.tetCount() * (8 * sizeof(std::int32_t) + (p.cellData_ ? scalarBytes : 0));
    if (s.uniqueVertices)
        s.vertexDuplicationPct = 100.0 * (double(s.blockVertices) - double(s.uniqueVertices)) / double(s.uniqueVertices);
    if (s.globalBytes)
        s.storageOverheadPct = 100.0 * (double(s.blockBytes) - double(s.globalBytes)) / double(s.globalBytes);
#ifdef __GLIBC__
    // The builder's scratch (the centroid order, the faces between blocks) lay between the blocks in the heap:
    // give its pages back, so that the frame's buffers do not come on top of them.
    malloc_trim(0);
#endif
    return p;
}

void Partition::setField(const TetMesh& mesh) {
    if (!replaceable_) throw std::logic_error("Partition::setField: the partition was built without replaceableField");
    if (mesh.pointCount() != meshPoints_ || mesh.tetCount() != meshTets_ || mesh.scalars.size() !=
        (mesh.association == FieldAssociation::Point ? mesh.pointCount() : mesh.tetCount()))
        throw std::logic_error("Partition::setField: the mesh has other counts than the one the partition was built from");
    const bool point = mesh.association == FieldAssociation::Point;
    cellData_ = !point;
    for (std::size_t b = 0; b < blocks_.size(); ++b) {
        CellBlock& block = blocks_[b];
        const std::vector<std::int32_t>& from = point ? sources_[b].vertices : sources_[b].tets;
        HugePageVector<float>& to = point ? block.pointScalar : block.cellScalar;
        (point ? block.cellScalar : block.pointScalar).clear();
        to.resize(from.size());
        float smin = INFINITY, smax = -INFINITY;
        for (std::size_t i = 0; i < from.size(); ++i) {
            to[i] = static_cast<float>(mesh.scalars[static_cast<std::size_t>(from[i])]);
            smin = std::min(smin, to[i]);
            smax = std::max(smax, to[i]);
        }
        block.scalarMin = smin;
        block.scalarMax = smax;
    }
}

std::vector<int> Partition::frontToBack(const View& view) const {
    std::vector<int> order;
    order.reserve(blocks_.size());
    if (nodes_.empty()) return order;
    // Perspective: the child on the eye's side of the split plane is nearer. Parallel: the side the view
    // direction comes from.
    std::vector<int> stack{0};
    while (!stack.empty()) {
        const int n = stack.back();
        stack.pop_back();
        const KdNode& node = nodes_[n];
        if (node.axis < 0) {
            if (node.block >= 0) order.push_back(node.block);
            continue;
        }
        bool lowerFirst;
        if (view.parallel)
            lowerFirst = view.forward[node.axis] > 0;
        else
            lowerFirst = view.eye[node.axis] < node.split;
        // Push the far child first so the near one is visited first.
        stack.push_back(node.child[lowerFirst ? 1 : 0]);
        stack.push_back(node.child[lowerFirst ? 0 : 1]);
    }
    return order;
}

void frontToBackChunks(const CellBlock& block, const View& view, std::vector<std::uint32_t>& order,
                       std::vector<OrderChunk>& chunks) {
    const std::size_t n = block.tree.empty() ? 0 : block.tetCount();
    order.resize(n + kBlockLeafTets);  // listLeaf's room after the last leaf
    chunks.clear();
    // The leaves of a chunk follow one another in the walk: a chunk begins where the leaves' chunk changes.
    std::uint32_t* const first = order.data();
    std::uint32_t* out = first;
    bool unchunked = false;
    visitFrontToBack(block, view, [&](const BlockNode& leaf) {
        const auto at = static_cast<std::uint32_t>(out - first);
        if (chunks.empty() || chunks.back().chunk != leaf.chunk) {
            if (!chunks.empty()) chunks.back().end = at;
            chunks.push_back({at, 0, leaf.chunk});
        }
        unchunked |= leaf.chunk < 0;
        out = listLeaf(out, leaf);
    });
    order.resize(n);
    if (unchunked) chunks.clear();
    if (!chunks.empty()) chunks.back().end = static_cast<std::uint32_t>(out - first);
}

} // namespace ugvr
