// The AVX2 kernel's pixels of a tetrahedron (tet_kernel_avx2.cpp only): a pixel's four faces in one 4-lane vector
// (lane f is face f), four rows' hull crossings at once. Wholly in front of the eye, in perspective, with point data
// and no clip (the common case), the tetrahedron's pixels are listed row after row and one loop runs over the list
// (sequenceLoop); every other tetrahedron takes the row loop. Each lane computes the scalar kernel's expressions in
// the same order: the same bits. Included after tet_setup.inl and pixel_loop_vector.inl; no include guard on purpose.
#if !UGVR_ISA_AVX2 || UGVR_ISA_AVX512
#error "pixel_loop_avx2.inl is the AVX2 kernel's (tet_kernel_avx2.cpp)"
#endif

namespace ugvr::UGVR_ISA_NAMESPACE {

// One edge of every face (its edge ab, bc or ac; lane f face f): makeEdge's terms.
struct FaceEdges {
    __m256d wx, wy, wz;
    // -1 on the lanes whose exactly-zero E counts as positive (makeEdge's tiePositive), 0 on the others: E's bits
    // compared as an integer above this (side).
    __m256i tieBelow;
};
[[gnu::always_inline]] inline FaceEdges faceEdges(__m256d ax, __m256d ay, __m256d aw, __m256d bx, __m256d by, __m256d bw) {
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
}

// E > 0, or E >= 0 on a tie-positive edge, as E's bits compared as a signed integer: above 0 on the other lanes,
// above -1 on those (a double's sign and order are its bits', and E is never -0: "rows never -0"). One integer
// comparison a vector, a bit a face.
[[gnu::always_inline]] inline unsigned side(__m256d e, const FaceEdges& edges) {
    return static_cast<unsigned>(_mm256_movemask_pd(_mm256_castsi256_pd(_mm256_cmpgt_epi64(_mm256_castpd_si256(e), edges.tieBelow))));
}

// The faces' edges ab, bc and ac, their vertices' values, and the face codes of the tetrahedron's orientation
// (indexed by the three side masks, FaceTable::bySides).
struct TetEdges {
    FaceEdges ab, bc, ac;
    FaceValues faces;
    const unsigned char* faceCodes;
};

// Lane f: a field's value at face f's vertex a, b or c, from its four vertex lanes: vertices (1, 0, 0, 0),
// (2, 2, 1, 1) and (3, 3, 3, 2).
[[gnu::always_inline]] inline __m256d vertexA(__m256d q) { return _mm256_permute4x64_pd(q, _MM_SHUFFLE(0, 0, 0, 1)); }
[[gnu::always_inline]] inline __m256d vertexB(__m256d q) { return _mm256_permute4x64_pd(q, _MM_SHUFFLE(1, 1, 2, 2)); }
[[gnu::always_inline]] inline __m256d vertexC(__m256d q) { return _mm256_permute4x64_pd(q, _MM_SHUFFLE(2, 3, 3, 3)); }

// Each face's edges are built from their two vertices in ascending order with makeEdge's expressions, lane by lane:
// the scalar kernel's bits. Each of the six edges lies in two faces, so it is computed twice: fewer instructions
// than gathering it.
[[gnu::always_inline]] inline TetEdges tetEdges(const ProjectionInputs& in, const TetSetup& tet) {
    const std::uint32_t* vi = tet.vi;
    const __m256d hx4 = _mm256_setr_pd(in.hx[vi[0]], in.hx[vi[1]], in.hx[vi[2]], in.hx[vi[3]]);
    const __m256d hy4 = _mm256_setr_pd(in.hy[vi[0]], in.hy[vi[1]], in.hy[vi[2]], in.hy[vi[3]]);
    const __m256d hw4 = _mm256_setr_pd(in.hw[vi[0]], in.hw[vi[1]], in.hw[vi[2]], in.hw[vi[3]]);
    const __m256d Ax = vertexA(hx4), Ay = vertexA(hy4), Aw = vertexA(hw4);
    const __m256d Bx = vertexB(hx4), By = vertexB(hy4), Bw = vertexB(hw4);
    const __m256d Cx = vertexC(hx4), Cy = vertexC(hy4), Cw = vertexC(hw4);
    return {faceEdges(Ax, Ay, Aw, Bx, By, Bw), faceEdges(Bx, By, Bw, Cx, Cy, Cw), faceEdges(Ax, Ay, Aw, Cx, Cy, Cw),
            faceValues(tet.vz, tet.vs), kFaceTable.bySides[in.block.negative[tet.t] ? 1 : 0]};
}

// Row Y's part of each face's three edge functions (+ 0: rows never -0).
struct RowEdges {
    __m256d ab, bc, ac;
};
[[gnu::always_inline]] inline RowEdges rowEdges(const TetEdges& edges, double Y) {
    const __m256d rowY4 = _mm256_set1_pd(Y), zero4 = _mm256_setzero_pd();
    return RowEdges{_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(edges.ab.wy, rowY4), edges.ab.wz), zero4),
                    _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(edges.bc.wy, rowY4), edges.bc.wz), zero4),
                    _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(edges.ac.wy, rowY4), edges.ac.wz), zero4)};
}

