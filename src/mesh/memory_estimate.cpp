// The memory model of docs/architecture.md ("Memory"): what each stage holds at its peak, per point and per
// tetrahedron, as the code lays it out (measured against the process's maximum resident set size in
// tests/cli/scale_cli_test.cpp).
#include "ugvr/memory_estimate.h"

#include <algorithm>


namespace ugvr {

namespace {

// The process's code, libraries, stacks and small allocations.
constexpr std::uint64_t kProcessBytes = 32ull << 20;
// The renderer's per-pixel state at its peak: merger records, the float image, the 8-bit frame, the encoder's.
constexpr std::uint64_t kPixelBytes = 100;
// The cell blocks: per tetrahedron 4 x 16-bit local vertex ids, the orientation byte, 4 x 32-bit face
// neighbours, the block's own tree (28-byte nodes, leaves of 8: 12 bytes a tetrahedron), chunk bounds and remote
// faces; per point its copies in the blocks (about 1.6 of them, 3 doubles and a float each).
constexpr std::uint64_t kBlockBytesPerTet = 40, kBlockBytesPerPoint = 45;

} // namespace

MemoryEstimate estimateMemory(const MeshCounts& c, std::uint64_t pixels) {
    const std::uint64_t P = c.points, T = c.tetrahedra, C = c.cells;
    // The file's arrays as RawGrid holds them: doubles, 32-bit connectivity, 64-bit offsets, a type byte a cell.
    const std::uint64_t grid = 24 * P + 8 * c.pointValues * P + 8 * c.cellValues * C + 4 * c.connectivity + 9 * C + 8;
    // TetMesh: coordinates in double, 4 x 32-bit vertex ids a tetrahedron, the field in double.
    const bool cellField = c.pointValues == 0 && c.cellValues > 0;
    const std::uint64_t mesh = 24 * P + 16 * T + 8 * (cellField ? T : P);
    const std::uint64_t blocks = kBlockBytesPerTet * T + kBlockBytesPerPoint * P;
    MemoryEstimate e;
    e.read = c.fileBytes + grid;
    e.build = grid + mesh;
    e.preprocess = mesh + blocks + 16 * T /* the centroid order */ + 4 * T /* linking the blocks */;
    e.render = mesh + blocks + 4 * T /* each visible block's order */ + kPixelBytes * pixels;
    const std::uint64_t most = std::max({e.read, e.build, e.preprocess, e.render});
    e.peak = kProcessBytes + most;
    e.bytesPerTetrahedron = T > 0 ? double(most) / double(T) : 0;
    return e;
}

std::uint64_t tetrahedraWithin(const MeshCounts& like, std::uint64_t bytes, std::uint64_t pixels) {
    if (like.tetrahedra == 0) return 0;
    auto scaled = [&](double s) {
        auto mul = [s](std::uint64_t v) { return static_cast<std::uint64_t>(double(v) * s); };
        MeshCounts c = like;
        c.points = mul(like.points);
        c.cells = mul(like.cells);
        c.tetrahedra = mul(like.tetrahedra);
        c.connectivity = mul(like.connectivity);
        c.fileBytes = mul(like.fileBytes);
        return c;
    };
    if (estimateMemory(scaled(0), pixels).peak > bytes) return 0;
    double lo = 0, hi = 1;
    while (estimateMemory(scaled(hi), pixels).peak <= bytes && hi < 1e12) hi *= 2;
    for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (estimateMemory(scaled(mid), pixels).peak <= bytes ? lo : hi) = mid;
    }
    return scaled(lo).tetrahedra;
}

MeshCounts countsOf(const RawGrid& grid) {
    MeshCounts c;
    c.points = grid.pointCount();
    c.cells = grid.cellCount();
    c.connectivity = grid.connectivity.size();
    for (const DataArray& a : grid.pointData) c.pointValues += static_cast<std::uint64_t>(std::max(a.components, 0));
    for (const DataArray& a : grid.cellData) c.cellValues += static_cast<std::uint64_t>(std::max(a.components, 0));
    // As buildTetMesh splits them (its capacity): the other types give none.
    for (const std::uint8_t t : grid.types) {
        switch (t) {
        case kVtkTetra: c.tetrahedra += 1; break;
        case kVtkPyramid: c.tetrahedra += 2; break;
        case kVtkWedge: c.tetrahedra += 3; break;
        case kVtkHexahedron:
        case kVtkVoxel: c.tetrahedra += 6; break;
        default: break;
        }
    }
    return c;
}

} // namespace ugvr
