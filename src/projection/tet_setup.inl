// What every instruction set's projector kernel shares, without vectors: the call's inputs, a tetrahedron's setup
// before its pixel tests (its vertices, the culling, its pixel box, the early-termination test), the columns a row
// of it may cover, and the general path's tail of a segment (cell data, the eye, the clip box, the depth scale).
// Included first by each tet_kernel_*.cpp inside its instruction set's region (src/isa/), so that it lands in
// ugvr::scalar, ugvr::avx2 or ugvr::avx512 and inlines into that set's pixel loops. No include guard on purpose.
//
// Every step is always_inline: the kernel is one function after inlining, as the cursor must stay in a register
// across the pixel loops, and the loops keep their register allocation.
namespace ugvr::UGVR_ISA_NAMESPACE {

using namespace ugvr::detail;

// What every tetrahedron of one call reads. The transformed vertices and the depth scales through local pointers:
// the sink's stores might alias the vectors' own fields.
struct ProjectionInputs {
    const CellBlock& block;
    const ProjectionSetup& setup;
    int width, height;
    int colMin, colMax, rowMin, rowMax;  // the projector's window, clamped to the image
    const double* colX;                  // the pixel centres' X and Y (View::columnX, rowY)
    const double* rowY;
    bool parallel, cellData, clip;       // each false unless the kernel is the General one
    const float* pointScalar;
    const float* depthScale;
    const double *hx, *hy, *hw, *depth, *u, *v;
    const std::uint8_t* front;
    const VertexPixelBounds* bounds;
    VertexPixelBounds window;  // the window's bounds as a vertex's: rowMin, -rowMax, colMin, -colMax
};

template <bool General>
[[gnu::always_inline]] inline ProjectionInputs projectionInputs(const PixelWindow& window, const CellBlock& block,
                                                                const ProjectedVertices& vertices,
                                                                const ProjectionSetup& setup) {
    const View& view = *setup.view;
    return {.block = block,
            .setup = setup,
            .width = view.width,
            .height = view.height,
            .colMin = std::max(0, window.col0),
            .colMax = std::min(view.width - 1, window.col1),
            .rowMin = std::max(0, window.row0),
            .rowMax = std::min(view.height - 1, window.row1),
            .colX = view.columnX.data(),
            .rowY = view.rowY.data(),
            .parallel = General && view.parallel,
            .cellData = General && !block.cellScalar.empty(),
            .clip = General && setup.clip,
            .pointScalar = block.pointScalar.data(),
            .depthScale = setup.depthScale.data(),
            .hx = vertices.hx.data(),
            .hy = vertices.hy.data(),
            .hw = vertices.hw.data(),
            .depth = vertices.depth.data(),
            .u = vertices.u.data(),
            .v = vertices.v.data(),
            .front = vertices.front.data(),
            .bounds = vertices.bounds.data(),
            .window = {std::max(0, window.row0), -std::min(view.height - 1, window.row1), std::max(0, window.col0),
                       -std::min(view.width - 1, window.col1)}};
}

// A tetrahedron whose pixel box holds pixel centres to test (setUpTet).
struct TetSetup {
    std::size_t t;         // its index in the block
    std::uint32_t vi[4];   // its vertices, in the block's (ascending) order
    int inFront;           // how many of them lie in front of the eye
    int c0, c1, r0, r1;    // its pixel box
    // Wholly in front of the eye (perspective), a ray's entry and exit depths are >= 0: on the face it crosses, the
    // three edge functions' terms all have the sign of their sum, so the depth is a non-negative combination of the
    // face's positive vertex depths (NaN only where all three are 0, which the depth test drops too). The tests for
    // the eye then only matter where a vertex lies behind it (or in the General kernel).
    bool eyeChecks;
    // Each row's covered columns lie between where the row crosses the projected vertices' convex hull: worth
    // computing for a tetrahedron wholly in front of the eye whose box is not tiny (the edge tests stay the judge).
    bool spans;
    double vz[4], vs[4];   // the vertices' view depths and scalars
};

// The pixel box of a tetrahedron wholly in front of the eye: most tetrahedra hold no pixel centre, so this test is
// the common path. The rounding to pixel indices is done per vertex (transformBlock): ceil and floor commute with
// min and max. With the upper bounds negated, the box is a lane-wise minimum of the four vertices' records and a
// maximum with the window's: one 4-lane integer vector in the vector sets. False where the box is empty.
#if UGVR_ISA_AVX2
[[gnu::always_inline]] inline __m128i boundsVector(const VertexPixelBounds& b) {
    return _mm_load_si128(reinterpret_cast<const __m128i*>(&b));
}
#endif
[[gnu::always_inline]] inline bool boxOfVertices(const ProjectionInputs& in, const std::uint32_t vi[4], TetSetup& tet) {
#if UGVR_ISA_AVX2
    const VertexPixelBounds* b = in.bounds;
    const __m128i box = _mm_max_epi32(_mm_min_epi32(_mm_min_epi32(boundsVector(b[vi[0]]), boundsVector(b[vi[1]])),
                                                    _mm_min_epi32(boundsVector(b[vi[2]]), boundsVector(b[vi[3]]))),
                                      boundsVector(in.window));
    // (r0, -r1, c0, -c1): empty where r0 - r1 > 0 or c0 - c1 > 0
    const __m128i width = _mm_add_epi32(box, _mm_shuffle_epi32(box, _MM_SHUFFLE(2, 3, 0, 1)));
    if ((_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(width, _mm_setzero_si128()))) & 0b0101) != 0) return false;
    tet.r0 = _mm_cvtsi128_si32(box);
    tet.r1 = -_mm_extract_epi32(box, 1);
    tet.c0 = _mm_extract_epi32(box, 2);
    tet.c1 = -_mm_extract_epi32(box, 3);
    return true;
