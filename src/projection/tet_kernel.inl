// The projector's kernel for one instruction set: included once by each of tet_kernel_scalar.cpp,
// tet_kernel_avx2.cpp and tet_kernel_avx512.cpp, inside the region their target header opened (src/isa/), so that
// everything here lands in namespace ugvr::scalar, ugvr::avx2 or ugvr::avx512. No include guard on purpose.
//
// Which loops run: a tetrahedron's setup (its edges, the faces' values, the hull crossings of its rows) in the
// instruction set's vectors; then, for the common case (perspective, point data, no clip, wholly in front of the
// eye), the pixel-sequence loop (AVX-512: two pixels a step; AVX2: one pixel, its four faces in a vector), and the
// row loop for the rest (and for every tetrahedron in the scalar kernel). Every kernel gives the scalar kernel's
// bits: each vector lane computes the scalar expression's operations in the same order.
#define UGVR_PROJECTOR_AVX512 UGVR_ISA_AVX512
#define UGVR_PROJECTOR_AVX2 (UGVR_ISA_AVX2 && !UGVR_ISA_AVX512)

namespace ugvr::UGVR_ISA_NAMESPACE {

using namespace ugvr::detail;

#if UGVR_PROJECTOR_AVX512 || UGVR_PROJECTOR_AVX2
// Per face (lane f), its vertices' depths and scalars in ascending order (kFaceVertex).
struct FaceValues {
    __m256d za, zb, zc, sa, sb, sc;
};
inline FaceValues faceValues(const double vz[4], const double vs[4]) {
    return {_mm256_setr_pd(vz[1], vz[0], vz[0], vz[0]), _mm256_setr_pd(vz[2], vz[2], vz[1], vz[1]),
            _mm256_setr_pd(vz[3], vz[3], vz[3], vz[2]), _mm256_setr_pd(vs[1], vs[0], vs[0], vs[0]),
            _mm256_setr_pd(vs[2], vs[2], vs[1], vs[1]), _mm256_setr_pd(vs[3], vs[3], vs[3], vs[2])};
}

// Depth and scalar where the ray enters and leaves (the code's faces), from every face's edge functions ab, bc
// and ac (lane f): the scalar kernel's hit() lane by lane, one division for the four faces. Returns (tIn, tOut,
// sIn, sOut).
inline __m256d faceEnds(__m256d eab, __m256d ebc, __m256d eac, const FaceValues& f, unsigned code) {
    const __m256d inv = _mm256_div_pd(_mm256_set1_pd(1.0), _mm256_add_pd(_mm256_sub_pd(ebc, eac), eab));
    const __m256d depth = _mm256_mul_pd(
        _mm256_add_pd(_mm256_sub_pd(_mm256_mul_pd(ebc, f.za), _mm256_mul_pd(eac, f.zb)), _mm256_mul_pd(eab, f.zc)), inv);
    const __m256d scalar = _mm256_mul_pd(
        _mm256_add_pd(_mm256_sub_pd(_mm256_mul_pd(ebc, f.sa), _mm256_mul_pd(eac, f.sb)), _mm256_mul_pd(eab, f.sc)), inv);
#if UGVR_PROJECTOR_AVX512
    return _mm256_permutex2var_pd(depth, _mm256_load_si256(reinterpret_cast<const __m256i*>(kEndLanes.twoVectors[code & 15])), scalar);
#else
    const __m256i lanes = _mm256_load_si256(reinterpret_cast<const __m256i*>(kEndLanes.oneVector[code & 15]));
    return _mm256_blend_pd(_mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(depth), lanes)),
                           _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(scalar), lanes)), 0b1100);
#endif
}
// The segment's four floats (dIn, dOut, sIn, sOut) from (tIn, tOut, sIn, sOut) and the pixel's depth scale:
// the scalar tail's arithmetic lane by lane (the scalars' product by 1 is exact), one conversion for the four.
inline __m128 segmentFloats(__m256d ends, float depthScale) {
    return _mm256_cvtpd_ps(_mm256_mul_pd(ends, _mm256_blend_pd(_mm256_set1_pd(1.0), _mm256_set1_pd(double(depthScale)), 0b0011)));
}
inline constexpr int kSequenceChunk = 16;
// Appends a row's pixels first..last to the vector kernels' pixel sequence at `at`: their columns, the row's
// offset `part` into the row parts and their pixel indices (row start `base` plus column), in whole chunks of
// kSequenceChunk: a few stores a row instead of a loop over its pixels (rows hold about seven); the next row
// overwrites what lies past `last`.
inline void appendRowPixels(int first, int last, int base, std::uint32_t part, std::int32_t* column,
                            std::uint32_t* parts, std::uint32_t* pixel, std::uint32_t at) {
    for (int x = first; x <= last; x += kSequenceChunk, at += kSequenceChunk) {
#if UGVR_PROJECTOR_AVX512
        const __m512i columns = _mm512_add_epi32(_mm512_set1_epi32(x), _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
        _mm512_storeu_si512(column + at, columns);
        _mm512_storeu_si512(parts + at, _mm512_set1_epi32(static_cast<int>(part)));
        _mm512_storeu_si512(pixel + at, _mm512_add_epi32(columns, _mm512_set1_epi32(base)));
#else
        const __m256i columns = _mm256_add_epi32(_mm256_set1_epi32(x), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
        const __m256i columns2 = _mm256_add_epi32(columns, _mm256_set1_epi32(8));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(column + at), columns);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(column + at + 8), columns2);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(parts + at), _mm256_set1_epi32(static_cast<int>(part)));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(parts + at + 8), _mm256_set1_epi32(static_cast<int>(part)));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(pixel + at), _mm256_add_epi32(columns, _mm256_set1_epi32(base)));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(pixel + at + 8), _mm256_add_epi32(columns2, _mm256_set1_epi32(base)));
#endif
    }
}
#endif

