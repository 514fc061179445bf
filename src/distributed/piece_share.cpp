// Per-piece loading (docs/distributed.md, "Input"): every rank reads only its own pieces of a partitioned file
// and keeps their cells as its share; only the whole mesh's numbers travel.
#include <algorithm>
#include <cmath>
#include <limits>

#include "distributed/mpi_comm.h"

namespace ugvr::dist {

PieceRange piecesOfRank(std::size_t pieces, int ranks, int rank) {
    const auto r = static_cast<std::size_t>(rank), n = static_cast<std::size_t>(std::max(1, ranks));
    return {pieces * r / n, pieces * (r + 1) / n};
}

namespace {

// The finite range of the values the cells use (NaN kept for nan_color is no part of it); empty: +inf, -inf.
void finiteRange(const TetMesh& m, double& lo, double& hi) {
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    auto take = [&](double v) {
        if (std::isnan(v)) return;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    };
    if (m.association == FieldAssociation::Cell) {
        for (const double v : m.scalars) take(v);
        return;
    }
    for (const auto& t : m.tets)
        for (const std::int32_t v : t) take(m.scalars[static_cast<std::size_t>(v)]);
}

// Every rank's warnings, in rank order, on rank 0.
std::vector<std::string> gatherWarnings(MPI_Comm comm, int me, int ranks, const std::vector<std::string>& mine) {
    std::string text;
    for (const std::string& w : mine) text += w + '\n';
    int len = static_cast<int>(text.size());
    std::vector<int> lens(static_cast<std::size_t>(ranks)), at(static_cast<std::size_t>(ranks));
    MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, comm);
    std::string all;
    if (me == 0) {
        int total = 0;
        for (int r = 0; r < ranks; ++r) {
            at[static_cast<std::size_t>(r)] = total;
            total += lens[static_cast<std::size_t>(r)];
        }
        all.resize(static_cast<std::size_t>(total));
    }
    MPI_Gatherv(text.data(), len, MPI_CHAR, all.data(), lens.data(), at.data(), MPI_CHAR, 0, comm);
    std::vector<std::string> out;
    for (std::size_t b = 0, e; (e = all.find('\n', b)) != std::string::npos; b = e + 1) out.push_back(all.substr(b, e - b));
    return out;
}

} // namespace

LocalShare shareOwnParts(const Communicator& c, const std::function<TetMesh()>& loadOwn) {
    const MPI_Comm comm = mpiComm(c);
    const int me = c.rank(), ranks = c.size();
    LocalShare share;
    collectively(c, [&] { share.mesh = loadOwn(); });
    TetMesh& m = share.mesh;
    const bool empty = m.tets.empty();

    // The field's range and the bounds over all ranks; a rank without cells takes no part in them.
    double lo = 0, hi = 0;
    finiteRange(m, lo, hi);
    const double inf = std::numeric_limits<double>::infinity();
    double mins[4] = {lo, empty ? inf : m.bounds.lo[0], empty ? inf : m.bounds.lo[1], empty ? inf : m.bounds.lo[2]};
    double maxs[4] = {hi, empty ? -inf : m.bounds.hi[0], empty ? -inf : m.bounds.hi[1], empty ? -inf : m.bounds.hi[2]};
    MPI_Allreduce(MPI_IN_PLACE, mins, 4, MPI_DOUBLE, MPI_MIN, comm);
    MPI_Allreduce(MPI_IN_PLACE, maxs, 4, MPI_DOUBLE, MPI_MAX, comm);
    const bool anyFinite = mins[0] <= maxs[0];
    m.scalarMin = anyFinite ? mins[0] : 0;
    m.scalarMax = anyFinite ? maxs[0] : 0;
    if (mins[1] <= maxs[1])
        for (int a = 0; a < 3; ++a) {
            share.globalBounds.lo[a] = mins[1 + a];
            share.globalBounds.hi[a] = maxs[1 + a];
        }

    // Counts summed; the association of the ranks with cells (every piece holds the index's arrays).
    const MeshReport& r = m.report;
    std::int64_t sums[8] = {static_cast<std::int64_t>(m.tetCount()), static_cast<std::int64_t>(m.pointCount()),
                            static_cast<std::int64_t>(r.pointsIn),   static_cast<std::int64_t>(r.cellsIn),
                            static_cast<std::int64_t>(r.skippedCells), static_cast<std::int64_t>(r.degenerateDropped),
                            static_cast<std::int64_t>(r.invertedFixed), static_cast<std::int64_t>(r.addedPoints)};
    MPI_Allreduce(MPI_IN_PLACE, sums, 8, MPI_INT64_T, MPI_SUM, comm);
    std::int64_t cellData = !empty && m.association == FieldAssociation::Cell;
    MPI_Allreduce(MPI_IN_PLACE, &cellData, 1, MPI_INT64_T, MPI_MAX, comm);
    if (empty) m.association = cellData ? FieldAssociation::Cell : FieldAssociation::Point;
    share.globalTets = static_cast<std::size_t>(sums[0]);
    share.globalPoints = static_cast<std::size_t>(sums[1]);
    MeshReport& g = share.globalReport;
    g.pointsIn = static_cast<std::size_t>(sums[2]);
    g.cellsIn = static_cast<std::size_t>(sums[3]);
    g.skippedCells = static_cast<std::size_t>(sums[4]);
    g.degenerateDropped = static_cast<std::size_t>(sums[5]);
    g.invertedFixed = static_cast<std::size_t>(sums[6]);
    g.addedPoints = static_cast<std::size_t>(sums[7]);
    g.tetsOut = share.globalTets;
    g.warnings = gatherWarnings(comm, me, ranks, r.warnings);

    std::uint64_t mine = m.tetCount();
    share.tetsPerRank.resize(static_cast<std::size_t>(ranks));
    static_assert(sizeof(std::size_t) == sizeof(std::uint64_t));
    MPI_Allgather(&mine, 1, MPI_UINT64_T, share.tetsPerRank.data(), 1, MPI_UINT64_T, comm);
    return share;
}

} // namespace ugvr::dist
