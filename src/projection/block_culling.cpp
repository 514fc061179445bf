#include "projection/block_culling.h"

#include <algorithm>
#include <cmath>

namespace ugvr {

namespace {

// A box's eight corners in pixel coordinates: their bounds, the largest view depth, and whether all are in
// front of the near plane (perspective; in parallel projection always).
struct BoxImage {
    double umin = INFINITY, umax = -INFINITY, vmin = INFINITY, vmax = -INFINITY, zmax = -INFINITY;
    bool allFront = true;
};

BoxImage projectBox(const Bounds& box, const ProjectionSetup& setup) {
    const View& view = *setup.view;
    BoxImage b;
    for (int corner = 0; corner < 8; ++corner) {
        const Vec3 p{corner & 1 ? box.hi[0] : box.lo[0], corner & 2 ? box.hi[1] : box.lo[1], corner & 4 ? box.hi[2] : box.lo[2]};
        const Vec3 c = view.toCamera(p);
        b.zmax = std::max(b.zmax, c.z);
        if (!view.parallel && c.z <= setup.zNear) {
            b.allFront = false;
            continue;
        }
        const double w = view.parallel ? 1.0 : c.z;
        const double u = c.x / w * setup.uScale + setup.uOffset, v = c.y / w * setup.vScale + setup.vOffset;
        b.umin = std::min(b.umin, u);
        b.umax = std::max(b.umax, u);
        b.vmin = std::min(b.vmin, v);
        b.vmax = std::max(b.vmax, v);
    }
    return b;
}

} // namespace

bool boxMayBeVisible(const Bounds& box, const ProjectionSetup& setup) {
    const View& view = *setup.view;
    const BoxImage b = projectBox(box, setup);
    if (b.zmax <= 0) return false;
    if (!b.allFront) return true;  // straddles the eye's plane: cannot bound it cheaply
    return !(b.umax < -1 || b.vmax < -1 || b.umin > view.width || b.vmin > view.height);
}

PixelWindow boxFootprint(const Bounds& box, const ProjectionSetup& setup) {
    const View& view = *setup.view;
    const BoxImage b = projectBox(box, setup);
    if (b.zmax <= 0) return {0, -1, 0, -1};
    if (!b.allFront) return {0, view.height - 1, 0, view.width - 1};
    if (b.umax < -2 || b.vmax < -2 || b.umin > view.width + 1 || b.vmin > view.height + 1) return {0, -1, 0, -1};
    auto clampTo = [](double x, int hi) { return static_cast<int>(std::clamp(x, 0.0, double(hi))); };
    return {clampTo(std::floor(b.vmin) - 2, view.height - 1), clampTo(std::ceil(b.vmax) + 2, view.height - 1),
            clampTo(std::floor(b.umin) - 2, view.width - 1), clampTo(std::ceil(b.umax) + 2, view.width - 1)};
}

float nearestRayDepth(const Bounds& box, const View& view) {
    double d = 0;
    if (view.parallel) {
        d = INFINITY;
        for (int corner = 0; corner < 8; ++corner) {
            const Vec3 p{corner & 1 ? box.hi[0] : box.lo[0], corner & 2 ? box.hi[1] : box.lo[1], corner & 4 ? box.hi[2] : box.lo[2]};
            d = std::min(d, view.toCamera(p).z);
        }
    } else {
        const double e[3] = {view.eye.x, view.eye.y, view.eye.z};
        double s = 0;
        for (int a = 0; a < 3; ++a) {
            const double gap = std::max({box.lo[a] - e[a], 0.0, e[a] - box.hi[a]});
            s += gap * gap;
        }
        d = std::sqrt(s);
    }
    return static_cast<float>(std::max(0.0, d * (1 - kDepthBoundMargin)));
}

float farthestRayDepth(const Bounds& box, const View& view) {
    double d = -INFINITY;
    for (int corner = 0; corner < 8; ++corner) {
        const Vec3 p{corner & 1 ? box.hi[0] : box.lo[0], corner & 2 ? box.hi[1] : box.lo[1], corner & 4 ? box.hi[2] : box.lo[2]};
        d = std::max(d, view.parallel ? view.toCamera(p).z : length(p - view.eye));
    }
    return static_cast<float>(d + std::abs(d) * kDepthBoundMargin);
}

bool visibilityOrderPays(double cellAreaShare, const PixelWindow& footprint) {
    if (footprint.row0 > footprint.row1 || footprint.col0 > footprint.col1) return false;
    const double pixels = double(footprint.row1 - footprint.row0 + 1) * double(footprint.col1 - footprint.col0 + 1);
    return pixels * cellAreaShare > kVisibilityOrderThreshold;
}

double blockCellAreaShare(const CellBlock& block) {
    const double dx = block.bounds.hi[0] - block.bounds.lo[0], dy = block.bounds.hi[1] - block.bounds.lo[1],
                 dz = block.bounds.hi[2] - block.bounds.lo[2];
    const double boxArea = 2 * (dx * dy + dy * dz + dz * dx);
    const std::size_t tets = block.tetCount();
    if (tets == 0 || !(boxArea > 0)) return 0;
    // A mean over evenly spaced tetrahedra (every tets / kSamples-th: fewer than 2 x kSamples): cheap for any
    // block, and the measure needs no more precision than this.
    constexpr std::size_t kSamples = 512;
    const std::size_t stride = std::max<std::size_t>(1, tets / kSamples);
    double area = 0;  // twice the sampled tetrahedra's surface
    std::size_t sampled = 0;
    for (std::size_t t = 0; t < tets; t += stride, ++sampled) {
        std::uint32_t v[4];
        for (int k = 0; k < 4; ++k)
            v[k] = block.wideIndices() ? block.tetVertices32[4 * t + k] : block.tetVertices16[4 * t + k];
        const Vec3 p[4] = {{block.x[v[0]], block.y[v[0]], block.z[v[0]]}, {block.x[v[1]], block.y[v[1]], block.z[v[1]]},
                           {block.x[v[2]], block.y[v[2]], block.z[v[2]]}, {block.x[v[3]], block.y[v[3]], block.z[v[3]]}};
        for (int f = 0; f < 4; ++f) {
            const Vec3& a = p[(f + 1) & 3];
            const Vec3 e1 = p[(f + 2) & 3] - a, e2 = p[(f + 3) & 3] - a;
            area += length(cross(e1, e2));
        }
    }
    return area / 2 / double(sampled) / boxArea;
}

BlockCulling::BlockCulling(const Partition& partition, const TransferFunction& tf, bool skipInvisible)
    : partition_(partition), skipInvisible_(skipInvisible) {
    Bounds all{{INFINITY, INFINITY, INFINITY}, {-INFINITY, -INFINITY, -INFINITY}};
    for (const CellBlock& b : partition.blocks()) {
        for (int a = 0; a < 3; ++a) {
            all.lo[a] = std::min(all.lo[a], b.bounds.lo[a]);
            all.hi[a] = std::max(all.hi[a], b.bounds.hi[a]);
        }
        cellAreaShare_.push_back(blockCellAreaShare(b));  // the geometry's: kept when setField changes the field
    }
    update(tf);
    if (!partition.blocks().empty()) {
        const double dx = all.hi[0] - all.lo[0], dy = all.hi[1] - all.lo[1], dz = all.hi[2] - all.lo[2];
        sceneDiagonal_ = std::sqrt(dx * dx + dy * dy + dz * dz);
    }
}

void BlockCulling::update(const TransferFunction& tf) {
    maxTau_.clear();
    for (const CellBlock& b : partition_.blocks()) maxTau_.push_back(tf.maxTau(b.scalarMin, b.scalarMax));
}

bool BlockCulling::visible(int index, const ProjectionSetup& setup) const {
    const auto i = static_cast<std::size_t>(index);
    if (skipInvisible_ && maxTau_[i] <= 0) return false;
    return boxMayBeVisible(partition_.blocks()[i].bounds, setup);
}

} // namespace ugvr
