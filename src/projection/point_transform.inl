// Points into the camera frame of one view and their pixel bounds (transformPoints, tet_projector.h), for one
// instruction set: included by point_transform_scalar.cpp, point_transform_avx2.cpp and point_transform_avx512.cpp
// inside the region their target header opened (src/isa/). Those files are compiled with -fno-trapping-math: the
// pixel bounds of a point behind the near plane are computed from a stand-in value chosen by a select, and with
// trapping math GCC keeps that arithmetic behind a branch and does not vectorise the loop. The values are the same
// IEEE operations in the same order either way. No include guard on purpose.
namespace ugvr::UGVR_ISA_NAMESPACE {

namespace {

[[gnu::always_inline]] inline double clampTo(double value, double lo, double hi) {  // std::clamp's result, by value
    const double atLeastLo = value < lo ? lo : value;
    return hi < atLeastLo ? hi : atLeastLo;
}

// ceil(u - slack) .. floor(u + slack), likewise for v, clamped to [-1, size]; the upper ends negated.
[[gnu::always_inline]] inline VertexPixelBounds pixelBounds(double u, double v, double maxCol, double maxRow) {
    VertexPixelBounds b;
    b.rowLo = static_cast<std::int32_t>(std::ceil(clampTo(v - kPixelBoxSlack, -1.0, maxRow)));
    b.negRowHi = -static_cast<std::int32_t>(std::floor(clampTo(v + kPixelBoxSlack, -1.0, maxRow)));
    b.colLo = static_cast<std::int32_t>(std::ceil(clampTo(u - kPixelBoxSlack, -1.0, maxCol)));
    b.negColHi = -static_cast<std::int32_t>(std::floor(clampTo(u + kPixelBoxSlack, -1.0, maxCol)));
    return b;
}

// The camera frame's axes and the projection's constants, as transformPoints' loops read them.
struct PointTransformConstants {
    double ex, ey, ez;
    Vec3 r, up, f;
    double uScale, uOffset, vScale, vOffset, zNear, maxCol, maxRow;
};

// The loops take their arrays as restrict parameters (not as a struct's members, where GCC would test their
// overlap at run time, for eight arrays more than it is willing to).
template <bool Parallel>
[[gnu::noinline]] void transformLoop(const double* __restrict x, const double* __restrict y,
                                     const double* __restrict z, std::size_t count, const PointTransformConstants& k,
                                     double* __restrict hx, double* __restrict hy, double* __restrict hw,
                                     double* __restrict depth, double* __restrict u, double* __restrict v,
                                     std::uint8_t* __restrict front, VertexPixelBounds* __restrict bounds) {
    const double ex = k.ex, ey = k.ey, ez = k.ez;
    const Vec3 r = k.r, up = k.up, f = k.f;
    const double uScale = k.uScale, uOffset = k.uOffset, vScale = k.vScale, vOffset = k.vOffset;
    const double zNear = k.zNear, maxCol = k.maxCol, maxRow = k.maxRow;
    for (std::size_t i = 0; i < count; ++i) {
        const double dx = x[i] - ex, dy = y[i] - ey, dz = z[i] - ez;
        const double cx = (dx * r.x + dy * r.y) + dz * r.z;
        const double cy = (dx * up.x + dy * up.y) + dz * up.z;
        const double cz = (dx * f.x + dy * f.y) + dz * f.z;
        hx[i] = cx;
        hy[i] = cy;
        depth[i] = cz;
        if constexpr (Parallel) {
            hw[i] = 1.0;
            front[i] = 1;
            const double pu = cx * uScale + uOffset, pv = cy * vScale + vOffset;
            u[i] = pu;
            v[i] = pv;
            bounds[i] = pixelBounds(pu, pv, maxCol, maxRow);
        } else {
            hw[i] = cz;
            const bool inFront = cz > zNear;
            front[i] = inFront ? 1 : 0;
            const double inv = 1.0 / cz;
            const double pu = (cx * inv) * uScale + uOffset, pv = (cy * inv) * vScale + vOffset;
            u[i] = pu;
            v[i] = pv;
            // Behind the near plane the projection is meaningless (possibly not a number): the bounds of the whole
            // plane, computed from a stand-in.
            const VertexPixelBounds b = pixelBounds(inFront ? pu : 0.0, inFront ? pv : 0.0, maxCol, maxRow);
            bounds[i] = inFront ? b : kBoundsOfAll;
        }
    }
}

} // namespace

void transformPoints(const double* x, const double* y, const double* z, std::size_t count,
                     const ProjectionSetup& setup, const PointsInView& out) {
    const View& view = *setup.view;
    const PointTransformConstants k{view.eye.x,   view.eye.y,    view.eye.z,    view.right,  view.up,
                                    view.forward, setup.uScale,  setup.uOffset, setup.vScale, setup.vOffset,
                                    setup.zNear,  double(view.width), double(view.height)};
    if (view.parallel)
        transformLoop<true>(x, y, z, count, k, out.hx, out.hy, out.hw, out.depth, out.u, out.v, out.front, out.bounds);
    else
        transformLoop<false>(x, y, z, count, k, out.hx, out.hy, out.hw, out.depth, out.u, out.v, out.front, out.bounds);
}

} // namespace ugvr::UGVR_ISA_NAMESPACE