#else
    const VertexPixelBounds &a = in.bounds[vi[0]], &b = in.bounds[vi[1]], &c = in.bounds[vi[2]], &d = in.bounds[vi[3]];
    const VertexPixelBounds& w = in.window;
    tet.r0 = std::max(w.rowLo, std::min(std::min(a.rowLo, b.rowLo), std::min(c.rowLo, d.rowLo)));
    tet.r1 = -std::max(w.negRowHi, std::min(std::min(a.negRowHi, b.negRowHi), std::min(c.negRowHi, d.negRowHi)));
    if (tet.r0 > tet.r1) return false;
    tet.c0 = std::max(w.colLo, std::min(std::min(a.colLo, b.colLo), std::min(c.colLo, d.colLo)));
    tet.c1 = -std::max(w.negColHi, std::min(std::min(a.negColHi, b.negColHi), std::min(c.negColHi, d.negColHi)));
    return tet.c0 <= tet.c1;
#endif
}

// The pixel box of a tetrahedron that straddles the near plane (perspective only): the box of the part in front of
// it, the vertices in front and the points where edges cross the plane. False where the box is empty.
[[gnu::always_inline]] inline bool boxOfFrontPart(const ProjectionInputs& in, const std::uint32_t vi[4], TetSetup& tet) {
    const ProjectionSetup& setup = in.setup;
    double umin = INFINITY, umax = -INFINITY, vmin = INFINITY, vmax = -INFINITY;
    auto addPoint = [&](double x, double y, double w) {
        const double u = x / w * setup.uScale + setup.uOffset, v = y / w * setup.vScale + setup.vOffset;
        umin = std::min(umin, u);
        umax = std::max(umax, u);
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
    };
    for (int k = 0; k < 4; ++k)
        if (in.front[vi[k]]) addPoint(in.hx[vi[k]], in.hy[vi[k]], in.hw[vi[k]]);
    for (int e = 0; e < 6; ++e) {
        const std::uint32_t a = vi[kEdgeA[e]], b = vi[kEdgeB[e]];
        if (in.front[a] == in.front[b]) continue;
        const double f = (setup.zNear - in.hw[a]) / (in.hw[b] - in.hw[a]);
        addPoint(in.hx[a] + f * (in.hx[b] - in.hx[a]), in.hy[a] + f * (in.hy[b] - in.hy[a]), setup.zNear);
    }
    tet.c0 = std::max(in.colMin, static_cast<int>(std::ceil(std::max(umin - kPixelBoxSlack, -1.0))));
    tet.c1 = std::min(in.colMax, static_cast<int>(std::floor(std::min(umax + kPixelBoxSlack, double(in.width)))));
    if (tet.c0 > tet.c1) return false;
    tet.r0 = std::max(in.rowMin, static_cast<int>(std::ceil(std::max(vmin - kPixelBoxSlack, -1.0))));
    tet.r1 = std::min(in.rowMax, static_cast<int>(std::floor(std::min(vmax + kPixelBoxSlack, double(in.height)))));
    return tet.r0 <= tet.r1;
}