// GCC cannot see that the hull-crossing terms (spanHalf) are read only where `spans` set them; initialising them
// per tetrahedron would cost the common, small ones.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Lambdas taking or returning vectors, all inlined: GCC 12 notes the ABI they would have if they were not.
#pragma GCC diagnostic ignored "-Wpsabi"
// General: any projection, cell data, a clip box; otherwise perspective, point data and no clip (the common case,
// whose per-pixel tail then tests none of them).
template <bool General, class Index>
void projectTetsWith(TetProjector& projector, const CellBlock& block, const ProjectedVertices& vertices,
                     const Index* tetVertices, const std::uint32_t* list, std::size_t count,
                     const ProjectionSetup& setup, SinkRef& sink) {
    using namespace detail;
    const View& view = *setup.view;
    const int width = view.width;
    const int colMin = std::max(0, projector.window.col0), colMax = std::min(view.width - 1, projector.window.col1);
    const int rowMin = std::max(0, projector.window.row0), rowMax = std::min(view.height - 1, projector.window.row1);
    const double* colX = view.columnX.data();
    const double* rowY = view.rowY.data();
    const bool parallel = General && view.parallel;
    const bool cellData = General && !block.cellScalar.empty();
    const bool clip = General && setup.clip;
    const float* pointScalar = block.pointScalar.data();
    const float* depthScale = setup.depthScale.data();  // a local: the sink's stores might alias setup's vector
    constexpr double kBoxSlack = kPixelBoxSlack;
    constexpr std::size_t kPrefetchTets = 16;
    // Counted in a local copy: through the member every increment is a load and a store the compiler must keep
    // (the sink might alias it).
    ProjectorCounters tally = projector.counters;
    SegmentCursor cursor = sink.openCursor();
    RaySegment* cursorStart = cursor.next;
    // After the cursor moved on: a full buffer is handed to the sink (counted by how far the cursor moved).
    auto handOnIfFull = [&] {
        if (cursor.next == cursor.end) {
            tally.segments += static_cast<std::uint64_t>(cursor.next - cursorStart);
            cursor = sink.flushCursor(cursor.next);
            cursorStart = cursor.next;
        }
    };
    // The transformed vertices through local pointers: the sink's stores might alias the vectors' own fields.
    const double *const hx = vertices.hx.data(), *const hy = vertices.hy.data(), *const hw = vertices.hw.data();
    const double *const vdepth = vertices.depth.data(), *const pu = vertices.u.data(), *const pv = vertices.v.data();
    const std::uint8_t* const front = vertices.front.data();
    const std::int32_t *const colLo = vertices.colLo.data(), *const colHi = vertices.colHi.data();
    const std::int32_t *const rowLo = vertices.rowLo.data(), *const rowHi = vertices.rowHi.data();

    for (std::size_t i = 0; i < count; ++i) {
        const std::size_t t = list[i];
        ++tally.tets;
        // In a visibility order the tetrahedra's vertex indices are read in no pattern the hardware can follow.
        if (i + kPrefetchTets < count) __builtin_prefetch(tetVertices + 4 * list[i + kPrefetchTets]);
        const Index* tv = tetVertices + 4 * t;
        const std::uint32_t vi[4] = {tv[0], tv[1], tv[2], tv[3]};
        const int inFront = front[vi[0]] + front[vi[1]] + front[vi[2]] + front[vi[3]];
        if (inFront == 0) continue;  // wholly behind the eye
        if (parallel && std::max(std::max(vdepth[vi[0]], vdepth[vi[1]]), std::max(vdepth[vi[2]], vdepth[vi[3]])) <= 0)
            continue;  // wholly behind the image plane

        // Pixel bounding box: most tetrahedra hold no pixel centre, so this test is the common path. The
        // rounding to pixel indices is done per vertex (transformBlock): ceil and floor commute with min/max.
        int c0, c1, r0, r1;
        if (inFront == 4) {
            r0 = std::max(rowMin, std::min(std::min(rowLo[vi[0]], rowLo[vi[1]]), std::min(rowLo[vi[2]], rowLo[vi[3]])));
            r1 = std::min(rowMax, std::max(std::max(rowHi[vi[0]], rowHi[vi[1]]), std::max(rowHi[vi[2]], rowHi[vi[3]])));
            if (r0 > r1) continue;
            c0 = std::max(colMin, std::min(std::min(colLo[vi[0]], colLo[vi[1]]), std::min(colLo[vi[2]], colLo[vi[3]])));
            c1 = std::min(colMax, std::max(std::max(colHi[vi[0]], colHi[vi[1]]), std::max(colHi[vi[2]], colHi[vi[3]])));
            if (c0 > c1) continue;
        } else {
            double umin, umax, vmin, vmax;
            // Straddles the near plane (perspective only): bound the part in front of it, the vertices in front
            // and the points where edges cross the plane.
            umin = vmin = INFINITY;
            umax = vmax = -INFINITY;
            auto addPoint = [&](double x, double y, double w) {
                const double u = x / w * setup.uScale + setup.uOffset, v = y / w * setup.vScale + setup.vOffset;
                umin = std::min(umin, u);
                umax = std::max(umax, u);
                vmin = std::min(vmin, v);
                vmax = std::max(vmax, v);
            };
            for (int k = 0; k < 4; ++k)
                if (front[vi[k]]) addPoint(hx[vi[k]], hy[vi[k]], hw[vi[k]]);
            for (int e = 0; e < 6; ++e) {
                const std::uint32_t a = vi[kEdgeA[e]], b = vi[kEdgeB[e]];
                if (front[a] == front[b]) continue;
                const double f = (setup.zNear - hw[a]) / (hw[b] - hw[a]);
                addPoint(hx[a] + f * (hx[b] - hx[a]), hy[a] + f * (hy[b] - hy[a]), setup.zNear);
            }
            c0 = std::max(colMin, static_cast<int>(std::ceil(std::max(umin - kBoxSlack, -1.0))));
            c1 = std::min(colMax, static_cast<int>(std::floor(std::min(umax + kBoxSlack, double(width)))));
            if (c0 > c1) continue;
            r0 = std::max(rowMin, static_cast<int>(std::ceil(std::max(vmin - kBoxSlack, -1.0))));
            r1 = std::min(rowMax, static_cast<int>(std::floor(std::min(vmax + kBoxSlack, double(view.height)))));
            if (r0 > r1) continue;
        }
        // Early ray termination (a sink that can tell): the tetrahedron is hidden where every pixel of its box is
        // already opaque in front of it. A segment's depth is view depth times the pixel's ray length per unit
        // view depth, so the nearest vertex's view depth times the smallest such factor over the box (at the
        // box's point nearest the image centre) bounds them from below (less kDepthBoundMargin).
        {
            if (inFront == 4 && sink.mayHide()) {
                const double zmin = std::min(std::min(vdepth[vi[0]], vdepth[vi[1]]), std::min(vdepth[vi[2]], vdepth[vi[3]]));
                double scale = 1;
                if (!parallel) {
                    const double x = std::clamp(0.0, std::min(colX[c0], colX[c1]), std::max(colX[c0], colX[c1]));
                    const double y = std::clamp(0.0, std::min(rowY[r0], rowY[r1]), std::max(rowY[r0], rowY[r1]));
                    scale = std::sqrt(1 + x * x + y * y);
                }
                if (sink.hidden(r0, r1, c0, c1, static_cast<float>(std::max(0.0, zmin * scale * (1 - kDepthBoundMargin))))) {
                    ++tally.tetsHidden;
                    continue;
                }
            }
        }
        ++tally.tetsWithPixels;
        // Wholly in front of the eye (perspective), a ray's entry and exit depths are >= 0: on the face it crosses,
        // the three edge functions' terms all have the sign of their sum, so the depth is a non-negative
        // combination of the face's positive vertex depths (NaN only where all three are 0, which the depth test
        // below drops too). The tests for the eye then only matter where a vertex lies behind it.
        const bool eyeChecks = General || inFront != 4;

        double vz[4], vs[4];
        for (int k = 0; k < 4; ++k) {
            vz[k] = vdepth[vi[k]];
            vs[k] = cellData ? double(block.cellScalar[t]) : double(pointScalar[vi[k]]);
        }
#if UGVR_PROJECTOR_AVX2
        const unsigned char* faceCodes = kFaceTable.bySides[block.negative[t] ? 1 : 0];
#else
        const unsigned char* faceTable = kFaceTable.code[block.negative[t] ? 1 : 0];
#endif
        // For a tetrahedron wholly in front of the eye, each row's covered columns lie between where the row
        // crosses the projected vertices' convex hull: test only those (the edge tests stay the judge).
        const bool spans = inFront == 4 && (c1 - c0 + 1) * (r1 - r0 + 1) >= 16;
#if UGVR_PROJECTOR_AVX512
        // The six edges (lane e: vertices kEdgeA[e] < kEdgeB[e]; lanes 6 and 7 repeat edge 01 and never take
        // part), built from the four vertices by permutes: makeEdge's expressions lane by lane, the same bits.
        const __m512i edgeA = _mm512_setr_epi64(0, 0, 0, 1, 1, 2, 0, 0), edgeB = _mm512_setr_epi64(1, 2, 3, 2, 3, 3, 1, 1);
        auto lanes = [&](const double* q) {
            return _mm512_castpd256_pd512(_mm256_setr_pd(q[vi[0]], q[vi[1]], q[vi[2]], q[vi[3]]));
        };
        const __m512d hx4 = lanes(hx), hy4 = lanes(hy), hw4 = lanes(hw);
        const __m512d ax = _mm512_permutexvar_pd(edgeA, hx4), ay = _mm512_permutexvar_pd(edgeA, hy4),
                      aw = _mm512_permutexvar_pd(edgeA, hw4), bx = _mm512_permutexvar_pd(edgeB, hx4),
                      by = _mm512_permutexvar_pd(edgeB, hy4), bw = _mm512_permutexvar_pd(edgeB, hw4);
        const __m512d wxV = _mm512_sub_pd(_mm512_mul_pd(ay, bw), _mm512_mul_pd(aw, by));
        const __m512d wyV = _mm512_sub_pd(_mm512_mul_pd(aw, bx), _mm512_mul_pd(ax, bw));
        const __m512d wzV = _mm512_sub_pd(_mm512_mul_pd(ax, by), _mm512_mul_pd(ay, bx));
        const __m512d zero8 = _mm512_setzero_pd();
        const unsigned ties =
            (_mm512_cmp_pd_mask(wxV, zero8, _CMP_GT_OQ) |
             (_mm512_cmp_pd_mask(wxV, zero8, _CMP_EQ_OQ) &
              (_mm512_cmp_pd_mask(wyV, zero8, _CMP_GT_OQ) |
               (_mm512_cmp_pd_mask(wyV, zero8, _CMP_EQ_OQ) & _mm512_cmp_pd_mask(wzV, zero8, _CMP_GT_OQ))))) & 63u;
        // -1 on the tie-positive edges' lanes, 0 on the others: E's bits compared as an integer above this (as in
        // the AVX2 kernel).
        const __m512i tieBelow8 = _mm512_maskz_mov_epi64(static_cast<__mmask8>(ties), _mm512_set1_epi64(-1));
        // Per face (lane f), its vertices' depth and scalar in ascending order and its three edges (the face's
        // edges ab, bc, ac; kFaceEdge).
        const FaceValues faces = faceValues(vz, vs);
        const __m512i faceEdgeAB = _mm512_setr_epi64(3, 1, 0, 0, 0, 0, 0, 0);
        const __m512i faceEdgeBC = _mm512_setr_epi64(5, 5, 4, 3, 0, 0, 0, 0);
        const __m512i faceEdgeAC = _mm512_setr_epi64(4, 2, 2, 1, 0, 0, 0, 0);
        // The same for two pixels' edge vectors, the second's in lanes 4-7 (its edges are indices 8-13), and the
        // faces' vertex values in both halves.
        const __m512i pairEdgeAB = _mm512_setr_epi64(3, 1, 0, 0, 11, 9, 8, 8);
        const __m512i pairEdgeBC = _mm512_setr_epi64(5, 5, 4, 3, 13, 13, 12, 11);
        const __m512i pairEdgeAC = _mm512_setr_epi64(4, 2, 2, 1, 12, 10, 10, 9);
        // Row Y's part of the six edge functions (+ 0: rows never -0).
        auto rowEdges = [&](double Y) { return _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(wyV, _mm512_set1_pd(Y)), wzV), _mm512_setzero_pd()); };
        const __m512d za8 = _mm512_broadcast_f64x4(faces.za), zb8 = _mm512_broadcast_f64x4(faces.zb),
                      zc8 = _mm512_broadcast_f64x4(faces.zc), sa8 = _mm512_broadcast_f64x4(faces.sa),
                      sb8 = _mm512_broadcast_f64x4(faces.sb), sc8 = _mm512_broadcast_f64x4(faces.sc);
        // The hull crossing for the six edges at once (the scalar kernel's expressions lane by lane).
        __m512d spanLo8 = _mm512_set1_pd(INFINITY), spanHi8 = _mm512_set1_pd(-INFINITY), evLo8 = zero8, evHi8 = zero8,
                eu08 = zero8, ev08 = zero8, dudv8 = zero8;
        if (spans) {
            const __m512d u4 = lanes(pu), v4 = lanes(pv);
            const __m512d ua = _mm512_permutexvar_pd(edgeA, u4), ub = _mm512_permutexvar_pd(edgeB, u4);
            const __m512d va = _mm512_permutexvar_pd(edgeA, v4), vb = _mm512_permutexvar_pd(edgeB, v4);
            const __m512d dv = _mm512_sub_pd(vb, va);
            dudv8 = _mm512_maskz_div_pd(_mm512_cmp_pd_mask(dv, zero8, _CMP_NEQ_UQ), _mm512_sub_pd(ub, ua), dv);
            evLo8 = _mm512_min_pd(va, vb);
            evHi8 = _mm512_max_pd(va, vb);
            eu08 = ua;
            ev08 = va;
            spanLo8 = _mm512_mask_mov_pd(_mm512_sub_pd(evLo8, _mm512_set1_pd(kBoxSlack)), 0xC0, _mm512_set1_pd(INFINITY));
            spanHi8 = _mm512_mask_mov_pd(_mm512_add_pd(evHi8, _mm512_set1_pd(kBoxSlack)), 0xC0, _mm512_set1_pd(-INFINITY));
        }