// The face code of the pixel at column X of a row (0: a miss; FaceTable), and its three edge vectors.
[[gnu::always_inline]] inline unsigned faceCode(const TetEdges& edges, const RowEdges& row, double X, __m256d& eab,
                                                __m256d& ebc, __m256d& eac) {
    const __m256d X4 = _mm256_set1_pd(X);
    eab = _mm256_add_pd(row.ab, _mm256_mul_pd(edges.ab.wx, X4));
    ebc = _mm256_add_pd(row.bc, _mm256_mul_pd(edges.bc.wx, X4));
    eac = _mm256_add_pd(row.ac, _mm256_mul_pd(edges.ac.wx, X4));
    return edges.faceCodes[side(eab, edges.ab) | side(ebc, edges.bc) << 4 | side(eac, edges.ac) << 8];
}

// The ray's (tIn, tOut, sIn, sOut) from the faces' hits: the code's entry and exit lanes of the depths and the
// scalars, by one lane permute each and a blend.
[[gnu::always_inline]] inline __m256d faceEnds(__m256d eab, __m256d ebc, __m256d eac, const FaceValues& f, unsigned code) {
    const FaceHits hits = faceHits(eab, ebc, eac, f);
    const __m256i lanes = _mm256_load_si256(reinterpret_cast<const __m256i*>(kEndLanes.oneVector[code & 15]));
    return _mm256_blend_pd(_mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(hits.depth), lanes)),
                           _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(hits.scalar), lanes)), 0b1100);
}

// The segment's four floats (dIn, dOut, sIn, sOut) from (tIn, tOut, sIn, sOut) and the pixel's depth scale: the
// scalar tail's arithmetic lane by lane (the scalars' product by 1 is exact), one conversion for the four.
[[gnu::always_inline]] inline __m128 segmentFloats(__m256d ends, float depthScale) {
    return _mm256_cvtpd_ps(_mm256_mul_pd(ends, _mm256_blend_pd(_mm256_set1_pd(1.0), _mm256_set1_pd(double(depthScale)), 0b0011)));
}

// The hull crossing's per-edge terms (HullCrossings in the scalar kernel, lane by lane) in two 4-lane halves: edges
// 0-3 and 4-5, whose lanes 6 and 7 never cross a row.
struct SpanHalf {
    __m256d lo, hi, evLo, evHi, eu0, ev0, dudv;
};
struct HullCrossings {
    SpanHalf half[2];
};

