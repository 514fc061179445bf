#include "projection/surface_raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ugvr/error.h"

namespace ugvr {

using detail::Edge;
using detail::makeEdge;

SurfaceRaster::SurfaceRaster(const SurfaceMesh& mesh, const SurfacesSpec& shading, const TransferFunction& tf)
    : mesh_(mesh), shading_(shading), tf_(tf) {
    if (shading_.colorByField && !mesh_.hasField())
        throw InputError(mesh_.origin + ": surfaces.color \"field\": the surface has no field to colour by");
    sorted_.reserve(mesh_.triangleCount());
    normals_.reserve(mesh_.triangleCount());
    for (auto tri : mesh_.triangles) {
        std::sort(tri.begin(), tri.end());
        sorted_.push_back(tri);
        const Vec3 a{mesh_.x[tri[0]], mesh_.y[tri[0]], mesh_.z[tri[0]]};
        const Vec3 b{mesh_.x[tri[1]], mesh_.y[tri[1]], mesh_.z[tri[1]]};
        const Vec3 c{mesh_.x[tri[2]], mesh_.y[tri[2]], mesh_.z[tri[2]]};
        const Vec3 n = cross(b - a, c - a);
        const double len = length(n);
        normals_.push_back(len > 0 ? (1.0 / len) * n : Vec3{0, 0, 0});
    }
}

// transformBlock's expressions, point by point (tet_kernel.inl): the same bits for the same coordinates.
void SurfaceRaster::transformPoints(const ProjectionSetup& setup) {
    const View& view = *setup.view;
    const std::size_t n = mesh_.pointCount();
    for (auto* v : {&hx_, &hy_, &hw_, &depth_}) v->resize(n);
    bounds_.resize(n);
    front_.resize(n);
    const double maxCol = view.width, maxRow = view.height;
    auto toPixels = [&](std::size_t i, double u, double v) {
        bounds_[i] = {static_cast<std::int32_t>(std::ceil(std::clamp(u - kPixelBoxSlack, -1.0, maxCol))),
                      static_cast<std::int32_t>(std::floor(std::clamp(u + kPixelBoxSlack, -1.0, maxCol))),
                      static_cast<std::int32_t>(std::ceil(std::clamp(v - kPixelBoxSlack, -1.0, maxRow))),
                      static_cast<std::int32_t>(std::floor(std::clamp(v + kPixelBoxSlack, -1.0, maxRow)))};
    };
    const double ex = view.eye.x, ey = view.eye.y, ez = view.eye.z;
    const Vec3 r = view.right, up = view.up, f = view.forward;
    for (std::size_t i = 0; i < n; ++i) {
        const double dx = mesh_.x[i] - ex, dy = mesh_.y[i] - ey, dz = mesh_.z[i] - ez;
        const double cx = (dx * r.x + dy * r.y) + dz * r.z;
        const double cy = (dx * up.x + dy * up.y) + dz * up.z;
        const double cz = (dx * f.x + dy * f.y) + dz * f.z;
        hx_[i] = cx;
        hy_[i] = cy;
        depth_[i] = cz;
        if (view.parallel) {
            hw_[i] = 1.0;
            front_[i] = 1;
            toPixels(i, cx * setup.uScale + setup.uOffset, cy * setup.vScale + setup.vOffset);
        } else {
            hw_[i] = cz;
            front_[i] = cz > setup.zNear ? 1 : 0;
            const double inv = 1.0 / cz;
            if (front_[i]) toPixels(i, (cx * inv) * setup.uScale + setup.uOffset, (cy * inv) * setup.vScale + setup.vOffset);
        }
    }
}

void SurfaceRaster::render(const ProjectionSetup& setup, SurfaceImage& out) {
    const View& view = *setup.view;
    const std::size_t pixels = static_cast<std::size_t>(view.width) * view.height;
    if (out.width != view.width || out.height != view.height || hits_.size() != pixels) {
        out.width = view.width;
        out.height = view.height;
        out.depth.assign(pixels, std::numeric_limits<float>::infinity());
        out.color.assign(pixels, Rgba{});
        hits_.assign(pixels, Hit{-1, 0});
    } else {  // only the last frame's hits need clearing
        for (int row = out.row0; row <= out.row1; ++row)
            for (int col = out.col0; col <= out.col1; ++col) {
                const std::size_t p = static_cast<std::size_t>(row) * view.width + col;
                out.depth[p] = std::numeric_limits<float>::infinity();
                out.color[p] = Rgba{};
                hits_[p] = Hit{-1, 0};
            }
    }
    out.fragments = 0;
    out.row0 = view.height, out.row1 = -1, out.col0 = view.width, out.col1 = -1;
    transformPoints(setup);
    for (std::size_t t = 0; t < sorted_.size(); ++t) rasterizeTriangle(t, setup, out);
    out.pixelsHit = 0;
    for (int row = out.row0; row <= out.row1; ++row)
        for (int col = out.col0; col <= out.col1; ++col) {
            const std::size_t p = static_cast<std::size_t>(row) * view.width + col;
            if (hits_[p].triangle < 0) continue;
            out.color[p] = shade(p, col, row, view);
            ++out.pixelsHit;
        }
}

void SurfaceRaster::rasterizeTriangle(std::size_t t, const ProjectionSetup& setup, SurfaceImage& out) {
    const View& view = *setup.view;
    const auto& id = sorted_[t];
    const int inFront = front_[id[0]] + front_[id[1]] + front_[id[2]];
    if (inFront == 0) return;  // wholly behind the eye
    if (view.parallel && std::max({depth_[id[0]], depth_[id[1]], depth_[id[2]]}) <= 0) return;
    // Pixel bounds: the projected vertices' box where all are in front, else the whole image (a triangle
    // through the eye's plane, rare; the edge tests decide).
    int c0 = 0, c1 = view.width - 1, r0 = 0, r1 = view.height - 1;
    if (inFront == 3) {
        const PixelBounds &a = bounds_[id[0]], &b = bounds_[id[1]], &c = bounds_[id[2]];
        c0 = std::max(c0, std::min({a.colLo, b.colLo, c.colLo}));
        c1 = std::min(c1, std::max({a.colHi, b.colHi, c.colHi}));
        r0 = std::max(r0, std::min({a.rowLo, b.rowLo, c.rowLo}));
        r1 = std::min(r1, std::max({a.rowHi, b.rowHi, c.rowHi}));
        if (c0 > c1 || r0 > r1) return;
    }
    const int a = id[0], b = id[1], c = id[2];
    // Edges ab, bc, ac of the face, as a tetrahedron's face a < b < c has them.
    const Edge eAB = makeEdge(hx_[a], hy_[a], hw_[a], hx_[b], hy_[b], hw_[b]);
    const Edge eBC = makeEdge(hx_[b], hy_[b], hw_[b], hx_[c], hy_[c], hw_[c]);
    const Edge eAC = makeEdge(hx_[a], hy_[a], hw_[a], hx_[c], hy_[c], hw_[c]);
    const bool pointField = !mesh_.pointScalars.empty();
    const double sa = pointField ? mesh_.pointScalars[a] : 0, sb = pointField ? mesh_.pointScalars[b] : 0,
                 sc = pointField ? mesh_.pointScalars[c] : 0;
    const double za = depth_[a], zb = depth_[b], zc = depth_[c];
    auto side = [](double e, const Edge& edge) { return e > 0 || (e == 0 && edge.tiePositive); };
    for (int row = r0; row <= r1; ++row) {
        const double Y = view.rowY[row];
        const double rowAB = (eAB.wy * Y + eAB.wz) + 0.0, rowBC = (eBC.wy * Y + eBC.wz) + 0.0,
                     rowAC = (eAC.wy * Y + eAC.wz) + 0.0;
        for (int col = c0; col <= c1; ++col) {
            const double X = view.columnX[col];
            const double eab = rowAB + eAB.wx * X, ebc = rowBC + eBC.wx * X, eac = rowAC + eAC.wx * X;
            const bool sAB = side(eab, eAB), sBC = side(ebc, eBC), sAC = side(eac, eAC);
            if (sAB != sBC || sBC == sAC) continue;  // the ray misses the face (FaceTable's test)
            const double inv = 1.0 / ((ebc - eac) + eab);
            const double tHit = ((ebc * za - eac * zb) + eab * zc) * inv;
            if (!(tHit > 0)) continue;  // behind the eye
            ++out.fragments;
            const std::size_t p = static_cast<std::size_t>(row) * view.width + col;
            const double scale = view.parallel ? 1.0 : double(setup.depthScale[p]);
            const float d = static_cast<float>(tHit * scale);
            if (!(d < out.depth[p])) continue;
            out.depth[p] = d;
            const double s = pointField ? ((ebc * sa - eac * sb) + eab * sc) * inv
                             : mesh_.triangleScalars.empty() ? 0.0 : mesh_.triangleScalars[t];
            hits_[p] = Hit{static_cast<std::int32_t>(t), static_cast<float>(s)};
            out.row0 = std::min(out.row0, row), out.row1 = std::max(out.row1, row);
            out.col0 = std::min(out.col0, col), out.col1 = std::max(out.col1, col);
        }
    }
}

// Two-sided headlight: base x min(1, ambient + diffuse |n . d|), d the pixel ray's unit direction.
Rgba SurfaceRaster::shade(std::size_t pixel, int column, int row, const View& view) const {
    const Hit& h = hits_[pixel];
    std::array<double, 3> base = shading_.color;
    if (shading_.colorByField) {
        double tau = 0;
        tf_.evaluate(tf_.pieceOf(h.scalar), h.scalar, base, tau);
        for (double& k : base) k = std::clamp(k, 0.0, 1.0);
    }
    Vec3 o, d;
    view.pixelRay(column, row, o, d);
    const double cosine = std::abs(dot(normals_[static_cast<std::size_t>(h.triangle)], normalize(d)));
    const double light = std::min(1.0, shading_.ambient + shading_.diffuse * cosine);
    return {static_cast<float>(base[0] * light), static_cast<float>(base[1] * light), static_cast<float>(base[2] * light), 1.0f};
}

void compositeOverSurfaces(Image& image, const SurfaceImage& surfaces) {
    for (int row = surfaces.row0; row <= surfaces.row1; ++row)
        for (int col = surfaces.col0; col <= surfaces.col1; ++col) {
            const Rgba& s = surfaces.color[static_cast<std::size_t>(row) * surfaces.width + col];
            if (s.a > 0) image.at(col, row) = over(image.at(col, row), s);
        }
}

} // namespace ugvr
