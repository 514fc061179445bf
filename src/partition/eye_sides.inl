// The eye's side of every face of a block's tetrahedra, for the visibility order (visibility_order.cpp): included
// once by eye_sides_scalar.cpp and eye_sides_avx2.cpp inside the region their target header opened (src/isa/).
// No include guard on purpose.

// Lambdas taking or returning vectors, all inlined: GCC 12 notes the ABI they would have if they were not.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace ugvr::UGVR_ISA_NAMESPACE {

// Bit f set: the eye lies on the positive side of face f's plane, the face's vertices a < b < c (kFaceVertex's
// order: the face opposite vertex f) and the normal (b - a) x (c - a). Parallel projection: the side the view
// looks from. Every tetrahedron holding the face computes it from the same three vertices in the same order
// (blocks number their vertices in global order), so all get the same bits: the four faces in the lanes of one
// vector where the processor has AVX2, each lane the scalar expression's operations in the same order.
inline unsigned eyeAboveFaces(const double* X, const double* Y, const double* Z, const std::uint32_t v[4],
                              const double eye[3], const double forward[3], bool parallel) {
#if UGVR_ISA_AVX2
    const __m256d x4 = _mm256_setr_pd(X[v[0]], X[v[1]], X[v[2]], X[v[3]]);
    const __m256d y4 = _mm256_setr_pd(Y[v[0]], Y[v[1]], Y[v[2]], Y[v[3]]);
    const __m256d z4 = _mm256_setr_pd(Z[v[0]], Z[v[1]], Z[v[2]], Z[v[3]]);
    // Lane f: a = v[f == 0 ? 1 : 0], b = v[f <= 1 ? 2 : 1], c = v[f <= 2 ? 3 : 2].
    auto vertexA = [](__m256d q) { return _mm256_permute4x64_pd(q, _MM_SHUFFLE(0, 0, 0, 1)); };
    auto vertexB = [](__m256d q) { return _mm256_permute4x64_pd(q, _MM_SHUFFLE(1, 1, 2, 2)); };
    auto vertexC = [](__m256d q) { return _mm256_permute4x64_pd(q, _MM_SHUFFLE(2, 3, 3, 3)); };
    const __m256d ax = vertexA(x4), ay = vertexA(y4), az = vertexA(z4);
    const __m256d ux = _mm256_sub_pd(vertexB(x4), ax), uy = _mm256_sub_pd(vertexB(y4), ay), uz = _mm256_sub_pd(vertexB(z4), az);
    const __m256d wx = _mm256_sub_pd(vertexC(x4), ax), wy = _mm256_sub_pd(vertexC(y4), ay), wz = _mm256_sub_pd(vertexC(z4), az);
    const __m256d nx = _mm256_sub_pd(_mm256_mul_pd(uy, wz), _mm256_mul_pd(uz, wy));
    const __m256d ny = _mm256_sub_pd(_mm256_mul_pd(uz, wx), _mm256_mul_pd(ux, wz));
    const __m256d nz = _mm256_sub_pd(_mm256_mul_pd(ux, wy), _mm256_mul_pd(uy, wx));
    __m256d side;
    if (parallel) {  // -(n . forward)
        const __m256d dot = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx, _mm256_set1_pd(forward[0])),
                                                        _mm256_mul_pd(ny, _mm256_set1_pd(forward[1]))),
                                          _mm256_mul_pd(nz, _mm256_set1_pd(forward[2])));
        side = _mm256_xor_pd(dot, _mm256_set1_pd(-0.0));
    } else {  // n . (eye - a)
        side = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx, _mm256_sub_pd(_mm256_set1_pd(eye[0]), ax)),
                                           _mm256_mul_pd(ny, _mm256_sub_pd(_mm256_set1_pd(eye[1]), ay))),
                             _mm256_mul_pd(nz, _mm256_sub_pd(_mm256_set1_pd(eye[2]), az)));
    }
    return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(side, _mm256_setzero_pd(), _CMP_GT_OQ)));
#else
    unsigned above = 0;
    for (int f = 0; f < 4; ++f) {
        const std::uint32_t a = v[f == 0 ? 1 : 0], b = v[f <= 1 ? 2 : 1], c = v[f <= 2 ? 3 : 2];
        const double ax = X[a], ay = Y[a], az = Z[a];
        const double ux = X[b] - ax, uy = Y[b] - ay, uz = Z[b] - az;
        const double wx = X[c] - ax, wy = Y[c] - ay, wz = Z[c] - az;
        const double nx = uy * wz - uz * wy, ny = uz * wx - ux * wz, nz = ux * wy - uy * wx;
        const double side = parallel ? -((nx * forward[0] + ny * forward[1]) + nz * forward[2])
                                     : (nx * (eye[0] - ax) + ny * (eye[1] - ay)) + nz * (eye[2] - az);
        above |= static_cast<unsigned>(side > 0) << f;
    }
    return above;
#endif
}

void eyeSidesOfBlock(const CellBlock& block, const View& view, std::uint8_t* sides) {
    const double eye[3] = {view.eye.x, view.eye.y, view.eye.z};
    const double forward[3] = {view.forward.x, view.forward.y, view.forward.z};
    const bool parallel = view.parallel, wide = block.wideIndices();
    const double *const X = block.x.data(), *const Y = block.y.data(), *const Z = block.z.data();
    for (std::size_t t = 0, nt = block.tetCount(); t < nt; ++t) {
        std::uint32_t v[4];
        for (int k = 0; k < 4; ++k) v[k] = wide ? block.tetVertices32[4 * t + k] : block.tetVertices16[4 * t + k];
        sides[t] = static_cast<std::uint8_t>(eyeAboveFaces(X, Y, Z, v, eye, forward, parallel));
    }
}

} // namespace ugvr::UGVR_ISA_NAMESPACE

#pragma GCC diagnostic pop