[[gnu::always_inline]] inline void hullCrossings(const ProjectionInputs& in, const TetSetup& tet, HullCrossings& hull) {
    const std::uint32_t* vi = tet.vi;
    const __m256d u4 = _mm256_setr_pd(in.u[vi[0]], in.u[vi[1]], in.u[vi[2]], in.u[vi[3]]);
    const __m256d v4 = _mm256_setr_pd(in.v[vi[0]], in.v[vi[1]], in.v[vi[2]], in.v[vi[3]]);
    // Edge e runs from vertex kEdgeA[e] to kEdgeB[e]: (0, 0, 0, 1 | 1, 2) to (1, 2, 3, 2 | 3, 3).
    const __m256d ua[2] = {_mm256_permute4x64_pd(u4, _MM_SHUFFLE(1, 0, 0, 0)), _mm256_permute4x64_pd(u4, _MM_SHUFFLE(2, 2, 2, 1))};
    const __m256d ub[2] = {_mm256_permute4x64_pd(u4, _MM_SHUFFLE(2, 3, 2, 1)), _mm256_permute4x64_pd(u4, _MM_SHUFFLE(3, 3, 3, 3))};
    const __m256d va[2] = {_mm256_permute4x64_pd(v4, _MM_SHUFFLE(1, 0, 0, 0)), _mm256_permute4x64_pd(v4, _MM_SHUFFLE(2, 2, 2, 1))};
    const __m256d vb[2] = {_mm256_permute4x64_pd(v4, _MM_SHUFFLE(2, 3, 2, 1)), _mm256_permute4x64_pd(v4, _MM_SHUFFLE(3, 3, 3, 3))};
    const __m256d zero = _mm256_setzero_pd(), slack = _mm256_set1_pd(kPixelBoxSlack);
    for (int h = 0; h < 2; ++h) {
        SpanHalf& half = hull.half[h];
        const __m256d dv = _mm256_sub_pd(vb[h], va[h]);
        half.dudv = _mm256_and_pd(_mm256_div_pd(_mm256_sub_pd(ub[h], ua[h]), dv), _mm256_cmp_pd(dv, zero, _CMP_NEQ_UQ));
        half.evLo = _mm256_min_pd(va[h], vb[h]);
        half.evHi = _mm256_max_pd(va[h], vb[h]);
        half.eu0 = ua[h];
        half.ev0 = va[h];
        half.lo = _mm256_sub_pd(half.evLo, slack);
        half.hi = _mm256_add_pd(half.evHi, slack);
    }
    hull.half[1].lo = _mm256_blend_pd(hull.half[1].lo, _mm256_set1_pd(INFINITY), 0b1100);
    hull.half[1].hi = _mm256_blend_pd(hull.half[1].hi, _mm256_set1_pd(-INFINITY), 0b1100);
}

// The columns of row r the tetrahedron may cover: its box's, or (tet.spans) between where the row crosses the
// projected vertices' hull: the scalar loop's u, lane by lane, and its min and max over the edges that cross the
// row. False where it crosses none.
[[gnu::always_inline]] inline bool rowColumns(const TetSetup& tet, const HullCrossings& hull, int r, int& cFirst, int& cLast) {
    cFirst = tet.c0;
    cLast = tet.c1;
    if (!tet.spans) return true;
    const __m256d rv4 = _mm256_set1_pd(r);
    __m256d lo4 = _mm256_set1_pd(INFINITY), hi4 = _mm256_set1_pd(-INFINITY);
    for (const SpanHalf& h : hull.half) {
        const __m256d crossing = _mm256_and_pd(_mm256_cmp_pd(rv4, h.lo, _CMP_GE_OQ), _mm256_cmp_pd(rv4, h.hi, _CMP_LE_OQ));
        const __m256d u4 = _mm256_add_pd(h.eu0, _mm256_mul_pd(_mm256_sub_pd(_mm256_min_pd(_mm256_max_pd(rv4, h.evLo), h.evHi), h.ev0), h.dudv));
        lo4 = _mm256_min_pd(lo4, _mm256_blendv_pd(_mm256_set1_pd(INFINITY), u4, crossing));
        hi4 = _mm256_max_pd(hi4, _mm256_blendv_pd(_mm256_set1_pd(-INFINITY), u4, crossing));
    }
    const __m128d lo2 = _mm_min_pd(_mm256_castpd256_pd128(lo4), _mm256_extractf128_pd(lo4, 1));
    const __m128d hi2 = _mm_max_pd(_mm256_castpd256_pd128(hi4), _mm256_extractf128_pd(hi4, 1));
    const double lo = _mm_cvtsd_f64(_mm_min_sd(lo2, _mm_unpackhi_pd(lo2, lo2)));
    const double hi = _mm_cvtsd_f64(_mm_max_sd(hi2, _mm_unpackhi_pd(hi2, hi2)));
    return columnsBetween(tet, lo, hi, cFirst, cLast);
}

