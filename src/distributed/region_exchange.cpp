// Per-piece loading for the composite strategy (docs/distributed.md, "Per-piece loading"): every rank reads its
// own pieces, then the cells move to the ranks of the spatial regions they meet, as sort-last compositing needs.
#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <numeric>

#include "distributed/distribution.h"
#include "distributed/mpi_comm.h"
#include "ugvr/error.h"

namespace ugvr::dist {

namespace {

// Centroids that place the split planes (a sample of every stride-th cell in the whole mesh's order).
constexpr std::size_t kSampleCells = std::size_t{1} << 16;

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

// What a rank sends, destination after destination: each destination's points (the ones its cells use, in
// increasing number) and its cells, their vertices numbered within that list. Each sender's points are a range of
// the whole file's points below the next rank's, so the receiver's concatenation in rank order is the whole
// mesh's vertex order (on which the projector's shared faces depend), with no sorting and no global numbers.
struct Outgoing {
    std::vector<int> points, cells;  // per destination rank
    std::vector<double> x, y, z, pointScalars;
    std::vector<std::array<std::int32_t, 4>> tets;
    std::vector<double> cellScalars;
};

int checkedCount(std::size_t n, const char* what) {
    if (n > static_cast<std::size_t>(INT_MAX))
        throw std::runtime_error(std::string("too many ") + what + " for one exchange between the ranks (more than 2^31-1)");
    return static_cast<int>(n);
}

// Every cell to each rank whose region its bounding box meets, with the points it uses (once per destination).
Outgoing pack(const TetMesh& m, const RegionTree& regions, int ranks) {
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
    std::vector<std::int32_t> listed(m.pointCount(), -1);  // a point's number in the current destination's list
    std::vector<std::int32_t> used;
    for (int r = 0; r < ranks; ++r) {
        std::vector<std::int32_t>& cells = cellsTo[static_cast<std::size_t>(r)];
        used.clear();
        for (const std::int32_t t : cells)
            for (const std::int32_t v : m.tets[static_cast<std::size_t>(t)]) used.push_back(v);
        std::sort(used.begin(), used.end());
        used.erase(std::unique(used.begin(), used.end()), used.end());
        for (std::size_t i = 0; i < used.size(); ++i) {
            const auto p = static_cast<std::size_t>(used[i]);
            listed[p] = static_cast<std::int32_t>(i);
            out.x.push_back(m.x[p]);
            out.y.push_back(m.y[p]);
            out.z.push_back(m.z[p]);
            if (pointField) out.pointScalars.push_back(m.scalars[p]);
        }
        for (const std::int32_t t : cells) {
            const auto& tv = m.tets[static_cast<std::size_t>(t)];
            out.tets.push_back({listed[static_cast<std::size_t>(tv[0])], listed[static_cast<std::size_t>(tv[1])],
                                listed[static_cast<std::size_t>(tv[2])], listed[static_cast<std::size_t>(tv[3])]});
            if (!pointField) out.cellScalars.push_back(m.scalars[static_cast<std::size_t>(t)]);
        }
        out.points[static_cast<std::size_t>(r)] = checkedCount(used.size(), "points");
        out.cells[static_cast<std::size_t>(r)] = checkedCount(cells.size(), "cells");
        cells = {};
    }
    checkedCount(out.x.size(), "points");
    checkedCount(out.tets.size(), "cells");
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

// Elements of type T from every rank to every rank (MPI_Alltoallv in units of one element), straight into `recv`
// (already sized).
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

std::size_t sum(const std::vector<int>& v) { return static_cast<std::size_t>(std::accumulate(v.begin(), v.end(), std::int64_t{0})); }

// The region's mesh, sized for what will arrive.
void allocateRegion(TetMesh& m, std::size_t points, std::size_t cells) {
    m.x.resize(points);
    m.y.resize(points);
    m.z.resize(points);
    m.tets.resize(cells);
    m.scalars.resize(m.association == FieldAssociation::Point ? points : cells);
    m.report.tetsOut = cells;
}

// The vertex numbers that arrived are within each sender's list: shifted by where that list landed; and bounds.
void finishRegion(TetMesh& m, const std::vector<int>& inPoints, const std::vector<int>& inCells) {
    std::size_t t = 0;
    std::int32_t base = 0;
    for (std::size_t r = 0; r < inCells.size(); ++r) {
        for (const std::size_t end = t + static_cast<std::size_t>(inCells[r]); t < end; ++t)
            for (std::int32_t& v : m.tets[t]) v += base;
        base += inPoints[r];
    }
    Bounds b{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    for (std::size_t i = 0; i < m.pointCount(); ++i) {
        const double q[3] = {m.x[i], m.y[i], m.z[i]};
        for (int a = 0; a < 3; ++a) {
            b.lo[a] = std::min(b.lo[a], q[a]);
            b.hi[a] = std::max(b.hi[a], q[a]);
        }
    }
    m.bounds = m.pointCount() ? b : Bounds{};
}

} // namespace

LocalShare shareOwnPartsInRegions(const Communicator& c, const std::function<TetMesh()>& loadOwn) {
    LocalShare share = shareOwnParts(c, loadOwn);
    const MPI_Comm comm = mpiComm(c);
    const int me = c.rank(), ranks = c.size();
    TetMesh& mine = share.mesh;

    // The split planes from a sample of the centroids, the same on every rank (every rank gets the whole sample).
    const std::int64_t firstCell = offsetBefore(comm, me, static_cast<std::int64_t>(mine.tetCount()));
    const auto stride = static_cast<std::int64_t>(std::max<std::size_t>(1, (share.globalTets + kSampleCells - 1) / kSampleCells));
    Sample sample;
    collectively(c, [&] { sample = sampleCentroids(mine, firstCell, stride); });
    Sample all = gatherSample(comm, ranks, sample);
    sample = Sample{};
    collectively(c, [&] {
        share.regions = regionsOfCentroids(std::move(all.c[0]), std::move(all.c[1]), std::move(all.c[2]), ranks, share.globalBounds);
    });
    share.spatial = true;
    if (ranks == 1) return share;  // the one region is the whole mesh, as read

    // Every rank must send the same arrays: the field's association agreed on by the ranks with cells.
    const int cellField = mine.association == FieldAssociation::Cell;
    int kinds[2] = {mine.tetCount() ? cellField : INT_MAX, mine.tetCount() ? -cellField : INT_MAX};
    MPI_Allreduce(MPI_IN_PLACE, kinds, 2, MPI_INT, MPI_MIN, comm);
    collectively(c, [&] {
        if (kinds[0] != INT_MAX && kinds[0] != -kinds[1])
            throw InputError("the pieces disagree on the field's association (point data in some, cell data in others)");
        if (kinds[0] != INT_MAX) mine.association = kinds[0] ? FieldAssociation::Cell : FieldAssociation::Point;
    });

    // Cells and their points to the regions' ranks, received straight into the region's mesh.
    Outgoing out;
    collectively(c, [&] {
        out = pack(mine, share.regions, ranks);
        TetMesh region;  // the field's description stays, the pieces are in `out` now
        region.association = mine.association;
        region.fieldName = mine.fieldName;
        region.scalarMin = mine.scalarMin;
        region.scalarMax = mine.scalarMax;
        mine = std::move(region);
    });
    std::vector<int> inPoints(static_cast<std::size_t>(ranks)), inCells(static_cast<std::size_t>(ranks));
    MPI_Alltoall(out.points.data(), 1, MPI_INT, inPoints.data(), 1, MPI_INT, comm);
    MPI_Alltoall(out.cells.data(), 1, MPI_INT, inCells.data(), 1, MPI_INT, comm);
    collectively(c, [&] {
        checkedCount(sum(inPoints), "points");
        checkedCount(sum(inCells), "cells");
        allocateRegion(mine, sum(inPoints), sum(inCells));
    });
    exchange(comm, out.x, out.points, mine.x, inPoints);
    exchange(comm, out.y, out.points, mine.y, inPoints);
    exchange(comm, out.z, out.points, mine.z, inPoints);
    if (mine.association == FieldAssociation::Point)
        exchange(comm, out.pointScalars, out.points, mine.scalars, inPoints);
    else
        exchange(comm, out.cellScalars, out.cells, mine.scalars, inCells);
    exchange(comm, out.tets, out.cells, mine.tets, inCells);
    out = Outgoing{};
    finishRegion(mine, inPoints, inCells);

    std::uint64_t held = mine.tetCount();
    MPI_Allgather(&held, 1, MPI_UINT64_T, share.tetsPerRank.data(), 1, MPI_UINT64_T, comm);
    return share;
}

} // namespace ugvr::dist