#else
#if UGVR_PROJECTOR_AVX2
        // Lane f is face f (vertices a < b < c, kFaceVertex); its edges ab, bc and ac are built from their two
        // vertices in ascending order with makeEdge's expressions, lane by lane: the scalar kernel's bits. Each
        // of the six edges lies in two faces, so it is computed twice: fewer instructions than gathering it.
        const __m256d hx4 = _mm256_setr_pd(hx[vi[0]], hx[vi[1]], hx[vi[2]], hx[vi[3]]);
        const __m256d hy4 = _mm256_setr_pd(hy[vi[0]], hy[vi[1]], hy[vi[2]], hy[vi[3]]);
        const __m256d hw4 = _mm256_setr_pd(hw[vi[0]], hw[vi[1]], hw[vi[2]], hw[vi[3]]);
        // Vertex a, b and c of each face: lanes (1, 0, 0, 0), (2, 2, 1, 1) and (3, 3, 3, 2).
        auto vertexA = [](__m256d q) { return _mm256_permute4x64_pd(q, _MM_SHUFFLE(0, 0, 0, 1)); };
        auto vertexB = [](__m256d q) { return _mm256_permute4x64_pd(q, _MM_SHUFFLE(1, 1, 2, 2)); };
        auto vertexC = [](__m256d q) { return _mm256_permute4x64_pd(q, _MM_SHUFFLE(2, 3, 3, 3)); };
        const __m256d Ax = vertexA(hx4), Ay = vertexA(hy4), Aw = vertexA(hw4);
        const __m256d Bx = vertexB(hx4), By = vertexB(hy4), Bw = vertexB(hw4);
        const __m256d Cx = vertexC(hx4), Cy = vertexC(hy4), Cw = vertexC(hw4);
        struct FaceEdges {
            __m256d wx, wy, wz;
            // -1 on the lanes whose exactly-zero E counts as positive (makeEdge's tiePositive), 0 on the others:
            // E's bits compared as an integer above this.
            __m256i tieBelow;
        };
        auto faceEdges = [](__m256d ax, __m256d ay, __m256d aw, __m256d bx, __m256d by, __m256d bw) {
            FaceEdges e;
            e.wx = _mm256_sub_pd(_mm256_mul_pd(ay, bw), _mm256_mul_pd(aw, by));
            e.wy = _mm256_sub_pd(_mm256_mul_pd(aw, bx), _mm256_mul_pd(ax, bw));
            e.wz = _mm256_sub_pd(_mm256_mul_pd(ax, by), _mm256_mul_pd(ay, bx));
            const __m256d zero = _mm256_setzero_pd();
            auto gt = [&](__m256d v) { return _mm256_cmp_pd(v, zero, _CMP_GT_OQ); };
            auto eq = [&](__m256d v) { return _mm256_cmp_pd(v, zero, _CMP_EQ_OQ); };
            e.tieBelow = _mm256_castpd_si256(_mm256_or_pd(
                gt(e.wx), _mm256_and_pd(eq(e.wx), _mm256_or_pd(gt(e.wy), _mm256_and_pd(eq(e.wy), gt(e.wz))))));
            return e;
        };
        const FaceEdges edgeAB = faceEdges(Ax, Ay, Aw, Bx, By, Bw), edgeBC = faceEdges(Bx, By, Bw, Cx, Cy, Cw),
                        edgeAC = faceEdges(Ax, Ay, Aw, Cx, Cy, Cw);
        // E > 0, or E >= 0 on a tie-positive edge, as E's bits compared as a signed integer: above 0 on the other
        // lanes, above -1 on those (a double's sign and order are its bits', and E is never -0: "rows never -0").
        // One integer comparison a vector, a bit a face.
        auto side = [](__m256d e, const FaceEdges& edges) {
            return static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpgt_epi64(_mm256_castpd_si256(e), edges.tieBelow))));
        };
        // Row Y's part of each face's three edge functions (+ 0: rows never -0).
        struct RowEdges {
            __m256d ab, bc, ac;
        };
        auto rowEdges = [&](double Y) {
            const __m256d rowY4 = _mm256_set1_pd(Y), zero4 = _mm256_setzero_pd();
            return RowEdges{_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(edgeAB.wy, rowY4), edgeAB.wz), zero4),
                            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(edgeBC.wy, rowY4), edgeBC.wz), zero4),
                            _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(edgeAC.wy, rowY4), edgeAC.wz), zero4)};
        };
        const FaceValues faces = faceValues(vz, vs);
