// Who renders which cells, and getting them there (docs/distributed.md, "Data distribution").
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

#include "distributed/distribution.h"
#include "distributed/mpi_comm.h"
#include "ugvr/error.h"

namespace ugvr::dist {

namespace {

struct Centroids {
    std::vector<double> c[3];
    Centroids(std::vector<double> x, std::vector<double> y, std::vector<double> z) : c{std::move(x), std::move(y), std::move(z)} {}
    explicit Centroids(const TetMesh& m) {
        const std::size_t n = m.tetCount();
        for (auto& v : c) v.resize(n);
        const double* xyz[3] = {m.x.data(), m.y.data(), m.z.data()};
        for (std::size_t t = 0; t < n; ++t) {
            const auto& v = m.tets[t];
            for (int a = 0; a < 3; ++a) c[a][t] = 0.25 * (xyz[a][v[0]] + xyz[a][v[1]] + xyz[a][v[2]] + xyz[a][v[3]]);
        }
    }
};

// Longest axis of the centroids of order[lo, hi).
int longestAxis(const Centroids& cen, const std::vector<std::int32_t>& order, std::size_t lo, std::size_t hi) {
    double l[3] = {INFINITY, INFINITY, INFINITY}, h[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (std::size_t i = lo; i < hi; ++i)
        for (int a = 0; a < 3; ++a) {
            l[a] = std::min(l[a], cen.c[a][order[i]]);
            h[a] = std::max(h[a], cen.c[a][order[i]]);
        }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
        if (h[a] - l[a] > h[axis] - l[axis]) axis = a;
    return axis;
}

// Partitions order[lo, hi) at `mid` along `axis` (ties broken by index, so every rank computes the same).
void splitAt(const Centroids& cen, std::vector<std::int32_t>& order, std::size_t lo, std::size_t mid, std::size_t hi,
             int axis) {
    const double* key = cen.c[axis].data();
    std::nth_element(order.begin() + static_cast<std::ptrdiff_t>(lo), order.begin() + static_cast<std::ptrdiff_t>(mid),
                     order.begin() + static_cast<std::ptrdiff_t>(hi),
                     [key](std::int32_t a, std::int32_t b) { return key[a] < key[b] || (key[a] == key[b] && a < b); });
}

// Splits order[lo, hi) until a block has at most `blockCells` cells and at most `budget` of estimated work.
void collectBlocks(const Centroids& cen, const std::vector<double>& work, std::vector<std::int32_t>& order, std::size_t lo,
                   std::size_t hi, std::size_t blockCells, double budget, std::vector<std::pair<std::size_t, std::size_t>>& blocks) {
    double w = 0;
    for (std::size_t i = lo; i < hi; ++i) w += work[static_cast<std::size_t>(order[i])];
    if (hi - lo <= 1 || (hi - lo <= blockCells && w <= budget)) {
        if (hi > lo) blocks.emplace_back(lo, hi);
        return;
    }
    const std::size_t mid = lo + (hi - lo) / 2;
    splitAt(cen, order, lo, mid, hi, longestAxis(cen, order, lo, hi));
    collectBlocks(cen, work, order, lo, mid, blockCells, budget, blocks);
    collectBlocks(cen, work, order, mid, hi, blockCells, budget, blocks);
}

Bounds outerBox(const Bounds& meshBounds) {
    // A little outside the mesh, so that clipping to a region's outer faces never shaves a boundary segment.
    Bounds b = meshBounds;
    double diag = 0;
    for (int a = 0; a < 3; ++a) diag = std::max(diag, b.hi[a] - b.lo[a]);
    const double pad = 0.01 * diag + 1e-6;
    for (int a = 0; a < 3; ++a) {
        b.lo[a] -= pad;
        b.hi[a] += pad;
    }
    return b;
}

struct SpatialBuilder {
    const Centroids& cen;
    std::vector<std::int32_t>& order;
    Assignment& out;

    int build(std::size_t lo, std::size_t hi, int rank0, int ranks, const Bounds& box) {
        const int index = static_cast<int>(out.regions.nodes.size());
        out.regions.nodes.emplace_back();
        if (ranks == 1) {
            out.regions.nodes[index].rank = rank0;
            out.regions.boxes[rank0] = box;
            out.tets[rank0].assign(order.begin() + static_cast<std::ptrdiff_t>(lo), order.begin() + static_cast<std::ptrdiff_t>(hi));
            return index;
        }
        const int left = ranks / 2;
        // Cells in proportion to the ranks on each side, so regions hold about equal numbers of cells.
        const std::size_t mid = lo + static_cast<std::size_t>(std::llround(double(hi - lo) * left / ranks));
        int axis;
        double split;
        if (mid > lo && mid < hi) {
            axis = longestAxis(cen, order, lo, hi);
            splitAt(cen, order, lo, mid, hi, axis);
            split = cen.c[axis][order[mid]];
        } else {  // too few cells to share: cut the box in the middle, some region stays empty
            axis = 0;
            for (int a = 1; a < 3; ++a)
                if (box.hi[a] - box.lo[a] > box.hi[axis] - box.lo[axis]) axis = a;
            split = 0.5 * (box.lo[axis] + box.hi[axis]);
        }
        Bounds lowBox = box, highBox = box;
        lowBox.hi[axis] = split;
        highBox.lo[axis] = split;
        const int c0 = build(lo, mid, rank0, left, lowBox);
        const int c1 = build(mid, hi, rank0 + left, ranks - left, highBox);
        RegionNode& n = out.regions.nodes[index];
        n.axis = axis;
        n.split = split;
        n.child[0] = c0;
        n.child[1] = c1;
        return index;
    }
};

// A small, fully specified generator (Steele et al.'s SplitMix64).
std::uint64_t splitmix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

void sortEach(Assignment& a) {
    for (auto& v : a.tets) std::sort(v.begin(), v.end());
}

} // namespace

std::vector<int> RegionTree::frontToBack(const View& view) const {
    std::vector<int> order;
    if (nodes.empty()) return order;
    std::vector<int> stack{0};
    while (!stack.empty()) {
        const RegionNode& n = nodes[stack.back()];
        stack.pop_back();
        if (n.axis < 0) {
            order.push_back(n.rank);
            continue;
        }
        // The same rule as Partition::frontToBack: the eye's side of the plane is nearer.
        const bool lowerFirst = view.parallel ? view.forward[n.axis] > 0 : view.eye[n.axis] < n.split;
        stack.push_back(n.child[lowerFirst ? 1 : 0]);
        stack.push_back(n.child[lowerFirst ? 0 : 1]);
    }
    return order;
}

void regionsMeetingCell(const RegionTree& tree, const TetMesh& mesh, std::size_t t, std::vector<int>& out) {
    out.clear();
    const double* xyz[3] = {mesh.x.data(), mesh.y.data(), mesh.z.data()};
    double lo[3], hi[3];
    for (int ax = 0; ax < 3; ++ax) {
        lo[ax] = hi[ax] = xyz[ax][mesh.tets[t][0]];
        for (int k = 1; k < 4; ++k) {
            lo[ax] = std::min(lo[ax], xyz[ax][mesh.tets[t][k]]);
            hi[ax] = std::max(hi[ax], xyz[ax][mesh.tets[t][k]]);
        }
    }
    // Closed intervals: a cell touching a plane goes to both sides, where clipping leaves it nothing or its part.
    std::vector<int> stack{0};
    while (!stack.empty()) {
        const RegionNode& n = tree.nodes[static_cast<std::size_t>(stack.back())];
        stack.pop_back();
        if (n.axis < 0) {
            out.push_back(n.rank);
            continue;
        }
        if (lo[n.axis] <= n.split) stack.push_back(n.child[0]);
        if (hi[n.axis] >= n.split) stack.push_back(n.child[1]);
    }
}

RegionTree regionsOfCentroids(std::vector<double> x, std::vector<double> y, std::vector<double> z, int ranks,
                              const Bounds& meshBounds) {
    Assignment a;
    a.tets.resize(static_cast<std::size_t>(ranks));
    a.regions.boxes.resize(static_cast<std::size_t>(ranks));
    const Centroids cen(std::move(x), std::move(y), std::move(z));
    std::vector<std::int32_t> order(cen.c[0].size());
    std::iota(order.begin(), order.end(), 0);
    SpatialBuilder{cen, order, a}.build(0, order.size(), 0, ranks, outerBox(meshBounds));
    return std::move(a.regions);
}

Assignment assignRoundRobin(const TetMesh& mesh, int ranks, int blockCells) {
    Assignment a;
    a.tets.resize(static_cast<std::size_t>(ranks));
    const Centroids cen(mesh);
    std::vector<std::int32_t> order(mesh.tetCount());
    std::iota(order.begin(), order.end(), 0);
    // A cell's segments are about its projected area in pixels: volume^(2/3) as a view-independent guess.
    std::vector<double> work(mesh.tetCount());
    double total = 0;
    const double* xyz[3] = {mesh.x.data(), mesh.y.data(), mesh.z.data()};
    for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
        const auto& v = mesh.tets[t];
        double e[3][3];
        for (int k = 0; k < 3; ++k)
            for (int ax = 0; ax < 3; ++ax) e[k][ax] = xyz[ax][v[k + 1]] - xyz[ax][v[0]];
        const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) - e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                           e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
        work[t] = std::cbrt(std::fabs(det) / 6);
        work[t] *= work[t];
        total += work[t];
    }
    const std::size_t cells = static_cast<std::size_t>(std::max(1, blockCells));
    const double budget = mesh.tetCount() ? total * double(cells) / double(mesh.tetCount()) : 0;
    std::vector<std::pair<std::size_t, std::size_t>> blocks;
    collectBlocks(cen, work, order, 0, order.size(), cells, budget, blocks);
    // Dealt in a fixed pseudo-random order of the blocks, not b mod P: in k-d order, b mod P gives a rank
    // the same child position in every group of sibling blocks (for P a power of two, always the same side
    // of the last splits), and where cell size grades across the domain that is always the coarser or
    // always the finer side: on ONERA M6 a 1.2-1.3 imbalance of segments at 4 ranks, whatever the block size,
    // against 1.02-1.05 in this order. The order is computed here (not std::shuffle, whose algorithm is the
    // library's) so that every rank computing the plan gets the same one.
    std::vector<std::size_t> dealOrder(blocks.size());
    std::iota(dealOrder.begin(), dealOrder.end(), std::size_t{0});
    std::uint64_t state = 0x9e3779b97f4a7c15ull;
    for (std::size_t i = dealOrder.size(); i > 1; --i) std::swap(dealOrder[i - 1], dealOrder[splitmix64(state) % i]);
    const auto p = static_cast<std::size_t>(ranks);
    for (std::size_t k = 0; k < blocks.size(); ++k) {
        const std::size_t b = dealOrder[k];
        auto& dst = a.tets[k % p];
        dst.insert(dst.end(), order.begin() + static_cast<std::ptrdiff_t>(blocks[b].first),
                   order.begin() + static_cast<std::ptrdiff_t>(blocks[b].second));
    }
    sortEach(a);
    return a;
}

