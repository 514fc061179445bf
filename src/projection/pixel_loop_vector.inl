// What the AVX2 and AVX-512 pixel loops share (tet_kernel_avx2.cpp and tet_kernel_avx512.cpp, after
// tet_setup.inl): the faces' vertex values a face a lane, the rays' hits on the four faces, and the pixel sequence's
// memory. No include guard on purpose.
#if !UGVR_ISA_AVX2
#error "pixel_loop_vector.inl is the vector kernels' (tet_kernel_avx2.cpp, tet_kernel_avx512.cpp)"
#endif

namespace ugvr::UGVR_ISA_NAMESPACE {

// Per face (lane f), its vertices' depths and scalars in ascending order (kFaceVertex).
struct FaceValues {
    __m256d za, zb, zc, sa, sb, sc;
};
// From the four vertices' values in one vector each, by lane permutes: vertices (1, 0, 0, 0), (2, 2, 1, 1) and
// (3, 3, 3, 2).
[[gnu::always_inline]] inline FaceValues faceValues(const double vz[4], const double vs[4]) {
    const __m256d z4 = _mm256_loadu_pd(vz), s4 = _mm256_loadu_pd(vs);
    constexpr int kA = _MM_SHUFFLE(0, 0, 0, 1), kB = _MM_SHUFFLE(1, 1, 2, 2), kC = _MM_SHUFFLE(2, 3, 3, 3);
    return {_mm256_permute4x64_pd(z4, kA), _mm256_permute4x64_pd(z4, kB), _mm256_permute4x64_pd(z4, kC),
            _mm256_permute4x64_pd(s4, kA), _mm256_permute4x64_pd(s4, kB), _mm256_permute4x64_pd(s4, kC)};
}

// Every face's depth and scalar where the ray meets its plane, from its edge functions ab, bc and ac (lane f): the
// scalar kernel's faceHit lane by lane, one division for the four faces.
struct FaceHits {
    __m256d depth, scalar;
};
[[gnu::always_inline]] inline FaceHits faceHits(__m256d eab, __m256d ebc, __m256d eac, const FaceValues& f) {
    const __m256d inv = _mm256_div_pd(_mm256_set1_pd(1.0), _mm256_add_pd(_mm256_sub_pd(ebc, eac), eab));
    return {_mm256_mul_pd(_mm256_add_pd(_mm256_sub_pd(_mm256_mul_pd(ebc, f.za), _mm256_mul_pd(eac, f.zb)), _mm256_mul_pd(eab, f.zc)), inv),
            _mm256_mul_pd(_mm256_add_pd(_mm256_sub_pd(_mm256_mul_pd(ebc, f.sa), _mm256_mul_pd(eac, f.sb)), _mm256_mul_pd(eab, f.sc)), inv)};
}

// The pixel sequence: a tetrahedron's pixels row after row, listed before one loop runs over them all (one loop
// exit a tetrahedron instead of one a row; rows hold about seven pixels). Per listed row its edges' row parts, per
// pixel its column, its row's offset into the row parts and its pixel index. Rows are appended in whole chunks of
// kSequenceChunk pixels: a few stores a row instead of a loop over its pixels; the next row overwrites what lies
// past a row's last pixel.
inline constexpr int kSequenceChunk = 16;
struct PixelSequence {
    double* rowPart;
    std::int32_t* column;
    std::uint32_t* part;
    std::uint32_t* pixel;
    std::uint32_t rows = 0, total = 0;  // listed so far
};

// The sequence in the projector's scratch, grown to hold `rowDoubles` row parts and `pixels` pixels.
// Its capacities and pointers are read from the scratch's own fields (ProjectorScratch::Sequence): fewer
// instructions a tetrahedron than four vectors' sizes and data.
[[gnu::always_inline]] inline PixelSequence pixelSequence(ProjectorScratch& scratch, std::size_t rowDoubles, std::size_t pixels) {
    ProjectorScratch::Sequence& s = scratch.sequence;
    if (rowDoubles > s.rowPartCapacity || pixels > s.pixelCapacity) [[unlikely]]
        scratch.grow(rowDoubles, pixels);
    return {s.rowParts, s.column, s.part, s.pixel};
}

} // namespace ugvr::UGVR_ISA_NAMESPACE
