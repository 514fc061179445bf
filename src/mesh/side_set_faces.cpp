// The faces of a mesh's side sets as a SurfaceMesh: for each face of a side set, the faces of its cell's
// tetrahedra whose three corners are corners of that face. So a quadrilateral comes out split as the cell split
// it (cell_split.h), and the surface is made of the volume's own tetrahedron faces on the volume's own points:
// watertight with it, as walls are.
#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "io/io_common.h"
#include "mesh/mesh_internal.h"
#include "ugvr/error.h"
#include "ugvr/surface.h"

namespace ugvr {
namespace {

std::string trimmed(const std::string& s) {
    const auto a = s.find_first_not_of(" \t");
    if (a == std::string::npos) return {};
    return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

bool isInteger(const std::string& s) {
    const std::size_t start = !s.empty() && s[0] == '-' ? 1 : 0;
    return s.size() > start && s.size() < 19 && s.find_first_not_of("0123456789", start) == std::string::npos;
}

std::string listing(const std::vector<SideSet>& sets) {
    std::string out;
    for (const SideSet& s : sets) {
        out += out.empty() ? "" : ", ";
        out += (s.name.empty() ? std::string("(no name)") : "'" + s.name + "'") + " (id " + std::to_string(s.id) + ", " +
               io::withCommas(s.faces.size()) + " faces)";
    }
    return out;
}

// The side sets `selector` names: names or ids separated by commas, a name matched before an id.
std::vector<const SideSet*> chosenSets(const TetMesh& mesh, const std::string& selector) {
    const std::string what = "surfaces sideset:" + selector;
    if (mesh.sideSets.empty())
        throw InputError(what + ": the mesh has no side sets (side sets are read from Exodus II files that declare them)");
    std::vector<const SideSet*> out;
    std::size_t from = 0;
    while (from <= selector.size()) {
        const std::size_t comma = std::min(selector.find(',', from), selector.size());
        const std::string item = trimmed(selector.substr(from, comma - from));
        from = comma + 1;
        if (item.empty()) throw InputError(what + ": expected side set names or ids separated by commas; the mesh has " + listing(mesh.sideSets));
        const SideSet* found = nullptr;
        for (const SideSet& s : mesh.sideSets)
            if (!found && s.name == item) found = &s;
        for (const SideSet& s : mesh.sideSets)
            if (!found && isInteger(item) && s.id == std::stoll(item)) found = &s;
        if (!found) throw InputError(what + ": no side set named or numbered '" + item + "'; the mesh has " + listing(mesh.sideSets));
        if (std::find(out.begin(), out.end(), found) == out.end()) out.push_back(found);
    }
    return out;
}

// The tetrahedra [first, end) split from grid cell `cell` (TetMesh::tetCells runs in increasing cell order).
std::pair<std::size_t, std::size_t> tetsOfCell(const TetMesh& mesh, std::uint32_t cell) {
    if (mesh.tetCells.empty()) return cell < mesh.tetCount() ? std::pair<std::size_t, std::size_t>{cell, cell + 1} : std::pair<std::size_t, std::size_t>{0, 0};
    const auto range = std::equal_range(mesh.tetCells.begin(), mesh.tetCells.end(), cell);
    return {static_cast<std::size_t>(range.first - mesh.tetCells.begin()), static_cast<std::size_t>(range.second - mesh.tetCells.begin())};
}

// A positively oriented tetrahedron's faces, each leaving out one vertex, ordered outward.
constexpr int kOutwardFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

} // namespace

SurfaceMesh sideSetSurface(const TetMesh& mesh, const std::string& selector) {
    const std::vector<const SideSet*> sets = chosenSets(mesh, selector);
    SurfaceMesh out;
    out.origin = "sideset:" + selector;
    out.fieldName = mesh.fieldName;
    const bool cellData = mesh.association == FieldAssociation::Cell;
    std::vector<std::array<std::int32_t, 3>> seen;  // each triangle once (a face listed twice, or in two sets)
    for (const SideSet* set : sets) {
        for (const SideSet::Face& face : set->faces) {
            const auto corners = face.corners;
            auto onFace = [&](std::int32_t v) { return std::find(corners.begin(), corners.end(), v) != corners.end(); };
            const auto [first, end] = tetsOfCell(mesh, face.cell);
            for (std::size_t t = first; t < end; ++t) {
                const auto& tet = mesh.tets[t];
                for (const auto& f : kOutwardFace) {
                    const std::array<std::int32_t, 3> tri{tet[f[0]], tet[f[1]], tet[f[2]]};
                    if (!onFace(tri[0]) || !onFace(tri[1]) || !onFace(tri[2])) continue;
                    out.triangles.push_back(tri);
                    if (cellData) out.triangleScalars.push_back(mesh.scalars[t]);
                    std::array<std::int32_t, 3> key = tri;
                    std::sort(key.begin(), key.end());
                    seen.push_back(key);
                }
            }
        }
    }
    // Duplicates dropped, the first of each kept.
    std::vector<std::size_t> order(seen.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return seen[a] < seen[b]; });
    std::vector<char> keep(seen.size(), 1);
    for (std::size_t i = 1; i < order.size(); ++i) keep[order[i]] = seen[order[i]] != seen[order[i - 1]];
    std::size_t n = 0;
    for (std::size_t i = 0; i < keep.size(); ++i) {
        if (!keep[i]) continue;
        out.triangles[n] = out.triangles[i];
        if (cellData) out.triangleScalars[n] = out.triangleScalars[i];
        ++n;
    }
    out.triangles.resize(n);
    if (cellData) out.triangleScalars.resize(n);
    std::vector<std::uint32_t> scratch(mesh.pointCount());
    detail::keepUsedPoints(mesh.x, mesh.y, mesh.z, cellData ? nullptr : &mesh.scalars, scratch, out);
    return out;
}

} // namespace ugvr
