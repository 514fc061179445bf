#include "test_meshes.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <unordered_map>

#include "merging/integrate.h"
#include "ugvr/partition.h"

namespace ugvr::test {

void finalizeMesh(TetMesh& mesh) {
    for (auto& t : mesh.tets) {
        const double ax = mesh.x[t[1]] - mesh.x[t[0]], ay = mesh.y[t[1]] - mesh.y[t[0]], az = mesh.z[t[1]] - mesh.z[t[0]];
        const double bx = mesh.x[t[2]] - mesh.x[t[0]], by = mesh.y[t[2]] - mesh.y[t[0]], bz = mesh.z[t[2]] - mesh.z[t[0]];
        const double cx = mesh.x[t[3]] - mesh.x[t[0]], cy = mesh.y[t[3]] - mesh.y[t[0]], cz = mesh.z[t[3]] - mesh.z[t[0]];
        const double det = ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
        if (det < 0) {
            std::swap(t[2], t[3]);
            ++mesh.report.invertedFixed;
        }
    }
    Bounds b{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    for (const auto& t : mesh.tets)
        for (auto v : t) {
            const double p[3] = {mesh.x[v], mesh.y[v], mesh.z[v]};
            for (int a = 0; a < 3; ++a) {
                b.lo[a] = std::min(b.lo[a], p[a]);
                b.hi[a] = std::max(b.hi[a], p[a]);
            }
        }
    mesh.bounds = b;
    if (!mesh.scalars.empty()) {
        auto [mn, mx] = std::minmax_element(mesh.scalars.begin(), mesh.scalars.end());
        mesh.scalarMin = *mn;
        mesh.scalarMax = *mx;
    }
    mesh.report.tetsOut = mesh.tets.size();
}

TetMesh refineTets(const TetMesh& mesh) {
    TetMesh out;
    out.x = mesh.x;
    out.y = mesh.y;
    out.z = mesh.z;
    out.association = mesh.association;
    out.fieldName = mesh.fieldName;
    const bool point = mesh.association == FieldAssociation::Point;
    if (point) out.scalars = mesh.scalars;
    std::unordered_map<std::uint64_t, std::int32_t> midpoint;
    midpoint.reserve(mesh.tets.size() * 2);
    auto mid = [&](std::int32_t a, std::int32_t b) {
        if (a > b) std::swap(a, b);
        const std::uint64_t key = std::uint64_t(std::uint32_t(a)) << 32 | std::uint32_t(b);
        const auto [it, added] = midpoint.try_emplace(key, static_cast<std::int32_t>(out.x.size()));
        if (added) {
            out.x.push_back(0.5 * (mesh.x[a] + mesh.x[b]));
            out.y.push_back(0.5 * (mesh.y[a] + mesh.y[b]));
            out.z.push_back(0.5 * (mesh.z[a] + mesh.z[b]));
            if (point) out.scalars.push_back(0.5 * (mesh.scalars[a] + mesh.scalars[b]));
        }
        return it->second;
    };
    // Local vertices 0-3 the corners, 4-9 the midpoints of edges 01 02 03 12 13 23 (refine_tets.py's numbering).
    static constexpr int kCorner[4][4] = {{0, 4, 5, 6}, {4, 1, 7, 8}, {5, 7, 2, 9}, {6, 8, 9, 3}};
    static constexpr int kDiagonal[3][2] = {{4, 9}, {5, 8}, {6, 7}};
    static constexpr int kOcta[3][4][4] = {{{4, 9, 5, 7}, {4, 9, 7, 8}, {4, 9, 8, 6}, {4, 9, 6, 5}},
                                           {{5, 8, 4, 7}, {5, 8, 7, 9}, {5, 8, 9, 6}, {5, 8, 6, 4}},
                                           {{6, 7, 4, 5}, {6, 7, 5, 9}, {6, 7, 9, 8}, {6, 7, 8, 4}}};
    out.tets.reserve(8 * mesh.tets.size());
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
        const auto& c = mesh.tets[t];
        const std::int32_t v[10] = {c[0], c[1], c[2], c[3], mid(c[0], c[1]), mid(c[0], c[2]), mid(c[0], c[3]),
                                    mid(c[1], c[2]), mid(c[1], c[3]), mid(c[2], c[3])};
        auto length2 = [&](int i, int j) {
            const double dx = out.x[v[i]] - out.x[v[j]], dy = out.y[v[i]] - out.y[v[j]], dz = out.z[v[i]] - out.z[v[j]];
            return dx * dx + dy * dy + dz * dz;
        };
        int best = 0;
        for (int d = 1; d < 3; ++d)
            if (length2(kDiagonal[d][0], kDiagonal[d][1]) < length2(kDiagonal[best][0], kDiagonal[best][1])) best = d;
        for (const auto& k : kCorner) out.tets.push_back({v[k[0]], v[k[1]], v[k[2]], v[k[3]]});
        for (const auto& k : kOcta[best]) out.tets.push_back({v[k[0]], v[k[1]], v[k[2]], v[k[3]]});
        if (!point)
            for (int i = 0; i < 8; ++i) out.scalars.push_back(mesh.scalars[t]);
    }
    finalizeMesh(out);
    out.report.invertedFixed = 0;
    return out;
}

TetMesh boxGridMesh(const BoxGridSpec& spec, const std::function<double(double, double, double)>& field) {
    TetMesh mesh;
    const int px = spec.nx + 1, py = spec.ny + 1, pz = spec.nz + 1;
    const std::size_t np = static_cast<std::size_t>(px) * py * pz;
    std::mt19937 rng(spec.seed);
    std::uniform_real_distribution<double> jit(-1.0, 1.0);
    std::vector<std::int32_t> number(np);
    std::iota(number.begin(), number.end(), 0);
    if (spec.shuffle) std::shuffle(number.begin(), number.end(), rng);
    mesh.x.resize(np);
    mesh.y.resize(np);
    mesh.z.resize(np);
    const double h[3] = {(spec.hi[0] - spec.lo[0]) / spec.nx, (spec.hi[1] - spec.lo[1]) / spec.ny,
                         (spec.hi[2] - spec.lo[2]) / spec.nz};
    auto index = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * py + j) * px + i; };
    for (int k = 0; k < pz; ++k)
        for (int j = 0; j < py; ++j)
            for (int i = 0; i < px; ++i) {
                double p[3] = {spec.lo[0] + i * h[0], spec.lo[1] + j * h[1], spec.lo[2] + k * h[2]};
                const bool boundary[3] = {i == 0 || i == spec.nx, j == 0 || j == spec.ny, k == 0 || k == spec.nz};
                if (spec.jitter > 0)
                    for (int a = 0; a < 3; ++a)
                        if (!boundary[a]) p[a] += spec.jitter * h[a] * jit(rng);
                const std::size_t id = number[index(i, j, k)];
                mesh.x[id] = p[0];
                mesh.y[id] = p[1];
                mesh.z[id] = p[2];
            }
    // Kuhn split: the six paths from corner 0 to corner 7 along the axes.
    static constexpr int kPerm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    static constexpr bool kOdd[6] = {false, true, true, false, false, true};
    auto det = [&](const std::array<std::int32_t, 4>& t) {
        const double a[3] = {mesh.x[t[1]] - mesh.x[t[0]], mesh.y[t[1]] - mesh.y[t[0]], mesh.z[t[1]] - mesh.z[t[0]]};
        const double b[3] = {mesh.x[t[2]] - mesh.x[t[0]], mesh.y[t[2]] - mesh.y[t[0]], mesh.z[t[2]] - mesh.z[t[0]]};
        const double c[3] = {mesh.x[t[3]] - mesh.x[t[0]], mesh.y[t[3]] - mesh.y[t[0]], mesh.z[t[3]] - mesh.z[t[0]]};
        return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
    };
    for (int k = 0; k < spec.nz; ++k)
        for (int j = 0; j < spec.ny; ++j)
            for (int i = 0; i < spec.nx; ++i) {
                if (spec.omitCell && spec.omitCell(i, j, k)) continue;
                for (int pi = 0; pi < 6; ++pi) {
                    const auto& perm = kPerm[pi];
                    int c[3] = {i, j, k};
                    std::array<std::int32_t, 4> tet;
                    tet[0] = number[index(c[0], c[1], c[2])];
                    for (int s = 0; s < 3; ++s) {
                        ++c[perm[s]];
                        tet[s + 1] = number[index(c[0], c[1], c[2])];
                    }
                    if (kOdd[pi]) std::swap(tet[2], tet[3]);
                    // The jitter must keep the mesh a valid (unfolded) tetrahedralization.
                    if (!(det(tet) > 0)) throw std::runtime_error("boxGridMesh: jitter too large, a tetrahedron inverted");
                    if (spec.shuffle) std::shuffle(tet.begin(), tet.end(), rng);
                    mesh.tets.push_back(tet);
                }
            }
    mesh.association = FieldAssociation::Point;
    mesh.scalars.resize(np);
    for (std::size_t v = 0; v < np; ++v) mesh.scalars[v] = field(mesh.x[v], mesh.y[v], mesh.z[v]);
    mesh.fieldName.assign(1, 'f');  // not = "f": GCC 12 warns falsely (-Wrestrict, its bug 105329)
    finalizeMesh(mesh);
    return mesh;
}

