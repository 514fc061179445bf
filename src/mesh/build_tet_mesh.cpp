// buildTetMesh: RawGrid -> TetMesh. Checks the grid's structure and coordinates, takes the chosen field
// (mesh/selected_field.h), splits the cells into tetrahedra on all threads (mesh/cell_tets.h: conformingly,
// degenerate ones dropped, inverted ones re-oriented), then the bounds, the field's range and the warnings.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "common/on_workers.h"
#include "io/cell_types.h"
#include "io/io_common.h"
#include "mesh/cell_split.h"
#include "mesh/cell_tets.h"
#include "mesh/mesh_internal.h"
#include "mesh/selected_field.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr {

namespace detail {

namespace {

using io::withCommas;

// Which points the tetrahedra use: the bounds and a point field's range are over those. The tetrahedra a range
// at a time on each thread, the marks stored as relaxed atomics (threads mark the same points).
std::vector<std::uint8_t> usedPoints(const TetMesh& mesh, unsigned threads = 0) {
    std::vector<std::uint8_t> used(mesh.x.size(), 0);
    const std::size_t width = std::size_t{1} << 16, ranges = (mesh.tets.size() + width - 1) / width;
    std::atomic<std::size_t> next{0};
    onAvailableThreads(static_cast<unsigned>(std::clamp<std::size_t>(ranges, 1, buildThreads(threads))), [&] {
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
                                      const std::vector<std::uint8_t>& used, const SelectedField& field, const std::string& file) {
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

    copyPoints(grid, mesh, file, buildThreads(options.threads));

    SelectedField field = selectField(grid, grid, selection, file, r.warnings);
    mesh.association = field.association;
    mesh.fieldName = field.array ? field.array->name : std::string();
    if (field.association == FieldAssociation::Point) {
        if (field.array) {
            mesh.scalars = std::move(field.values);  // the Builder reads point values from the mesh
        } else {
            io::resizeLarge(mesh.scalars, np);
        }
    }

    splitCells(grid, mesh, field, file, options);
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

MeshField meshFieldImpl(const TetMesh& mesh, const RawGrid& grid, const RawGrid& arrays, const FieldSelection& selection) {
    const std::string file = arrays.source.empty() ? std::string("(grid)") : arrays.source;
    const std::size_t np = grid.pointCount(), nc = grid.cellCount();
    if (np != mesh.report.pointsIn || nc != mesh.report.cellsIn || np + mesh.addedPointCells.size() != mesh.pointCount())
        throw std::logic_error("meshField: the grid has other points or cells than the mesh's");
    std::vector<std::string> warnings;
    SelectedField field = selectField(arrays, grid, &selection, file, warnings);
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
            const VertexIndex* ids = grid.connectivity.data() + grid.offsets[cell];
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
