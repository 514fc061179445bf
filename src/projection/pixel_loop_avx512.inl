// The AVX-512 kernel's pixels of a tetrahedron (tet_kernel_avx512.cpp only): a pixel's six edge functions in one
// 8-lane vector, eight rows' hull crossings at once. Wholly in front of the eye, in perspective, with point data and
// no clip (the common case), the tetrahedron's pixels are listed row after row and one loop runs over the list two
// pixels a step (pairLoop); every other tetrahedron takes the row loop. Each lane computes the scalar kernel's
// expressions in the same order: the same bits. Included after tet_setup.inl and pixel_loop_vector.inl; no include
// guard on purpose.
#if !UGVR_ISA_AVX512
#error "pixel_loop_avx512.inl is the AVX-512 kernel's (tet_kernel_avx512.cpp)"
#endif

namespace ugvr::UGVR_ISA_NAMESPACE {

// The six edges (lane e: from vertex kEdgeA[e] to kEdgeB[e]; lanes 6 and 7 repeat edge 01 and never take part),
// the faces' vertex values and the face table of the tetrahedron's orientation.
struct TetEdges {
    __m512d wx, wy, wz;
    // -1 on the tie-positive edges' lanes, 0 on the others: E > 0, or E >= 0 on a tie-positive edge, is E's bits
    // compared as an integer above this (as in the AVX2 kernel; E is never -0: "rows never -0").
    __m512i tieBelow;
    FaceValues faces;
    const unsigned char* faceTable;
};

// A vertex field's values at the tetrahedron's four vertices, in lanes 0-3.
[[gnu::always_inline]] inline __m512d vertexLanes(const double* q, const std::uint32_t vi[4]) {
    return _mm512_castpd256_pd512(_mm256_setr_pd(q[vi[0]], q[vi[1]], q[vi[2]], q[vi[3]]));
}
// Lane e: a field's value at edge e's first vertex (kEdgeA) or second (kEdgeB), from its four vertex lanes.
[[gnu::always_inline]] inline __m512d atEdgeA(__m512d q4) { return _mm512_permutexvar_pd(_mm512_setr_epi64(0, 0, 0, 1, 1, 2, 0, 0), q4); }
[[gnu::always_inline]] inline __m512d atEdgeB(__m512d q4) { return _mm512_permutexvar_pd(_mm512_setr_epi64(1, 2, 3, 2, 3, 3, 1, 1), q4); }

// The edges built from the four vertices by permutes: makeEdge's expressions lane by lane, the same bits.
[[gnu::always_inline]] inline TetEdges tetEdges(const ProjectionInputs& in, const TetSetup& tet) {
    const __m512d hx4 = vertexLanes(in.hx, tet.vi), hy4 = vertexLanes(in.hy, tet.vi), hw4 = vertexLanes(in.hw, tet.vi);
    const __m512d ax = atEdgeA(hx4), ay = atEdgeA(hy4), aw = atEdgeA(hw4);
    const __m512d bx = atEdgeB(hx4), by = atEdgeB(hy4), bw = atEdgeB(hw4);
    TetEdges edges;
    edges.wx = _mm512_sub_pd(_mm512_mul_pd(ay, bw), _mm512_mul_pd(aw, by));
    edges.wy = _mm512_sub_pd(_mm512_mul_pd(aw, bx), _mm512_mul_pd(ax, bw));
    edges.wz = _mm512_sub_pd(_mm512_mul_pd(ax, by), _mm512_mul_pd(ay, bx));
    const __m512d zero8 = _mm512_setzero_pd();
    const unsigned ties =
        (_mm512_cmp_pd_mask(edges.wx, zero8, _CMP_GT_OQ) |
         (_mm512_cmp_pd_mask(edges.wx, zero8, _CMP_EQ_OQ) &
          (_mm512_cmp_pd_mask(edges.wy, zero8, _CMP_GT_OQ) |
           (_mm512_cmp_pd_mask(edges.wy, zero8, _CMP_EQ_OQ) & _mm512_cmp_pd_mask(edges.wz, zero8, _CMP_GT_OQ))))) & 63u;
    edges.tieBelow = _mm512_maskz_mov_epi64(static_cast<__mmask8>(ties), _mm512_set1_epi64(-1));
    edges.faces = faceValues(tet.vz, tet.vs);
    edges.faceTable = kFaceTable.code[in.block.negative[tet.t] ? 1 : 0];
    return edges;
}

// Row Y's part of the six edge functions (+ 0: rows never -0).
[[gnu::always_inline]] inline __m512d rowEdges(const TetEdges& edges, double Y) {
    return _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(edges.wy, _mm512_set1_pd(Y)), edges.wz), _mm512_setzero_pd());
}

