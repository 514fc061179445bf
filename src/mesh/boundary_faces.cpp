// The mesh's boundary faces (faces of exactly one tetrahedron) as a SurfaceMesh, and the walls among them.
//
// Faces are grouped by their smallest vertex id (a counting sort, linear in the faces) and, within a group, by
// the other two: a face seen twice is interior. On a mesh of tens of millions of faces this needs no hash table
// and no global sort.
#include <algorithm>
#include <cmath>

#include "ugvr/surface.h"

namespace ugvr {
namespace {

struct FaceRef {
    std::int32_t mid, high;  // the face's other two vertex ids, ascending
    std::uint32_t tetFace;   // 4 x tetrahedron + local face
};

// Tetrahedron faces opposite each vertex; any winding (shading is two-sided).
constexpr int kFace[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};

std::array<std::int32_t, 3> sortedFace(const std::array<std::int32_t, 4>& tet, int f) {
    std::array<std::int32_t, 3> v{tet[kFace[f][0]], tet[kFace[f][1]], tet[kFace[f][2]]};
    std::sort(v.begin(), v.end());
    return v;
}

// Whether all three vertices lie in one of the six planes of the bounding box (docs/scene-format.md: within
// 1e-6 of the box's largest extent).
bool inBoxPlane(const TetMesh& mesh, const std::array<std::int32_t, 3>& v) {
    const Bounds& b = mesh.bounds;
    const double extent = std::max({b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]});
    const double tol = 1e-6 * extent;
    const std::vector<double>* coord[3] = {&mesh.x, &mesh.y, &mesh.z};
    for (int axis = 0; axis < 3; ++axis)
        for (const double plane : {b.lo[axis], b.hi[axis]}) {
            bool all = true;
            for (const std::int32_t id : v) all = all && std::abs((*coord[axis])[id] - plane) <= tol;
            if (all) return true;
        }
    return false;
}

} // namespace

SurfaceMesh extractBoundary(const TetMesh& mesh, BoundaryFaces which) {
    const std::size_t points = mesh.pointCount();
    // Counting sort of the 4 n faces by their smallest vertex.
    std::vector<std::uint32_t> start(points + 1, 0);
    for (const auto& tet : mesh.tets)
        for (int f = 0; f < 4; ++f) ++start[sortedFace(tet, f)[0] + 1];
    for (std::size_t p = 0; p < points; ++p) start[p + 1] += start[p];
    std::vector<FaceRef> faces(start[points]);
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t t = 0; t < mesh.tetCount(); ++t)
        for (int f = 0; f < 4; ++f) {
            const auto v = sortedFace(mesh.tets[t], f);
            faces[fill[v[0]]++] = {v[1], v[2], static_cast<std::uint32_t>(4 * t + f)};
        }

    SurfaceMesh out;
    out.origin = which == BoundaryFaces::Walls ? "walls" : "boundary";
    out.fieldName = mesh.fieldName;
    out.x = mesh.x;
    out.y = mesh.y;
    out.z = mesh.z;
    const bool cellData = mesh.association == FieldAssociation::Cell;
    if (!cellData) out.pointScalars = mesh.scalars;
    auto byOtherTwo = [](const FaceRef& a, const FaceRef& b) {
        return a.mid != b.mid ? a.mid < b.mid : a.high != b.high ? a.high < b.high : a.tetFace < b.tetFace;
    };
    for (std::size_t p = 0; p < points; ++p) {
        FaceRef* const first = faces.data() + start[p];
        FaceRef* const last = faces.data() + start[p + 1];
        std::sort(first, last, byOtherTwo);
        for (FaceRef* g = first; g != last;) {
            FaceRef* h = g + 1;
            while (h != last && h->mid == g->mid && h->high == g->high) ++h;
            if (h - g == 1) {
                const std::array<std::int32_t, 3> v{static_cast<std::int32_t>(p), g->mid, g->high};
                if (which == BoundaryFaces::All || !inBoxPlane(mesh, v)) {
                    out.triangles.push_back(v);
                    if (cellData) out.triangleScalars.push_back(mesh.scalars[g->tetFace / 4]);
                }
            }
            g = h;
        }
    }
    return out;
}

} // namespace ugvr
