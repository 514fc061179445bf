// buildTetMesh: RawGrid -> TetMesh. Splits cells conformingly (mesh/cell_split.h), validates indices, values and
// coordinates, drops degenerate tetrahedra, re-orients inverted ones and extracts the chosen field; the points and
// the cells a range at a time on all threads, into the places the one-thread build would give them.
#include <algorithm>
#include <atomic>
#include <exception>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "common/on_workers.h"
#include "io/io_common.h"
#include "mesh/cell_split.h"
#include "io/cell_types.h"
#include "mesh/mesh_internal.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr {

namespace detail {

namespace {

using io::withCommas;

std::string arraysListing(const RawGrid& grid) {
    auto list = [](const std::vector<DataArray>& arrays) {
        std::string s;
        for (const auto& a : arrays) {
            if (!s.empty()) s += ", ";
            s += "'" + a.name + "'";
            if (a.components != 1) s += " (" + std::to_string(a.components) + " components)";
        }
        return s.empty() ? std::string("none") : s;
    };
    return "point data: " + list(grid.pointData) + "; cell data: " + list(grid.cellData);
}

const DataArray* findArray(const std::vector<DataArray>& arrays, const std::string& name) {
    for (const auto& a : arrays) {
        if (a.name == name) return &a;
    }
    return nullptr;
}

struct Field {
    const DataArray* array = nullptr;
    FieldAssociation association = FieldAssociation::Point;
    int component = -1;
    bool keepNaN = false;        // NaN values stay (FieldSelection::keepNaN); infinities are still errors
    std::vector<double> values;  // one per point or per cell
};

// Whether a value of the field is refused: non-finite, but for NaN when NaN values are kept.
bool refused(const Field& f, double v) { return !std::isfinite(v) && !(f.keepNaN && std::isnan(v)); }

Field selectField(const RawGrid& grid, const FieldSelection* selection, const std::string& file,
                  std::vector<std::string>& warnings) {
    Field f;
    if (!selection) return f;
    if (selection->name.empty()) {
        // No name: the file's active point scalars, else its first point array, else the same for cell data.
        if (!grid.activePointScalars.empty()) f.array = findArray(grid.pointData, grid.activePointScalars);
        if (!f.array && !grid.pointData.empty()) f.array = &grid.pointData.front();
        if (f.array) {
            f.association = FieldAssociation::Point;
        } else {
            if (!grid.activeCellScalars.empty()) f.array = findArray(grid.cellData, grid.activeCellScalars);
            if (!f.array && !grid.cellData.empty()) f.array = &grid.cellData.front();
            f.association = FieldAssociation::Cell;
        }
        if (!f.array) {
            warnings.push_back(file + ": the grid has no point or cell data arrays: the scalar field is 0 everywhere");
            f.association = FieldAssociation::Point;
            return f;
        }
    } else {
        f.array = findArray(grid.pointData, selection->name);
        f.association = FieldAssociation::Point;
        if (!f.array) {
            f.array = findArray(grid.cellData, selection->name);
            f.association = FieldAssociation::Cell;
        }
        if (!f.array) {
            throw errorInFile(file, "no point or cell data array named '" + selection->name + "'; the file has " +
                                        arraysListing(grid));
        }
    }
    const DataArray& a = *f.array;
    const bool point = f.association == FieldAssociation::Point;
    const std::size_t tuples = point ? grid.pointCount() : grid.cellCount();
    const std::string what = std::string(point ? "point" : "cell") + " data array '" + a.name + "'";
    if (a.components < 1 || a.values.size() != tuples * static_cast<std::size_t>(a.components)) {
        throw errorInFile(file, what + " has " + std::to_string(a.values.size()) + " values, expected " +
                                    std::to_string(tuples) + " " + (point ? "points" : "cells") + " x " +
                                    std::to_string(a.components) + " components");
    }
    f.component = selection->component;
    f.keepNaN = selection->keepNaN;
    if (f.component >= a.components) {
        throw errorInFile(file, what + " has " + std::to_string(a.components) + " component" +
                                    (a.components == 1 ? "" : "s") + " (0.." + std::to_string(a.components - 1) +
                                    "): component " + std::to_string(f.component) + " is out of range");
    }
    const auto c = static_cast<std::size_t>(a.components);
    io::resizeLarge(f.values, tuples);
    if (f.component >= 0) {
        for (std::size_t i = 0; i < tuples; ++i) f.values[i] = a.values[i * c + static_cast<std::size_t>(f.component)];
    } else if (c == 1) {
        std::copy(a.values.begin(), a.values.end(), f.values.begin());
    } else {
        for (std::size_t i = 0; i < tuples; ++i) {
            double s = 0;
            for (std::size_t k = 0; k < c; ++k) s += a.values[i * c + k] * a.values[i * c + k];
            f.values[i] = std::sqrt(s);
        }
    }
    return f;
}

[[noreturn]] void nonFinite(const std::string& file, const Field& f, std::size_t tuple, double value) {
    const bool point = f.association == FieldAssociation::Point;
    std::string what = std::string(point ? "point" : "cell") + " data array '" + f.array->name + "'";
    std::string comp;
    if (f.component >= 0) comp = " component " + std::to_string(f.component);
    else if (f.array->components > 1) comp = " (magnitude)";
    throw errorInFile(file, what + ": tuple " + std::to_string(tuple) + " (" + (point ? "point " : "cell ") +
                                std::to_string(tuple) + ")" + comp + " is " + io::formatNumber(value) +
                                ": the rendered field must be finite" +
                                (std::isnan(value) ? std::string(" (--nan-color R,G,B or the scene's \"nan_color\" renders NaN cells in a colour)")
                                                   : std::string()));
}

unsigned threadsFor(unsigned threads) { return threads ? threads : std::max(1u, std::thread::hardware_concurrency()); }

// Which points the tetrahedra use: the bounds and a point field's range are over those. The tetrahedra a range
// at a time on each thread, the marks stored as relaxed atomics (threads mark the same points).
std::vector<std::uint8_t> usedPoints(const TetMesh& mesh, unsigned threads = 0) {
    std::vector<std::uint8_t> used(mesh.x.size(), 0);
    const std::size_t width = std::size_t{1} << 16, ranges = (mesh.tets.size() + width - 1) / width;
    std::atomic<std::size_t> next{0};
    onAvailableThreads(static_cast<unsigned>(std::clamp<std::size_t>(ranges, 1, threadsFor(threads))), [&] {
        const std::array<std::int32_t, 4>* tets = mesh.tets.data();
        std::uint8_t* marks = used.data();
        for (std::size_t r; (r = next.fetch_add(1, std::memory_order_relaxed)) < ranges;) {
            const std::size_t end = std::min(mesh.tets.size(), (r + 1) * width);
            for (std::size_t t = r * width; t < end; ++t) {
                for (const std::int32_t v : tets[t]) std::atomic_ref(marks[v]).store(1, std::memory_order_relaxed);
            }
        }
    });
    return used;
}

// The range of `scalars` (the association's, over the points the tetrahedra use) with kept NaN values left out,
// a point field's values checked; 0, 0 without tetrahedra or finite values.
std::pair<double, double> scalarRange(FieldAssociation association, const std::vector<double>& scalars, bool anyTets,
                                      const std::vector<std::uint8_t>& used, const Field& field, const std::string& file) {
    const double inf = std::numeric_limits<double>::infinity();
    double lo = inf, hi = -inf;
    if (association == FieldAssociation::Point) {
        for (std::size_t i = 0; i < used.size(); ++i) {
            if (!used[i]) continue;
            const double v = scalars[i];
            if (refused(field, v)) nonFinite(file, field, i, v);
            if (std::isnan(v)) continue;  // kept NaN: not part of the range
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    } else {
        for (const double v : scalars) {
            if (std::isnan(v)) continue;
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    }
    if (!anyTets || lo > hi) lo = hi = 0;  // no cells, or no finite value among them
    return {lo, hi};
}

unsigned threadsFor(const BuildOptions& options) { return threadsFor(options.threads); }

constexpr std::size_t kPrefetchCells = 8;
constexpr std::size_t kCellsPerRange = std::size_t{1} << 15;

// The cells are split in ranges on all threads, in two passes that give the one-pass result whatever the thread
// count: the first checks each range's cells and counts its tetrahedra with four distinct vertices (its slots)
// and its cell centres, prefix sums place each range's output, and the second splits the cells into place. A
// tetrahedron the volume test drops leaves a hole, closed afterwards in order. Of the errors, the one of the
// lowest cell is thrown, as one pass in file order would: the second pass stops at the first pass's first bad cell.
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
    Builder(const RawGrid& grid, TetMesh& mesh, const Field& field, const std::string& file, const BuildOptions& options)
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
    const Field& field_;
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
    const unsigned threads = static_cast<unsigned>(std::min<std::size_t>(threadsFor(options_), ranges_.size()));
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

// The cell's vertex ids as its split rule numbers them (voxels re-ordered to hexahedra) in h.
const std::int64_t* ruleOrder(int type, const std::int64_t* ids, std::int64_t (&h)[8]) {
    if (type != kVtkVoxel) return ids;
    for (int i = 0; i < 8; ++i) h[i] = ids[kVoxelToHex[static_cast<std::size_t>(i)]];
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
    const std::int64_t* conn = grid_.connectivity.data();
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
            const std::int64_t* ids = conn + off[c];
            if (type != kVtkTetra || n != 4) checkShape(c, type, n);
            for (std::int64_t k = 0; k < n; ++k) {
                if (static_cast<std::uint64_t>(ids[k]) >= np) badIndex(c, type, static_cast<std::size_t>(k), ids[k]);
            }
            std::size_t cellSlots = 0;
            if (type == kVtkTetra) {
                cellSlots = distinct(ids[0], ids[1], ids[2], ids[3]) ? 1 : 0;
                repeated += 1 - cellSlots;
            } else if (const int kind = splitKind(type); kind >= 0) {
                const SplitRule& rule = *range.rules[static_cast<std::size_t>(kind)];
                std::int64_t h[8];
                const std::int64_t* v = ruleOrder(type, ids, h);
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
        const std::int64_t* ids = conn.data() + off[c];
        if (c + kPrefetchCells < nc) {
            // The coordinates of a cell a few ahead: the loads of emit() are random accesses into the points.
            const std::int64_t* ahead = conn.data() + off[c + kPrefetchCells];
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
            split(range, slot, centre, *range.rules[static_cast<std::size_t>(kind)], ruleOrder(type, ids, h), c);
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

// The readers check their side sets with file positions; grids built in memory get the same checks here.
void checkSideSets(const RawGrid& grid, const std::string& file) {
    const std::size_t np = grid.pointCount(), nc = grid.cellCount();
    for (const SideSet& s : grid.sideSets) {
        for (std::size_t f = 0; f < s.faces.size(); ++f) {
            const SideSet::Face& face = s.faces[f];
            const std::string where = "side set " + std::to_string(s.id) + ", face " + std::to_string(f);
            if (face.cell >= nc) throw errorInFile(file, where + ": cell " + std::to_string(face.cell) + " out of range (" + withCommas(nc) + " cells)");
            for (int k = 0; k < 4; ++k) {
                const std::int32_t c = face.corners[static_cast<std::size_t>(k)];
                if (k == 3 && c == -1) break;
                if (c < 0 || static_cast<std::size_t>(c) >= np)
                    throw errorInFile(file, where + ": corner " + std::to_string(k) + " (point " + std::to_string(c) + ") out of range (" +
                                                withCommas(np) + " points)");
            }
        }
    }
}

// The grid's interleaved points into the mesh's x, y, z arrays, a range of points at a time on each thread; a
// non-finite coordinate is an error, the lowest point's.
void copyPoints(const RawGrid& grid, TetMesh& mesh, const std::string& file, unsigned threads) {
    const std::size_t np = grid.pointCount(), width = std::size_t{1} << 16;
    io::resizeLarge(mesh.x, np);
    io::resizeLarge(mesh.y, np);
    io::resizeLarge(mesh.z, np);
    const std::size_t ranges = (np + width - 1) / width;
    std::vector<std::size_t> bad(ranges, np);  // per range, its first bad point
    std::atomic<std::size_t> next{0};
    onAvailableThreads(static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(ranges, 1))), [&] {
        for (std::size_t r; (r = next.fetch_add(1, std::memory_order_relaxed)) < ranges;) {
            for (std::size_t i = r * width; i < std::min(np, (r + 1) * width); ++i) {
                const double px = grid.points[3 * i], py = grid.points[3 * i + 1], pz = grid.points[3 * i + 2];
                if (!std::isfinite(px) || !std::isfinite(py) || !std::isfinite(pz)) {
                    bad[r] = i;
                    break;
                }
                mesh.x[i] = px;
                mesh.y[i] = py;
                mesh.z[i] = pz;
            }
        }
    });
    for (const std::size_t i : bad) {
        if (i == np) continue;
        const double px = grid.points[3 * i], py = grid.points[3 * i + 1], pz = grid.points[3 * i + 2];
        const double v = !std::isfinite(px) ? px : !std::isfinite(py) ? py : pz;
        throw errorInFile(file, "point " + std::to_string(i) + " has a non-finite coordinate (" + io::formatNumber(v) +
                                    "): coordinates must be finite numbers");
    }
}

} // namespace

TetMesh buildTetMeshImpl(const RawGrid& grid, const FieldSelection* selection, const BuildOptions& options) {
    const std::string file = grid.source.empty() ? std::string("(grid)") : grid.source;
    TetMesh mesh;
    MeshReport& r = mesh.report;
    r.warnings = grid.warnings;

    // The structure of the grid (the readers check all of this with file positions; grids built in memory get
    // the same checks here, by cell number).
    if (grid.points.size() % 3 != 0) {
        throw errorInFile(file, "the points array has " + std::to_string(grid.points.size()) +
                                    " values, not a multiple of 3");
    }
    const std::size_t np = grid.pointCount(), nc = grid.cellCount();
    if (np >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
        throw errorInFile(file, withCommas(np) + " points: ugvr's meshes use 32-bit indices (at most 2,147,483,646 points)");
    }
    if (grid.offsets.size() != nc + 1 && !(nc == 0 && grid.offsets.empty())) {
        throw errorInFile(file, "the offsets array has " + std::to_string(grid.offsets.size()) + " entries, expected " +
                                    std::to_string(nc + 1) + " (cells + 1)");
    }
    if (nc > 0) {
        if (grid.offsets[0] != 0) throw errorInFile(file, "the offsets must start at 0, got " + std::to_string(grid.offsets[0]));
        for (std::size_t c = 0; c < nc; ++c) {
            if (grid.offsets[c + 1] < grid.offsets[c]) {
                throw errorInFile(file, "cell " + std::to_string(c) + ": the offsets decrease (" +
                                            std::to_string(grid.offsets[c]) + " then " +
                                            std::to_string(grid.offsets[c + 1]) + ")");
            }
        }
        if (static_cast<std::uint64_t>(grid.offsets[nc]) != grid.connectivity.size()) {
            throw errorInFile(file, "the offsets end at " + std::to_string(grid.offsets[nc]) + " but the connectivity has " +
                                        std::to_string(grid.connectivity.size()) + " entries");
        }
    }
    r.pointsIn = np;
    r.cellsIn = nc;

    copyPoints(grid, mesh, file, threadsFor(options));

    Field field = selectField(grid, selection, file, r.warnings);
    mesh.association = field.association;
    mesh.fieldName = field.array ? field.array->name : std::string();
    if (field.association == FieldAssociation::Point) {
        if (field.array) {
            mesh.scalars = std::move(field.values);  // the Builder reads point values from the mesh
        } else {
            io::resizeLarge(mesh.scalars, np);
        }
    }

    Builder(grid, mesh, field, file, options).run();
    checkSideSets(grid, file);
    mesh.sideSets = grid.sideSets;

    const std::vector<std::uint8_t> used = usedPoints(mesh, options.threads);
    const double inf = std::numeric_limits<double>::infinity();
    Bounds b{{inf, inf, inf}, {-inf, -inf, -inf}};
    for (std::size_t i = 0; i < used.size(); ++i) {
        if (!used[i]) continue;
        b.lo[0] = std::min(b.lo[0], mesh.x[i]);
        b.hi[0] = std::max(b.hi[0], mesh.x[i]);
        b.lo[1] = std::min(b.lo[1], mesh.y[i]);
        b.hi[1] = std::max(b.hi[1], mesh.y[i]);
        b.lo[2] = std::min(b.lo[2], mesh.z[i]);
        b.hi[2] = std::max(b.hi[2], mesh.z[i]);
    }
    if (mesh.tets.empty()) b = Bounds{};
    mesh.bounds = b;
    std::tie(mesh.scalarMin, mesh.scalarMax) = scalarRange(mesh.association, mesh.scalars, !mesh.tets.empty(), used, field, file);

    // Warnings, one line each.
    if (r.skippedCells > 0) {
        std::string line = file + ": skipped " + withCommas(r.skippedCells) + " cell" + (r.skippedCells == 1 ? "" : "s") +
                           " of unsupported types:";
        bool first = true;
        for (const auto& [type, count] : r.skippedByType) {
            line += (first ? " " : ", ") + withCommas(count) + " " + cellTypeName(type);
            first = false;
        }
        r.warnings.push_back(line);
    }
    if (r.degenerateDropped > 0) {
        r.warnings.push_back(file + ": dropped " + withCommas(r.degenerateDropped) +
                             " degenerate tetrahedra (a repeated vertex, or |6V| <= 1e-12 L^3 with L the longest edge)");
    }
    if (r.invertedFixed > 0) {
        r.warnings.push_back(file + ": re-oriented " + withCommas(r.invertedFixed) +
                             " inverted tetrahedra (negative volume; two vertices swapped)");
    }
    if (r.addedPoints > 0) {
        r.warnings.push_back(file + ": added " + withCommas(r.addedPoints) +
                             " cell-centre points to split cells with repeated vertices");
    }
    if (mesh.tets.empty()) {
        r.warnings.push_back(file + ": the mesh is empty: no tetrahedra left (" + withCommas(nc) + " cells in, " +
                             withCommas(r.skippedCells) + " skipped, " + withCommas(r.degenerateDropped) +
                             " degenerate tetrahedra dropped)");
    }
    return mesh;
}

MeshField meshFieldImpl(const TetMesh& mesh, const RawGrid& grid, const FieldSelection& selection) {
    const std::string file = grid.source.empty() ? std::string("(grid)") : grid.source;
    const std::size_t np = grid.pointCount(), nc = grid.cellCount();
    if (np != mesh.report.pointsIn || nc != mesh.report.cellsIn || np + mesh.addedPointCells.size() != mesh.pointCount())
        throw std::logic_error("meshField: the grid has other points or cells than the mesh's");
    std::vector<std::string> warnings;
    Field field = selectField(grid, &selection, file, warnings);
    MeshField out;
    out.association = field.association;
    out.name = field.array ? field.array->name : std::string();
    std::vector<double>& scalars = out.scalars;
    if (field.association == FieldAssociation::Cell) {
        io::resizeLarge(scalars, mesh.tetCount());
        for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
            const std::size_t cell = mesh.tetCells.empty() ? t : mesh.tetCells[t];
            const double v = field.values[cell];
            if (refused(field, v)) nonFinite(file, field, cell, v);
            scalars[t] = v;
        }
    } else {
        if (field.array)
            scalars = std::move(field.values);
        else
            scalars.assign(np, 0.0);
        // Added cell centres: the mean of the corners, summed in the order the builder summed them.
        for (const std::uint32_t cell : mesh.addedPointCells) {
            const std::int64_t* ids = grid.connectivity.data() + grid.offsets[cell];
            const auto n = static_cast<int>(grid.offsets[cell + 1] - grid.offsets[cell]);
            double s = 0;
            for (int i = 0; i < n; ++i)
                s += scalars[static_cast<std::size_t>(ids[grid.types[cell] == kVtkVoxel ? kVoxelToHex[static_cast<std::size_t>(i)] : i])];
            scalars.push_back(s * (1.0 / n));
        }
    }
    std::tie(out.min, out.max) = scalarRange(out.association, scalars, !mesh.tets.empty(), usedPoints(mesh), field, file);
    return out;
}

} // namespace detail

MeshField meshField(const TetMesh& mesh, const RawGrid& grid, const FieldSelection& field) {
    try {
        return detail::meshFieldImpl(mesh, grid, field);
    } catch (const std::bad_alloc&) {
        throw errorInFile(grid.source.empty() ? std::string("(grid)") : grid.source, "out of memory while reading the field");
    }
}

void replaceField(TetMesh& mesh, MeshField field) {
    mesh.association = field.association;
    mesh.fieldName = std::move(field.name);
    mesh.scalars = std::move(field.scalars);
    mesh.scalarMin = field.min;
    mesh.scalarMax = field.max;
}

bool sameGeometry(const RawGrid& a, const RawGrid& b) {
    auto same = [](const auto& x, const auto& y) {
        return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
    };
    return same(a.points, b.points) && same(a.offsets, b.offsets) && same(a.types, b.types) && same(a.connectivity, b.connectivity);
}

TetMesh buildTetMesh(const RawGrid& grid, const FieldSelection& field) {
    try {
        return detail::buildTetMeshImpl(grid, &field);
    } catch (const std::bad_alloc&) {
        throw errorInFile(grid.source.empty() ? std::string("(grid)") : grid.source,
                          "out of memory while building the tetrahedral mesh");
    }
}

} // namespace ugvr