// The face code (FaceTable) of a pixel whose six edge functions are e8.
[[gnu::always_inline]] inline unsigned faceCode(const TetEdges& edges, __m512d e8) {
    return edges.faceTable[_mm512_cmpgt_epi64_mask(_mm512_castpd_si512(e8), edges.tieBelow) & 63u];
}

// The hull crossing's per-edge terms (HullCrossings in the scalar kernel, lane by lane; lanes 6 and 7 never cross
// a row), where tet.spans; the neutral terms elsewhere.
struct HullCrossings {
    __m512d lo, hi, evLo, evHi, eu0, ev0, dudv;
};

[[gnu::always_inline]] inline HullCrossings hullCrossings(const ProjectionInputs& in, const TetSetup& tet) {
    const __m512d zero8 = _mm512_setzero_pd();
    HullCrossings hull{_mm512_set1_pd(INFINITY), _mm512_set1_pd(-INFINITY), zero8, zero8, zero8, zero8, zero8};
    if (!tet.spans) return hull;
    const __m512d u4 = vertexLanes(in.u, tet.vi), v4 = vertexLanes(in.v, tet.vi);
    const __m512d ua = atEdgeA(u4), ub = atEdgeB(u4), va = atEdgeA(v4), vb = atEdgeB(v4);
    const __m512d dv = _mm512_sub_pd(vb, va);
    hull.dudv = _mm512_maskz_div_pd(_mm512_cmp_pd_mask(dv, zero8, _CMP_NEQ_UQ), _mm512_sub_pd(ub, ua), dv);
    hull.evLo = _mm512_min_pd(va, vb);
    hull.evHi = _mm512_max_pd(va, vb);
    hull.eu0 = ua;
    hull.ev0 = va;
    hull.lo = _mm512_mask_mov_pd(_mm512_sub_pd(hull.evLo, _mm512_set1_pd(kPixelBoxSlack)), 0xC0, _mm512_set1_pd(INFINITY));
    hull.hi = _mm512_mask_mov_pd(_mm512_add_pd(hull.evHi, _mm512_set1_pd(kPixelBoxSlack)), 0xC0, _mm512_set1_pd(-INFINITY));
    return hull;
}

// The columns of row r the tetrahedron may cover: its box's, or (tet.spans) between where the row crosses the
// projected vertices' hull. False where it crosses none.
[[gnu::always_inline]] inline bool rowColumns(const TetSetup& tet, const HullCrossings& hull, int r, int& cFirst, int& cLast) {
    cFirst = tet.c0;
    cLast = tet.c1;
    if (!tet.spans) return true;
    const __m512d rv8 = _mm512_set1_pd(r);
    const __mmask8 crossing = _mm512_cmp_pd_mask(rv8, hull.lo, _CMP_GE_OQ) & _mm512_cmp_pd_mask(rv8, hull.hi, _CMP_LE_OQ);
    const __m512d u8 = _mm512_add_pd(
        hull.eu0, _mm512_mul_pd(_mm512_sub_pd(_mm512_min_pd(_mm512_max_pd(rv8, hull.evLo), hull.evHi), hull.ev0), hull.dudv));
    // The minimum of u and of -u over the crossing edges in one reduction: both vectors' halves side by side, then
    // within the halves (a third fewer instructions than a min and a max reduction).
    const __m512d inf8 = _mm512_set1_pd(INFINITY);
    const __m512d w = _mm512_mask_mov_pd(inf8, crossing, u8);
    const __m512d x = _mm512_mask_mov_pd(inf8, crossing, _mm512_xor_pd(u8, _mm512_set1_pd(-0.0)));
    __m512d m = _mm512_min_pd(_mm512_shuffle_f64x2(w, x, _MM_SHUFFLE(1, 0, 1, 0)), _mm512_shuffle_f64x2(w, x, _MM_SHUFFLE(3, 2, 3, 2)));
    m = _mm512_min_pd(m, _mm512_shuffle_f64x2(m, m, _MM_SHUFFLE(2, 3, 0, 1)));
    m = _mm512_min_pd(m, _mm512_permute_pd(m, 0x55));
    const double lo = _mm512_cvtsd_f64(m), hi = -_mm_cvtsd_f64(_mm512_extractf64x2_pd(m, 2));
    return columnsBetween(tet, lo, hi, cFirst, cLast);
}