// The columns of rows rb..rb+3 between their hull crossings, a row a lane (rowColumns' expressions lane by lane,
// the same columns), from the terms laid out an edge a column (term[t][e]). Bit j of the result: row rb + j
// crosses the hull.
[[gnu::always_inline]] inline unsigned fourRowsColumns(const TetSetup& tet, const double (&term)[7][8], int rb,
                                                       std::int32_t* firsts, std::int32_t* lasts) {
    const __m256d rv4 = _mm256_add_pd(_mm256_set1_pd(rb), _mm256_setr_pd(0, 1, 2, 3));
    __m256d lo4 = _mm256_set1_pd(INFINITY), hi4 = _mm256_set1_pd(-INFINITY);
    for (int e = 0; e < 6; ++e) {
        auto at = [&](int t) { return _mm256_set1_pd(term[t][e]); };
        const __m256d crossing = _mm256_and_pd(_mm256_cmp_pd(rv4, at(0), _CMP_GE_OQ), _mm256_cmp_pd(rv4, at(1), _CMP_LE_OQ));
        const __m256d u4 = _mm256_add_pd(at(4), _mm256_mul_pd(_mm256_sub_pd(_mm256_min_pd(_mm256_max_pd(rv4, at(2)), at(3)), at(5)), at(6)));
        lo4 = _mm256_min_pd(lo4, _mm256_blendv_pd(_mm256_set1_pd(INFINITY), u4, crossing));
        hi4 = _mm256_max_pd(hi4, _mm256_blendv_pd(_mm256_set1_pd(-INFINITY), u4, crossing));
    }
    _mm_store_si128(reinterpret_cast<__m128i*>(firsts),
                    _mm_max_epi32(_mm_set1_epi32(tet.c0), _mm256_cvttpd_epi32(_mm256_round_pd(
                        _mm256_sub_pd(lo4, _mm256_set1_pd(1e-6)), _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC))));
    _mm_store_si128(reinterpret_cast<__m128i*>(lasts),
                    _mm_min_epi32(_mm_set1_epi32(tet.c1), _mm256_cvttpd_epi32(_mm256_round_pd(
                        _mm256_add_pd(hi4, _mm256_set1_pd(1e-6)), _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC))));
    return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(lo4, hi4, _CMP_LE_OQ)));
}

// Appends row r's pixels first..last to the sequence: its three row vectors, then its columns, row offset and pixel
// indices in whole chunks of kSequenceChunk.
[[gnu::always_inline]] inline void listRow(const ProjectionInputs& in, const TetEdges& edges, PixelSequence& seq, int r,
                                           int first, int last) {
    const RowEdges row = rowEdges(edges, in.rowY[r]);
    const std::uint32_t part = 12 * seq.rows;
    _mm256_storeu_pd(seq.rowPart + part, row.ab);
    _mm256_storeu_pd(seq.rowPart + part + 4, row.bc);
    _mm256_storeu_pd(seq.rowPart + part + 8, row.ac);
    const int base = r * in.width;
    std::uint32_t at = seq.total;
    for (int x = first; x <= last; x += kSequenceChunk, at += kSequenceChunk) {
        const __m256i columns = _mm256_add_epi32(_mm256_set1_epi32(x), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
        const __m256i columns2 = _mm256_add_epi32(columns, _mm256_set1_epi32(8));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(seq.column + at), columns);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(seq.column + at + 8), columns2);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(seq.part + at), _mm256_set1_epi32(static_cast<int>(part)));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(seq.part + at + 8), _mm256_set1_epi32(static_cast<int>(part)));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(seq.pixel + at), _mm256_add_epi32(columns, _mm256_set1_epi32(base)));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(seq.pixel + at + 8), _mm256_add_epi32(columns2, _mm256_set1_epi32(base)));
    }
    ++seq.rows;
    seq.total += static_cast<std::uint32_t>(last - first + 1);
}

