// Per-piece loading for the composite strategy (docs/distributed.md, "Per-piece loading"): every rank reads its
// own pieces, then the cells move to the ranks of the spatial regions they meet, as sort-last compositing needs.
#include <algorithm>
#include <climits>
#include <cmath>
#include <numeric>

#include "distributed/distribution.h"
#include "distributed/mpi_comm.h"

namespace ugvr::dist {

namespace {

// Centroids that place the split planes (a sample of every stride-th cell in the whole mesh's order).
constexpr std::size_t kSampleCells = std::size_t{1} << 16;

// A point and a cell as they travel: global point numbers (the rank's offset + its own), so that the receiver
// orders its vertices as the whole mesh does (the projector's shared faces depend on that order).
struct PointRecord {
    std::int64_t id;
    double x, y, z, s;
};
struct CellRecord {
    std::int64_t v[4];
    double s;
};

// The sum of `mine` over the ranks before this one.
std::int64_t offsetBefore(MPI_Comm comm, int me, std::int64_t mine) {
    std::int64_t before = 0;
    MPI_Exscan(&mine, &before, 1, MPI_INT64_T, MPI_SUM, comm);
    return me == 0 ? 0 : before;  // MPI_Exscan leaves rank 0's undefined
}

struct Sample {
    std::vector<double> c[3];
};

// This rank's cells whose global number is a multiple of `stride`: the sample is the same whatever the ranks.
Sample sampleCentroids(const TetMesh& m, std::int64_t firstCell, std::int64_t stride) {
    Sample s;
    const double* xyz[3] = {m.x.data(), m.y.data(), m.z.data()};
    for (std::size_t t = static_cast<std::size_t>((stride - firstCell % stride) % stride); t < m.tetCount();
         t += static_cast<std::size_t>(stride)) {
        const auto& v = m.tets[t];
        for (int a = 0; a < 3; ++a) s.c[a].push_back(0.25 * (xyz[a][v[0]] + xyz[a][v[1]] + xyz[a][v[2]] + xyz[a][v[3]]));
    }
    return s;
}

// Every rank's sample on every rank, in rank order.
Sample gatherSample(MPI_Comm comm, int ranks, const Sample& mine) {
    int n = static_cast<int>(mine.c[0].size());
    std::vector<int> counts(static_cast<std::size_t>(ranks)), at(static_cast<std::size_t>(ranks));
    MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
    int total = 0;
    for (int r = 0; r < ranks; ++r) {
        at[static_cast<std::size_t>(r)] = total;
        total += counts[static_cast<std::size_t>(r)];
    }
    Sample all;
    for (int a = 0; a < 3; ++a) {
        all.c[a].resize(static_cast<std::size_t>(total));
        MPI_Allgatherv(mine.c[a].data(), n, MPI_DOUBLE, all.c[a].data(), counts.data(), at.data(), MPI_DOUBLE, comm);
    }
    return all;
}

struct Outgoing {
    std::vector<int> points, cells;  // records per destination rank
    std::vector<PointRecord> pointData;
    std::vector<CellRecord> cellData;
};

int checkedCount(std::size_t n, const char* what) {
    if (n > static_cast<std::size_t>(INT_MAX))
        throw std::runtime_error(std::string("too many ") + what + " for one exchange between the ranks (more than 2^31-1)");
    return static_cast<int>(n);
}

// Every cell to each rank whose region its bounding box meets, with the points it uses (once per destination).
Outgoing pack(const TetMesh& m, const RegionTree& regions, int ranks, std::int64_t firstPoint) {
    std::vector<std::vector<std::int32_t>> cellsTo(static_cast<std::size_t>(ranks));
    std::vector<int> meets;
    for (std::size_t t = 0; t < m.tetCount(); ++t) {
        regionsMeetingCell(regions, m, t, meets);
        for (const int r : meets) cellsTo[static_cast<std::size_t>(r)].push_back(static_cast<std::int32_t>(t));
    }
    const bool pointField = m.association == FieldAssociation::Point;
    Outgoing out;
    out.points.resize(static_cast<std::size_t>(ranks));
    out.cells.resize(static_cast<std::size_t>(ranks));
    std::vector<std::int32_t> used;
    for (int r = 0; r < ranks; ++r) {
        std::vector<std::int32_t>& cells = cellsTo[static_cast<std::size_t>(r)];
        used.clear();
        for (const std::int32_t t : cells)
            for (const std::int32_t v : m.tets[static_cast<std::size_t>(t)]) used.push_back(v);
        std::sort(used.begin(), used.end());
        used.erase(std::unique(used.begin(), used.end()), used.end());
        for (const std::int32_t v : used) {
            const auto p = static_cast<std::size_t>(v);
            out.pointData.push_back({firstPoint + v, m.x[p], m.y[p], m.z[p], pointField ? m.scalars[p] : 0.0});
        }
        for (const std::int32_t t : cells) {
            const auto& tv = m.tets[static_cast<std::size_t>(t)];
            out.cellData.push_back({{firstPoint + tv[0], firstPoint + tv[1], firstPoint + tv[2], firstPoint + tv[3]},
                                    pointField ? 0.0 : m.scalars[static_cast<std::size_t>(t)]});
        }
        out.points[static_cast<std::size_t>(r)] = checkedCount(used.size(), "points");
        out.cells[static_cast<std::size_t>(r)] = checkedCount(cells.size(), "cells");
        cells = {};
    }
    checkedCount(out.pointData.size(), "points");
    checkedCount(out.cellData.size(), "cells");
    return out;
}

std::vector<int> displacements(const std::vector<int>& counts) {
    std::vector<int> at(counts.size());
    std::size_t total = 0;
    for (std::size_t r = 0; r < counts.size(); ++r) {
        at[r] = static_cast<int>(total);
        total += static_cast<std::size_t>(counts[r]);
    }
    checkedCount(total, "records");
    return at;
}

// Records of type T from every rank to every rank (MPI_Alltoallv in units of one record).
template <class T>
void exchange(MPI_Comm comm, const std::vector<T>& send, const std::vector<int>& sendCounts, std::vector<T>& recv,
              const std::vector<int>& recvCounts) {
    MPI_Datatype type;
    MPI_Type_contiguous(static_cast<int>(sizeof(T)), MPI_BYTE, &type);
    MPI_Type_commit(&type);
    const std::vector<int> sendAt = displacements(sendCounts), recvAt = displacements(recvCounts);
    MPI_Alltoallv(send.data(), sendCounts.data(), sendAt.data(), type, recv.data(), recvCounts.data(), recvAt.data(), type,
                  comm);
    MPI_Type_free(&type);
}

// The region's mesh from what arrived: vertices in increasing global number, cells in the senders' order
// (rank order, then each rank's own: the whole mesh's order).
TetMesh unpack(std::vector<PointRecord> points, const std::vector<CellRecord>& cells, const TetMesh& like) {
    auto byId = [](const PointRecord& a, const PointRecord& b) { return a.id < b.id; };
    if (!std::is_sorted(points.begin(), points.end(), byId)) std::sort(points.begin(), points.end(), byId);
    points.erase(std::unique(points.begin(), points.end(), [](const PointRecord& a, const PointRecord& b) { return a.id == b.id; }),
                 points.end());
    TetMesh m;
    m.association = like.association;
    m.fieldName = like.fieldName;
    m.scalarMin = like.scalarMin;
    m.scalarMax = like.scalarMax;
    const bool pointField = m.association == FieldAssociation::Point;
    const std::size_t np = points.size();
    m.x.resize(np);
    m.y.resize(np);
    m.z.resize(np);
    if (pointField) m.scalars.resize(np);
    Bounds b{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    for (std::size_t i = 0; i < np; ++i) {
        const PointRecord& p = points[i];
        m.x[i] = p.x;
        m.y[i] = p.y;
        m.z[i] = p.z;
        if (pointField) m.scalars[i] = p.s;
        const double q[3] = {p.x, p.y, p.z};
        for (int a = 0; a < 3; ++a) {
            b.lo[a] = std::min(b.lo[a], q[a]);
            b.hi[a] = std::max(b.hi[a], q[a]);
        }
    }
    m.bounds = np ? b : Bounds{};
    m.tets.resize(cells.size());
    if (!pointField) m.scalars.resize(cells.size());
    for (std::size_t t = 0; t < cells.size(); ++t) {
        for (int k = 0; k < 4; ++k) {
            const auto it = std::lower_bound(points.begin(), points.end(), cells[t].v[k],
                                             [](const PointRecord& p, std::int64_t id) { return p.id < id; });
            if (it == points.end() || it->id != cells[t].v[k]) throw std::logic_error("a cell arrived without one of its points");
            m.tets[t][k] = static_cast<std::int32_t>(it - points.begin());
        }
        if (!pointField) m.scalars[t] = cells[t].s;
    }
    m.report.tetsOut = m.tets.size();
    return m;
}

} // namespace

LocalShare shareOwnPartsInRegions(const Communicator& c, const std::function<TetMesh()>& loadOwn) {
    LocalShare share = shareOwnParts(c, loadOwn);
    const MPI_Comm comm = mpiComm(c);
    const int me = c.rank(), ranks = c.size();
    TetMesh& mine = share.mesh;

    // The split planes from a sample of the centroids, the same on every rank (every rank gets the whole sample).
    const std::int64_t firstCell = offsetBefore(comm, me, static_cast<std::int64_t>(mine.tetCount()));
    const std::int64_t firstPoint = offsetBefore(comm, me, static_cast<std::int64_t>(mine.pointCount()));
    const auto stride = static_cast<std::int64_t>(std::max<std::size_t>(1, (share.globalTets + kSampleCells - 1) / kSampleCells));
    Sample sample;
    collectively(c, [&] { sample = sampleCentroids(mine, firstCell, stride); });
    Sample all = gatherSample(comm, ranks, sample);
    sample = Sample{};
    collectively(c, [&] {
        share.regions = regionsOfCentroids(std::move(all.c[0]), std::move(all.c[1]), std::move(all.c[2]), ranks, share.globalBounds);
    });
    share.spatial = true;

    // Cells and their points to the regions' ranks.
    Outgoing out;
    collectively(c, [&] {
        out = pack(mine, share.regions, ranks, firstPoint);
        TetMesh like;  // what the region's mesh keeps of the pieces': the field's description
        like.association = mine.association;
        like.fieldName = mine.fieldName;
        like.scalarMin = mine.scalarMin;
        like.scalarMax = mine.scalarMax;
        mine = std::move(like);  // the pieces are in the records now
    });
    std::vector<int> inPoints(static_cast<std::size_t>(ranks)), inCells(static_cast<std::size_t>(ranks));
    MPI_Alltoall(out.points.data(), 1, MPI_INT, inPoints.data(), 1, MPI_INT, comm);
    MPI_Alltoall(out.cells.data(), 1, MPI_INT, inCells.data(), 1, MPI_INT, comm);
    std::vector<PointRecord> points;
    std::vector<CellRecord> cells;
    collectively(c, [&] {
        points.resize(static_cast<std::size_t>(std::accumulate(inPoints.begin(), inPoints.end(), std::int64_t{0})));
        cells.resize(static_cast<std::size_t>(std::accumulate(inCells.begin(), inCells.end(), std::int64_t{0})));
        displacements(inPoints);
        displacements(inCells);
    });
    exchange(comm, out.pointData, out.points, points, inPoints);
    exchange(comm, out.cellData, out.cells, cells, inCells);
    out = Outgoing{};
    collectively(c, [&] { mine = unpack(std::move(points), cells, mine); });

    std::uint64_t held = mine.tetCount();
    MPI_Allgather(&held, 1, MPI_UINT64_T, share.tetsPerRank.data(), 1, MPI_UINT64_T, comm);
    return share;
}

} // namespace ugvr::dist
