// splitCells: see cell_tets.h.
#include "mesh/cell_tets.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <exception>
#include <numeric>
#include <vector>

#include "common/on_workers.h"
#include "io/cell_types.h"
#include "io/io_common.h"
#include "mesh/cell_split.h"
#include "ugvr/error.h"

namespace ugvr::detail {

namespace {

using io::withCommas;

constexpr std::size_t kPrefetchCells = 8;
constexpr std::size_t kCellsPerRange = std::size_t{1} << 15;

struct CellRange {
    std::size_t begin = 0, end = 0;  // cells
    std::array<std::size_t, 256> byType{};
    std::array<const SplitRule*, 3> rules{};  // by SplitKind, those the range's cells need
    std::size_t slots = 0, centres = 0, repeated = 0;  // first pass; repeated: tetrahedra with a repeated vertex
    bool oneEach = true;                               // every cell gives one slot
    std::size_t slotBase = 0, centreBase = 0;
    std::size_t flat = 0, inverted = 0;  // second pass: dropped by the volume test, re-oriented
    std::size_t errorCell = 0;  // first pass: the first bad cell, where it has one
    std::exception_ptr error;  // the range's first error, in cell order
};

// A slot the volume test emptied (a real tetrahedron's first vertex is >= 0).
constexpr std::int32_t kHole = -1;

class Builder {
public:
    Builder(const RawGrid& grid, TetMesh& mesh, const SelectedField& field, const std::string& file, const BuildOptions& options)
        : grid_(grid), mesh_(mesh), field_(field), file_(file), options_(options),
          cellField_(field.association == FieldAssociation::Cell && field.array) {}

    void run();

private:
    template <class Work>
    void eachRange(Work&& work);
    void count(CellRange& range) const;
    void checkShape(std::size_t cell, int type, std::int64_t vertices) const;
    void write(CellRange& range);
    void emit(CellRange& range, std::size_t& slot, std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d,
              std::size_t cell);
    void split(CellRange& range, std::size_t& slot, std::size_t& centre, const SplitRule& rule, const std::int64_t* ids,
               std::size_t cell);
    void closeHoles(bool oneEach);
    [[noreturn]] void badIndex(std::size_t cell, int type, std::size_t vertex, std::int64_t index) const;