namespace {
bool slab(const AnalyticBox& b, const Vec3& o, const Vec3& d, double& t0, double& t1) {
    t0 = -INFINITY;
    t1 = INFINITY;
    for (int a = 0; a < 3; ++a) {
        const double oa = o[a], da = d[a];
        if (da == 0) {
            if (oa < b.lo[a] || oa > b.hi[a]) return false;
            continue;
        }
        double u0 = (b.lo[a] - oa) / da, u1 = (b.hi[a] - oa) / da;
        if (u0 > u1) std::swap(u0, u1);
        t0 = std::max(t0, u0);
        t1 = std::min(t1, u1);
    }
    t0 = std::max(t0, 0.0);
    return t1 > t0;
}
} // namespace

Image analyticBoxesImage(const std::vector<AnalyticBox>& boxes, const LinearField& field, const TransferFunction& tf,
                         const View& view, const std::vector<AnalyticBox>& holes) {
    Image img(view.width, view.height);
    for (int j = 0; j < view.height; ++j)
        for (int i = 0; i < view.width; ++i) {
            Vec3 o, d;
            view.pixelRay(i, j, o, d);
            std::vector<std::pair<double, std::array<double, 4>>> parts;
            for (const auto& b : boxes) {
                double t0, t1;
                if (!slab(b, o, d, t0, t1)) continue;
                std::vector<std::pair<double, double>> pieces{{t0, t1}};
                for (const auto& h : holes) {
                    double h0, h1;
                    if (!slab(h, o, d, h0, h1)) continue;
                    std::vector<std::pair<double, double>> cut;
                    for (auto [a, c] : pieces) {
                        if (h1 <= a || h0 >= c) {
                            cut.push_back({a, c});
                            continue;
                        }
                        if (h0 > a) cut.push_back({a, h0});
                        if (h1 < c) cut.push_back({h1, c});
                    }
                    pieces = cut;
                }
                for (auto [a, c] : pieces) {
                    const Vec3 p0 = o + a * d, p1 = o + c * d;
                    parts.push_back({a, integrateSegmentDouble(tf, field(p0.x, p0.y, p0.z), field(p1.x, p1.y, p1.z),
                                                               (c - a) * length(d))});
                }
            }
            std::sort(parts.begin(), parts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
            double acc[4] = {0, 0, 0, 0};
            for (const auto& p : parts) {
                const double t = 1 - acc[3];
                for (int c = 0; c < 4; ++c) acc[c] += t * p.second[c];
            }
            img.at(i, j) = {float(acc[0]), float(acc[1]), float(acc[2]), float(acc[3])};
        }
    return img;
}

namespace {

// One piece of a ray inside the solid; whether each end lies on a surface, and on which box's face.
struct SolidPiece {
    double a, c;
    const AnalyticBox* aFace;  // nullptr: not a surface
    const AnalyticBox* cFace;
};

// The axis of the face of `b` that point p lies on.
int faceAxis(const AnalyticBox& b, const Vec3& p) {
    int best = 0;
    double bestDistance = INFINITY;
    for (int a = 0; a < 3; ++a) {
        const double dist = std::min(std::abs(p[a] - b.lo[a]), std::abs(p[a] - b.hi[a]));
        if (dist < bestDistance) {
            bestDistance = dist;
            best = a;
        }
    }
    return best;
}

} // namespace

Image analyticBoxSurfacesImage(const AnalyticBox& box, const std::vector<AnalyticBox>& holes, const LinearField& field,
                               const TransferFunction& tf, const View& view, const SurfacesSpec& shading, bool boundary) {
    Image img(view.width, view.height);
    for (int j = 0; j < view.height; ++j)
        for (int i = 0; i < view.width; ++i) {
            Vec3 o, d;
            view.pixelRay(i, j, o, d);
            double t0, t1;
            std::vector<SolidPiece> pieces;
            if (slab(box, o, d, t0, t1)) {
                const AnalyticBox* outer = boundary ? &box : nullptr;
                pieces.push_back({t0, t1, t0 > 0 ? outer : nullptr, outer});
            }
            for (const auto& h : holes) {
                double h0, h1;
                if (!slab(h, o, d, h0, h1)) continue;
                std::vector<SolidPiece> cut;
                for (const SolidPiece& q : pieces) {
                    if (h1 <= q.a || h0 >= q.c) {
                        cut.push_back(q);
                        continue;
                    }
                    if (h0 > q.a) cut.push_back({q.a, h0, q.aFace, &h});
                    if (h1 < q.c) cut.push_back({h1, q.c, &h, q.cFace});
                }
                pieces = cut;
            }
            // The first surface along the ray.
            double tHit = INFINITY;
            const AnalyticBox* hitBox = nullptr;
            for (const SolidPiece& q : pieces) {
                if (q.aFace && q.a > 0 && q.a < tHit) {
                    tHit = q.a;
                    hitBox = q.aFace;
                }
                if (q.cFace && q.c < tHit) {
                    tHit = q.c;
                    hitBox = q.cFace;
                }
            }
            std::sort(pieces.begin(), pieces.end(), [](const SolidPiece& x, const SolidPiece& y) { return x.a < y.a; });
            double acc[4] = {0, 0, 0, 0};
            for (const SolidPiece& q : pieces) {
                const double a = q.a, c = std::min(q.c, tHit);
                if (!(c > a)) continue;
                const Vec3 p0 = o + a * d, p1 = o + c * d;
                const auto rgba = integrateSegmentDouble(tf, field(p0.x, p0.y, p0.z), field(p1.x, p1.y, p1.z), (c - a) * length(d));
                const double t = 1 - acc[3];
                for (int k = 0; k < 4; ++k) acc[k] += t * rgba[k];
            }
            if (hitBox) {
                const Vec3 p = o + tHit * d;
                std::array<double, 3> base = shading.color;
                if (shading.colorByField) {
                    const double s = field(p.x, p.y, p.z);
                    double tau;
                    tf.evaluate(tf.pieceOf(s), s, base, tau);
                }
                const double cosine = std::abs(d[faceAxis(*hitBox, p)]) / length(d);
                const double light = std::min(1.0, shading.ambient + shading.diffuse * cosine);
                const double t = 1 - acc[3];
                for (int k = 0; k < 3; ++k) acc[k] += t * base[k] * light;
                acc[3] = 1;
            }
            img.at(i, j) = {float(acc[0]), float(acc[1]), float(acc[2]), float(acc[3])};
        }
    return img;
}

bool rayGrazesBox(const std::vector<AnalyticBox>& boxes, const View& view, int i, int j, double margin) {
    Vec3 o, d;
    view.pixelRay(i, j, o, d);
    for (const auto& b : boxes) {
        // Grazing: the ray passes within `margin` of the box surface's edges: grow and shrink the box and
        // see whether the number of faces crossed changes.
        AnalyticBox grown = b, shrunk = b;
        for (int a = 0; a < 3; ++a) {
            grown.lo[a] -= margin;
            grown.hi[a] += margin;
            shrunk.lo[a] += margin;
            shrunk.hi[a] -= margin;
        }
        double t0, t1, u0, u1;
        const bool hitGrown = slab(grown, o, d, t0, t1);
        const bool hitShrunk = slab(shrunk, o, d, u0, u1);
        if (hitGrown != hitShrunk) return true;
    }
    return false;
}

TransferFunctionSpec rampTransferFunction(double s0, double s1, double alpha0, double alpha1, double unitDistance) {
    TransferFunctionSpec tf;
    tf.color = {{s0, {0.1, 0.2, 0.9}}, {s1, {0.95, 0.6, 0.1}}};
    tf.opacity = {{s0, alpha0}, {s1, alpha1}};
    tf.unitDistance = unitDistance;
    return tf;
}

Image renderPipeline(const TetMesh& mesh, const TransferFunction& tf, const View& view, const RenderOptions& options,
                     int kdLevels, FrameStats* stats) {
    const Partition partition = buildPartition(mesh, kdLevels);
    Renderer renderer(partition, tf, options);
    return renderer.renderFrame(view, stats);
}

CameraSpec lookAt(Vec3 eye, Vec3 focal, Vec3 up, double viewAngleDeg, double parallelScale) {
    CameraSpec c;
    c.position = eye;
    c.focalPoint = focal;
    c.viewUp = up;
    c.viewAngleDeg = viewAngleDeg;
    c.parallel = parallelScale > 0;
    c.parallelScale = parallelScale > 0 ? parallelScale : 1;
    return c;
}

} // namespace ugvr::test