#else
        double wx[6], wy[6], wz[6];
        unsigned ties = 0;
        for (int e = 0; e < 6; ++e) {
            const std::uint32_t a = vi[kEdgeA[e]], b = vi[kEdgeB[e]];
            const Edge edge = makeEdge(hx[a], hy[a], hw[a], hx[b], hy[b], hw[b]);
            wx[e] = edge.wx;
            wy[e] = edge.wy;
            wz[e] = edge.wz;
            ties |= (edge.tiePositive ? 1u : 0u) << e;
        }
#endif
#if UGVR_PROJECTOR_AVX2
        // The hull crossing's per-edge terms (the scalar kernel's, lane by lane) in two 4-lane halves: edges 0-3
        // and 4-5, whose lanes 6 and 7 never cross a row.
        struct SpanHalf {
            __m256d lo, hi, evLo, evHi, eu0, ev0, dudv;
        };
        SpanHalf spanHalf[2];
        if (spans) {
            const __m256d u4 = _mm256_setr_pd(pu[vi[0]], pu[vi[1]], pu[vi[2]], pu[vi[3]]);
            const __m256d v4 = _mm256_setr_pd(pv[vi[0]], pv[vi[1]], pv[vi[2]], pv[vi[3]]);
            // Edge e runs from vertex kEdgeA[e] to kEdgeB[e]: (0, 0, 0, 1 | 1, 2) to (1, 2, 3, 2 | 3, 3).
            const __m256d ua[2] = {_mm256_permute4x64_pd(u4, _MM_SHUFFLE(1, 0, 0, 0)), _mm256_permute4x64_pd(u4, _MM_SHUFFLE(2, 2, 2, 1))};
            const __m256d ub[2] = {_mm256_permute4x64_pd(u4, _MM_SHUFFLE(2, 3, 2, 1)), _mm256_permute4x64_pd(u4, _MM_SHUFFLE(3, 3, 3, 3))};
            const __m256d va[2] = {_mm256_permute4x64_pd(v4, _MM_SHUFFLE(1, 0, 0, 0)), _mm256_permute4x64_pd(v4, _MM_SHUFFLE(2, 2, 2, 1))};
            const __m256d vb[2] = {_mm256_permute4x64_pd(v4, _MM_SHUFFLE(2, 3, 2, 1)), _mm256_permute4x64_pd(v4, _MM_SHUFFLE(3, 3, 3, 3))};
            const __m256d zero = _mm256_setzero_pd(), slack = _mm256_set1_pd(kBoxSlack);
            for (int h = 0; h < 2; ++h) {
                SpanHalf& half = spanHalf[h];
                const __m256d dv = _mm256_sub_pd(vb[h], va[h]);
                half.dudv = _mm256_and_pd(_mm256_div_pd(_mm256_sub_pd(ub[h], ua[h]), dv), _mm256_cmp_pd(dv, zero, _CMP_NEQ_UQ));
                half.evLo = _mm256_min_pd(va[h], vb[h]);
                half.evHi = _mm256_max_pd(va[h], vb[h]);
                half.eu0 = ua[h];
                half.ev0 = va[h];
                half.lo = _mm256_sub_pd(half.evLo, slack);
                half.hi = _mm256_add_pd(half.evHi, slack);
            }
            spanHalf[1].lo = _mm256_blend_pd(spanHalf[1].lo, _mm256_set1_pd(INFINITY), 0b1100);
            spanHalf[1].hi = _mm256_blend_pd(spanHalf[1].hi, _mm256_set1_pd(-INFINITY), 0b1100);
        }
#else
        double eu0[6], ev0[6], dudv[6], evLo[6], evHi[6];
        if (spans) {
            for (int e = 0; e < 6; ++e) {
                const std::uint32_t a = vi[kEdgeA[e]], b = vi[kEdgeB[e]];
                eu0[e] = pu[a];
                ev0[e] = pv[a];
                const double dv = pv[b] - pv[a];
                dudv[e] = dv != 0 ? (pu[b] - pu[a]) / dv : 0;
                evLo[e] = std::min(pv[a], pv[b]);
                evHi[e] = std::max(pv[a], pv[b]);
            }
        }