// The tetrahedron's pixels as one sequence, row after row: where the hull narrows the rows' columns, four rows at a
// time (a box of three rows or more) or row by row; else every row's columns are the box's, and the hull's terms are
// not live across that loop (fewer registers spilled for the many small tetrahedra).
[[gnu::always_inline]] inline PixelSequence listPixels(const ProjectionInputs& in, const TetSetup& tet, const TetEdges& edges,
                                                       const HullCrossings& hull, ProjectorScratch& scratch) {
    const std::size_t rowsNeed = static_cast<std::size_t>(tet.r1 - tet.r0 + 1);
    const std::size_t pixelsNeed = static_cast<std::size_t>(tet.c1 - tet.c0 + 1) * rowsNeed + kSequenceChunk;
    PixelSequence seq = pixelSequence(scratch, 12 * rowsNeed, pixelsNeed);
    if (tet.spans && tet.r1 - tet.r0 >= 2) {
        alignas(32) double term[7][8];
        for (int h = 0; h < 2; ++h) {
            const SpanHalf& half = hull.half[h];
            _mm256_store_pd(term[0] + 4 * h, half.lo);
            _mm256_store_pd(term[1] + 4 * h, half.hi);
            _mm256_store_pd(term[2] + 4 * h, half.evLo);
            _mm256_store_pd(term[3] + 4 * h, half.evHi);
            _mm256_store_pd(term[4] + 4 * h, half.eu0);
            _mm256_store_pd(term[5] + 4 * h, half.ev0);
            _mm256_store_pd(term[6] + 4 * h, half.dudv);
        }
        for (int rb = tet.r0; rb <= tet.r1; rb += 4) {
            alignas(16) std::int32_t firsts[4], lasts[4];
            const unsigned crossed = fourRowsColumns(tet, term, rb, firsts, lasts);
            const int rows4 = std::min(4, tet.r1 - rb + 1);
            for (int j = 0; j < rows4; ++j)
                if (((crossed >> j) & 1u) != 0 && firsts[j] <= lasts[j]) listRow(in, edges, seq, rb + j, firsts[j], lasts[j]);
        }
    } else if (tet.spans) {
        for (int r = tet.r0; r <= tet.r1; ++r) {
            int first, last;
            if (rowColumns(tet, hull, r, first, last) && first <= last) listRow(in, edges, seq, r, first, last);
        }
    } else {
        for (int r = tet.r0; r <= tet.r1; ++r) listRow(in, edges, seq, r, tet.c0, tet.c1);
    }
    return seq;
}

// The listed pixels, one a step (its four faces fill the vector): the row loop's expressions, the same segments
// in the same order, each written at the cursor.
[[gnu::always_inline]] inline void sequenceLoop(const ProjectionInputs& in, const TetEdges& edges, const PixelSequence& seq,
                                                SegmentOutput& out, ProjectorCounters& tally) {
    tally.pixelTests += seq.total;
    std::uint64_t anomalies = 0;
    for (std::uint32_t k = 0; k < seq.total; ++k) {
        const std::uint32_t pixel = seq.pixel[k];
        const double* const part = seq.rowPart + seq.part[k];
        const RowEdges row{_mm256_loadu_pd(part), _mm256_loadu_pd(part + 4), _mm256_loadu_pd(part + 8)};
        __m256d eab, ebc, eac;
        const unsigned code = faceCode(edges, row, in.colX[seq.column[k]], eab, ebc, eac);
        if ((code & 0x80u) == 0) {  // a miss or an anomaly
            anomalies += code == FaceTable::kAnomaly ? 1u : 0u;
            continue;
        }
        const __m128 floats = segmentFloats(faceEnds(eab, ebc, eac, edges.faces, code), in.depthScale[pixel]);
        // thinner than float resolution: contributes nothing
        if (!(_mm_cvtss_f32(_mm_movehdup_ps(floats)) > _mm_cvtss_f32(floats))) continue;
        RaySegment* const segment = out.cursor.next++;
        segment->pixel = pixel - out.cursor.pixelBase;
        _mm_storeu_ps(reinterpret_cast<float*>(reinterpret_cast<char*>(segment) + offsetof(RaySegment, depthIn)), floats);
        out.handOnIfFull();
    }
    tally.anomalies += anomalies;
}

