// describeGrid: the text of `ugvr info`.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "io/io_common.h"
#include "mesh/mesh_internal.h"
#include "ugvr/field_stats.h"
#include "ugvr/surface.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr {

namespace {

using io::withCommas;

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

std::string pad(const std::string& s, std::size_t width) {
    return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}
std::string padLeft(const std::string& s, std::size_t width) {
    return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

struct Range {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    std::size_t nonFinite = 0;
    void add(double v) {
        if (!std::isfinite(v)) {
            ++nonFinite;
            return;
        }
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    [[nodiscard]] std::string text() const {
        std::string s = lo <= hi ? num(lo) + " .. " + num(hi) : std::string("(no finite values)");
        if (nonFinite) s += "  (" + withCommas(nonFinite) + " non-finite)";
        return s;
    }
};

constexpr std::size_t kLabel = 13;

// One line a side set (what `surfaces: "sideset:NAME"` draws): its name, id and faces.
void describeSideSets(std::string& out, const std::vector<SideSet>& sets) {
    std::size_t width = 1;
    for (const SideSet& s : sets) width = std::max(width, withCommas(s.faces.size()).size());
    for (std::size_t i = 0; i < sets.size(); ++i) {
        const SideSet& s = sets[i];
        out += pad(i == 0 ? "side sets" : "", kLabel) + padLeft(withCommas(s.faces.size()), width) + " faces  " +
               (s.name.empty() ? std::string("(no name)") : "'" + s.name + "'") + " (id " + std::to_string(s.id) + ")";
        if (s.skippedFaces > 0) out += ", " + withCommas(s.skippedFaces) + " more on skipped blocks";
        out += "\n";
    }
}
constexpr int kHistogramBins = 10, kHistogramBar = 40;

// The array's distribution (its only component, or the magnitude): quantiles on one line, then a bar chart.
void describeDistribution(std::string& out, const std::vector<double>& values, std::size_t indent) {
    static const double kP[] = {0, 0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99, 1};
    static const char* kName[] = {"min", "1%", "5%", "25%", "50%", "75%", "95%", "99%", "max"};
    const std::vector<double> q = fieldQuantiles(values, kP);
    if (q.empty() || !std::isfinite(q[0])) return;
    std::string line = std::string(indent, ' ') + "quantiles";
    for (std::size_t k = 0; k < q.size(); ++k) line += std::string("  ") + kName[k] + " " + num(q[k]);
    out += line + "\n";
    out += histogramText(fieldHistogram(values, kHistogramBins), kHistogramBar, std::string(indent, ' '));
}

void describeArrays(std::string& out, const char* label, const std::vector<DataArray>& arrays, const std::string& active) {
    if (arrays.empty()) {
        out += pad(label, kLabel) + "none\n";
        return;
    }
    out += pad(label, kLabel) + withCommas(arrays.size()) + (arrays.size() == 1 ? " array\n" : " arrays\n");
    std::size_t nameWidth = 4;
    for (const auto& a : arrays) nameWidth = std::max(nameWidth, a.name.size() + 3);  // quotes and the '*' mark
    for (const auto& a : arrays) {
        const auto c = static_cast<std::size_t>(std::max(a.components, 1));
        const std::size_t tuples = a.values.size() / c;
        std::vector<Range> comp(c);
        Range mag;
        std::vector<double> shown;  // the scalar, or the magnitude
        shown.reserve(tuples);
        for (std::size_t i = 0; i < tuples; ++i) {
            double s = 0;
            for (std::size_t k = 0; k < c; ++k) {
                const double v = a.values[i * c + k];
                comp[k].add(v);
                s += v * v;
            }
            if (c > 1) mag.add(std::sqrt(s));
            shown.push_back(c > 1 ? std::sqrt(s) : a.values[i * c]);
        }
        const std::string name = "'" + a.name + "'" + (a.name == active ? "*" : "");
        const std::string comps = std::to_string(c) + (c == 1 ? " component " : " components");
        if (c == 1) {
            out += "  " + pad(name, nameWidth) + "  " + comps + "  " + comp[0].text() + "\n";
        } else {
            out += "  " + pad(name, nameWidth) + "  " + comps + "  magnitude " + mag.text() + "\n";
            for (std::size_t k = 0; k < c; ++k) {
                std::string index = "[";
                index += std::to_string(k);
                index += ']';
                out += std::string(2 + nameWidth + 2 + comps.size() + 2, ' ');
                out += pad(index, 10);
                out += comp[k].text();
                out += '\n';
            }
        }
        describeDistribution(out, shown, 4);
    }
}

} // namespace

std::string describeGrid(const RawGrid& grid) {
    std::string out;
    out += pad("file", kLabel) + (grid.source.empty() ? std::string("(in memory)") : grid.source) + "\n";
    if (grid.pieces > 1) out += pad("pieces", kLabel) + withCommas(grid.pieces) + " (joined into one grid)\n";
    out += pad("points", kLabel) + withCommas(grid.pointCount()) + "\n";
    out += pad("cells", kLabel) + withCommas(grid.cellCount()) + "\n";
    {
        std::vector<std::size_t> byType(256, 0);
        for (const auto t : grid.types) ++byType[t];
        std::size_t width = 1;
        for (int t = 0; t < 256; ++t) {
            if (byType[t]) width = std::max(width, withCommas(byType[t]).size());
        }
        for (int t = 0; t < 256; ++t) {
            if (!byType[t]) continue;
            out += pad("", kLabel) + padLeft(withCommas(byType[t]), width) + "  " + cellTypeName(t) + " (" +
                   std::to_string(t) + ")\n";
        }
    }
    if (grid.pointCount() > 0) {
        Range r[3];
        for (std::size_t i = 0; i < grid.pointCount(); ++i) {
            for (int k = 0; k < 3; ++k) r[k].add(grid.points[3 * i + static_cast<std::size_t>(k)]);
        }
        static const char* kAxis[] = {"x", "y", "z"};
        for (int k = 0; k < 3; ++k) {
            out += pad(k == 0 ? "bounds" : "", kLabel) + kAxis[k] + "  " + r[k].text() + (k == 0 ? "   (all points)" : "") + "\n";
        }
    }
    describeArrays(out, "point data", grid.pointData, grid.activePointScalars);
    describeArrays(out, "cell data", grid.cellData, grid.activeCellScalars);
    if (!grid.activePointScalars.empty() || !grid.activeCellScalars.empty()) {
        out += pad("", kLabel) + "(* the file's active scalars)\n";
    }
    describeSideSets(out, grid.sideSets);

    // What the conversion to tetrahedra would do.
    try {
        const TetMesh mesh = detail::buildTetMeshImpl(grid, nullptr);
        const MeshReport& r = mesh.report;
        out += pad("tetrahedra", kLabel) + withCommas(r.tetsOut) + " after splitting and validation\n";
        const std::pair<const char*, std::size_t> rows[] = {
            {"cells skipped (unsupported types)", r.skippedCells},
            {"degenerate tetrahedra dropped", r.degenerateDropped},
            {"inverted tetrahedra re-oriented", r.invertedFixed},
            {"cell-centre points added", r.addedPoints},
        };
        std::size_t width = 1;
        for (const auto& row : rows) width = std::max(width, withCommas(row.second).size());
        for (const auto& row : rows) out += pad("", kLabel) + padLeft(withCommas(row.second), width) + "  " + row.first + "\n";
        if (!mesh.tets.empty()) {
            static const char* kAxis[] = {"x", "y", "z"};
            for (int k = 0; k < 3; ++k) {
                out += pad(k == 0 ? "mesh bounds" : "", kLabel) + kAxis[k] + "  " + num(mesh.bounds.lo[k]) + " .. " +
                       num(mesh.bounds.hi[k]) + (k == 0 ? "   (points used by tetrahedra)" : "") + "\n";
            }
            // What `surfaces` would draw (docs/scene-format.md).
            const auto [boundary, walls] = countBoundaryFaces(mesh);
            const std::size_t w = std::max(withCommas(boundary).size(), withCommas(walls).size());
            out += pad("surfaces", kLabel) + padLeft(withCommas(boundary), w) + "  boundary faces (faces of one tetrahedron)\n";
            out += pad("", kLabel) + padLeft(withCommas(walls), w) + "  walls (boundary faces not in a plane of the bounds)\n";
        }
        for (const auto& w : r.warnings) out += pad("warning", kLabel) + w + "\n";
    } catch (const InputError& e) {
        out += pad("error", kLabel) + e.what() + "\n";
    }
    return out;
}

} // namespace ugvr
