// The volume mesh's field at a surface's points (or, for cell data, in its triangles): for surface files that carry
// no field of their own, coloured by the field (docs/scene-format.md, "surfaces").
//
// Point location through a uniform grid over the mesh's bounds, each cell listing the tetrahedra whose bounding
// boxes overlap it; a point is in the tetrahedron it lies nearest inside of, if no farther outside than a tolerance,
// so that points on the mesh's boundary (a wall, its coordinates rounded in a file) are found too.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "ugvr/error.h"
#include "ugvr/surface.h"
#include "ugvr/vec3.h"

namespace ugvr {
namespace {

class PointLocator {
public:
    explicit PointLocator(const TetMesh& mesh) : mesh_(mesh) {
        const Bounds& b = mesh.bounds;
        // On the mesh within docs/scene-format.md's tolerance for the box planes (a file's float coordinates of a
        // wall's points fall a little inside the body).
        tolerance_ = 1e-6 * std::max({b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]});
        const double target = std::max(1.0, std::cbrt(double(mesh.tetCount())));  // about one tetrahedron a cell
        for (int a = 0; a < 3; ++a) {
            lo_[a] = b.lo[a];
            const double extent = std::max(b.hi[a] - b.lo[a], 1e-300);
            cells_[a] = static_cast<int>(std::clamp(target, 1.0, 1024.0));
            scale_[a] = cells_[a] / extent;
        }
        const std::size_t n = static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2];
        start_.assign(n + 1, 0);
        forEachCellOfEachTet([&](std::size_t cell, std::uint32_t) { ++start_[cell + 1]; });
        for (std::size_t c = 0; c < n; ++c) start_[c + 1] += start_[c];
        entries_.resize(start_[n]);
        std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
        forEachCellOfEachTet([&](std::size_t cell, std::uint32_t t) { entries_[fill[cell]++] = t; });
    }

    // The tetrahedron holding p and its barycentric coordinates; false when none does (within the tolerance).
    bool locate(const Vec3& p, std::size_t& tet, std::array<double, 4>& weights) const {
        int c[3];
        for (int a = 0; a < 3; ++a) {
            const double f = (p[a] - lo_[a]) * scale_[a];
            if (!(f >= -1e-9 * cells_[a] && f <= cells_[a] * (1 + 1e-9))) return false;
            c[a] = std::clamp(static_cast<int>(f), 0, cells_[a] - 1);
        }
        const std::size_t cell = (static_cast<std::size_t>(c[2]) * cells_[1] + c[1]) * cells_[0] + c[0];
        // The tetrahedron the point is nearest to being inside of: how far outside it lies, about the most negative
        // barycentric coordinate times the tetrahedron's size.
        double best = INFINITY;
        for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) {
            std::array<double, 4> w;
            const double size = barycentric(entries_[k], p, w);
            const double outside = std::max(0.0, -std::min({w[0], w[1], w[2], w[3]})) * size;
            if (outside < best) {
                best = outside;
                tet = entries_[k];
                weights = w;
                if (outside == 0) break;
            }
        }
        return best <= tolerance_;
    }

private:

    template <class F>
    void forEachCellOfEachTet(F f) const {
        for (std::size_t t = 0; t < mesh_.tetCount(); ++t) {
            int c0[3], c1[3];
            for (int a = 0; a < 3; ++a) {
                const std::vector<double>& x = a == 0 ? mesh_.x : a == 1 ? mesh_.y : mesh_.z;
                double lo = INFINITY, hi = -INFINITY;
                for (const std::int32_t v : mesh_.tets[t]) lo = std::min(lo, x[v]), hi = std::max(hi, x[v]);
                c0[a] = std::clamp(static_cast<int>((lo - lo_[a]) * scale_[a]), 0, cells_[a] - 1);
                c1[a] = std::clamp(static_cast<int>((hi - lo_[a]) * scale_[a]), 0, cells_[a] - 1);
            }
            for (int k = c0[2]; k <= c1[2]; ++k)
                for (int j = c0[1]; j <= c1[1]; ++j)
                    for (int i = c0[0]; i <= c1[0]; ++i)
                        f((static_cast<std::size_t>(k) * cells_[1] + j) * cells_[0] + i, static_cast<std::uint32_t>(t));
        }
    }

    // p's barycentric coordinates in tetrahedron t; returns the tetrahedron's longest edge.
    double barycentric(std::size_t t, const Vec3& p, std::array<double, 4>& w) const {
        Vec3 v[4];
        for (int k = 0; k < 4; ++k) {
            const std::int32_t id = mesh_.tets[t][k];
            v[k] = {mesh_.x[id], mesh_.y[id], mesh_.z[id]};
        }
        const Vec3 e1 = v[1] - v[0], e2 = v[2] - v[0], e3 = v[3] - v[0], q = p - v[0];
        const double det = dot(e1, cross(e2, e3));
        w[1] = dot(q, cross(e2, e3)) / det;
        w[2] = dot(e1, cross(q, e3)) / det;
        w[3] = dot(e1, cross(e2, q)) / det;
        w[0] = 1 - w[1] - w[2] - w[3];
        double longest = 0;
        for (int a = 0; a < 4; ++a)
            for (int b = a + 1; b < 4; ++b) longest = std::max(longest, length(v[b] - v[a]));
        return longest;
    }

    const TetMesh& mesh_;
    double tolerance_ = 0;
    double lo_[3], scale_[3];
    int cells_[3];
    std::vector<std::uint32_t> start_, entries_;
};

[[noreturn]] void outside(const SurfaceMesh& s, const std::string& what, const Vec3& p) {
    throw InputError(s.origin + ": surfaces.color \"field\": the surface has no field \"" + s.fieldName + "\" and " + what +
                     " (" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) +
                     ") lies outside the volume mesh, whose field could colour it");
}

} // namespace

void sampleVolumeField(const TetMesh& mesh, SurfaceMesh& surface) {
    surface.fieldName = mesh.fieldName;
    surface.pointScalars.clear();
    surface.triangleScalars.clear();
    const PointLocator locator(mesh);
    std::size_t tet = 0;
    std::array<double, 4> w{};
    if (mesh.association == FieldAssociation::Cell) {  // each triangle the value of the cell holding its centroid
        for (std::size_t t = 0; t < surface.triangleCount(); ++t) {
            const auto& id = surface.triangles[t];
            const Vec3 c = (1.0 / 3) * (Vec3{surface.x[id[0]], surface.y[id[0]], surface.z[id[0]]} +
                                        Vec3{surface.x[id[1]], surface.y[id[1]], surface.z[id[1]]} +
                                        Vec3{surface.x[id[2]], surface.y[id[2]], surface.z[id[2]]});
            if (!locator.locate(c, tet, w)) outside(surface, "triangle " + std::to_string(t) + "'s centre", c);
            surface.triangleScalars.push_back(mesh.scalars[tet]);
        }
        return;
    }
    surface.pointScalars.resize(surface.pointCount());
    for (std::size_t p = 0; p < surface.pointCount(); ++p) {
        const Vec3 q{surface.x[p], surface.y[p], surface.z[p]};
        if (!locator.locate(q, tet, w)) outside(surface, "point " + std::to_string(p), q);
        double s = 0;
        for (int k = 0; k < 4; ++k) s += w[k] * mesh.scalars[mesh.tets[tet][k]];
        surface.pointScalars[p] = s;
    }
}

} // namespace ugvr