// Early ray termination (a sink that can tell): the tetrahedron is hidden where every pixel of its box is already
// opaque in front of it. A segment's depth is view depth times the pixel's ray length per unit view depth, so the
// nearest vertex's view depth times the smallest such factor over the box (at the box's point nearest the image
// centre) bounds them from below (less kDepthBoundMargin). A sink's OcclusionHint learns here whether the
// tetrahedron can reach an opaque depth: its box meets the window where pixels can be opaque and, wholly in front
// of the eye, it does not lie wholly before the window's nearest opaque depth, nor, while only surfaces are
// opaque, before every surface over its box. Then the surfaces' depths (OcclusionTiles) decide whether it is
// hidden, without a call to the sink.
[[gnu::always_inline]] inline bool hiddenBehindOpaque(const ProjectionInputs& in, const TetSetup& tet, const SinkRef& sink) {
    const std::uint32_t* vi = tet.vi;
    OcclusionHint* hint = sink.occlusionHint();
    if (hint) {
        const PixelWindow& w = hint->occludable;
        bool meets = tet.r0 <= w.row1 && tet.r1 >= w.row0 && tet.c0 <= w.col1 && tet.c1 >= w.col0;
        if (meets && tet.inFront == 4 && hint->nearestOpaque > 0) {
            const double zmax = std::max(std::max(in.depth[vi[0]], in.depth[vi[1]]), std::max(in.depth[vi[2]], in.depth[vi[3]]));
            const double zfar = zmax * hint->farScale;
            meets = !(zfar < hint->nearestOpaque);
            // Only surfaces opaque: their depths over the box (its first pixel inline, alone for a box of one).
            if (meets && hint->tiles) {
                const int r0 = std::max(tet.r0, w.row0), c0 = std::max(tet.c0, w.col0);
                const int r1 = std::min(tet.r1, w.row1), c1 = std::min(tet.c1, w.col1);
                meets = !(zfar < hint->tiles->depthAt(r0, c0)) ||
                        ((r0 != r1 || c0 != c1) && hint->tiles->anyAtOrBefore(r0, r1, c0, c1, zfar));
            }
        }
        hint->tetMeets = meets;
        hint->bufferMeets |= meets;
        if (!meets || !(tet.r0 >= w.row0 && tet.r1 <= w.row1 && tet.c0 >= w.col0 && tet.c1 <= w.col1)) return false;
    }
    if (tet.inFront != 4 || (!hint && !sink.mayHide())) return false;  // (a box inside the hint's window: it may)
    const double zmin = std::min(std::min(in.depth[vi[0]], in.depth[vi[1]]), std::min(in.depth[vi[2]], in.depth[vi[3]]));
    double scale = 1;
    if (!in.parallel) {
        const double* colX = in.colX;
        const double* rowY = in.rowY;
        const double x = std::clamp(0.0, std::min(colX[tet.c0], colX[tet.c1]), std::max(colX[tet.c0], colX[tet.c1]));
        const double y = std::clamp(0.0, std::min(rowY[tet.r0], rowY[tet.r1]), std::max(rowY[tet.r0], rowY[tet.r1]));
        scale = std::sqrt(1 + x * x + y * y);
    }
    const float bound = static_cast<float>(std::max(0.0, zmin * scale * (1 - kDepthBoundMargin)));
    if (hint) {
        if (bound < hint->nearestOpaque) return false;
        if (hint->tiles) {
            if (hint->tiles->depthAt(tet.r0, tet.c0) <= bound &&
                ((tet.r0 == tet.r1 && tet.c0 == tet.c1) || hint->tiles->hide(tet.r0, tet.r1, tet.c0, tet.c1, bound)))
                return true;  // (a box of one pixel: that pixel decides)
            if (hint->nearestOpaque > 0) return false;  // only the surfaces are opaque, and they leave a pixel open
        }
    }
    return sink.hidden(tet.r0, tet.r1, tet.c0, tet.c1, bound);
}

// Tetrahedron t's setup: false (counted) where it has no pixel to test: wholly behind the eye or the image plane,
// its box empty, or hidden.
template <bool General, class Index>
[[gnu::always_inline]] inline bool setUpTet(const ProjectionInputs& in, const Index* tetVertices, std::size_t t,
                                            const SinkRef& sink, ProjectorCounters& tally, TetSetup& tet) {
    const Index* tv = tetVertices + 4 * t;
    const std::uint32_t vi[4] = {tv[0], tv[1], tv[2], tv[3]};
    const std::uint8_t* front = in.front;
    const int inFront = front[vi[0]] + front[vi[1]] + front[vi[2]] + front[vi[3]];
    if (inFront == 0) return false;  // wholly behind the eye
    if (in.parallel && std::max(std::max(in.depth[vi[0]], in.depth[vi[1]]), std::max(in.depth[vi[2]], in.depth[vi[3]])) <= 0)
        return false;  // wholly behind the image plane
    if (!(inFront == 4 ? boxOfVertices(in, vi, tet) : boxOfFrontPart(in, vi, tet))) return false;
    tet.t = t;
    for (int k = 0; k < 4; ++k) tet.vi[k] = vi[k];
    tet.inFront = inFront;
    if (hiddenBehindOpaque(in, tet, sink)) {
        ++tally.tetsHidden;
        return false;
    }
    ++tally.tetsWithPixels;
    tet.eyeChecks = General || inFront != 4;
    tet.spans = inFront == 4 && (tet.c1 - tet.c0 + 1) * (tet.r1 - tet.r0 + 1) >= 16;
    for (int k = 0; k < 4; ++k) {
        tet.vz[k] = in.depth[vi[k]];
        tet.vs[k] = in.cellData ? double(in.block.cellScalar[t]) : double(in.pointScalar[vi[k]]);
    }
    return true;
}

