#include "projection/surface_raster.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "ugvr/error.h"

namespace ugvr {

using detail::Edge;
using detail::makeEdge;

SurfaceRaster::SurfaceRaster(const SurfaceMesh& mesh, const SurfacesSpec& shading, const TransferFunction& tf,
                             std::size_t chunk)
    : mesh_(mesh), shading_(shading), tf_(tf), chunk_(std::max<std::size_t>(1, chunk)) {
    if (shading_.colorByField && !mesh_.hasField())
        throw InputError(mesh_.origin + ": surfaces.color \"field\": the surface has no field to colour by");
    candidates_.resize((mesh_.triangleCount() + chunk_ - 1) / chunk_);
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

void SurfaceRaster::beginFrame(const ProjectionSetup& setup, SurfaceImage& out) {
    const View& view = *setup.view;
    const std::size_t pixels = static_cast<std::size_t>(view.width) * view.height;
    if (out.width != view.width || out.height != view.height || hits_.size() != pixels) {
        out.width = view.width;
        out.height = view.height;
        out.depth.assign(pixels, std::numeric_limits<float>::infinity());
        out.color.assign(pixels, Rgba{});
        hits_.assign(pixels, Hit{-1, 0});
        previous_ = SurfaceRows{};
    } else {  // only the last frame's hits need clearing (renderRows)
        previous_.row0 = out.row0, previous_.row1 = out.row1, previous_.col0 = out.col0, previous_.col1 = out.col1;
    }
    out.row0 = 1, out.row1 = 0, out.col0 = 1, out.col1 = 0;
    points_.resize(mesh_.pointCount());
}

// The tetrahedra's vertex transform, so that a wall's points have the bits of the same points of the blocks.
void SurfaceRaster::transformChunk(const ProjectionSetup& setup, std::size_t k) {
    const std::size_t first = k * chunk_, end = std::min(mesh_.pointCount(), first + chunk_);
    transformPoints(mesh_.x.data() + first, mesh_.y.data() + first, mesh_.z.data() + first, end - first, setup,
                    points_.from(first));
}

void SurfaceRaster::collectChunk(const ProjectionSetup& setup, std::size_t k) {
    const View& view = *setup.view;
    std::vector<Candidate>& list = candidates_[k];
    list.clear();
    const std::size_t end = std::min(sorted_.size(), (k + 1) * chunk_);
    const VertexPixelBounds* bounds = points_.bounds.data();
    const std::uint8_t* front = points_.front.data();
    const double* depth = points_.depth.data();
    for (std::size_t t = k * chunk_; t < end; ++t) {
        // Pixel bounds: the projected vertices' box (most triangles of a distant view cover no pixel centre: the
        // common path), the whole image for a triangle through the eye's plane (a point behind it has the bounds
        // of everything; the edge tests decide). The rows first, and out where they hold no pixel centre
        // (boxOfVertices' order).
        const auto& id = sorted_[t];
        const VertexPixelBounds &a = bounds[id[0]], &b = bounds[id[1]], &d = bounds[id[2]];
        const std::int32_t r0 = std::max(0, std::min(std::min(a.rowLo, b.rowLo), d.rowLo));
        const std::int32_t r1 = std::min(view.height - 1, -std::min(std::min(a.negRowHi, b.negRowHi), d.negRowHi));
        if (r0 > r1) continue;
        const Candidate c{static_cast<std::int32_t>(t), std::max(0, std::min(std::min(a.colLo, b.colLo), d.colLo)),
                          std::min(view.width - 1, -std::min(std::min(a.negColHi, b.negColHi), d.negColHi)), r0, r1};
        if (c.c0 > c.c1) continue;
        if (front[id[0]] + front[id[1]] + front[id[2]] == 0) continue;  // wholly behind the eye
        if (view.parallel && std::max({depth[id[0]], depth[id[1]], depth[id[2]]}) <= 0) continue;
        list.push_back(c);
    }
}

SurfaceRows SurfaceRaster::renderRows(const ProjectionSetup& setup, SurfaceImage& out, int row0, int row1) {
    const View& view = *setup.view;
    for (int row = std::max(row0, previous_.row0); row <= std::min(row1, previous_.row1); ++row)
        for (int col = previous_.col0; col <= previous_.col1; ++col) {
            const std::size_t p = static_cast<std::size_t>(row) * view.width + col;
            out.depth[p] = std::numeric_limits<float>::infinity();
            out.color[p] = Rgba{};
            hits_[p] = Hit{-1, 0};
        }
    SurfaceRows found;
    found.row0 = view.height, found.row1 = -1, found.col0 = view.width, found.col1 = -1;
    for (const auto& list : candidates_)
        for (const Candidate& c : list)
            if (c.r0 <= row1 && c.r1 >= row0) rasterizeTriangle(c, row0, row1, setup, out, found);
    for (int row = found.row0; row <= found.row1; ++row)
        for (int col = found.col0; col <= found.col1; ++col) {
            const std::size_t p = static_cast<std::size_t>(row) * view.width + col;
            if (hits_[p].triangle < 0) continue;
            out.color[p] = shade(p, col, row, view);
            ++found.pixelsHit;
        }
    return found;
}

void SurfaceRaster::endFrame(SurfaceImage& out, const SurfaceRows* rows, std::size_t count) {
    out.pixelsHit = out.fragments = 0;
    out.row0 = out.height, out.row1 = -1, out.col0 = out.width, out.col1 = -1;
    for (std::size_t k = 0; k < count; ++k) {
        const SurfaceRows& r = rows[k];
        out.pixelsHit += r.pixelsHit;
        out.fragments += r.fragments;
        if (r.row0 > r.row1) continue;
        out.row0 = std::min(out.row0, r.row0), out.row1 = std::max(out.row1, r.row1);
        out.col0 = std::min(out.col0, r.col0), out.col1 = std::max(out.col1, r.col1);
    }
}

void SurfaceRaster::render(const ProjectionSetup& setup, SurfaceImage& out) {
    beginFrame(setup, out);
    for (std::size_t k = 0; k < pointChunks(); ++k) transformChunk(setup, k);
    for (std::size_t k = 0; k < triangleChunks(); ++k) collectChunk(setup, k);
    const SurfaceRows rows = renderRows(setup, out, 0, setup.view->height - 1);
    endFrame(out, &rows, 1);
}

void SurfaceRaster::rasterizeTriangle(const Candidate& box, int row0, int row1, const ProjectionSetup& setup,
                                      SurfaceImage& out, SurfaceRows& found) {
    const View& view = *setup.view;
    const std::size_t t = static_cast<std::size_t>(box.triangle);
    const auto& id = sorted_[t];
    const int r0 = std::max(box.r0, row0), r1 = std::min(box.r1, row1), c0 = box.c0, c1 = box.c1;
    const int a = id[0], b = id[1], c = id[2];
    // Edges ab, bc, ac of the face, as a tetrahedron's face a < b < c has them.
    const double *hx = points_.hx.data(), *hy = points_.hy.data(), *hw = points_.hw.data();
    const Edge eAB = makeEdge(hx[a], hy[a], hw[a], hx[b], hy[b], hw[b]);
    const Edge eBC = makeEdge(hx[b], hy[b], hw[b], hx[c], hy[c], hw[c]);
    const Edge eAC = makeEdge(hx[a], hy[a], hw[a], hx[c], hy[c], hw[c]);
    const bool pointField = !mesh_.pointScalars.empty();
    const double sa = pointField ? mesh_.pointScalars[a] : 0, sb = pointField ? mesh_.pointScalars[b] : 0,
                 sc = pointField ? mesh_.pointScalars[c] : 0;
    const double za = points_.depth[a], zb = points_.depth[b], zc = points_.depth[c];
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
            ++found.fragments;
            const std::size_t p = static_cast<std::size_t>(row) * view.width + col;
            const double scale = view.parallel ? 1.0 : double(setup.depthScale[p]);
            const float d = static_cast<float>(tHit * scale);
            if (!(d < out.depth[p])) continue;
            out.depth[p] = d;
            const double s = pointField ? ((ebc * sa - eac * sb) + eab * sc) * inv
                             : mesh_.triangleScalars.empty() ? 0.0 : mesh_.triangleScalars[t];
            hits_[p] = Hit{static_cast<std::int32_t>(t), static_cast<float>(s)};
            found.row0 = std::min(found.row0, row), found.row1 = std::max(found.row1, row);
            found.col0 = std::min(found.col0, col), found.col1 = std::max(found.col1, col);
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
    std::array<double, 3> rgb{base[0] * light, base[1] * light, base[2] * light};
    if (shading_.edges) {
        const double k = surfaceEdgeCover(edgeDistance(static_cast<std::size_t>(h.triangle), column, row, view), shading_.edgeWidth);
        for (int i = 0; i < 3; ++i) rgb[i] = (1 - k) * rgb[i] + k * shading_.edgeColor[i];
    }
    return {static_cast<float>(rgb[0]), static_cast<float>(rgb[1]), static_cast<float>(rgb[2]), 1.0f};
}

// Each edge's homogeneous edge function is a linear function of the image-plane point (X, Y), zero on the
// edge's projection: its value over its gradient in pixel units is the distance in pixels. Inside the triangle
// the nearest of the three lines is the nearest edge. A triangle with a corner behind the eye draws none.
double SurfaceRaster::edgeDistance(std::size_t t, int column, int row, const View& view) const {
    const auto& id = sorted_[t];
    const int a = id[0], b = id[1], c = id[2];
    if (!points_.front[a] || !points_.front[b] || !points_.front[c]) return INFINITY;
    const double *hx = points_.hx.data(), *hy = points_.hy.data(), *hw = points_.hw.data();
    const double pitchX = 2 * view.tanX / view.width, pitchY = 2 * view.tanY / view.height;
    const double X = view.columnX[column], Y = view.rowY[row];
    double nearest = INFINITY;
    for (const auto [p, q] : {std::pair{a, b}, std::pair{b, c}, std::pair{a, c}}) {
        const Edge e = makeEdge(hx[p], hy[p], hw[p], hx[q], hy[q], hw[q]);
        const double gradient = std::hypot(e.wx * pitchX, e.wy * pitchY);
        if (gradient > 0) nearest = std::min(nearest, std::abs(e.wx * X + e.wy * Y + e.wz) / gradient);
    }
    return nearest;
}

void compositeOverSurfaces(Image& image, const SurfaceImage& surfaces) {
    for (int row = surfaces.row0; row <= surfaces.row1; ++row)
        for (int col = surfaces.col0; col <= surfaces.col1; ++col) {
            const Rgba& s = surfaces.color[static_cast<std::size_t>(row) * surfaces.width + col];
            if (s.a > 0) image.at(col, row) = over(image.at(col, row), s);
        }
}

} // namespace ugvr