#endif
#endif
        // The columns of row r the tetrahedron may cover: the box's, or between where the row crosses the projected
        // vertices' hull. False where it crosses none.
        auto rowColumns = [&](int r, int& cFirst, int& cLast) {
            cFirst = c0;
            cLast = c1;
            if (spans) {
                const double rv = r;
#if UGVR_PROJECTOR_AVX512
                const __m512d rv8 = _mm512_set1_pd(rv);
                const __mmask8 crossing =
                    _mm512_cmp_pd_mask(rv8, spanLo8, _CMP_GE_OQ) & _mm512_cmp_pd_mask(rv8, spanHi8, _CMP_LE_OQ);
                const __m512d u8 = _mm512_add_pd(
                    eu08, _mm512_mul_pd(_mm512_sub_pd(_mm512_min_pd(_mm512_max_pd(rv8, evLo8), evHi8), ev08), dudv8));
                // The minimum of u and of -u over the crossing edges in one reduction: both vectors' halves side by
                // side, then within the halves (a third fewer instructions than a min and a max reduction).
                const __m512d inf8 = _mm512_set1_pd(INFINITY);
                const __m512d w = _mm512_mask_mov_pd(inf8, crossing, u8);
                const __m512d x = _mm512_mask_mov_pd(inf8, crossing, _mm512_xor_pd(u8, _mm512_set1_pd(-0.0)));
                __m512d m = _mm512_min_pd(_mm512_shuffle_f64x2(w, x, _MM_SHUFFLE(1, 0, 1, 0)), _mm512_shuffle_f64x2(w, x, _MM_SHUFFLE(3, 2, 3, 2)));
                m = _mm512_min_pd(m, _mm512_shuffle_f64x2(m, m, _MM_SHUFFLE(2, 3, 0, 1)));
                m = _mm512_min_pd(m, _mm512_permute_pd(m, 0x55));
                const double lo = _mm512_cvtsd_f64(m), hi = -_mm_cvtsd_f64(_mm512_extractf64x2_pd(m, 2));
#elif UGVR_PROJECTOR_AVX2
                // The scalar loop's u, lane by lane, and its min and max over the edges that cross the row.
                const __m256d rv4 = _mm256_set1_pd(rv);
                __m256d lo4 = _mm256_set1_pd(INFINITY), hi4 = _mm256_set1_pd(-INFINITY);
                for (const SpanHalf& h : spanHalf) {
                    const __m256d crossing =
                        _mm256_and_pd(_mm256_cmp_pd(rv4, h.lo, _CMP_GE_OQ), _mm256_cmp_pd(rv4, h.hi, _CMP_LE_OQ));
                    const __m256d u4 = _mm256_add_pd(
                        h.eu0, _mm256_mul_pd(_mm256_sub_pd(_mm256_min_pd(_mm256_max_pd(rv4, h.evLo), h.evHi), h.ev0), h.dudv));
                    lo4 = _mm256_min_pd(lo4, _mm256_blendv_pd(_mm256_set1_pd(INFINITY), u4, crossing));
                    hi4 = _mm256_max_pd(hi4, _mm256_blendv_pd(_mm256_set1_pd(-INFINITY), u4, crossing));
                }
                const __m128d lo2 = _mm_min_pd(_mm256_castpd256_pd128(lo4), _mm256_extractf128_pd(lo4, 1));
                const __m128d hi2 = _mm_max_pd(_mm256_castpd256_pd128(hi4), _mm256_extractf128_pd(hi4, 1));
                const double lo = _mm_cvtsd_f64(_mm_min_sd(lo2, _mm_unpackhi_pd(lo2, lo2)));
                const double hi = _mm_cvtsd_f64(_mm_max_sd(hi2, _mm_unpackhi_pd(hi2, hi2)));
#else
                double lo = INFINITY, hi = -INFINITY;
                for (int e = 0; e < 6; ++e) {
                    if (rv < evLo[e] - kBoxSlack || rv > evHi[e] + kBoxSlack) continue;
                    const double u = eu0[e] + (std::clamp(rv, evLo[e], evHi[e]) - ev0[e]) * dudv[e];
                    lo = std::min(lo, u);
                    hi = std::max(hi, u);
                }
#endif
                if (!(lo <= hi)) return false;
                // A little more slack than the box: the hull crossing is computed another way than the tests.
                cFirst = std::max(c0, static_cast<int>(std::ceil(lo - 1e-6)));
                cLast = std::min(c1, static_cast<int>(std::floor(hi + 1e-6)));
            }
            return true;
        };