    const RawGrid& grid_;
    TetMesh& mesh_;
    const SelectedField& field_;
    const std::string& file_;
    const BuildOptions& options_;
    const bool cellField_;
    std::vector<CellRange> ranges_;
    bool writeCells_ = false;  // the second pass writes TetMesh::tetCells (not while slot s is cell s)
};

void Builder::badIndex(std::size_t cell, int type, std::size_t vertex, std::int64_t index) const {
    throw errorInFile(file_, "cell " + std::to_string(cell) + " (" + cellTypeName(type) + "), vertex " +
                                 std::to_string(vertex) + " (connectivity entry " +
                                 std::to_string(grid_.offsets[cell] + static_cast<std::int64_t>(vertex)) +
                                 "): index " + std::to_string(index) + " is out of range (" +
                                 withCommas(grid_.pointCount()) + " points)");
}

template <class Work>
void Builder::eachRange(Work&& work) {
    const unsigned threads = static_cast<unsigned>(std::min<std::size_t>(buildThreads(options_.threads), ranges_.size()));
    std::atomic<std::size_t> next{0};
    onAvailableThreads(std::max(1u, threads), [&] {
        for (std::size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < ranges_.size();) {
            try {
                work(ranges_[i]);
            } catch (...) {
                ranges_[i].error = std::current_exception();
            }
        }
    });
}

bool distinct(std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d) {
    return !(a == b || a == c || a == d || b == c || b == d || c == d);
}

// The cell's `n` (at most 8) vertex ids as its split rule numbers them (voxels re-ordered to hexahedra) in h.
const std::int64_t* ruleOrder(int type, const VertexIndex* ids, std::int64_t n, std::int64_t (&h)[8]) {
    if (type == kVtkVoxel) {
        for (int i = 0; i < 8; ++i) h[i] = ids[kVoxelToHex[static_cast<std::size_t>(i)]];
    } else {
        std::copy(ids, ids + std::min<std::int64_t>(n, 8), h);
    }
    return h;
}

int splitKind(int type) {
    switch (type) {
    case kVtkPyramid: return static_cast<int>(SplitKind::Pyramid);
    case kVtkWedge: return static_cast<int>(SplitKind::Wedge);
    case kVtkHexahedron:
    case kVtkVoxel: return static_cast<int>(SplitKind::Hexahedron);
    default: return -1;
    }
}

void Builder::checkShape(std::size_t c, int type, std::int64_t n) const {
    const CellTypeInfo info = cellTypeInfo(type);
    if (!info.defined) {
        throw errorInFile(file_, "cell " + std::to_string(c) + " has cell type " + std::to_string(type) +
                                     ", which is not a VTK cell type (see vtkCellType.h)");
    }
    if (info.fixedVertices >= 0 ? n != info.fixedVertices : n < info.minVertices) {
        throw errorInFile(file_, "cell " + std::to_string(c) + " (" + cellTypeName(type) + ") has " + std::to_string(n) +
                                     " vertices, expected " + (info.fixedVertices >= 0 ? "" : "at least ") +
                                     std::to_string(info.fixedVertices >= 0 ? info.fixedVertices : info.minVertices));
    }
}

void Builder::count(CellRange& range) const {
    const std::uint8_t* types = grid_.types.data();
    const std::int64_t* off = grid_.offsets.data();
    const VertexIndex* conn = grid_.connectivity.data();
    const auto np = static_cast<std::uint64_t>(grid_.pointCount());
    for (std::size_t c = range.begin; c < range.end; ++c) ++range.byType[types[c]];
    for (int t = 0; t < 256; ++t) {
        const int kind = splitKind(t);
        if (kind >= 0 && range.byType[static_cast<std::size_t>(t)]) range.rules[static_cast<std::size_t>(kind)] = &splitRule(static_cast<SplitKind>(kind));
    }
    // In locals: the stores into the range would otherwise be re-read after every byte-typed load.
    std::size_t slots = 0, centres = 0, repeated = 0;
    bool oneEach = true;
    std::size_t c = range.begin;
    range.errorCell = c;
    auto keep = [&] {
        range.slots = slots;
        range.centres = centres;
        range.repeated = repeated;
        range.oneEach = oneEach;
    };
    try {
        for (; c < range.end; ++c) {
            const int type = types[c];
            const std::int64_t n = off[c + 1] - off[c];
            const VertexIndex* ids = conn + off[c];
            if (type != kVtkTetra || n != 4) checkShape(c, type, n);
            for (std::int64_t k = 0; k < n; ++k) {
                if (static_cast<std::uint64_t>(std::int64_t{ids[k]}) >= np) badIndex(c, type, static_cast<std::size_t>(k), ids[k]);
            }
            std::size_t cellSlots = 0;
            if (type == kVtkTetra) {
                cellSlots = distinct(ids[0], ids[1], ids[2], ids[3]) ? 1 : 0;
                repeated += 1 - cellSlots;
            } else if (const int kind = splitKind(type); kind >= 0) {
                const SplitRule& rule = *range.rules[static_cast<std::size_t>(kind)];
                std::int64_t h[8];
                const std::int64_t* v = ruleOrder(type, ids, n, h);
                const SplitCase& sc = rule.cases[splitPattern(rule, v)];
                std::int64_t local[9];
                std::copy(v, v + rule.vertices, local);
                local[rule.vertices] = -1;  // the centre: distinct from every vertex
                for (int t = 0; t < sc.tetCount; ++t) {
                    const auto& tt = sc.tets[static_cast<std::size_t>(t)];
                    if (distinct(local[tt[0]], local[tt[1]], local[tt[2]], local[tt[3]])) ++cellSlots;
                    else ++repeated;
                }
                centres += sc.needsCentre ? 1 : 0;
            }
            slots += cellSlots;
            oneEach = oneEach && cellSlots == 1;
        }
    } catch (...) {
        keep();  // the cells before the bad one
        range.errorCell = c;
        throw;
    }
    keep();
}

inline void Builder::emit(CellRange& range, std::size_t& slot, std::int64_t a, std::int64_t b, std::int64_t c,
                          std::int64_t d, std::size_t cell) {
    if (!distinct(a, b, c, d)) return;  // counted by the first pass, given no slot
    // Coordinates from the grid's interleaved points (one cache line per vertex, where the mesh's x, y, z arrays
    // would need three), or from the mesh for added cell centres.
    const auto np = static_cast<std::int64_t>(grid_.pointCount());
    const double* P = grid_.points.data();
    auto load = [&](std::int64_t i, double& px, double& py, double& pz) {
        if (i < np) {
            px = P[3 * i];
            py = P[3 * i + 1];
            pz = P[3 * i + 2];
        } else {
            px = mesh_.x[static_cast<std::size_t>(i)];
            py = mesh_.y[static_cast<std::size_t>(i)];
            pz = mesh_.z[static_cast<std::size_t>(i)];
        }
    };
    double ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz;
    load(a, ax, ay, az);
    load(b, bx, by, bz);
    load(c, cx, cy, cz);
    load(d, dx, dy, dz);
    const double ux = bx - ax, uy = by - ay, uz = bz - az;
    const double vx = cx - ax, vy = cy - ay, vz = cz - az;
    const double wx = dx - ax, wy = dy - ay, wz = dz - az;
    const double det = ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx);
    // Scale-aware degeneracy: |6V| <= 1e-12 L^3 with L the longest edge (a regular tetrahedron has 6V = 0.71 L^3).
    const double e0 = ux * ux + uy * uy + uz * uz, e1 = vx * vx + vy * vy + vz * vz, e2 = wx * wx + wy * wy + wz * wz;
    const double px = cx - bx, py = cy - by, pz = cz - bz;
    const double qx = dx - bx, qy = dy - by, qz = dz - bz;
    const double rx = dx - cx, ry = dy - cy, rz = dz - cz;
    const double e3 = px * px + py * py + pz * pz, e4 = qx * qx + qy * qy + qz * qz, e5 = rx * rx + ry * ry + rz * rz;
    const double l2 = std::max({e0, e1, e2, e3, e4, e5});
    const double threshold = kDegenerateRelVolume * l2 * std::sqrt(l2);
    const std::size_t s = slot++;
    if (!(std::abs(det) > threshold)) {  // also catches NaN from overflowing coordinates
        ++range.flat;
        mesh_.tets[s][0] = kHole;
        return;
    }
    if (det < 0) {
        std::swap(b, c);
        ++range.inverted;
    }
    mesh_.tets[s] = {static_cast<std::int32_t>(a), static_cast<std::int32_t>(b), static_cast<std::int32_t>(c),
                     static_cast<std::int32_t>(d)};
    if (writeCells_) mesh_.tetCells[s] = static_cast<std::uint32_t>(cell);
    if (cellField_) {
        const double v = field_.values[cell];
        if (refused(field_, v)) nonFinite(file_, field_, cell, v);
        mesh_.scalars[s] = v;
    }
}

void Builder::split(CellRange& range, std::size_t& slot, std::size_t& centre, const SplitRule& rule,
                    const std::int64_t* ids, std::size_t cell) {
    const SplitCase& sc = rule.cases[splitPattern(rule, ids)];
    std::int64_t local[9];
    std::copy(ids, ids + rule.vertices, local);
    if (sc.needsCentre) {
        // Only cells with repeated vertices get here (the min-vertex rule never produces a pattern that needs a
        // Steiner point otherwise): add the centre, with the mean of the corners' values.
        const bool pointField = !cellField_ && !mesh_.scalars.empty();
        double cx = 0, cy = 0, cz = 0, s = 0;
        for (int i = 0; i < rule.vertices; ++i) {
            cx += mesh_.x[ids[i]];
            cy += mesh_.y[ids[i]];
            cz += mesh_.z[ids[i]];
            if (pointField) s += mesh_.scalars[ids[i]];
        }
        const double inv = 1.0 / rule.vertices;
        const std::size_t p = grid_.pointCount() + centre;
        if (p >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
            throw errorInFile(file_, "too many points for 32-bit indices after adding cell centres");
        }
        local[rule.vertices] = static_cast<std::int64_t>(p);
        mesh_.x[p] = cx * inv;
        mesh_.y[p] = cy * inv;
        mesh_.z[p] = cz * inv;
        if (pointField) mesh_.scalars[p] = s * inv;
        mesh_.addedPointCells[centre++] = static_cast<std::uint32_t>(cell);
    }
    for (int t = 0; t < sc.tetCount; ++t) {
        const auto& tt = sc.tets[static_cast<std::size_t>(t)];
        emit(range, slot, local[tt[0]], local[tt[1]], local[tt[2]], local[tt[3]], cell);
    }
}

void Builder::write(CellRange& range) {
    const std::size_t nc = grid_.cellCount();
    const auto& off = grid_.offsets;
    const auto& conn = grid_.connectivity;
    std::size_t slot = range.slotBase, centre = range.centreBase;
    for (std::size_t c = range.begin; c < range.end; ++c) {
        const int type = grid_.types[c];
        const VertexIndex* ids = conn.data() + off[c];
        if (c + kPrefetchCells < nc) {
            // The coordinates of a cell a few ahead: the loads of emit() are random accesses into the points.
            const VertexIndex* ahead = conn.data() + off[c + kPrefetchCells];
            const std::int64_t m = std::min<std::int64_t>(off[c + kPrefetchCells + 1] - off[c + kPrefetchCells], 8);
            const auto np = static_cast<std::int64_t>(grid_.pointCount());
            for (std::int64_t k = 0; k < m; ++k) {
                if (ahead[k] >= 0 && ahead[k] < np) __builtin_prefetch(grid_.points.data() + 3 * ahead[k]);
            }
        }
        if (type == kVtkTetra) {
            emit(range, slot, ids[0], ids[1], ids[2], ids[3], c);
        } else if (const int kind = splitKind(type); kind >= 0) {
            std::int64_t h[8];
            split(range, slot, centre, *range.rules[static_cast<std::size_t>(kind)], ruleOrder(type, ids, off[c + 1] - off[c], h), c);
        }
    }
}

// Moves the tetrahedra (and their cells and values) over the holes, in order, from the first range with one.
void Builder::closeHoles(bool oneEach) {
    std::size_t from = 0;
    while (from < ranges_.size() && ranges_[from].flat == 0) ++from;
    if (from == ranges_.size()) return;
    auto& tets = mesh_.tets;
    auto& cells = mesh_.tetCells;
    if (oneEach) cells.resize(tets.size());  // slot s was cell s: now they move apart
    std::size_t out = ranges_[from].slotBase;
    for (std::size_t s = out; s < tets.size(); ++s) {
        if (tets[s][0] == kHole) continue;
        tets[out] = tets[s];
        if (oneEach) cells[out] = static_cast<std::uint32_t>(s);
        else if (!cells.empty()) cells[out] = cells[s];
        if (cellField_) mesh_.scalars[out] = mesh_.scalars[s];
        ++out;
    }
    if (oneEach) std::iota(cells.begin(), cells.begin() + static_cast<std::ptrdiff_t>(ranges_[from].slotBase), 0u);
    tets.resize(out);
    if (!cells.empty()) cells.resize(out);
    if (cellField_) mesh_.scalars.resize(out);
}

void Builder::run() {
    const std::size_t nc = grid_.cellCount();
    const std::size_t width = options_.cellsPerRange ? options_.cellsPerRange : kCellsPerRange;
    for (std::size_t c = 0; c < nc; c += width) {
        ranges_.emplace_back();
        ranges_.back().begin = c;
        ranges_.back().end = std::min(nc, c + width);
    }
    eachRange([&](CellRange& range) { count(range); });

    std::array<std::size_t, 256> byType{};
    for (const CellRange& range : ranges_) {
        for (int t = 0; t < 256; ++t) byType[static_cast<std::size_t>(t)] += range.byType[static_cast<std::size_t>(t)];
    }
    const std::size_t capacity = byType[kVtkTetra] + 2 * byType[kVtkPyramid] + 3 * byType[kVtkWedge] +
                                 6 * (byType[kVtkHexahedron] + byType[kVtkVoxel]);
    if (capacity > io::kMaxTetrahedra) {
        throw errorInFile(file_, withCommas(nc) + " cells would give " + withCommas(capacity) +
                                     " tetrahedra: ugvr numbers tetrahedra in 32 bits (at most " + withCommas(io::kMaxTetrahedra) +
                                     "); split the mesh into pieces and render them on several MPI ranks, or coarsen it");
    }

    // The second pass stops before the first bad cell; its own errors (a cell's value, too many centres) come
    // from cells before it and win.
    std::exception_ptr firstBad;
    for (std::size_t i = 0; i < ranges_.size(); ++i) {
        if (!ranges_[i].error) continue;
        firstBad = ranges_[i].error;
        ranges_[i].error = nullptr;
        ranges_[i].end = ranges_[i].errorCell;
        ranges_.resize(i + 1);
        break;
    }
    std::size_t slots = 0, centres = 0, repeated = 0;
    bool oneEach = true;
    for (CellRange& range : ranges_) {
        range.slotBase = slots;
        range.centreBase = centres;
        slots += range.slots;
        centres += range.centres;
        repeated += range.repeated;
        oneEach = oneEach && range.oneEach;
    }
    io::resizeLarge(mesh_.tets, slots);
    writeCells_ = !oneEach;
    if (writeCells_) io::resizeLarge(mesh_.tetCells, slots);
    if (cellField_) io::resizeLarge(mesh_.scalars, slots);
    const std::size_t points = grid_.pointCount() + centres;
    mesh_.x.resize(points);
    mesh_.y.resize(points);
    mesh_.z.resize(points);
    if (!cellField_ && !mesh_.scalars.empty()) mesh_.scalars.resize(points);
    mesh_.addedPointCells.resize(centres);
    eachRange([&](CellRange& range) { write(range); });
    for (const CellRange& range : ranges_) {
        if (range.error) std::rethrow_exception(range.error);
    }
    if (firstBad) std::rethrow_exception(firstBad);

    closeHoles(oneEach);
    // TetMesh::tetCells stays empty while every tetrahedron is its own cell.
    auto& cells = mesh_.tetCells;
    std::size_t same = 0;
    while (same < cells.size() && cells[same] == same) ++same;
    if (same == cells.size()) std::vector<std::uint32_t>().swap(cells);

    MeshReport& r = mesh_.report;
    std::size_t flat = 0, inverted = 0;
    for (const CellRange& range : ranges_) {
        flat += range.flat;
        inverted += range.inverted;
    }
    for (int t = 0; t < 256; ++t) {
        if (!byType[static_cast<std::size_t>(t)]) continue;
        r.cellsByType[t] = byType[static_cast<std::size_t>(t)];
        if (splitKind(t) < 0 && t != kVtkTetra) {
            r.skippedByType[t] = byType[static_cast<std::size_t>(t)];
            r.skippedCells += byType[static_cast<std::size_t>(t)];
        }
    }
    r.addedPoints = centres;
    r.degenerateDropped = repeated + flat;
    r.invertedFixed = inverted;
    r.tetsOut = mesh_.tets.size();
}

} // namespace

void splitCells(const RawGrid& grid, TetMesh& mesh, const SelectedField& field, const std::string& file, const BuildOptions& options) {
    Builder(grid, mesh, field, file, options).run();
}

} // namespace ugvr::detail
