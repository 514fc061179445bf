// The projector's kernel for one instruction set, its loop over a list of tetrahedra and its entry points
// (projectTets, transformBlock; the dispatch: tet_kernels.cpp). Included last by each of tet_kernel_scalar.cpp,
// tet_kernel_avx2.cpp and tet_kernel_avx512.cpp, inside the region their target header opened (src/isa/), after
// tet_setup.inl (a tetrahedron's setup, the same for all) and the set's own pixel loops (pixel_loop_scalar.inl,
// pixel_loop_avx2.inl or pixel_loop_avx512.inl: each defines projectTetPixels), so that everything lands in
// namespace ugvr::scalar, ugvr::avx2 or ugvr::avx512. No include guard on purpose.
namespace ugvr::UGVR_ISA_NAMESPACE {

// General: any projection, cell data, a clip box; otherwise perspective, point data and no clip (the common case,
// whose pixel loops then test none of them). Every step below is inlined into this one function.
template <bool General, class Index>
void projectTetsWith(TetProjector& projector, const CellBlock& block, const ProjectedVertices& vertices,
                     const Index* tetVertices, const std::uint32_t* list, std::size_t count,
                     const ProjectionSetup& setup, SinkRef& sink) {
    constexpr std::size_t kPrefetchTets = 16;
    const ProjectionInputs in = projectionInputs<General>(projector.window, block, vertices, setup);
    // Counted in a local copy: through the member every increment is a load and a store the compiler must keep
    // (the sink might alias it).
    ProjectorCounters tally = projector.counters;
    SegmentOutput out(sink, tally);
    for (std::size_t i = 0; i < count; ++i) {
        ++tally.tets;
        // In a visibility order the tetrahedra's vertex indices are read in no pattern the hardware can follow.
        if (i + kPrefetchTets < count) __builtin_prefetch(tetVertices + 4 * list[i + kPrefetchTets]);
        TetSetup tet;
        if (!setUpTet<General>(in, tetVertices, list[i], sink, tally, tet)) continue;
        projectTetPixels<General>(in, tet, projector.scratch, out, tally);
    }
    out.close();
    projector.counters = tally;
}

// A block's vertices into the camera frame and their pixel bounds (transformBlock), the loop vectorised for the
// instruction set by the compiler.
void transformBlock(const CellBlock& block, const ProjectionSetup& setup, ProjectedVertices& out) {
    const View& view = *setup.view;
    const std::size_t n = block.vertexCount();
    out.hx.resize(n);
    out.hy.resize(n);
    out.hw.resize(n);
    out.depth.resize(n);
    out.u.resize(n);
    out.v.resize(n);
    out.front.resize(n);
    out.bounds.resize(n);
    const double maxCol = view.width, maxRow = view.height;
    auto toPixels = [&](std::size_t i) {
        VertexPixelBounds& b = out.bounds[i];
        b.colLo = static_cast<std::int32_t>(std::ceil(std::clamp(out.u[i] - kPixelBoxSlack, -1.0, maxCol)));
        b.negColHi = -static_cast<std::int32_t>(std::floor(std::clamp(out.u[i] + kPixelBoxSlack, -1.0, maxCol)));
        b.rowLo = static_cast<std::int32_t>(std::ceil(std::clamp(out.v[i] - kPixelBoxSlack, -1.0, maxRow)));
        b.negRowHi = -static_cast<std::int32_t>(std::floor(std::clamp(out.v[i] + kPixelBoxSlack, -1.0, maxRow)));
    };
    const double ex = view.eye.x, ey = view.eye.y, ez = view.eye.z;
    const Vec3 r = view.right, up = view.up, f = view.forward;
    const bool parallel = view.parallel;
    for (std::size_t i = 0; i < n; ++i) {
        const double dx = block.x[i] - ex, dy = block.y[i] - ey, dz = block.z[i] - ez;
        const double cx = (dx * r.x + dy * r.y) + dz * r.z;
        const double cy = (dx * up.x + dy * up.y) + dz * up.z;
        const double cz = (dx * f.x + dy * f.y) + dz * f.z;
        out.hx[i] = cx;
        out.hy[i] = cy;
        out.depth[i] = cz;
        if (parallel) {
            out.hw[i] = 1.0;
            out.front[i] = 1;
            out.u[i] = cx * setup.uScale + setup.uOffset;
            out.v[i] = cy * setup.vScale + setup.vOffset;
            toPixels(i);
        } else {
            out.hw[i] = cz;
            out.front[i] = cz > setup.zNear ? 1 : 0;
            const double inv = 1.0 / cz;
            out.u[i] = (cx * inv) * setup.uScale + setup.uOffset;
            out.v[i] = (cy * inv) * setup.vScale + setup.vOffset;
            if (out.front[i]) toPixels(i);
        }
    }
}

void projectTets(TetProjector& projector, const CellBlock& block, const ProjectedVertices& vertices,
                 const std::uint32_t* list, std::size_t count, const ProjectionSetup& setup, SinkRef& sink) {
    const bool general = setup.view->parallel || !block.cellScalar.empty() || setup.clip;
    if (block.wideIndices()) {
        const std::uint32_t* tv = block.tetVertices32.data();
        if (general)
            projectTetsWith<true>(projector, block, vertices, tv, list, count, setup, sink);
        else
            projectTetsWith<false>(projector, block, vertices, tv, list, count, setup, sink);
    } else {
        const std::uint16_t* tv = block.tetVertices16.data();
        if (general)
            projectTetsWith<true>(projector, block, vertices, tv, list, count, setup, sink);
        else
            projectTetsWith<false>(projector, block, vertices, tv, list, count, setup, sink);
    }
}

} // namespace ugvr::UGVR_ISA_NAMESPACE
