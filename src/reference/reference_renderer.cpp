#include "ugvr/reference.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "merging/integrate.h"

namespace ugvr {
namespace {

struct Crossing {
    double tIn, tOut;
    std::array<double, 4> rgba;
};

// Per tetrahedron: outward face planes and the scalar's gradient, in double precision.
// A conservative pixel bounding box (one pixel of margin; the ray tests decide).
struct PixelBox {
    int rowLo, rowHi, colLo, colHi;
};

// The box of points given in the camera frame (perspective: the part in front of zNear, the edges cut there);
// false when nothing lies in front or the box misses the image.
bool pixelBox(const View& view, const Vec3* c, int n, double zNear, PixelBox& box) {
    const int W = view.width, H = view.height;
    const double uScale = W / (2.0 * view.tanX), uOffset = W / 2.0 - 0.5;
    const double vScale = -H / (2.0 * view.tanY), vOffset = H / 2.0 - 0.5;
    double umin = INFINITY, umax = -INFINITY, vmin = INFINITY, vmax = -INFINITY;
    bool anyFront = false;
    auto add = [&](double x, double y, double w) {
        const double u = x / w * uScale + uOffset, v = y / w * vScale + vOffset;
        umin = std::min(umin, u);
        umax = std::max(umax, u);
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
    };
    if (view.parallel) {
        for (int k = 0; k < n; ++k) {
            add(c[k].x, c[k].y, 1.0);
            anyFront = anyFront || c[k].z > 0;
        }
    } else {
        for (int k = 0; k < n; ++k)
            if (c[k].z > zNear) {
                add(c[k].x, c[k].y, c[k].z);
                anyFront = true;
            }
        for (int a = 0; a < n; ++a)
            for (int b = a + 1; b < n; ++b)
                if ((c[a].z > zNear) != (c[b].z > zNear)) {
                    const double f = (zNear - c[a].z) / (c[b].z - c[a].z);
                    add(c[a].x + f * (c[b].x - c[a].x), c[a].y + f * (c[b].y - c[a].y), zNear);
                }
    }
    if (!anyFront) return false;
    box.colLo = static_cast<int>(std::max(0.0, std::floor(std::max(umin, -2.0)) - 1));
    box.colHi = static_cast<int>(std::min(double(W - 1), std::ceil(std::min(umax, double(W) + 1)) + 1));
    box.rowLo = static_cast<int>(std::max(0.0, std::floor(std::max(vmin, -2.0)) - 1));
    box.rowHi = static_cast<int>(std::min(double(H - 1), std::ceil(std::min(vmax, double(H) + 1)) + 1));
    return box.colLo <= box.colHi && box.rowLo <= box.rowHi;
}

// A surface triangle: its corners, field values and pixel box.
struct TriangleGeometry {
    Vec3 a, b, c;
    double sa, sb, sc;
    PixelBox box;
};

std::vector<TriangleGeometry> surfaceGeometry(const SurfaceMesh& surface, const View& view, double zNear) {
    std::vector<TriangleGeometry> out;
    for (std::size_t t = 0; t < surface.triangleCount(); ++t) {
        const auto& id = surface.triangles[t];
        TriangleGeometry g;
        Vec3* corner[3] = {&g.a, &g.b, &g.c};
        double* value[3] = {&g.sa, &g.sb, &g.sc};
        Vec3 cam[3];
        for (int k = 0; k < 3; ++k) {
            *corner[k] = {surface.x[id[k]], surface.y[id[k]], surface.z[id[k]]};
            cam[k] = view.toCamera(*corner[k]);
            *value[k] = !surface.pointScalars.empty()      ? surface.pointScalars[id[k]]
                        : !surface.triangleScalars.empty() ? surface.triangleScalars[t]
                                                           : 0.0;
        }
        if (pixelBox(view, cam, 3, zNear, g.box)) out.push_back(g);
    }
    return out;
}

// The nearest surface along one ray (t in the ray's parameter), and its shaded colour.
struct SurfaceHit {
    double t = INFINITY;
    std::array<double, 3> rgb{};
};

// Moller-Trumbore: the ray parameter of the hit, or NaN; u, v the barycentric weights of b and c.
double intersect(const TriangleGeometry& g, Vec3 o, Vec3 d, double& u, double& v) {
    const Vec3 e1 = g.b - g.a, e2 = g.c - g.a;
    const Vec3 p = cross(d, e2);
    const double det = dot(e1, p);
    if (det == 0) return NAN;
    const Vec3 s = o - g.a;
    u = dot(s, p) / det;
    const Vec3 q = cross(s, e1);
    v = dot(d, q) / det;
    if (u < 0 || v < 0 || u + v > 1) return NAN;
    return dot(e2, q) / det;
}

std::array<double, 3> shadeSurface(const TriangleGeometry& g, double u, double v, Vec3 d, const TransferFunction& tf,
                                   const SurfacesSpec& shading) {
    std::array<double, 3> base = shading.color;
    if (shading.colorByField) {
        const double s = (1 - u - v) * g.sa + u * g.sb + v * g.sc;
        double tau;
        tf.evaluate(tf.pieceOf(s), s, base, tau);
        for (double& k : base) k = std::clamp(k, 0.0, 1.0);
    }
    const Vec3 n = cross(g.b - g.a, g.c - g.a);
    const double cosine = std::abs(dot(n, d)) / (length(n) * length(d));
    const double light = std::min(1.0, shading.ambient + shading.diffuse * cosine);
    return {base[0] * light, base[1] * light, base[2] * light};
}

// The pixel centre's distance in pixels, in the image plane, from the nearest edge of the triangle's projection
// (its corners projected one by one; none drawn where a corner is not in front of the eye).
double edgeDistance(const TriangleGeometry& g, const View& view, int column, int row) {
    const double pitchX = 2 * view.tanX / view.width, pitchY = 2 * view.tanY / view.height;
    double u[3], v[3];
    const Vec3 corners[3] = {g.a, g.b, g.c};
    for (int k = 0; k < 3; ++k) {
        const Vec3 c = view.toCamera(corners[k]);
        if (!view.parallel && !(c.z > 0)) return INFINITY;
        u[k] = (view.parallel ? c.x : c.x / c.z) / pitchX;
        v[k] = (view.parallel ? c.y : c.y / c.z) / pitchY;
    }
    const double pu = view.columnX[column] / pitchX, pv = view.rowY[row] / pitchY;
    double nearest = INFINITY;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        const double dx = u[j] - u[i], dy = v[j] - v[i], len = std::hypot(dx, dy);
        if (len > 0) nearest = std::min(nearest, std::abs(dx * (pv - v[i]) - dy * (pu - u[i])) / len);
    }
    return nearest;
}

struct TetGeometry {
    Vec3 normal[4];
    double offset[4];  // plane: dot(normal, x) = offset; inside where dot(normal, x) <= offset
    Vec3 v0;
    double s0;
    Vec3 grad;  // scalar = s0 + dot(grad, x - v0); zero for cell data
    PixelBox box;
};

bool makeGeometry(const TetMesh& mesh, std::size_t t, TetGeometry& g) {
    const auto& ids = mesh.tets[t];
    Vec3 v[4];
    for (int k = 0; k < 4; ++k) v[k] = {mesh.x[ids[k]], mesh.y[ids[k]], mesh.z[ids[k]]};
    // Positively oriented: the face opposite vertex k, wound so its normal points away from vertex k.
    static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
    for (int f = 0; f < 4; ++f) {
        const Vec3 a = v[kFace[f][0]], b = v[kFace[f][1]], c = v[kFace[f][2]];
        Vec3 n = cross(b - a, c - a);
        if (dot(n, v[f] - a) > 0) n = -n;  // whatever the orientation, point outward
        g.normal[f] = n;
        g.offset[f] = dot(n, a);
    }
    g.v0 = v[0];
    if (mesh.association == FieldAssociation::Cell) {
        g.s0 = mesh.scalars[t];
        g.grad = {0, 0, 0};
    } else {
        const double s[4] = {mesh.scalars[ids[0]], mesh.scalars[ids[1]], mesh.scalars[ids[2]], mesh.scalars[ids[3]]};
        const Vec3 e1 = v[1] - v[0], e2 = v[2] - v[0], e3 = v[3] - v[0];
        const double det = dot(e1, cross(e2, e3));
        if (det == 0) return false;
        // grad = (ds1 (e2 x e3) + ds2 (e3 x e1) + ds3 (e1 x e2)) / det
        g.grad = (1.0 / det) * ((s[1] - s[0]) * cross(e2, e3) + (s[2] - s[0]) * cross(e3, e1) + (s[3] - s[0]) * cross(e1, e2));
        g.s0 = s[0];
    }
    return true;
}

} // namespace