// The columns of a row that crosses the projected vertices' hull between u = lo and u = hi, within the box: false
// where it crosses none. A little more slack than the box: the hull crossing is computed another way than the tests.
[[gnu::always_inline]] inline bool columnsBetween(const TetSetup& tet, double lo, double hi, int& cFirst, int& cLast) {
    if (!(lo <= hi)) return false;
    cFirst = std::max(tet.c0, static_cast<int>(std::ceil(lo - 1e-6)));
    cLast = std::min(tet.c1, static_cast<int>(std::floor(hi + 1e-6)));
    return true;
}

// Where the segments go: the sink's cursor, which stays in a register across the pixel loops, and the
// segment count (by how far the cursor moved).
struct SegmentOutput {
    SinkRef& sink;
    ProjectorCounters& tally;
    SegmentCursor cursor;
    RaySegment* cursorStart;

    [[gnu::always_inline]] SegmentOutput(SinkRef& s, ProjectorCounters& counters)
        : sink(s), tally(counters), cursor(s.openCursor()), cursorStart(cursor.next) {}
    // After the cursor moved on: a full buffer is handed to the sink.
    [[gnu::always_inline]] void handOnIfFull() {
        if (cursor.next == cursor.end) {
            tally.segments += static_cast<std::uint64_t>(cursor.next - cursorStart);
            cursor = sink.flushCursor(cursor.next);
            cursorStart = cursor.next;
        }
    }
    [[gnu::always_inline]] void close() {
        tally.segments += static_cast<std::uint64_t>(cursor.next - cursorStart);
        sink.closeCursor(cursor.next);
    }
};

// The general path's segment at pixel (r, c) from where the ray enters and leaves (depth tIn, tOut; scalar sIn,
// sOut): cell data's constant scalar, the part in front of the eye, the part inside the region's clip box, depths
// along the ray; written unless thinner than float resolution (then it contributes nothing).
[[gnu::always_inline]] inline void emitSegment(const ProjectionInputs& in, const TetSetup& tet, int r, int c,
                                               double tIn, double tOut, double sIn, double sOut, SegmentOutput& out) {
    if (in.cellData) sIn = sOut = tet.vs[0];  // piecewise constant: exact, not interpolated
    if (tet.eyeChecks) {
        if (!(tOut > 0)) return;  // behind the eye
        if (tIn < 0) {            // the eye (or image plane) is inside: start the segment there
            sIn = sIn + (sOut - sIn) * (-tIn / (tOut - tIn));
            tIn = 0;
        }
    }
    const std::uint32_t pixel = static_cast<std::uint32_t>(r) * static_cast<std::uint32_t>(in.width) + c;
    if (in.clip) {  // keep the part inside this region's box
        const double lo = in.setup.clipIn[pixel], hi = in.setup.clipOut[pixel];
        if (!(tOut > lo && tIn < hi)) return;
        const double t0 = tIn, t1 = tOut, s0 = sIn, s1 = sOut;
        if (t0 < lo) {
            sIn = s0 + (s1 - s0) * ((lo - t0) / (t1 - t0));
            tIn = lo;
        }
        if (t1 > hi) {
            sOut = s0 + (s1 - s0) * ((hi - t0) / (t1 - t0));
            tOut = hi;
        }
    }
    const double scale = in.parallel ? 1.0 : double(in.depthScale[pixel]);
    const float dIn = static_cast<float>(tIn * scale), dOut = static_cast<float>(tOut * scale);
    if (!(dOut > dIn)) return;
    *out.cursor.next++ = RaySegment{pixel - out.cursor.pixelBase, dIn, dOut, static_cast<float>(sIn), static_cast<float>(sOut)};
    out.handOnIfFull();
}

} // namespace ugvr::UGVR_ISA_NAMESPACE
