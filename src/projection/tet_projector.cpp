#include "projection/tet_projector.h"

#include <algorithm>
#include <cmath>

namespace ugvr {

ProjectionSetup makeProjectionSetup(const View& view, double sceneDiagonal) {
    ProjectionSetup s;
    updateProjectionSetup(s, view, sceneDiagonal);
    return s;
}

void updateProjectionSetup(ProjectionSetup& s, const View& view, double sceneDiagonal) {
    // The depth scale depends only on the pixel's camera-frame direction: reuse it when nothing changed.
    const bool sameTable = s.view && s.depthScaleWidth == view.width && s.depthScaleHeight == view.height &&
                           s.depthScaleTanX == view.tanX && s.depthScaleTanY == view.tanY &&
                           s.depthScaleParallel == view.parallel;
    s.view = &view;
    if (!sameTable) {
        s.depthScale.resize(static_cast<std::size_t>(view.width) * view.height);
        for (int j = 0; j < view.height; ++j)
            for (int i = 0; i < view.width; ++i)
                s.depthScale[static_cast<std::size_t>(j) * view.width + i] = static_cast<float>(view.depthScale(i, j));
        s.depthScaleWidth = view.width;
        s.depthScaleHeight = view.height;
        s.depthScaleTanX = view.tanX;
        s.depthScaleTanY = view.tanY;
        s.depthScaleParallel = view.parallel;
    }
    // Anything nearer the eye than this is treated as behind it when bounding a tetrahedron's footprint; the
    // part of the volume lost is a sliver of relative thickness 1e-9 at the eye.
    s.zNear = view.parallel ? 0.0 : 1e-9 * std::max(sceneDiagonal, 1e-300);
    s.uScale = view.width / (2.0 * view.tanX);
    s.uOffset = view.width / 2.0 - 0.5;
    s.vScale = -view.height / (2.0 * view.tanY);
    s.vOffset = view.height / 2.0 - 0.5;
}

void setClipBox(ProjectionSetup& s, const View& view, const Bounds& box) {
    s.clip = true;
    const std::size_t n = static_cast<std::size_t>(view.width) * view.height;
    s.clipIn.assign(n, 0.0);
    s.clipOut.assign(n, 0.0);
    for (int j = 0; j < view.height; ++j)
        for (int i = 0; i < view.width; ++i) {
            Vec3 o, d;
            view.pixelRay(i, j, o, d);  // d's forward component is 1: t is view depth
            double t0 = -INFINITY, t1 = INFINITY;
            for (int a = 0; a < 3; ++a) {
                if (d[a] == 0) {
                    if (o[a] < box.lo[a] || o[a] > box.hi[a]) t1 = -INFINITY;
                    continue;
                }
                double u0 = (box.lo[a] - o[a]) / d[a], u1 = (box.hi[a] - o[a]) / d[a];
                if (u0 > u1) std::swap(u0, u1);
                t0 = std::max(t0, u0);
                t1 = std::min(t1, u1);
            }
            const std::size_t p = static_cast<std::size_t>(j) * view.width + i;
            s.clipIn[p] = t0;
            s.clipOut[p] = t1 > t0 ? t1 : t0;
        }
}

void ProjectedVertices::resize(std::size_t n) {
    for (auto* a : {&hx, &hy, &hw, &depth, &u, &v}) a->resize(n);
    front.resize(n);
    bounds.resize(n);
}

PointsInView ProjectedVertices::from(std::size_t first) {
    return {hx.data() + first, hy.data() + first, hw.data() + first, depth.data() + first,
            u.data() + first,  v.data() + first,  front.data() + first, bounds.data() + first};
}

void transformPoints(const double* x, const double* y, const double* z, std::size_t count,
                     const ProjectionSetup& setup, const PointsInView& out) {
    transformPointsKernel(activeIsa())(x, y, z, count, setup, out);
}

void transformBlock(const CellBlock& block, const ProjectionSetup& setup, ProjectedVertices& out,
                    TransformPointsKernel kernel) {
    const std::size_t n = block.vertexCount();
    out.resize(n);
    (kernel ? kernel : transformPointsKernel(activeIsa()))(block.x.data(), block.y.data(), block.z.data(), n, setup,
                                                           out.from(0));
}

} // namespace ugvr