Assignment assignSpatial(const TetMesh& mesh, int ranks, bool overlapping) {
    Assignment a;
    a.tets.resize(static_cast<std::size_t>(ranks));
    a.regions.boxes.resize(static_cast<std::size_t>(ranks));
    const Centroids cen(mesh);
    std::vector<std::int32_t> order(mesh.tetCount());
    std::iota(order.begin(), order.end(), 0);
    SpatialBuilder{cen, order, a}.build(0, order.size(), 0, ranks, outerBox(mesh.bounds));
    if (overlapping) {
        // Every cell whose bounding box meets a region.
        for (auto& v : a.tets) v.clear();
        std::vector<int> meets;
        for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
            regionsMeetingCell(a.regions, mesh, t, meets);
            for (const int r : meets) a.tets[static_cast<std::size_t>(r)].push_back(static_cast<std::int32_t>(t));
        }
    }
    sortEach(a);
    return a;
}

TetMesh extractTets(const TetMesh& mesh, const std::vector<std::int32_t>& tets) {
    TetMesh out;
    out.association = mesh.association;
    out.fieldName = mesh.fieldName;
    out.scalarMin = mesh.scalarMin;
    out.scalarMax = mesh.scalarMax;
    std::vector<std::int32_t> used;
    used.reserve(tets.size() * 2);
    for (std::int32_t t : tets)
        for (std::int32_t v : mesh.tets[t]) used.push_back(v);
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    const std::size_t nv = used.size();
    out.x.resize(nv);
    out.y.resize(nv);
    out.z.resize(nv);
    const bool point = mesh.association == FieldAssociation::Point;
    if (point) out.scalars.resize(nv);
    Bounds b{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    for (std::size_t l = 0; l < nv; ++l) {
        const std::int32_t g = used[l];
        out.x[l] = mesh.x[g];
        out.y[l] = mesh.y[g];
        out.z[l] = mesh.z[g];
        if (point) out.scalars[l] = mesh.scalars[g];
        const double p[3] = {out.x[l], out.y[l], out.z[l]};
        for (int a = 0; a < 3; ++a) {
            b.lo[a] = std::min(b.lo[a], p[a]);
            b.hi[a] = std::max(b.hi[a], p[a]);
        }
    }
    out.bounds = nv ? b : Bounds{};
    out.tets.resize(tets.size());
    if (!point) out.scalars.resize(tets.size());
    for (std::size_t i = 0; i < tets.size(); ++i) {
        for (int k = 0; k < 4; ++k) {
            const auto it = std::lower_bound(used.begin(), used.end(), mesh.tets[tets[i]][k]);
            out.tets[i][k] = static_cast<std::int32_t>(it - used.begin());
        }
        if (!point) out.scalars[i] = mesh.scalars[tets[i]];
    }
    out.report.tetsOut = out.tets.size();
    return out;
}

namespace {

// What rank 0 tells a rank before its share: sizes to allocate, or that rank 0 failed (then nothing follows).
struct ShareHeader {
    std::int64_t ok = 0;
    std::int64_t points = 0, tets = 0;
    std::int64_t cellData = 0;
    double scalarMin = 0, scalarMax = 0;
    double bounds[6] = {0, 0, 0, 0, 0, 0};
};

ShareHeader headerOf(const TetMesh& m) {
    ShareHeader h;
    h.ok = 1;
    h.points = static_cast<std::int64_t>(m.pointCount());
    h.tets = static_cast<std::int64_t>(m.tetCount());
    h.cellData = m.association == FieldAssociation::Cell;
    h.scalarMin = m.scalarMin;
    h.scalarMax = m.scalarMax;
    for (int a = 0; a < 3; ++a) {
        h.bounds[a] = m.bounds.lo[a];
        h.bounds[3 + a] = m.bounds.hi[a];
    }
    return h;
}

void sendShare(MPI_Comm comm, const TetMesh& m, int dest) {
    sendBytes(comm, m.x.data(), m.x.size() * sizeof(double), dest, kTagShareData);
    sendBytes(comm, m.y.data(), m.y.size() * sizeof(double), dest, kTagShareData);
    sendBytes(comm, m.z.data(), m.z.size() * sizeof(double), dest, kTagShareData);
    sendBytes(comm, m.tets.data(), m.tets.size() * sizeof(m.tets[0]), dest, kTagShareData);
    sendBytes(comm, m.scalars.data(), m.scalars.size() * sizeof(double), dest, kTagShareData);
}

void allocateShare(TetMesh& m, const ShareHeader& h) {
    m.association = h.cellData ? FieldAssociation::Cell : FieldAssociation::Point;
    m.scalarMin = h.scalarMin;
    m.scalarMax = h.scalarMax;
    for (int a = 0; a < 3; ++a) {
        m.bounds.lo[a] = h.bounds[a];
        m.bounds.hi[a] = h.bounds[3 + a];
    }
    const auto np = static_cast<std::size_t>(h.points), nt = static_cast<std::size_t>(h.tets);
    m.x.resize(np);
    m.y.resize(np);
    m.z.resize(np);
    m.tets.resize(nt);
    m.scalars.resize(h.cellData ? nt : np);
    m.report.tetsOut = nt;
}

void recvShare(MPI_Comm comm, TetMesh& m) {
    recvBytes(comm, m.x.data(), m.x.size() * sizeof(double), 0, kTagShareData);
    recvBytes(comm, m.y.data(), m.y.size() * sizeof(double), 0, kTagShareData);
    recvBytes(comm, m.z.data(), m.z.size() * sizeof(double), 0, kTagShareData);
    recvBytes(comm, m.tets.data(), m.tets.size() * sizeof(m.tets[0]), 0, kTagShareData);
    recvBytes(comm, m.scalars.data(), m.scalars.size() * sizeof(double), 0, kTagShareData);
}

// The region tree and a few global numbers travel from rank 0 to all.
void broadcastSummary(MPI_Comm comm, LocalShare& s, int ranks) {
    std::int64_t counts[3] = {static_cast<std::int64_t>(s.globalTets), static_cast<std::int64_t>(s.globalPoints),
                              static_cast<std::int64_t>(s.regions.nodes.size())};
    MPI_Bcast(counts, 3, MPI_INT64_T, 0, comm);
    s.globalTets = static_cast<std::size_t>(counts[0]);
    s.globalPoints = static_cast<std::size_t>(counts[1]);
    s.regions.nodes.resize(static_cast<std::size_t>(counts[2]));
    if (counts[2] > 0) {
        s.regions.boxes.resize(static_cast<std::size_t>(ranks));
        MPI_Bcast(s.regions.nodes.data(), static_cast<int>(s.regions.nodes.size() * sizeof(RegionNode)), MPI_BYTE, 0, comm);
        MPI_Bcast(s.regions.boxes.data(), static_cast<int>(s.regions.boxes.size() * sizeof(Bounds)), MPI_BYTE, 0, comm);
    }
    s.tetsPerRank.resize(static_cast<std::size_t>(ranks));
    static_assert(sizeof(std::size_t) == sizeof(std::uint64_t));
    MPI_Bcast(s.tetsPerRank.data(), ranks, MPI_UINT64_T, 0, comm);
}

Assignment assign(const TetMesh& mesh, const ShareOptions& o, int ranks) {
    if (o.partitioning == Partitioning::RoundRobin) return assignRoundRobin(mesh, ranks, o.blockCells);
    return assignSpatial(mesh, ranks, o.strategy == Strategy::Composite);
}

} // namespace

LocalShare distributeMesh(const Communicator& c, const ShareOptions& o, const std::function<TetMesh()>& load) {
    if (o.strategy == Strategy::Composite && o.partitioning != Partitioning::Spatial)
        throw UsageError("--mpi-strategy composite needs --mpi-partition spatial (convex regions to composite in order)");
    const MPI_Comm comm = mpiComm(c);
    const int me = c.rank(), ranks = c.size();
    LocalShare share;
    share.spatial = o.partitioning == Partitioning::Spatial;

    if (o.loading == Loading::Every) {
        collectively(c, [&] {
            TetMesh whole = load();
            Assignment a = assign(whole, o, ranks);
            share.mesh = extractTets(whole, a.tets[static_cast<std::size_t>(me)]);
            share.regions = std::move(a.regions);
            share.globalTets = whole.tetCount();
            share.globalPoints = whole.pointCount();
            share.globalReport = whole.report;
            share.globalBounds = whole.bounds;
            for (const auto& t : a.tets) share.tetsPerRank.push_back(t.size());
        });
        return share;
    }

    // Rank 0 reads and plans; the others only wait for the verdict.
    TetMesh whole;
    Assignment plan;
    collectively(c, [&] {
        if (me != 0) return;
        whole = load();
        plan = assign(whole, o, ranks);
        share.globalTets = whole.tetCount();
        share.globalPoints = whole.pointCount();
        share.globalReport = whole.report;
        share.globalBounds = whole.bounds;
        for (const auto& t : plan.tets) share.tetsPerRank.push_back(t.size());
        share.regions = plan.regions;
    });
    broadcastSummary(comm, share, ranks);

    // One rank at a time, so that rank 0 holds at most one extra share. Sizes first and a reply, so that a
    // rank that cannot allocate its share says so instead of leaving rank 0 blocked in a send.
    collectively(c, [&] {
        if (me == 0) {
            std::string failure;
            for (int r = 1; r < ranks; ++r) {
                TetMesh part;
                ShareHeader h;
                if (failure.empty()) {
                    try {
                        part = extractTets(whole, plan.tets[static_cast<std::size_t>(r)]);
                        h = headerOf(part);
                    } catch (const std::bad_alloc&) {
                        failure = "out of memory while preparing the share of rank " + std::to_string(r);
                    } catch (const std::exception& e) {
                        failure = e.what();
                    }
                }
                MPI_Send(&h, sizeof h, MPI_BYTE, r, kTagShareHeader, comm);
                if (!h.ok) continue;
                std::int64_t ready = 0;
                MPI_Recv(&ready, 1, MPI_INT64_T, r, kTagShareReply, comm, MPI_STATUS_IGNORE);
                if (ready) sendShare(comm, part, r);
                plan.tets[static_cast<std::size_t>(r)] = {};
            }
            if (!failure.empty()) throw std::runtime_error(failure);
            share.mesh = extractTets(whole, plan.tets[0]);
            whole = TetMesh{};
        } else {
            ShareHeader h;
            MPI_Recv(&h, sizeof h, MPI_BYTE, 0, kTagShareHeader, comm, MPI_STATUS_IGNORE);
            if (!h.ok) return;  // rank 0 failed and will say why
            std::int64_t ready = 1;
            try {
                allocateShare(share.mesh, h);
            } catch (const std::bad_alloc&) {
                ready = 0;
                share.mesh = TetMesh{};
            }
            MPI_Send(&ready, 1, MPI_INT64_T, 0, kTagShareReply, comm);
            if (!ready) throw std::bad_alloc();
            recvShare(comm, share.mesh);
        }
    });
    return share;
}

} // namespace ugvr::dist