#if UGVR_PROJECTOR_AVX512
        // Wholly in front of the eye, into a cursor: the tetrahedron's pixels as one sequence, row after row, two
        // at a time, their four faces each in the two halves of one vector, so that the division, the faces'
        // arithmetic and the picks serve both (the row loop's expressions lane by lane: the same bits, the
        // segments in the same order). The rows' pixels are listed first (appendRowPixels), then one loop runs
        // over the list: one loop exit a tetrahedron instead of one a row (rows hold about seven pixels), pairs
        // that run across rows, and no step from pixel to pixel (a step from a row's last column to the next
        // row's first was a branch mispredicted at every row's end, or in arithmetic a dependent chain).
        if constexpr (!General) {
            if (!eyeChecks) {
                const std::size_t rowsNeed = static_cast<std::size_t>(r1 - r0 + 2);
                const std::size_t pixelsNeed = static_cast<std::size_t>(c1 - c0 + 1) * rowsNeed + kSequenceChunk + 1;
                if (projector.scratch.rowParts.size() < 8 * rowsNeed) projector.scratch.rowParts.resize(8 * rowsNeed);
                if (projector.scratch.sequenceColumn.size() < pixelsNeed) {
                    projector.scratch.sequenceColumn.resize(pixelsNeed);
                    projector.scratch.sequencePart.resize(pixelsNeed);
                    projector.scratch.sequencePixel.resize(pixelsNeed);
                }
                double* const rowPart = projector.scratch.rowParts.data();
                std::int32_t* const seqColumn = projector.scratch.sequenceColumn.data();
                std::uint32_t *const seqPart = projector.scratch.sequencePart.data(), *const seqPixel = projector.scratch.sequencePixel.data();
                // Pixels listed less the cursor's pixelBase (fixed for its life), so that the loop writes them as
                // they are and reads their depth scales through a pointer moved by it: a register fewer there.
                const int bandBase = static_cast<int>(cursor.pixelBase);
                const float* const bandScale = depthScale + cursor.pixelBase;
                std::uint32_t rows = 0, total = 0;
                auto listRow = [&](int r, int first, int last) {
                    _mm512_storeu_pd(rowPart + 8 * rows, rowEdges(rowY[r]));
                    appendRowPixels(first, last, r * width - bandBase, 8 * rows, seqColumn, seqPart, seqPixel, total);
                    ++rows;
                    total += static_cast<std::uint32_t>(last - first + 1);
                };
                if (spans && r1 - r0 >= 2) {
                    // The hull crossings of eight rows at once, a row a lane (rowColumns' expressions lane by lane,
                    // the same columns), where rowColumns took one row's six edges a lane and reduced across
                    // them: a third of the instructions for a tetrahedron of ten rows.
                    alignas(64) double term[7][8];
                    _mm512_store_pd(term[0], spanLo8);
                    _mm512_store_pd(term[1], spanHi8);
                    _mm512_store_pd(term[2], evLo8);
                    _mm512_store_pd(term[3], evHi8);
                    _mm512_store_pd(term[4], eu08);
                    _mm512_store_pd(term[5], ev08);
                    _mm512_store_pd(term[6], dudv8);
                    const __m512d rowStep = _mm512_setr_pd(0, 1, 2, 3, 4, 5, 6, 7);
                    for (int rb = r0; rb <= r1; rb += 8) {
                        const __m512d rv8 = _mm512_add_pd(_mm512_set1_pd(rb), rowStep);
                        __m512d lo8 = _mm512_set1_pd(INFINITY), hi8 = _mm512_set1_pd(-INFINITY);
                        for (int e = 0; e < 6; ++e) {
                            auto at = [&](int t) { return _mm512_set1_pd(term[t][e]); };
                            const __mmask8 crossing =
                                _mm512_cmp_pd_mask(rv8, at(0), _CMP_GE_OQ) & _mm512_cmp_pd_mask(rv8, at(1), _CMP_LE_OQ);
                            const __m512d u8 = _mm512_add_pd(
                                at(4), _mm512_mul_pd(_mm512_sub_pd(_mm512_min_pd(_mm512_max_pd(rv8, at(2)), at(3)), at(5)), at(6)));
                            lo8 = _mm512_mask_min_pd(lo8, crossing, lo8, u8);
                            hi8 = _mm512_mask_max_pd(hi8, crossing, hi8, u8);
                        }
                        const unsigned crossed = _mm512_cmp_pd_mask(lo8, hi8, _CMP_LE_OQ) & 0xFFu;
                        alignas(32) std::int32_t firsts[8], lasts[8];
                        _mm256_store_si256(reinterpret_cast<__m256i*>(firsts),
                                           _mm256_max_epi32(_mm256_set1_epi32(c0), _mm512_cvttpd_epi32(_mm512_roundscale_pd(
                                               _mm512_sub_pd(lo8, _mm512_set1_pd(1e-6)), _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC))));
                        _mm256_store_si256(reinterpret_cast<__m256i*>(lasts),
                                           _mm256_min_epi32(_mm256_set1_epi32(c1), _mm512_cvttpd_epi32(_mm512_roundscale_pd(
                                               _mm512_add_pd(hi8, _mm512_set1_pd(1e-6)), _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC))));
                        const int rows8 = std::min(8, r1 - rb + 1);
                        for (int j = 0; j < rows8; ++j)
                            if (((crossed >> j) & 1u) != 0 && firsts[j] <= lasts[j]) listRow(rb + j, firsts[j], lasts[j]);
                    }
                } else {
                    for (int r = r0; r <= r1; ++r) {
                        int first, last;
                        if (rowColumns(r, first, last) && first <= last) listRow(r, first, last);
                    }
                }
                tally.pixelTests += total;
                if (total == 0) continue;
                // A pair's missing second: the last pixel again, on a row whose edge functions are all negative, so
                // that it misses (never kept) without a test in the loop.
                seqColumn[total] = seqColumn[total - 1];
                seqPixel[total] = seqPixel[total - 1];
                seqPart[total] = 8 * rows;
                _mm512_storeu_pd(rowPart + 8 * rows, _mm512_set1_pd(-1e300));
                std::uint64_t anomalies = 0;  // (a register: the tally's member lives in memory here)
                for (std::uint32_t k = 0; k < total; k += 2) {
                    const int cA = seqColumn[k], cB = seqColumn[k + 1];
                    const std::uint32_t partA = seqPart[k], partB = seqPart[k + 1];
                    const std::uint32_t pixelA = seqPixel[k], pixelB = seqPixel[k + 1];
                    auto edges = [&](std::uint32_t part, int column) {
                        return _mm512_add_pd(_mm512_loadu_pd(rowPart + part), _mm512_mul_pd(wxV, _mm512_set1_pd(colX[column])));
                    };
                    const __m512d eA = edges(partA, cA), eB = edges(partB, cB);
                    const unsigned codeA = faceTable[_mm512_cmpgt_epi64_mask(_mm512_castpd_si512(eA), tieBelow8) & 63u];
                    const unsigned codeB = faceTable[_mm512_cmpgt_epi64_mask(_mm512_castpd_si512(eB), tieBelow8) & 63u];
                    // Bit 6 is set only in kAnomaly (rare), bit 7 in every face code (the ray crosses the tetrahedron).
                    if (((codeA | codeB) & FaceTable::kAnomaly) != 0) [[unlikely]]
                        anomalies += (codeA == FaceTable::kAnomaly ? 1u : 0u) + (codeB == FaceTable::kAnomaly ? 1u : 0u);
                    if (((codeA | codeB) & 0x80u) == 0) continue;
                    const __m512d eab = _mm512_permutex2var_pd(eA, pairEdgeAB, eB);
                    const __m512d ebc = _mm512_permutex2var_pd(eA, pairEdgeBC, eB);
                    const __m512d eac = _mm512_permutex2var_pd(eA, pairEdgeAC, eB);
                    const __m512d inv = _mm512_div_pd(_mm512_set1_pd(1.0), _mm512_add_pd(_mm512_sub_pd(ebc, eac), eab));
                    const __m512d depth = _mm512_mul_pd(
                        _mm512_add_pd(_mm512_sub_pd(_mm512_mul_pd(ebc, za8), _mm512_mul_pd(eac, zb8)), _mm512_mul_pd(eab, zc8)), inv);
                    const __m512d scalar = _mm512_mul_pd(
                        _mm512_add_pd(_mm512_sub_pd(_mm512_mul_pd(ebc, sa8), _mm512_mul_pd(eac, sb8)), _mm512_mul_pd(eab, sc8)), inv);
                    const __m512i pick = _mm512_inserti64x4(
                        _mm512_castsi256_si512(_mm256_load_si256(reinterpret_cast<const __m256i*>(kPairEndLanes.first[codeA]))),
                        _mm256_load_si256(reinterpret_cast<const __m256i*>(kPairEndLanes.second[codeB])), 1);
                    const __m512d ends = _mm512_permutex2var_pd(depth, pick, scalar);
                    // The two pixels' depth scales, each on its depth lanes.
                    const __m128d scaleAB = _mm_cvtps_pd(_mm_unpacklo_ps(_mm_load_ss(bandScale + pixelA), _mm_load_ss(bandScale + pixelB)));
                    const __m512d scales = _mm512_mask_permutexvar_pd(_mm512_set1_pd(1.0), 0x33, _mm512_setr_epi64(0, 0, 0, 0, 1, 1, 1, 1),
                                                                      _mm512_castpd128_pd512(scaleAB));
                    const __m256 floats = _mm512_cvtpd_ps(_mm512_mul_pd(ends, scales));
                    // dOut > dIn (lanes 1 > 0 and 5 > 4); thinner than float resolution contributes nothing.
                    const unsigned thick = _mm256_cmp_ps_mask(_mm256_movehdup_ps(floats), floats, _CMP_GT_OQ);
                    // Each pixel's segment written at the cursor, which moves on only for a segment kept.
                    auto put = [&](std::uint32_t p, __m128 f, bool keep) {
                        RaySegment* const out = cursor.next;
                        out->pixel = p;
                        _mm_storeu_ps(reinterpret_cast<float*>(reinterpret_cast<char*>(out) + offsetof(RaySegment, depthIn)), f);
                        cursor.next += keep ? 1 : 0;
                        handOnIfFull();
                    };
                    put(pixelA, _mm256_castps256_ps128(floats), (codeA & 0x80u) != 0 && (thick & 1u) != 0);
                    put(pixelB, _mm256_extractf128_ps(floats, 1), (codeB & 0x80u) != 0 && (thick & 0x10u) != 0);
                }
                tally.anomalies += anomalies;
                continue;
            }
        }