// The columns of rows rb..rb+7 between their hull crossings, a row a lane (rowColumns' expressions lane by lane, the
// same columns), where rowColumns takes one row's six edges a lane and reduces across them: a third of the
// instructions for a tetrahedron of ten rows. From the terms laid out an edge a column (term[t][e]); bit j of the
// result: row rb + j crosses the hull.
[[gnu::always_inline]] inline unsigned eightRowsColumns(const TetSetup& tet, const double (&term)[7][8], int rb,
                                                        std::int32_t* firsts, std::int32_t* lasts) {
    const __m512d rv8 = _mm512_add_pd(_mm512_set1_pd(rb), _mm512_setr_pd(0, 1, 2, 3, 4, 5, 6, 7));
    __m512d lo8 = _mm512_set1_pd(INFINITY), hi8 = _mm512_set1_pd(-INFINITY);
    for (int e = 0; e < 6; ++e) {
        auto at = [&](int t) { return _mm512_set1_pd(term[t][e]); };
        const __mmask8 crossing = _mm512_cmp_pd_mask(rv8, at(0), _CMP_GE_OQ) & _mm512_cmp_pd_mask(rv8, at(1), _CMP_LE_OQ);
        const __m512d u8 = _mm512_add_pd(at(4), _mm512_mul_pd(_mm512_sub_pd(_mm512_min_pd(_mm512_max_pd(rv8, at(2)), at(3)), at(5)), at(6)));
        lo8 = _mm512_mask_min_pd(lo8, crossing, lo8, u8);
        hi8 = _mm512_mask_max_pd(hi8, crossing, hi8, u8);
    }
    _mm256_store_si256(reinterpret_cast<__m256i*>(firsts),
                       _mm256_max_epi32(_mm256_set1_epi32(tet.c0), _mm512_cvttpd_epi32(_mm512_roundscale_pd(
                           _mm512_sub_pd(lo8, _mm512_set1_pd(1e-6)), _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC))));
    _mm256_store_si256(reinterpret_cast<__m256i*>(lasts),
                       _mm256_min_epi32(_mm256_set1_epi32(tet.c1), _mm512_cvttpd_epi32(_mm512_roundscale_pd(
                           _mm512_add_pd(hi8, _mm512_set1_pd(1e-6)), _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC))));
    return _mm512_cmp_pd_mask(lo8, hi8, _CMP_LE_OQ) & 0xFFu;
}

