// The mesh's boundary faces (faces of exactly one tetrahedron) as a SurfaceMesh, and the walls among them. The
// faces are matched by mesh/face_matching.h (on all cores, in scratch bounded by the mesh's size); they come in
// ascending order of their vertex triples, each triangle's vertices ascending.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mesh/face_matching.h"
#include "mesh/mesh_internal.h"
#include "ugvr/surface.h"

namespace ugvr {
namespace {

// Whether all three vertices lie in one of the six planes of the bounding box (docs/scene-format.md: within
// 1e-6 of the box's largest extent).
bool inBoxPlane(const Bounds& b, const std::vector<double>* const coord[3], const std::array<std::int32_t, 3>& v) {
    const double extent = std::max({b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]});
    const double tol = 1e-6 * extent;
    for (int axis = 0; axis < 3; ++axis)
        for (const double plane : {b.lo[axis], b.hi[axis]}) {
            bool all = true;
            for (const std::int32_t id : v) all = all && std::abs((*coord[axis])[id] - plane) <= tol;
            if (all) return true;
        }
    return false;
}

} // namespace

void detail::keepUsedPoints(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z,
                            const std::vector<double>* scalars, std::vector<std::uint32_t>& scratch, SurfaceMesh& out,
                            std::vector<std::uint32_t>* kept) {
    constexpr std::uint32_t kUnused = ~0u;
    std::fill(scratch.begin(), scratch.end(), kUnused);
    for (const auto& t : out.triangles)
        for (const std::int32_t v : t) scratch[static_cast<std::size_t>(v)] = 0;
    std::uint32_t next = 0;
    for (std::size_t p = 0; p < scratch.size(); ++p) {
        if (scratch[p] == kUnused) continue;
        scratch[p] = next++;
        if (kept) kept->push_back(static_cast<std::uint32_t>(p));
        out.x.push_back(x[p]);
        out.y.push_back(y[p]);
        out.z.push_back(z[p]);
        if (scalars) out.pointScalars.push_back((*scalars)[p]);
    }
    for (auto& t : out.triangles)
        for (std::int32_t& v : t) v = static_cast<std::int32_t>(scratch[static_cast<std::size_t>(v)]);
}


SurfaceMesh extractBoundary(const TetMesh& mesh, BoundaryFaces which, BoundaryFieldSource& source) {
    SurfaceMesh out;
    out.origin = which == BoundaryFaces::Walls ? "walls" : "boundary";
    out.fieldName = mesh.fieldName;
    const bool cellData = mesh.association == FieldAssociation::Cell;
    const std::vector<double>* const coord[3] = {&mesh.x, &mesh.y, &mesh.z};
    source = {};
    {
        const std::vector<detail::MatchedFace> faces = detail::matchBoundaryFaces(mesh);
        out.triangles.reserve(faces.size());
        source.tets.reserve(faces.size());
        for (const detail::MatchedFace& f : faces) {
            if (which == BoundaryFaces::Walls && inBoxPlane(mesh.bounds, coord, f.v)) continue;
            out.triangles.push_back(f.v);
            source.tets.push_back(static_cast<std::uint32_t>(f.tet));
            if (cellData) out.triangleScalars.push_back(mesh.scalars[f.tet]);
        }
    }
    std::vector<std::uint32_t> scratch(mesh.pointCount());  // for the renumbering: one entry a point
    detail::keepUsedPoints(mesh.x, mesh.y, mesh.z, cellData ? nullptr : &mesh.scalars, scratch, out, &source.points);
    return out;
}

SurfaceMesh extractBoundary(const TetMesh& mesh, BoundaryFaces which) {
    BoundaryFieldSource source;
    return extractBoundary(mesh, which, source);
}

void refreshBoundaryField(SurfaceMesh& boundary, const BoundaryFieldSource& source, const TetMesh& mesh) {
    if (source.points.size() != boundary.pointCount() || source.tets.size() != boundary.triangleCount())
        throw std::logic_error("refreshBoundaryField: the source is not this boundary's");
    const bool cellData = mesh.association == FieldAssociation::Cell;
    const std::size_t count = cellData ? mesh.tetCount() : mesh.pointCount();
    if (mesh.scalars.size() != count) throw std::logic_error("refreshBoundaryField: the mesh's field has other counts");
    boundary.fieldName = mesh.fieldName;
    boundary.pointScalars.clear();
    boundary.triangleScalars.clear();
    std::vector<double>& out = cellData ? boundary.triangleScalars : boundary.pointScalars;
    const std::vector<std::uint32_t>& from = cellData ? source.tets : source.points;
    out.resize(from.size());
    for (std::size_t i = 0; i < from.size(); ++i) {
        if (from[i] >= count) throw std::logic_error("refreshBoundaryField: the mesh is not the boundary's");
        out[i] = mesh.scalars[from[i]];
    }
}

SurfaceMesh wallsOf(const SurfaceMesh& boundary, const Bounds& meshBounds) {
    const std::vector<double>* const coord[3] = {&boundary.x, &boundary.y, &boundary.z};
    SurfaceMesh out;
    out.origin = "walls";
    out.fieldName = boundary.fieldName;
    const bool cellData = !boundary.triangleScalars.empty();
    for (std::size_t t = 0; t < boundary.triangleCount(); ++t) {
        if (inBoxPlane(meshBounds, coord, boundary.triangles[t])) continue;
        out.triangles.push_back(boundary.triangles[t]);
        if (cellData) out.triangleScalars.push_back(boundary.triangleScalars[t]);
    }
    // The points the walls use, in the boundary's order (the mesh's), as extractBoundary numbers them.
    std::vector<std::uint32_t> scratch(boundary.pointCount());
    const bool pointData = !boundary.pointScalars.empty();
    detail::keepUsedPoints(boundary.x, boundary.y, boundary.z, pointData ? &boundary.pointScalars : nullptr, scratch, out);
    return out;
}

BoundaryCounts countBoundaryFaces(const TetMesh& mesh) {
    const SurfaceMesh boundary = extractBoundary(mesh, BoundaryFaces::All);
    const std::vector<double>* const coord[3] = {&boundary.x, &boundary.y, &boundary.z};
    BoundaryCounts counts{boundary.triangleCount(), 0};
    for (const auto& t : boundary.triangles) counts.walls += !inBoxPlane(mesh.bounds, coord, t);
    return counts;
}

} // namespace ugvr