#elif UGVR_PROJECTOR_AVX2
        // The same sequence, one pixel a step (four faces fill the vector): each row's pixels and its three row
        // vectors first (the row loop's expressions), then one loop over the list.
        if constexpr (!General) {
            if (!eyeChecks) {
                const std::size_t rowsNeed = static_cast<std::size_t>(r1 - r0 + 1);
                const std::size_t pixelsNeed = static_cast<std::size_t>(c1 - c0 + 1) * rowsNeed + kSequenceChunk;
                if (projector.scratch.rowParts.size() < 12 * rowsNeed) projector.scratch.rowParts.resize(12 * rowsNeed);
                if (projector.scratch.sequenceColumn.size() < pixelsNeed) {
                    projector.scratch.sequenceColumn.resize(pixelsNeed);
                    projector.scratch.sequencePart.resize(pixelsNeed);
                    projector.scratch.sequencePixel.resize(pixelsNeed);
                }
                double* const rowPart = projector.scratch.rowParts.data();
                std::int32_t* const seqColumn = projector.scratch.sequenceColumn.data();
                std::uint32_t *const seqPart = projector.scratch.sequencePart.data(), *const seqPixel = projector.scratch.sequencePixel.data();
                std::uint32_t rows = 0, total = 0;
                auto listRow = [&](int r, int first, int last) {
                    const RowEdges row = rowEdges(rowY[r]);
                    double* const part = rowPart + 12 * rows;
                    _mm256_storeu_pd(part, row.ab);
                    _mm256_storeu_pd(part + 4, row.bc);
                    _mm256_storeu_pd(part + 8, row.ac);
                    appendRowPixels(first, last, r * width, 12 * rows, seqColumn, seqPart, seqPixel, total);
                    ++rows;
                    total += static_cast<std::uint32_t>(last - first + 1);
                };
                if (spans && r1 - r0 >= 2) {
                    // The hull crossings of four rows at once, a row a lane (as the AVX-512 kernel's eight):
                    // rowColumns' expressions lane by lane, the same columns.
                    alignas(32) double term[7][8];
                    for (int h = 0; h < 2; ++h) {
                        const SpanHalf& half = spanHalf[h];
                        _mm256_store_pd(term[0] + 4 * h, half.lo);
                        _mm256_store_pd(term[1] + 4 * h, half.hi);
                        _mm256_store_pd(term[2] + 4 * h, half.evLo);
                        _mm256_store_pd(term[3] + 4 * h, half.evHi);
                        _mm256_store_pd(term[4] + 4 * h, half.eu0);
                        _mm256_store_pd(term[5] + 4 * h, half.ev0);
                        _mm256_store_pd(term[6] + 4 * h, half.dudv);
                    }
                    const __m256d rowStep = _mm256_setr_pd(0, 1, 2, 3);
                    for (int rb = r0; rb <= r1; rb += 4) {
                        const __m256d rv4 = _mm256_add_pd(_mm256_set1_pd(rb), rowStep);
                        __m256d lo4 = _mm256_set1_pd(INFINITY), hi4 = _mm256_set1_pd(-INFINITY);
                        for (int e = 0; e < 6; ++e) {
                            auto at = [&](int t) { return _mm256_set1_pd(term[t][e]); };
                            const __m256d crossing =
                                _mm256_and_pd(_mm256_cmp_pd(rv4, at(0), _CMP_GE_OQ), _mm256_cmp_pd(rv4, at(1), _CMP_LE_OQ));
                            const __m256d u4 = _mm256_add_pd(
                                at(4), _mm256_mul_pd(_mm256_sub_pd(_mm256_min_pd(_mm256_max_pd(rv4, at(2)), at(3)), at(5)), at(6)));
                            lo4 = _mm256_min_pd(lo4, _mm256_blendv_pd(_mm256_set1_pd(INFINITY), u4, crossing));
                            hi4 = _mm256_max_pd(hi4, _mm256_blendv_pd(_mm256_set1_pd(-INFINITY), u4, crossing));
                        }
                        const unsigned crossed = static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(lo4, hi4, _CMP_LE_OQ)));
                        alignas(16) std::int32_t firsts[4], lasts[4];
                        _mm_store_si128(reinterpret_cast<__m128i*>(firsts),
                                        _mm_max_epi32(_mm_set1_epi32(c0), _mm256_cvttpd_epi32(_mm256_round_pd(
                                            _mm256_sub_pd(lo4, _mm256_set1_pd(1e-6)), _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC))));
                        _mm_store_si128(reinterpret_cast<__m128i*>(lasts),
                                        _mm_min_epi32(_mm_set1_epi32(c1), _mm256_cvttpd_epi32(_mm256_round_pd(
                                            _mm256_add_pd(hi4, _mm256_set1_pd(1e-6)), _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC))));
                        const int rows4 = std::min(4, r1 - rb + 1);
                        for (int j = 0; j < rows4; ++j)
                            if (((crossed >> j) & 1u) != 0 && firsts[j] <= lasts[j]) listRow(rb + j, firsts[j], lasts[j]);
                    }
                } else {
                    for (int r = r0; r <= r1; ++r) {
                        int first, last;
                        if (rowColumns(r, first, last) && first <= last) listRow(r, first, last);
                    }
                }
                tally.pixelTests += total;
                std::uint64_t anomalies = 0;
                for (std::uint32_t k = 0; k < total; ++k) {
                    const std::uint32_t pixel = seqPixel[k];
                    const double* const part = rowPart + seqPart[k];
                    const __m256d X4 = _mm256_set1_pd(colX[seqColumn[k]]);
                    const __m256d eab = _mm256_add_pd(_mm256_loadu_pd(part), _mm256_mul_pd(edgeAB.wx, X4));
                    const __m256d ebc = _mm256_add_pd(_mm256_loadu_pd(part + 4), _mm256_mul_pd(edgeBC.wx, X4));
                    const __m256d eac = _mm256_add_pd(_mm256_loadu_pd(part + 8), _mm256_mul_pd(edgeAC.wx, X4));
                    const unsigned code = faceCodes[side(eab, edgeAB) | side(ebc, edgeBC) << 4 | side(eac, edgeAC) << 8];
                    if ((code & 0x80u) == 0) {  // a miss or an anomaly
                        anomalies += code == FaceTable::kAnomaly ? 1u : 0u;
                        continue;
                    }
                    const __m128 floats = segmentFloats(faceEnds(eab, ebc, eac, faces, code), depthScale[pixel]);
                    // thinner than float resolution: contributes nothing
                    if (!(_mm_cvtss_f32(_mm_movehdup_ps(floats)) > _mm_cvtss_f32(floats))) continue;
                    RaySegment* const out = cursor.next++;
                    out->pixel = pixel - cursor.pixelBase;
                    _mm_storeu_ps(reinterpret_cast<float*>(reinterpret_cast<char*>(out) + offsetof(RaySegment, depthIn)), floats);
                    handOnIfFull();
                }
                tally.anomalies += anomalies;
                continue;
            }
        }
