// buildTetMesh: RawGrid -> TetMesh. Splits cells conformingly (mesh/cell_split.h), validates indices, values and
// coordinates, drops degenerate tetrahedra, re-orients inverted ones and extracts the chosen field.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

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

// `grid`'s arrays, checked against `geometry`'s point and cell counts (the same grid, or the points and cells of a
// step read without them).
Field selectField(const RawGrid& grid, const RawGrid& geometry, const FieldSelection* selection, const std::string& file,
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
    const std::size_t tuples = point ? geometry.pointCount() : geometry.cellCount();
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

// Which points the tetrahedra use: the bounds and a point field's range are over those.
std::vector<std::uint8_t> usedPoints(const TetMesh& mesh) {
    std::vector<std::uint8_t> used(mesh.x.size(), 0);
    for (const auto& t : mesh.tets) used[t[0]] = used[t[1]] = used[t[2]] = used[t[3]] = 1;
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

constexpr std::size_t kPrefetchCells = 8;

class Builder {
public:
    Builder(const RawGrid& grid, TetMesh& mesh, const Field& field, const std::string& file)
        : grid_(grid), mesh_(mesh), field_(field), file_(file), cellField_(field.association == FieldAssociation::Cell && field.array) {}

    void run();

private:
    void emit(std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d, std::size_t cell);
    // TetMesh::tetCells for the tetrahedron just added: kept empty while every tetrahedron is its own cell.
    void recordCell(std::size_t cell) {
        std::vector<std::uint32_t>& cells = mesh_.tetCells;
        const std::size_t t = mesh_.tets.size() - 1;
        if (cells.empty()) {
            if (cell == t) return;
            cells.resize(t);
            std::iota(cells.begin(), cells.end(), 0u);
        }
        cells.push_back(static_cast<std::uint32_t>(cell));
    }
    void split(const SplitRule& rule, const std::int64_t* ids, std::size_t cell);
    [[noreturn]] void badIndex(std::size_t cell, int type, std::size_t vertex, std::int64_t index) const;

    const RawGrid& grid_;
    TetMesh& mesh_;
    const Field& field_;
    const std::string& file_;
    const bool cellField_;
    std::size_t degenerate_ = 0, inverted_ = 0;
};

void Builder::badIndex(std::size_t cell, int type, std::size_t vertex, std::int64_t index) const {
    throw errorInFile(file_, "cell " + std::to_string(cell) + " (" + cellTypeName(type) + "), vertex " +
                                 std::to_string(vertex) + " (connectivity entry " +
                                 std::to_string(grid_.offsets[cell] + static_cast<std::int64_t>(vertex)) +
                                 "): index " + std::to_string(index) + " is out of range (" +
                                 withCommas(grid_.pointCount()) + " points)");
}

inline void Builder::emit(std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d, std::size_t cell) {
    if (a == b || a == c || a == d || b == c || b == d || c == d) {
        ++degenerate_;
        return;
    }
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
    if (!(std::abs(det) > threshold)) {  // also catches NaN from overflowing coordinates
        ++degenerate_;
        return;
    }
    if (det < 0) {
        std::swap(b, c);
        ++inverted_;
    }
    mesh_.tets.push_back({static_cast<std::int32_t>(a), static_cast<std::int32_t>(b), static_cast<std::int32_t>(c),
                          static_cast<std::int32_t>(d)});
    recordCell(cell);
    if (cellField_) {
        const double v = field_.values[cell];
        if (refused(field_, v)) nonFinite(file_, field_, cell, v);
        mesh_.scalars.push_back(v);
    }
}

void Builder::split(const SplitRule& rule, const std::int64_t* ids, std::size_t cell) {
    const SplitCase& sc = rule.cases[splitPattern(rule, ids)];
    std::int64_t local[9];
    std::copy(ids, ids + rule.vertices, local);
    if (sc.needsCentre) {
        // Only cells with repeated vertices get here (the min-vertex rule never produces a pattern that needs a
        // Steiner point otherwise): add the centre, with the mean of the corners' values.
        double cx = 0, cy = 0, cz = 0, s = 0;
        for (int i = 0; i < rule.vertices; ++i) {
            cx += mesh_.x[ids[i]];
            cy += mesh_.y[ids[i]];
            cz += mesh_.z[ids[i]];
            if (!cellField_ && !mesh_.scalars.empty()) s += mesh_.scalars[ids[i]];
        }
        const double inv = 1.0 / rule.vertices;
        if (mesh_.x.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
            throw errorInFile(file_, "too many points for 32-bit indices after adding cell centres");
        }
        local[rule.vertices] = static_cast<std::int64_t>(mesh_.x.size());
        mesh_.x.push_back(cx * inv);
        mesh_.y.push_back(cy * inv);
        mesh_.z.push_back(cz * inv);
        if (!cellField_ && !mesh_.scalars.empty()) mesh_.scalars.push_back(s * inv);
        mesh_.addedPointCells.push_back(static_cast<std::uint32_t>(cell));
        ++mesh_.report.addedPoints;
    }
    for (int t = 0; t < sc.tetCount; ++t) {
        const auto& tt = sc.tets[t];
        emit(local[tt[0]], local[tt[1]], local[tt[2]], local[tt[3]], cell);
    }
}

void Builder::run() {
    const std::size_t nc = grid_.cellCount();
    const auto np = static_cast<std::int64_t>(grid_.pointCount());
    const auto& off = grid_.offsets;
    const auto& conn = grid_.connectivity;
    std::array<std::size_t, 256> byType{};
    for (std::size_t c = 0; c < nc; ++c) ++byType[grid_.types[c]];

    std::size_t capacity = byType[kVtkTetra] + 2 * byType[kVtkPyramid] + 3 * byType[kVtkWedge] +
                           6 * (byType[kVtkHexahedron] + byType[kVtkVoxel]);
    if (capacity > io::kMaxTetrahedra) {
        throw errorInFile(file_, withCommas(nc) + " cells would give " + withCommas(capacity) +
                                     " tetrahedra: ugvr numbers tetrahedra in 32 bits (at most " + withCommas(io::kMaxTetrahedra) +
                                     "); split the mesh into pieces and render them on several MPI ranks, or coarsen it");
    }
    mesh_.tets.reserve(capacity);
    io::adviseHugePages(mesh_.tets.data(), mesh_.tets.capacity() * sizeof(mesh_.tets[0]));
    if (cellField_) {
        mesh_.scalars.reserve(capacity);
        io::adviseHugePages(mesh_.scalars.data(), mesh_.scalars.capacity() * sizeof(double));
    }

    const SplitRule* pyramid = byType[kVtkPyramid] ? &splitRule(SplitKind::Pyramid) : nullptr;
    const SplitRule* wedge = byType[kVtkWedge] ? &splitRule(SplitKind::Wedge) : nullptr;
    const SplitRule* hex = (byType[kVtkHexahedron] || byType[kVtkVoxel]) ? &splitRule(SplitKind::Hexahedron) : nullptr;

    std::array<std::size_t, 256> skipped{};
    for (std::size_t c = 0; c < nc; ++c) {
        const int type = grid_.types[c];
        const std::int64_t begin = off[c];
        const std::int64_t n = off[c + 1] - begin;
        const std::int64_t* ids = conn.data() + begin;
        if (c + kPrefetchCells < nc) {
            // The coordinates of a cell a few ahead: the loads of emit() are random accesses into the points.
            const std::int64_t* ahead = conn.data() + off[c + kPrefetchCells];
            const std::int64_t m = std::min<std::int64_t>(off[c + kPrefetchCells + 1] - off[c + kPrefetchCells], 8);
            for (std::int64_t k = 0; k < m; ++k) {
                if (ahead[k] >= 0 && ahead[k] < np) __builtin_prefetch(grid_.points.data() + 3 * ahead[k]);
            }
        }
        const CellTypeInfo info = cellTypeInfo(type);
        if (!info.defined) {
            throw errorInFile(file_, "cell " + std::to_string(c) + " has cell type " + std::to_string(type) +
                                         ", which is not a VTK cell type (see vtkCellType.h)");
        }
        if (info.fixedVertices >= 0 ? n != info.fixedVertices : n < info.minVertices) {
            throw errorInFile(file_, "cell " + std::to_string(c) + " (" + cellTypeName(type) + ") has " +
                                         std::to_string(n) + " vertices, expected " +
                                         (info.fixedVertices >= 0 ? "" : "at least ") +
                                         std::to_string(info.fixedVertices >= 0 ? info.fixedVertices : info.minVertices));
        }
        for (std::int64_t k = 0; k < n; ++k) {
            if (ids[k] < 0 || ids[k] >= np) badIndex(c, type, static_cast<std::size_t>(k), ids[k]);
        }
        switch (type) {
        case kVtkTetra: emit(ids[0], ids[1], ids[2], ids[3], c); break;
        case kVtkPyramid: split(*pyramid, ids, c); break;
        case kVtkWedge: split(*wedge, ids, c); break;
        case kVtkHexahedron: split(*hex, ids, c); break;
        case kVtkVoxel: {
            std::int64_t h[8];
            for (int i = 0; i < 8; ++i) h[i] = ids[kVoxelToHex[i]];
            split(*hex, h, c);
            break;
        }
        default: ++skipped[type]; break;
        }
    }

    MeshReport& r = mesh_.report;
    for (int t = 0; t < 256; ++t) {
        if (byType[t]) r.cellsByType[t] = byType[t];
        if (skipped[t]) {
            r.skippedByType[t] = skipped[t];
            r.skippedCells += skipped[t];
        }
    }
    r.degenerateDropped = degenerate_;
    r.invertedFixed = inverted_;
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

} // namespace

TetMesh buildTetMeshImpl(const RawGrid& grid, const FieldSelection* selection) {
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

    io::resizeLarge(mesh.x, np);
    io::resizeLarge(mesh.y, np);
    io::resizeLarge(mesh.z, np);
    for (std::size_t i = 0; i < np; ++i) {
        const double px = grid.points[3 * i], py = grid.points[3 * i + 1], pz = grid.points[3 * i + 2];
        if (!std::isfinite(px) || !std::isfinite(py) || !std::isfinite(pz)) {
            const double bad = !std::isfinite(px) ? px : !std::isfinite(py) ? py : pz;
            throw errorInFile(file, "point " + std::to_string(i) + " has a non-finite coordinate (" +
                                        io::formatNumber(bad) + "): coordinates must be finite numbers");
        }
        mesh.x[i] = px;
        mesh.y[i] = py;
        mesh.z[i] = pz;
    }

    Field field = selectField(grid, grid, selection, file, r.warnings);
    mesh.association = field.association;
    mesh.fieldName = field.array ? field.array->name : std::string();
    if (field.association == FieldAssociation::Point) {
        if (field.array) {
            mesh.scalars = std::move(field.values);  // the Builder reads point values from the mesh
        } else {
            io::resizeLarge(mesh.scalars, np);
        }
    }

    Builder(grid, mesh, field, file).run();
    checkSideSets(grid, file);
    mesh.sideSets = grid.sideSets;

    const std::vector<std::uint8_t> used = usedPoints(mesh);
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

MeshField meshFieldImpl(const TetMesh& mesh, const RawGrid& grid, const RawGrid& arrays, const FieldSelection& selection) {
    const std::string file = arrays.source.empty() ? std::string("(grid)") : arrays.source;
    const std::size_t np = grid.pointCount(), nc = grid.cellCount();
    if (np != mesh.report.pointsIn || nc != mesh.report.cellsIn || np + mesh.addedPointCells.size() != mesh.pointCount())
        throw std::logic_error("meshField: the grid has other points or cells than the mesh's");
    std::vector<std::string> warnings;
    Field field = selectField(arrays, grid, &selection, file, warnings);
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
    return meshField(mesh, grid, grid, field);
}

MeshField meshField(const TetMesh& mesh, const RawGrid& geometry, const RawGrid& arrays, const FieldSelection& field) {
    try {
        return detail::meshFieldImpl(mesh, geometry, arrays, field);
    } catch (const std::bad_alloc&) {
        throw errorInFile(arrays.source.empty() ? std::string("(grid)") : arrays.source, "out of memory while reading the field");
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
