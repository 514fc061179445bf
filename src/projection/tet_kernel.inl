// The projector's kernel for one instruction set, its loop over a list of tetrahedra and its entry points
// (projectTets; the dispatch: tet_kernels.cpp). Included last by each of tet_kernel_scalar.cpp,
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
