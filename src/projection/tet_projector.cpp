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

void TetProjector::transformBlock(const CellBlock& block, const ProjectionSetup& setup) {
    const View& view = *setup.view;
    const std::size_t n = block.vertexCount();
    hx_.resize(n);
    hy_.resize(n);
    hw_.resize(n);
    depth_.resize(n);
    u_.resize(n);
    v_.resize(n);
    front_.resize(n);
    colLo_.resize(n);
    colHi_.resize(n);
    rowLo_.resize(n);
    rowHi_.resize(n);
    const double maxCol = view.width, maxRow = view.height;
    auto toPixels = [&](std::size_t i) {
        colLo_[i] = static_cast<std::int32_t>(std::ceil(std::clamp(u_[i] - kPixelBoxSlack, -1.0, maxCol)));
        colHi_[i] = static_cast<std::int32_t>(std::floor(std::clamp(u_[i] + kPixelBoxSlack, -1.0, maxCol)));
        rowLo_[i] = static_cast<std::int32_t>(std::ceil(std::clamp(v_[i] - kPixelBoxSlack, -1.0, maxRow)));
        rowHi_[i] = static_cast<std::int32_t>(std::floor(std::clamp(v_[i] + kPixelBoxSlack, -1.0, maxRow)));
    };
    const double ex = view.eye.x, ey = view.eye.y, ez = view.eye.z;
    const Vec3 r = view.right, up = view.up, f = view.forward;
    const bool parallel = view.parallel;
    for (std::size_t i = 0; i < n; ++i) {
        const double dx = block.x[i] - ex, dy = block.y[i] - ey, dz = block.z[i] - ez;
        const double cx = (dx * r.x + dy * r.y) + dz * r.z;
        const double cy = (dx * up.x + dy * up.y) + dz * up.z;
        const double cz = (dx * f.x + dy * f.y) + dz * f.z;
        hx_[i] = cx;
        hy_[i] = cy;
        depth_[i] = cz;
        if (parallel) {
            hw_[i] = 1.0;
            front_[i] = 1;
            u_[i] = cx * setup.uScale + setup.uOffset;
            v_[i] = cy * setup.vScale + setup.vOffset;
            toPixels(i);
        } else {
            hw_[i] = cz;
            front_[i] = cz > setup.zNear ? 1 : 0;
            const double inv = 1.0 / cz;
            u_[i] = (cx * inv) * setup.uScale + setup.uOffset;
            v_[i] = (cy * inv) * setup.vScale + setup.vOffset;
            if (front_[i]) toPixels(i);
        }
    }
}

} // namespace ugvr
