// shareSurface: one rank's surface to all, reduced to the points its triangles use.
#include <cstdint>

#include "distributed/mpi_comm.h"
#include "ugvr/distributed.h"

namespace ugvr::dist {
namespace {

// The points the triangles use, in their original order (so that ascending ids stay ascending: the surface
// raster's tie rule and depths follow the ids' order, as the projector's do).
SurfaceMesh compacted(const SurfaceMesh& s) {
    std::vector<std::int32_t> newId(s.pointCount(), -1);
    for (const auto& t : s.triangles)
        for (const std::int32_t v : t) newId[static_cast<std::size_t>(v)] = 0;
    SurfaceMesh out;
    out.fieldName = s.fieldName;
    out.origin = s.origin;
    out.triangleScalars = s.triangleScalars;
    std::int32_t next = 0;
    for (std::size_t p = 0; p < s.pointCount(); ++p) {
        if (newId[p] < 0) continue;
        newId[p] = next++;
        out.x.push_back(s.x[p]);
        out.y.push_back(s.y[p]);
        out.z.push_back(s.z[p]);
        if (!s.pointScalars.empty()) out.pointScalars.push_back(s.pointScalars[p]);
    }
    out.triangles.reserve(s.triangleCount());
    for (const auto& t : s.triangles)
        out.triangles.push_back({newId[static_cast<std::size_t>(t[0])], newId[static_cast<std::size_t>(t[1])],
                                 newId[static_cast<std::size_t>(t[2])]});
    return out;
}

template <class T>
void broadcastVector(MPI_Comm comm, std::vector<T>& v) {
    std::uint64_t n = v.size();
    MPI_Bcast(&n, 1, MPI_UINT64_T, 0, comm);
    v.resize(n);
    // In pieces of at most 1 GiB: MPI counts are ints.
    constexpr std::uint64_t kPiece = 1u << 30;
    auto* bytes = reinterpret_cast<unsigned char*>(v.data());
    for (std::uint64_t done = 0, total = n * sizeof(T); done < total; done += kPiece)
        MPI_Bcast(bytes + done, static_cast<int>(std::min(kPiece, total - done)), MPI_BYTE, 0, comm);
}

void broadcastString(MPI_Comm comm, std::string& s) {
    std::vector<char> chars(s.begin(), s.end());
    broadcastVector(comm, chars);
    s.assign(chars.begin(), chars.end());
}

} // namespace

SurfaceMesh shareSurface(const Communicator& comm, const std::function<SurfaceMesh()>& load) {
    SurfaceMesh s;
    collectively(comm, [&] {
        if (comm.rank() == 0) s = compacted(load());
    });
    const MPI_Comm c = mpiComm(comm);
    for (auto* v : {&s.x, &s.y, &s.z, &s.pointScalars, &s.triangleScalars}) broadcastVector(c, *v);
    broadcastVector(c, s.triangles);
    broadcastString(c, s.fieldName);
    broadcastString(c, s.origin);
    return s;
}

} // namespace ugvr::dist