// Appends row r's pixels first..last to the sequence: its row vector, then its columns, row offset and pixel
// indices less `bandBase` in whole chunks of kSequenceChunk.
[[gnu::always_inline]] inline void listRow(const ProjectionInputs& in, const TetEdges& edges, PixelSequence& seq,
                                           int bandBase, int r, int first, int last) {
    const std::uint32_t part = 8 * seq.rows;
    _mm512_storeu_pd(seq.rowPart + part, rowEdges(edges, in.rowY[r]));
    const int base = r * in.width - bandBase;
    std::uint32_t at = seq.total;
    for (int x = first; x <= last; x += kSequenceChunk, at += kSequenceChunk) {
        const __m512i columns = _mm512_add_epi32(_mm512_set1_epi32(x), _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
        _mm512_storeu_si512(seq.column + at, columns);
        _mm512_storeu_si512(seq.part + at, _mm512_set1_epi32(static_cast<int>(part)));
        _mm512_storeu_si512(seq.pixel + at, _mm512_add_epi32(columns, _mm512_set1_epi32(base)));
    }
    ++seq.rows;
    seq.total += static_cast<std::uint32_t>(last - first + 1);
}

// The tetrahedron's pixels as one sequence, row after row, their pixel indices less `bandBase`: where the hull
// narrows the rows' columns, eight rows at a time (a box of three rows or more) or row by row; else every row's
// columns are the box's, and the hull's terms are not live across that loop. Room for a pair's missing second
// (pairLoop).
[[gnu::always_inline]] inline PixelSequence listPixels(const ProjectionInputs& in, const TetSetup& tet, const TetEdges& edges,
                                                       const HullCrossings& hull, int bandBase, ProjectorScratch& scratch) {
    const std::size_t rowsNeed = static_cast<std::size_t>(tet.r1 - tet.r0 + 2);
    const std::size_t pixelsNeed = static_cast<std::size_t>(tet.c1 - tet.c0 + 1) * rowsNeed + kSequenceChunk + 1;
    PixelSequence seq = pixelSequence(scratch, 8 * rowsNeed, pixelsNeed);
    if (tet.spans && tet.r1 - tet.r0 >= 2) {
        alignas(64) double term[7][8];
        _mm512_store_pd(term[0], hull.lo);
        _mm512_store_pd(term[1], hull.hi);
        _mm512_store_pd(term[2], hull.evLo);
        _mm512_store_pd(term[3], hull.evHi);
        _mm512_store_pd(term[4], hull.eu0);
        _mm512_store_pd(term[5], hull.ev0);
        _mm512_store_pd(term[6], hull.dudv);
        for (int rb = tet.r0; rb <= tet.r1; rb += 8) {
            alignas(32) std::int32_t firsts[8], lasts[8];
            const unsigned crossed = eightRowsColumns(tet, term, rb, firsts, lasts);
            const int rows8 = std::min(8, tet.r1 - rb + 1);
            for (int j = 0; j < rows8; ++j)
                if (((crossed >> j) & 1u) != 0 && firsts[j] <= lasts[j]) listRow(in, edges, seq, bandBase, rb + j, firsts[j], lasts[j]);
        }
    } else if (tet.spans) {
        for (int r = tet.r0; r <= tet.r1; ++r) {
            int first, last;
            if (rowColumns(tet, hull, r, first, last) && first <= last) listRow(in, edges, seq, bandBase, r, first, last);
        }
    } else {
        for (int r = tet.r0; r <= tet.r1; ++r) listRow(in, edges, seq, bandBase, r, tet.c0, tet.c1);
    }
    return seq;
}

// The listed pixels two at a time, their four faces each in the two halves of one vector, so that the division,
// the faces' arithmetic and the picks serve both (the row loop's expressions lane by lane: the same bits, the
// segments in the same order); pairs run across rows, and there is no step from pixel to pixel. Pixel indices are
// listed less the cursor's pixelBase (fixed for its life), so that the loop writes them as they are and reads their
// depth scales through a pointer moved by it: a register fewer here.
[[gnu::always_inline]] inline void pairLoop(const ProjectionInputs& in, const TetEdges& edges, PixelSequence& seq,
                                            SegmentOutput& out, ProjectorCounters& tally) {
    const std::uint32_t total = seq.total;
    if (total == 0) return;
    // A pair's missing second: the last pixel again, on a row whose edge functions are all negative, so that it
    // misses (never kept) without a test in the loop.
    seq.column[total] = seq.column[total - 1];
    seq.pixel[total] = seq.pixel[total - 1];
    seq.part[total] = 8 * seq.rows;
    _mm512_storeu_pd(seq.rowPart + 8 * seq.rows, _mm512_set1_pd(-1e300));
    const float* const bandScale = in.depthScale + out.cursor.pixelBase;
    // Two pixels' edge vectors side by side, the second's in lanes 4-7 (its edges are indices 8-13): each face's
    // edges ab, bc and ac (kFaceEdge), and its vertex values in both halves.
    const __m512i pairEdgeAB = _mm512_setr_epi64(3, 1, 0, 0, 11, 9, 8, 8);
    const __m512i pairEdgeBC = _mm512_setr_epi64(5, 5, 4, 3, 13, 13, 12, 11);
    const __m512i pairEdgeAC = _mm512_setr_epi64(4, 2, 2, 1, 12, 10, 10, 9);
    const FaceValues& faces = edges.faces;
    const __m512d za8 = _mm512_broadcast_f64x4(faces.za), zb8 = _mm512_broadcast_f64x4(faces.zb),
                  zc8 = _mm512_broadcast_f64x4(faces.zc), sa8 = _mm512_broadcast_f64x4(faces.sa),
                  sb8 = _mm512_broadcast_f64x4(faces.sb), sc8 = _mm512_broadcast_f64x4(faces.sc);
    std::uint64_t anomalies = 0;  // (a register: the tally's member lives in memory here)
    for (std::uint32_t k = 0; k < total; k += 2) {
        const int cA = seq.column[k], cB = seq.column[k + 1];
        const std::uint32_t partA = seq.part[k], partB = seq.part[k + 1];
        const std::uint32_t pixelA = seq.pixel[k], pixelB = seq.pixel[k + 1];
        auto pixelEdges = [&](std::uint32_t part, int column) {
            return _mm512_add_pd(_mm512_loadu_pd(seq.rowPart + part), _mm512_mul_pd(edges.wx, _mm512_set1_pd(in.colX[column])));
        };
        const __m512d eA = pixelEdges(partA, cA), eB = pixelEdges(partB, cB);
        const unsigned codeA = faceCode(edges, eA), codeB = faceCode(edges, eB);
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
            RaySegment* const segment = out.cursor.next;
            segment->pixel = p;
            _mm_storeu_ps(reinterpret_cast<float*>(reinterpret_cast<char*>(segment) + offsetof(RaySegment, depthIn)), f);
            out.cursor.next += keep ? 1 : 0;
            out.handOnIfFull();
        };
        put(pixelA, _mm256_castps256_ps128(floats), (codeA & 0x80u) != 0 && (thick & 1u) != 0);
        put(pixelB, _mm256_extractf128_ps(floats, 1), (codeB & 0x80u) != 0 && (thick & 0x10u) != 0);
    }
    tally.anomalies += anomalies;
}

