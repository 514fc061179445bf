// The scalar kernel's pixels of a tetrahedron (tet_kernel_scalar.cpp only): its six edge functions, each row's
// hull crossings and the row loop, one pixel and one edge at a time. The reference whose bits every vector kernel
// gives. Included after tet_setup.inl, inside the scalar region; no include guard on purpose.
#if UGVR_ISA_AVX2
#error "pixel_loop_scalar.inl is the baseline kernel's (tet_kernel_scalar.cpp)"
#endif

namespace ugvr::UGVR_ISA_NAMESPACE {

// The six edges' functions (edge e from vertex kEdgeA[e] to kEdgeB[e], makeEdge) and the face table of the
// tetrahedron's orientation.
struct TetEdges {
    double wx[6], wy[6], wz[6];
    unsigned ties;  // bit e: an exactly-zero E of edge e counts as positive
    const unsigned char* faceTable;
};

[[gnu::always_inline]] inline TetEdges tetEdges(const ProjectionInputs& in, const TetSetup& tet) {
    TetEdges edges;
    edges.faceTable = kFaceTable.code[in.block.negative[tet.t] ? 1 : 0];
    edges.ties = 0;
    for (int e = 0; e < 6; ++e) {
        const std::uint32_t a = tet.vi[kEdgeA[e]], b = tet.vi[kEdgeB[e]];
        const Edge edge = makeEdge(in.hx[a], in.hy[a], in.hw[a], in.hx[b], in.hy[b], in.hw[b]);
        edges.wx[e] = edge.wx;
        edges.wy[e] = edge.wy;
        edges.wz[e] = edge.wz;
        edges.ties |= (edge.tiePositive ? 1u : 0u) << e;
    }
    return edges;
}

// Where each edge crosses a row v: u = eu0 + (v - ev0) * dudv, for v between evLo and evHi.
struct HullCrossings {
    double eu0[6], ev0[6], dudv[6], evLo[6], evHi[6];
};

[[gnu::always_inline]] inline void hullCrossings(const ProjectionInputs& in, const TetSetup& tet, HullCrossings& hull) {
    for (int e = 0; e < 6; ++e) {
        const std::uint32_t a = tet.vi[kEdgeA[e]], b = tet.vi[kEdgeB[e]];
        hull.eu0[e] = in.u[a];
        hull.ev0[e] = in.v[a];
        const double dv = in.v[b] - in.v[a];
        hull.dudv[e] = dv != 0 ? (in.u[b] - in.u[a]) / dv : 0;
        hull.evLo[e] = std::min(in.v[a], in.v[b]);
        hull.evHi[e] = std::max(in.v[a], in.v[b]);
    }
}

// The columns of row r the tetrahedron may cover: its box's, or (tet.spans) between where the row crosses the
// projected vertices' hull. False where it crosses none.
[[gnu::always_inline]] inline bool rowColumns(const TetSetup& tet, const HullCrossings& hull, int r, int& cFirst, int& cLast) {
    cFirst = tet.c0;
    cLast = tet.c1;
    if (!tet.spans) return true;
    const double rv = r;
    double lo = INFINITY, hi = -INFINITY;
    for (int e = 0; e < 6; ++e) {
        if (rv < hull.evLo[e] - kPixelBoxSlack || rv > hull.evHi[e] + kPixelBoxSlack) continue;
        const double u = hull.eu0[e] + (std::clamp(rv, hull.evLo[e], hull.evHi[e]) - hull.ev0[e]) * hull.dudv[e];
        lo = std::min(lo, u);
        hi = std::max(hi, u);
    }
    return columnsBetween(tet, lo, hi, cFirst, cLast);
}

// Depth and scalar where the ray meets face f, from the edge functions E and the face's vertices in ascending order.
[[gnu::always_inline]] inline void faceHit(const double E[6], const TetSetup& tet, int f, double& depth, double& scalar) {
    const int a = kFaceVertex[f][0], b = kFaceVertex[f][1], cc = kFaceVertex[f][2];
    const double eab = E[kFaceEdge[f][0]], ebc = E[kFaceEdge[f][1]], eac = E[kFaceEdge[f][2]];
    const double inv = 1.0 / ((ebc - eac) + eab);
    depth = ((ebc * tet.vz[a] - eac * tet.vz[b]) + eab * tet.vz[cc]) * inv;
    scalar = ((ebc * tet.vs[a] - eac * tet.vs[b]) + eab * tet.vs[cc]) * inv;
}

// GCC cannot see that the hull crossings are read only where tet.spans set them; initialising them per
// tetrahedron would cost the common, small ones.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

// Every pixel of the tetrahedron, row by row (one loop for every case: General or not).
template <bool General>
[[gnu::always_inline]] inline void projectTetPixels(const ProjectionInputs& in, const TetSetup& tet, ProjectorScratch&,
                                                    SegmentOutput& out, ProjectorCounters& tally) {
    const TetEdges edges = tetEdges(in, tet);
    HullCrossings hull;
    if (tet.spans) hullCrossings(in, tet, hull);
    for (int r = tet.r0; r <= tet.r1; ++r) {
        const double Y = in.rowY[r];
        double rowPart[6];
        for (int e = 0; e < 6; ++e) rowPart[e] = (edges.wy[e] * Y + edges.wz[e]) + 0.0;  // + 0: rows never -0
        int cFirst, cLast;
        if (!rowColumns(tet, hull, r, cFirst, cLast)) continue;
        tally.pixelTests += static_cast<std::uint64_t>(std::max(0, cLast - cFirst + 1));
        for (int c = cFirst; c <= cLast; ++c) {
            const double X = in.colX[c];
            double E[6];
            unsigned positive = 0, zero = 0;
            for (int e = 0; e < 6; ++e) {
                E[e] = rowPart[e] + edges.wx[e] * X;
                positive |= static_cast<unsigned>(E[e] > 0) << e;
                zero |= static_cast<unsigned>(E[e] == 0) << e;
            }
            const unsigned code = edges.faceTable[positive | (zero & edges.ties)];
            if (code == 0) continue;  // the ray misses the tetrahedron
            if (code == FaceTable::kAnomaly) {
                ++tally.anomalies;
                continue;
            }
            double tIn, tOut, sIn, sOut;
            faceHit(E, tet, static_cast<int>(code & 3), tIn, sIn);
            faceHit(E, tet, static_cast<int>((code >> 2) & 3), tOut, sOut);
            emitSegment(in, tet, r, c, tIn, tOut, sIn, sOut, out);
        }
    }
}

#pragma GCC diagnostic pop

} // namespace ugvr::UGVR_ISA_NAMESPACE