#endif
        for (int r = r0; r <= r1; ++r) {
            const double Y = rowY[r];
#if UGVR_PROJECTOR_AVX512
            const __m512d rowV = rowEdges(Y);
#elif UGVR_PROJECTOR_AVX2
            const RowEdges row = rowEdges(Y);
            const __m256d rowAB = row.ab, rowBC = row.bc, rowAC = row.ac;
#else
            double rowPart[6];
            for (int e = 0; e < 6; ++e) rowPart[e] = (wy[e] * Y + wz[e]) + 0.0;  // + 0: rows never -0
#endif
            int cFirst, cLast;
            if (!rowColumns(r, cFirst, cLast)) continue;
            tally.pixelTests += static_cast<std::uint64_t>(std::max(0, cLast - cFirst + 1));
            for (int c = cFirst; c <= cLast; ++c) {
                const double X = colX[c];
                double tIn, tOut, sIn, sOut;
#if UGVR_PROJECTOR_AVX512
                // The six edge functions in one vector, all four faces' hits in another (the same expressions,
                // lane by lane, as the scalar code below: the same bits).
                const __m512d e8 = _mm512_add_pd(rowV, _mm512_mul_pd(wxV, _mm512_set1_pd(X)));
                // E > 0, or E >= 0 on a tie-positive edge, as one integer comparison of E's bits (E is never -0:
                // "rows never -0").
                const unsigned sides = _mm512_cmpgt_epi64_mask(_mm512_castpd_si512(e8), tieBelow8) & 63u;
                const unsigned code = faceTable[sides];
                if (code == 0) continue;  // the ray misses the tetrahedron
                if (code == FaceTable::kAnomaly) {
                    ++tally.anomalies;
                    continue;
                }
                const __m256d eab = _mm512_castpd512_pd256(_mm512_permutexvar_pd(faceEdgeAB, e8));
                const __m256d ebc = _mm512_castpd512_pd256(_mm512_permutexvar_pd(faceEdgeBC, e8));
                const __m256d eac = _mm512_castpd512_pd256(_mm512_permutexvar_pd(faceEdgeAC, e8));
                const __m256d ends = faceEnds(eab, ebc, eac, faces, code);
#elif UGVR_PROJECTOR_AVX2
                // Each face's three edge functions, lane by lane the scalar code's E; the ray crosses face f
                // where its edges ab and bc lie on one side and ac on the other (FaceTable).
                const __m256d X4 = _mm256_set1_pd(X);
                const __m256d eab = _mm256_add_pd(rowAB, _mm256_mul_pd(edgeAB.wx, X4));
                const __m256d ebc = _mm256_add_pd(rowBC, _mm256_mul_pd(edgeBC.wx, X4));
                const __m256d eac = _mm256_add_pd(rowAC, _mm256_mul_pd(edgeAC.wx, X4));
                // The three side masks index the table.
                const unsigned code = faceCodes[side(eab, edgeAB) | side(ebc, edgeBC) << 4 | side(eac, edgeAC) << 8];
                if (code == 0) continue;  // the ray misses the tetrahedron
                if (code == FaceTable::kAnomaly) {
                    ++tally.anomalies;
                    continue;
                }
                const __m256d ends = faceEnds(eab, ebc, eac, faces, code);
#else
                double E[6];
                unsigned positive = 0, zero = 0;
                for (int e = 0; e < 6; ++e) {
                    E[e] = rowPart[e] + wx[e] * X;
                    positive |= static_cast<unsigned>(E[e] > 0) << e;
                    zero |= static_cast<unsigned>(E[e] == 0) << e;
                }
                const unsigned code = faceTable[positive | (zero & ties)];
                if (code == 0) continue;  // the ray misses the tetrahedron
                if (code == FaceTable::kAnomaly) {
                    ++tally.anomalies;
                    continue;
                }
                // Depth and scalar where the ray meets a face, from the face's vertices in ascending order.
                auto hit = [&](int f, double& depth, double& scalar) {
                    const int a = kFaceVertex[f][0], b = kFaceVertex[f][1], cc = kFaceVertex[f][2];
                    const double eab = E[kFaceEdge[f][0]], ebc = E[kFaceEdge[f][1]], eac = E[kFaceEdge[f][2]];
                    const double inv = 1.0 / ((ebc - eac) + eab);
                    depth = ((ebc * vz[a] - eac * vz[b]) + eab * vz[cc]) * inv;
                    scalar = ((ebc * vs[a] - eac * vs[b]) + eab * vs[cc]) * inv;
                };
                hit(static_cast<int>(code & 3), tIn, sIn);
                hit(static_cast<int>((code >> 2) & 3), tOut, sOut);
#endif
#if UGVR_PROJECTOR_AVX512 || UGVR_PROJECTOR_AVX2
                // (A tetrahedron wholly in front of the eye, into a cursor, took the pixel sequence above.)
                {
                    alignas(32) double endAt[4];
                    _mm256_store_pd(endAt, ends);
                    tIn = endAt[0];
                    tOut = endAt[1];
                    sIn = endAt[2];
                    sOut = endAt[3];
                }
#endif
                if (cellData) sIn = sOut = vs[0];  // piecewise constant: exact, not interpolated
                if (eyeChecks) {
                    if (!(tOut > 0)) continue;  // behind the eye
                    if (tIn < 0) {              // the eye (or image plane) is inside: start the segment there
                        sIn = sIn + (sOut - sIn) * (-tIn / (tOut - tIn));
                        tIn = 0;
                    }
                }
                const std::uint32_t pixel = static_cast<std::uint32_t>(r) * static_cast<std::uint32_t>(width) + c;
                if (clip) {  // keep the part inside this region's box
                    const double lo = setup.clipIn[pixel], hi = setup.clipOut[pixel];
                    if (!(tOut > lo && tIn < hi)) continue;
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
                const double scale = parallel ? 1.0 : double(depthScale[pixel]);
                const float dIn = static_cast<float>(tIn * scale), dOut = static_cast<float>(tOut * scale);
                if (!(dOut > dIn)) continue;  // thinner than float resolution: contributes nothing
                // Counted by how far the cursor moved.
                *cursor.next++ = RaySegment{pixel - cursor.pixelBase, dIn, dOut, static_cast<float>(sIn), static_cast<float>(sOut)};
                handOnIfFull();
            }
        }
    }
    tally.segments += static_cast<std::uint64_t>(cursor.next - cursorStart);
    sink.closeCursor(cursor.next);
    projector.counters = tally;
}
#pragma GCC diagnostic pop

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
    out.colLo.resize(n);
    out.colHi.resize(n);
    out.rowLo.resize(n);
    out.rowHi.resize(n);
    const double maxCol = view.width, maxRow = view.height;
    auto toPixels = [&](std::size_t i) {
        out.colLo[i] = static_cast<std::int32_t>(std::ceil(std::clamp(out.u[i] - kPixelBoxSlack, -1.0, maxCol)));
        out.colHi[i] = static_cast<std::int32_t>(std::floor(std::clamp(out.u[i] + kPixelBoxSlack, -1.0, maxCol)));
        out.rowLo[i] = static_cast<std::int32_t>(std::ceil(std::clamp(out.v[i] - kPixelBoxSlack, -1.0, maxRow)));
        out.rowHi[i] = static_cast<std::int32_t>(std::floor(std::clamp(out.v[i] + kPixelBoxSlack, -1.0, maxRow)));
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

#undef UGVR_PROJECTOR_AVX512
#undef UGVR_PROJECTOR_AVX2