// The ray's (tIn, tOut, sIn, sOut) from the faces' hits: the code's entry and exit lanes of the depths and the
// scalars, by one two-vector permute.
[[gnu::always_inline]] inline __m256d faceEnds(__m256d eab, __m256d ebc, __m256d eac, const FaceValues& f, unsigned code) {
    const FaceHits hits = faceHits(eab, ebc, eac, f);
    return _mm256_permutex2var_pd(hits.depth, _mm256_load_si256(reinterpret_cast<const __m256i*>(kEndLanes.twoVectors[code & 15])), hits.scalar);
}

// Each face's edges ab, bc and ac (kFaceEdge), lane f face f, from a pixel's six edge functions.
struct FaceEdgeFunctions {
    __m256d ab, bc, ac;
};
[[gnu::always_inline]] inline FaceEdgeFunctions faceEdgeFunctions(__m512d e8) {
    return {_mm512_castpd512_pd256(_mm512_permutexvar_pd(_mm512_setr_epi64(3, 1, 0, 0, 0, 0, 0, 0), e8)),
            _mm512_castpd512_pd256(_mm512_permutexvar_pd(_mm512_setr_epi64(5, 5, 4, 3, 0, 0, 0, 0), e8)),
            _mm512_castpd512_pd256(_mm512_permutexvar_pd(_mm512_setr_epi64(4, 2, 2, 1, 0, 0, 0, 0), e8))};
}