// A box of one pixel centre, wholly in front of the eye (the common case of a mesh whose cells are about a pixel):
// sequenceLoop's expressions for that pixel, without listing it.
[[gnu::always_inline]] inline void onePixel(const ProjectionInputs& in, const TetEdges& edges, int r, int c,
                                            SegmentOutput& out, ProjectorCounters& tally) {
    ++tally.pixelTests;
    __m256d eab, ebc, eac;
    const unsigned code = faceCode(edges, rowEdges(edges, in.rowY[r]), in.colX[c], eab, ebc, eac);
    if ((code & 0x80u) == 0) {  // a miss or an anomaly
        tally.anomalies += code == FaceTable::kAnomaly ? 1u : 0u;
        return;
    }
    const auto pixel = static_cast<std::uint32_t>(r * in.width + c);
    const __m128 floats = segmentFloats(faceEnds(eab, ebc, eac, edges.faces, code), in.depthScale[pixel]);
    if (!(_mm_cvtss_f32(_mm_movehdup_ps(floats)) > _mm_cvtss_f32(floats))) return;  // thinner than float resolution
    RaySegment* const segment = out.cursor.next++;
    segment->pixel = pixel - out.cursor.pixelBase;
    _mm_storeu_ps(reinterpret_cast<float*>(reinterpret_cast<char*>(segment) + offsetof(RaySegment, depthIn)), floats);
    out.handOnIfFull();
}

// Every other tetrahedron (the General kernel's, or one with a vertex behind the eye): row by row, each pixel's
// ends through the shared tail (emitSegment).
[[gnu::always_inline]] inline void rowLoop(const ProjectionInputs& in, const TetSetup& tet, const TetEdges& edges,
                                           const HullCrossings& hull, SegmentOutput& out, ProjectorCounters& tally) {
    for (int r = tet.r0; r <= tet.r1; ++r) {
        const RowEdges row = rowEdges(edges, in.rowY[r]);
        int cFirst, cLast;
        if (!rowColumns(tet, hull, r, cFirst, cLast)) continue;
        tally.pixelTests += static_cast<std::uint64_t>(std::max(0, cLast - cFirst + 1));
        for (int c = cFirst; c <= cLast; ++c) {
            __m256d eab, ebc, eac;
            const unsigned code = faceCode(edges, row, in.colX[c], eab, ebc, eac);
            if (code == 0) continue;  // the ray misses the tetrahedron
            if (code == FaceTable::kAnomaly) {
                ++tally.anomalies;
                continue;
            }
            alignas(32) double ends[4];  // tIn, tOut, sIn, sOut
            _mm256_store_pd(ends, faceEnds(eab, ebc, eac, edges.faces, code));
            emitSegment(in, tet, r, c, ends[0], ends[1], ends[2], ends[3], out);
        }
    }
}

// GCC cannot see that the hull crossings are read only where tet.spans set them; initialising them per
// tetrahedron would cost the common, small ones.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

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
    HullCrossings hull;
    if (tet.spans) hullCrossings(in, tet, hull);
    if constexpr (!General) {
        if (!tet.eyeChecks) {
            sequenceLoop(in, edges, listPixels(in, tet, edges, hull, scratch), out, tally);
            return;
        }
    }
    rowLoop(in, tet, edges, hull, out, tally);
}

#pragma GCC diagnostic pop

} // namespace ugvr::UGVR_ISA_NAMESPACE