Image renderReference(const TetMesh& mesh, const TransferFunction& tf, const View& view, int threads,
                      ReferenceStats* stats, const SurfaceMesh* surfaces, const SurfacesSpec* shading) {
    const SurfacesSpec defaultShading;
    if (!shading) shading = &defaultShading;
    const int W = view.width, H = view.height;
    const std::size_t n = mesh.tetCount();
    std::vector<TetGeometry> geo(n);
    std::vector<char> valid(n, 0);

    double diag = 0;
    if (n) {
        const Bounds& b = mesh.bounds;
        diag = std::sqrt(std::pow(b.hi[0] - b.lo[0], 2) + std::pow(b.hi[1] - b.lo[1], 2) + std::pow(b.hi[2] - b.lo[2], 2));
    }
    const double zNear = 1e-9 * std::max(diag, 1e-300);
    for (std::size_t t = 0; t < n; ++t) {
        TetGeometry& g = geo[t];
        if (!makeGeometry(mesh, t, g)) continue;
        Vec3 c[4];
        for (int k = 0; k < 4; ++k) {
            const auto id = mesh.tets[t][k];
            c[k] = view.toCamera({mesh.x[id], mesh.y[id], mesh.z[id]});
        }
        valid[t] = pixelBox(view, c, 4, zNear, g.box) ? 1 : 0;
    }
    std::vector<TriangleGeometry> triangles;
    if (surfaces) triangles = surfaceGeometry(*surfaces, view, zNear);

    Image image(W, H);
    constexpr int kBand = 8;
    std::atomic<int> nextBand{0};
    std::atomic<std::uint64_t> segments{0};
    auto worker = [&] {
        std::vector<std::vector<Crossing>> lists(static_cast<std::size_t>(kBand) * W);
        std::vector<SurfaceHit> hits(static_cast<std::size_t>(kBand) * W);
        for (;;) {
            const int band = nextBand.fetch_add(1);
            const int r0 = band * kBand;
            if (r0 >= H) break;
            const int r1 = std::min(H, r0 + kBand);
            for (auto& l : lists) l.clear();
            std::fill(hits.begin(), hits.end(), SurfaceHit{});
            for (const TriangleGeometry& g : triangles) {
                if (g.box.rowHi < r0 || g.box.rowLo >= r1) continue;
                for (int r = std::max(r0, g.box.rowLo); r <= std::min(r1 - 1, g.box.rowHi); ++r)
                    for (int col = g.box.colLo; col <= g.box.colHi; ++col) {
                        Vec3 o, d;
                        view.pixelRay(col, r, o, d);
                        double u = 0, v = 0;
                        const double t = intersect(g, o, d, u, v);
                        SurfaceHit& h = hits[static_cast<std::size_t>(r - r0) * W + col];
                        if (!(t > 0 && t < h.t)) continue;
                        h = {t, shadeSurface(g, u, v, d, tf, *shading)};
                        if (shading->edges) {
                            const double k = surfaceEdgeCover(edgeDistance(g, view, col, r), shading->edgeWidth);
                            for (int i = 0; i < 3; ++i) h.rgb[i] = (1 - k) * h.rgb[i] + k * shading->edgeColor[i];
                        }
                    }
            }
            std::uint64_t local = 0;
            for (std::size_t t = 0; t < n; ++t) {
                if (!valid[t]) continue;
                const TetGeometry& g = geo[t];
                if (g.box.rowHi < r0 || g.box.rowLo >= r1) continue;
                for (int r = std::max(r0, g.box.rowLo); r <= std::min(r1 - 1, g.box.rowHi); ++r)
                    for (int col = g.box.colLo; col <= g.box.colHi; ++col) {
                        Vec3 o, d;
                        view.pixelRay(col, r, o, d);
                        double tIn = -INFINITY, tOut = INFINITY;
                        bool miss = false;
                        for (int f = 0; f < 4 && !miss; ++f) {
                            const double denom = dot(g.normal[f], d);
                            const double num = g.offset[f] - dot(g.normal[f], o);
                            if (denom < 0)
                                tIn = std::max(tIn, num / denom);
                            else if (denom > 0)
                                tOut = std::min(tOut, num / denom);
                            else if (num < 0)
                                miss = true;
                        }
                        if (miss) continue;
                        tIn = std::max(tIn, 0.0);
                        tOut = std::min(tOut, hits[static_cast<std::size_t>(r - r0) * W + col].t);  // the surface hides the rest
                        if (!(tOut > tIn)) continue;
                        const Vec3 pIn = o + tIn * d, pOut = o + tOut * d;
                        const double sIn = g.s0 + dot(g.grad, pIn - g.v0), sOut = g.s0 + dot(g.grad, pOut - g.v0);
                        const double len = (tOut - tIn) * length(d);
                        lists[static_cast<std::size_t>(r - r0) * W + col].push_back(
                            {tIn, tOut, integrateSegmentDouble(tf, sIn, sOut, len)});
                        ++local;
                    }
            }
            segments += local;
            for (int r = r0; r < r1; ++r)
                for (int col = 0; col < W; ++col) {
                    auto& l = lists[static_cast<std::size_t>(r - r0) * W + col];
                    std::sort(l.begin(), l.end(), [](const Crossing& a, const Crossing& b) { return a.tIn < b.tIn; });
                    double acc[4] = {0, 0, 0, 0};
                    for (const Crossing& c : l) {
                        const double tr = 1.0 - acc[3];
                        for (int k = 0; k < 4; ++k) acc[k] += tr * c.rgba[k];
                    }
                    const SurfaceHit& h = hits[static_cast<std::size_t>(r - r0) * W + col];
                    if (h.t < INFINITY) {
                        const double tr = 1.0 - acc[3];
                        for (int k = 0; k < 3; ++k) acc[k] += tr * h.rgb[k];
                        acc[3] = 1;
                    }
                    image.at(col, r) = {float(acc[0]), float(acc[1]), float(acc[2]), float(acc[3])};
                }
        }
    };
    const int nt = std::max(1, threads);
    std::vector<std::thread> pool;
    for (int i = 1; i < nt; ++i) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    if (stats) stats->segments = segments.load();
    return image;
}

} // namespace ugvr