// A box of one pixel centre, wholly in front of the eye (the common case of a mesh whose cells are about a pixel):
// pairLoop's expressions for that pixel (as one lane of its pair), without listing it.
[[gnu::always_inline]] inline void onePixel(const ProjectionInputs& in, const TetEdges& edges, int r, int c,
                                            SegmentOutput& out, ProjectorCounters& tally) {
    ++tally.pixelTests;
    const __m512d e8 = _mm512_add_pd(rowEdges(edges, in.rowY[r]), _mm512_mul_pd(edges.wx, _mm512_set1_pd(in.colX[c])));
    const unsigned code = faceCode(edges, e8);
    if ((code & 0x80u) == 0) {  // a miss or an anomaly
        tally.anomalies += code == FaceTable::kAnomaly ? 1u : 0u;
        return;
    }
    const auto pixel = static_cast<std::uint32_t>(r * in.width + c);
    const FaceEdgeFunctions e = faceEdgeFunctions(e8);
    // (dIn, dOut) scaled to the pixel's depth, the scalars times 1 (exact), as the pair's lanes.
    const __m256d scale = _mm256_blend_pd(_mm256_set1_pd(1.0), _mm256_set1_pd(double(in.depthScale[pixel])), 0b0011);
    const __m128 floats = _mm256_cvtpd_ps(_mm256_mul_pd(faceEnds(e.ab, e.bc, e.ac, edges.faces, code), scale));
    if (!(_mm_cvtss_f32(_mm_movehdup_ps(floats)) > _mm_cvtss_f32(floats))) return;  // thinner than float resolution
    RaySegment* const segment = out.cursor.next++;
    segment->pixel = pixel - out.cursor.pixelBase;
    _mm_storeu_ps(reinterpret_cast<float*>(reinterpret_cast<char*>(segment) + offsetof(RaySegment, depthIn)), floats);
    out.handOnIfFull();
}

// Every other tetrahedron (the General kernel's, or one with a vertex behind the eye): row by row, each pixel's six
// edge functions in one vector, its faces' hits in another, its ends through the shared tail (emitSegment).
[[gnu::always_inline]] inline void rowLoop(const ProjectionInputs& in, const TetSetup& tet, const TetEdges& edges,
                                           const HullCrossings& hull, SegmentOutput& out, ProjectorCounters& tally) {
    for (int r = tet.r0; r <= tet.r1; ++r) {
        const __m512d rowV = rowEdges(edges, in.rowY[r]);
        int cFirst, cLast;
        if (!rowColumns(tet, hull, r, cFirst, cLast)) continue;
        tally.pixelTests += static_cast<std::uint64_t>(std::max(0, cLast - cFirst + 1));
        for (int c = cFirst; c <= cLast; ++c) {
            const __m512d e8 = _mm512_add_pd(rowV, _mm512_mul_pd(edges.wx, _mm512_set1_pd(in.colX[c])));
            const unsigned code = faceCode(edges, e8);
            if (code == 0) continue;  // the ray misses the tetrahedron
            if (code == FaceTable::kAnomaly) {
                ++tally.anomalies;
                continue;
            }
            const FaceEdgeFunctions e = faceEdgeFunctions(e8);
            alignas(32) double ends[4];  // tIn, tOut, sIn, sOut
            _mm256_store_pd(ends, faceEnds(e.ab, e.bc, e.ac, edges.faces, code));
            emitSegment(in, tet, r, c, ends[0], ends[1], ends[2], ends[3], out);
        }
    }
}

template <bool General>
[[gnu::always_inline]] inline void projectTetPixels(const ProjectionInputs& in, const TetSetup& tet, ProjectorScratch& scratch,
                                                    SegmentOutput& out, ProjectorCounters& tally) {
    const TetEdges edges = tetEdges(in, tet);
    if constexpr (!General) {
        if (!tet.eyeChecks && tet.r0 == tet.r1 && tet.c0 == tet.c1) {
            onePixel(in, edges, tet.r0, tet.c0, out, tally);
            return;
        }
    }
    const HullCrossings hull = hullCrossings(in, tet);
    if constexpr (!General) {
        if (!tet.eyeChecks) {
            PixelSequence seq = listPixels(in, tet, edges, hull, static_cast<int>(out.cursor.pixelBase), scratch);
            tally.pixelTests += seq.total;
            pairLoop(in, edges, seq, out, tally);
            return;
        }
    }
    rowLoop(in, tet, edges, hull, out, tally);
}

} // namespace ugvr::UGVR_ISA_NAMESPACE
