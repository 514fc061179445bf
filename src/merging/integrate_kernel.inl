// The integrator's vector kernels for one instruction set: included once by integrate_kernel_avx2.cpp and
// integrate_kernel_avx512.cpp, inside the region their target header opened (src/isa/), so that everything here
// lands in namespace ugvr::avx2 or ugvr::avx512. No include guard on purpose. Every kernel gives the one-by-one
// integrator's bits (integrateSegment): each lane computes the scalar expressions' operations in the same order.
#define UGVR_INTEGRATE_AVX2 UGVR_ISA_AVX2
#define UGVR_INTEGRATE_AVX512 UGVR_ISA_AVX512

namespace ugvr::UGVR_ISA_NAMESPACE {

// The integrator's templates again, in this namespace: their instantiations for the lanes below are compiled for
// this instruction set and inline the lanes' operators.
#include "merging/integration_series.inl"

namespace {

using detail::PieceCoefficients;

// Which of a group of segments the vector kernel could not do: `general` marks those for the one-by-one
// integrator, quadrature[q] those among them that the quadrature kernel can do (one piece, thick, below
// kQuadPiece, with 1 << q panels), crossing those among them that cross a breakpoint (for the crossing pass,
// integrateAcrossEight or integrateAcrossSixteen, before the one-by-one integrator).
struct LaneMasks {
    unsigned general, quadrature[3];
    unsigned crossing = 0;
};

// Lanes of one register with the scalar operators (no fused multiply-add), so that psiTermsThinOf, the
// quadrature, psiTermsPlateauOf and the expressions below are lane by lane the scalar code's.
template <class Scalar, int N>
struct RegisterOf;
template <>
struct RegisterOf<double, 4> {
    using Type = __m256d;
    static Type broadcast(double x) { return _mm256_set1_pd(x); }
};
template <>
struct RegisterOf<float, 8> {
    using Type = __m256;
    static Type broadcast(float x) { return _mm256_set1_ps(x); }
};
template <>
struct RegisterOf<float, 4> {
    using Type = __m128;
    static Type broadcast(float x) { return _mm_set1_ps(x); }
};
template <class Scalar, int N>
struct Lanes {
    using Register = typename RegisterOf<Scalar, N>::Type;
    Register v;
    Lanes() = default;
    Lanes(Register x) : v(x) {}
    explicit Lanes(Scalar x) : v(RegisterOf<Scalar, N>::broadcast(x)) {}
};
#if UGVR_INTEGRATE_AVX512
// An AVX-512 comparison's lanes as the low bits of an integer, the rest zero. A plain conversion is not safe with
// GCC before 14: it may take the conversion for free (mask registers clear their upper bits) and, where it spills
// the 8-bit mask (kmovb, one byte), read the integer back with a 32-bit load, so bits 8 .. 31 are whatever lay on
// the stack. It did at -O1 under ThreadSanitizer: integrateEightWith's lane masks got bits past lane 7, and their
// "lanes" indexed colours past the batch, into the merger's stack frame (Embree works around the same bug). The
// empty asm puts the value in a general register the compiler knows nothing about, so the mask after it stays.
inline unsigned laneBits(__mmask8 m) {
    unsigned bits = m;
    asm("" : "+r"(bits));
    return bits & 0xFFu;
}
inline unsigned laneBits(__mmask16 m) {
    unsigned bits = m;
    asm("" : "+r"(bits));
    return bits & 0xFFFFu;
}
template <>
struct RegisterOf<float, 16> {
    using Type = __m512;
    static Type broadcast(float x) { return _mm512_set1_ps(x); }
};
using Float16 = Lanes<float, 16>;
inline Float16 operator+(Float16 a, Float16 b) { return _mm512_add_ps(a.v, b.v); }
inline Float16 operator-(Float16 a, Float16 b) { return _mm512_sub_ps(a.v, b.v); }
inline Float16 operator*(Float16 a, Float16 b) { return _mm512_mul_ps(a.v, b.v); }
inline Float16 zeroBelow(Float16 x) {
    return _mm512_mask_mov_ps(x.v, _mm512_cmp_ps_mask(x.v, _mm512_setzero_ps(), _CMP_LT_OQ), _mm512_setzero_ps());
}
inline Float16 magnitude(Float16 x) { return _mm512_abs_ps(x.v); }
template <>
struct RegisterOf<double, 8> {
    using Type = __m512d;
    static Type broadcast(double x) { return _mm512_set1_pd(x); }
};
using Double8 = Lanes<double, 8>;
inline Double8 operator+(Double8 a, Double8 b) { return _mm512_add_pd(a.v, b.v); }
inline Double8 operator-(Double8 a, Double8 b) { return _mm512_sub_pd(a.v, b.v); }
inline Double8 operator*(Double8 a, Double8 b) { return _mm512_mul_pd(a.v, b.v); }
#endif
using Double4 = Lanes<double, 4>;
using Float8 = Lanes<float, 8>;
using Float4 = Lanes<float, 4>;
inline Double4 operator+(Double4 a, Double4 b) { return _mm256_add_pd(a.v, b.v); }
inline Double4 operator-(Double4 a, Double4 b) { return _mm256_sub_pd(a.v, b.v); }
inline Double4 operator*(Double4 a, Double4 b) { return _mm256_mul_pd(a.v, b.v); }
inline Float8 operator+(Float8 a, Float8 b) { return _mm256_add_ps(a.v, b.v); }
inline Float8 operator-(Float8 a, Float8 b) { return _mm256_sub_ps(a.v, b.v); }
inline Float8 operator*(Float8 a, Float8 b) { return _mm256_mul_ps(a.v, b.v); }
inline Float4 operator+(Float4 a, Float4 b) { return _mm_add_ps(a.v, b.v); }
inline Float4 operator-(Float4 a, Float4 b) { return _mm_sub_ps(a.v, b.v); }
inline Float4 operator*(Float4 a, Float4 b) { return _mm_mul_ps(a.v, b.v); }
// zeroBelow and magnitude lane by lane (integrateRampOf): x < 0 ? 0 : x, and |x|.
inline Float8 zeroBelow(Float8 x) {
    return _mm256_blendv_ps(x.v, _mm256_setzero_ps(), _mm256_cmp_ps(x.v, _mm256_setzero_ps(), _CMP_LT_OQ));
}
inline Float8 magnitude(Float8 x) { return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), x.v); }
inline Double4 roundToInteger(Double4 x) { return _mm256_round_pd(x.v, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC); }
// std::ldexp for what expSmallNegative gives it (n integral in [-12, 0], x in [0.7, 1.5], the product normal):
// n added to the exponent field, which is exact there. n becomes an integer through the 2^52 + 2^51 shift.
inline Double4 timesPowerOfTwo(Double4 x, Double4 n) {
    const __m256d shift = _mm256_set1_pd(0x1.8p52);
    const __m256i exponent = _mm256_sub_epi64(_mm256_castpd_si256(_mm256_add_pd(n.v, shift)), _mm256_castpd_si256(shift));
    return _mm256_castsi256_pd(_mm256_add_epi64(_mm256_castpd_si256(x.v), _mm256_slli_epi64(exponent, 52)));
}
inline unsigned laneMask(__m256d m) { return static_cast<unsigned>(_mm256_movemask_pd(m)); }

// The AVX2 gathers, each the intrinsic's one instruction with every lane enabled, but written out so that the
// index register is never xmm4/ymm4: qemu 7.2's decoder (Debian 12's qemu-user, `-cpu max`) takes a VSIB index
// field of 4 (without VEX.X) for "no index", as it means in a plain SIB byte, so such a gather loads base + 0 into
// every lane. GCC picks xmm4 now and then (at -O3 integrateFourQuadrature's three gathers), and that, not the
// arithmetic, is why this kernel's results under that qemu depended on its register allocation
// (docs/kernels.md; reproducer: scripts/qemu-vsib-index4.cpp). The index goes in ymm15, the one
// register the kernels otherwise least need (a move where it was elsewhere, beside a gather's ~20 cycles);
// `Extent` elements from base make the memory the instruction may read an input, so that stores to it are not
// moved past it. Under AVX-512 (never emulated by qemu) the intrinsics stay.
template <std::size_t Extent, class Result, class Index, class Element>
[[gnu::always_inline]] inline Result gatherAvx2(const Element* base, Index index, Result mask) {
    register Index at asm("xmm15") = index;
    Result r;
    if constexpr (sizeof(Element) == 8 && sizeof(Index) == 32)
        asm("vgatherqpd %1, (%3,%2,8), %0" : "=&x"(r), "+&x"(mask) : "x"(at), "r"(base), "m"(*(const Element(*)[Extent])base));
    else if constexpr (sizeof(Element) == 8)
        asm("vgatherdpd %1, (%3,%2,8), %0" : "=&x"(r), "+&x"(mask) : "x"(at), "r"(base), "m"(*(const Element(*)[Extent])base));
    else if constexpr (sizeof(Result) == 16)
        asm("vgatherqps %1, (%3,%2,4), %0" : "=&x"(r), "+&x"(mask) : "x"(at), "r"(base), "m"(*(const Element(*)[Extent])base));
    else if constexpr (std::is_floating_point_v<Element>)
        asm("vgatherdps %1, (%3,%2,4), %0" : "=&x"(r), "+&x"(mask) : "x"(at), "r"(base), "m"(*(const Element(*)[Extent])base));
    else
        asm("vpgatherdd %1, (%3,%2,4), %0" : "=&x"(r), "+&x"(mask) : "x"(at), "r"(base), "m"(*(const Element(*)[Extent])base));
    return r;
}
constexpr std::size_t kTable = PieceCoefficients::kMaxPieces;  // a piece table's entries
constexpr std::size_t kBatch = 256;                            // a batch's segments (integrate.cpp's kBatch)
inline __m256d allLanesPd() { return _mm256_castsi256_pd(_mm256_set1_epi32(-1)); }
inline __m256 allLanesPs() { return _mm256_castsi256_ps(_mm256_set1_epi32(-1)); }

// Lane j of a 16-entry table at piece[j] (pieces as 64-bit lanes for doubles, 32-bit for floats and integers):
// with AVX-512 a permute across the table held in registers (the same values), else a gather.
inline __m256d pieceLookup(const double* table, __m256i piece) {
#if UGVR_INTEGRATE_AVX512
    return _mm512_castpd512_pd256(_mm512_permutex2var_pd(_mm512_load_pd(table), _mm512_castsi256_si512(piece), _mm512_load_pd(table + 8)));
#else
    return gatherAvx2<kTable>(table, piece, allLanesPd());
#endif
}
inline __m128 pieceLookup4(const float* table, __m256i piece) {
#if UGVR_INTEGRATE_AVX512
    return _mm512_castps512_ps128(_mm512_permutexvar_ps(_mm512_castsi128_si512(_mm256_cvtepi64_epi32(piece)), _mm512_load_ps(table)));
#else
    return gatherAvx2<kTable>(table, piece, _mm_castsi128_ps(_mm_set1_epi32(-1)));
#endif
}
inline __m256 pieceLookup8(const float* table, __m256i piece) {
#if UGVR_INTEGRATE_AVX512
    return _mm512_castps512_ps256(_mm512_permutexvar_ps(_mm512_castsi256_si512(piece), _mm512_load_ps(table)));
#else
    return gatherAvx2<kTable>(table, piece, allLanesPs());
#endif
}
inline __m256i pieceLookup8(const std::int32_t* table, __m256i piece) {
#if UGVR_INTEGRATE_AVX512
    return _mm512_castsi512_si256(_mm512_permutexvar_epi32(_mm512_castsi256_si512(piece), _mm512_load_si512(table)));
#else
    return gatherAvx2<kTable>(table, piece, _mm256_set1_epi32(-1));
#endif
}

static_assert(sizeof(PlateauPiece) == 8 * sizeof(float), "PieceCoefficients reads PlateauPiece's floats as an array");

// Which of four segments (exponent terms a, b, their lengths; `crossing`: lanes that cross a breakpoint) the
// kernel leaves to the one-by-one integrator, and which of those the quadrature kernel takes, with how many panels.
inline LaneMasks laneMasksOf(__m256d a, __m256d b, __m256d length, unsigned crossing) {
    const __m256d r = _mm256_add_pd(a, _mm256_andnot_pd(_mm256_set1_pd(-0.0), b));
    auto below = [&](double limit) { return laneMask(_mm256_cmp_pd(r, _mm256_set1_pd(limit), _CMP_LT_OQ)); };
    const unsigned thick = laneMask(_mm256_cmp_pd(r, _mm256_set1_pd(kThinPiece), _CMP_GE_OQ));
    const unsigned empty = laneMask(_mm256_cmp_pd(length, _mm256_setzero_pd(), _CMP_NGT_UQ));
    const unsigned general = crossing | thick | empty;
    const unsigned quadrature = thick & ~(crossing | empty) & below(kQuadPiece);
    const unsigned onePanel = below(kOnePanelBelow), twoPanels = below(kTwoPanelsBelow);  // quadraturePanels
    return {general, {quadrature & onePanel, quadrature & twoPanels & ~onePanel, quadrature & ~twoPanels}, crossing};
}

// integrateEightWith's arithmetic on four segments: with the piece hint holding all four, each coefficient is
// broadcast; otherwise each lane's piece is counted and its coefficients gathered.
template <int Panels>
inline LaneMasks integrateFourWith(const PieceCoefficients& tables, Double4 s0, Double4 s1, Double4 length, Rgba* out,
                                   int& hint) {
    const __m256d lower = _mm256_set1_pd(tables.lower[hint]), upper = _mm256_set1_pd(tables.upper[hint]);
    const unsigned inHint = laneMask(_mm256_and_pd(
        _mm256_and_pd(_mm256_cmp_pd(s0.v, lower, _CMP_GE_OQ), _mm256_cmp_pd(s0.v, upper, _CMP_LT_OQ)),
        _mm256_and_pd(_mm256_cmp_pd(s1.v, lower, _CMP_GE_OQ), _mm256_cmp_pd(s1.v, upper, _CMP_LT_OQ))));
    unsigned crossing = 0;
    const bool uniform = inHint == 15;
    const int uniformPiece = hint;
    __m256i k0 = _mm256_setzero_si256();
    if (!uniform) {
        __m256i k1 = _mm256_setzero_si256();
        for (int j = 0; j < tables.breakpoints; ++j) {  // a true comparison is all ones: minus one is plus one
            const __m256d bp = _mm256_set1_pd(tables.breakpoint[j]);
            k0 = _mm256_sub_epi64(k0, _mm256_castpd_si256(_mm256_cmp_pd(s0.v, bp, _CMP_GE_OQ)));
            k1 = _mm256_sub_epi64(k1, _mm256_castpd_si256(_mm256_cmp_pd(s1.v, bp, _CMP_GE_OQ)));
        }
        crossing = ~laneMask(_mm256_castsi256_pd(_mm256_cmpeq_epi64(k0, k1))) & 15u;
        hint = static_cast<int>(_mm256_extract_epi64(k0, 3));
    }
    auto lookup = [&](int j) -> Double4 {
        return uniform ? _mm256_set1_pd(tables.coefficient[j][uniformPiece])
                       : pieceLookup(tables.coefficient[j], k0);
    };
    const Double4 ps0 = lookup(0), tau0 = lookup(1), dtau = lookup(2);
    const Double4 d0 = s0 - ps0, d1 = s1 - ps0;
    const __m256d zero = _mm256_setzero_pd();
    Double4 tauF = tau0 + d0 * dtau, tauB = tau0 + d1 * dtau;
    tauF = _mm256_blendv_pd(tauF.v, zero, _mm256_cmp_pd(tauF.v, zero, _CMP_LT_OQ));
    tauB = _mm256_blendv_pd(tauB.v, zero, _mm256_cmp_pd(tauB.v, zero, _CMP_LT_OQ));
    const Double4 a = tauF * length, b = Double4(0.5) * (tauB - tauF) * length;
    PsiTermsOf<Double4> t;
    if constexpr (Panels == 0) {
        // All four in one piece of constant extinction: b is +0 in every lane that counts (the others, of no
        // length, are redone one by one).
        if (uniform && tables.coefficient[2][uniformPiece] == 0)
            t = psiTermsThinConstantOf(a);
        else
            t = psiTermsThinOf(a, b);
    } else {
        t = psiTermsQuadratureOf<Panels>(a, b);
    }
    __m128 channel[4];
    for (int c = 0; c < 3; ++c) {
        const Double4 base = lookup(3 + c), slope = lookup(6 + c);
        const Double4 front = base + d0 * slope, back = base + d1 * slope;
        channel[c] = _mm256_cvtpd_ps((front * t.oneMinusPsi + back * t.psiMinusZeta).v);
    }
    channel[3] = _mm256_cvtpd_ps(t.oneMinusZeta.v);
    _MM_TRANSPOSE4_PS(channel[0], channel[1], channel[2], channel[3]);  // four (r, g, b, a)
    float* o = &out[0].r;
    for (int j = 0; j < 4; ++j) _mm_storeu_ps(o + 4 * j, channel[j]);
    LaneMasks masks = laneMasksOf(a.v, b.v, length.v, crossing);
    if constexpr (Panels == 0) {
        // Lanes on a thin plateau (constant extinction, onThinPlateau) take the single-precision formula
        // (integratePlateauOf, four float lanes), in place of the above.
        const unsigned constant = laneMask(_mm256_cmp_pd(dtau.v, zero, _CMP_EQ_OQ)) & ~crossing & 15u;
        if (constant) {
            auto field = [&](int f) -> Float4 {  // PlateauPiece's float f of each lane's piece
                return uniform ? _mm_set1_ps(tables.plateauField[f][uniformPiece]) : pieceLookup4(tables.plateauField[f], k0);
            };
            const Float4 tau32 = field(0), length32 = _mm256_cvtpd_ps(length.v);
            const unsigned thin = static_cast<unsigned>(_mm_movemask_ps(
                _mm_and_ps(_mm_cmpgt_ps(length32.v, _mm_setzero_ps()),
                           _mm_cmplt_ps((tau32 * length32).v, _mm_set1_ps(kThinPlateau)))));
            if (const unsigned plateau = constant & thin) {
                const Float4 rgb0[3] = {field(2), field(3), field(4)}, drgb[3] = {field(5), field(6), field(7)};
                const PlateauResult<Float4> c = integratePlateauOf(tau32, field(1), rgb0, drgb, Float4(_mm256_cvtpd_ps(s0.v)),
                                                                  Float4(_mm256_cvtpd_ps(s1.v)), length32);
                __m128 row[4] = {c.r.v, c.g.v, c.b.v, c.a.v};
                _MM_TRANSPOSE4_PS(row[0], row[1], row[2], row[3]);
                for (unsigned q = plateau; q; q &= q - 1) {
                    const int j = __builtin_ctz(q);
                    _mm_storeu_ps(o + 4 * j, row[j]);
                }
                masks.general &= ~plateau;
                for (unsigned& q : masks.quadrature) q &= ~plateau;
            }
        }
    }
    return masks;
}

// Two groups of four side by side, with the scalar operators lane by lane: the series below are long chains of
// dependent multiplies and adds, and two independent chains in flight keep the floating-point units busier than
// one (integrateFourWith's group takes about the chains' latency).
struct Double4Pair {
    __m256d lo, hi;
    Double4Pair() = default;
    Double4Pair(__m256d l, __m256d h) : lo(l), hi(h) {}
    explicit Double4Pair(double x) : lo(_mm256_set1_pd(x)), hi(lo) {}
};
inline Double4Pair operator+(Double4Pair a, Double4Pair b) { return {_mm256_add_pd(a.lo, b.lo), _mm256_add_pd(a.hi, b.hi)}; }
inline Double4Pair operator-(Double4Pair a, Double4Pair b) { return {_mm256_sub_pd(a.lo, b.lo), _mm256_sub_pd(a.hi, b.hi)}; }
inline Double4Pair operator*(Double4Pair a, Double4Pair b) { return {_mm256_mul_pd(a.lo, b.lo), _mm256_mul_pd(a.hi, b.hi)}; }

// Two groups' masks as one group of eight: group hi's bits four places up.
inline LaneMasks pairedMasks(const LaneMasks& lo, const LaneMasks& hi) {
    return {lo.general | hi.general << 4,
            {lo.quadrature[0] | hi.quadrature[0] << 4, lo.quadrature[1] | hi.quadrature[1] << 4,
             lo.quadrature[2] | hi.quadrature[2] << 4},
            lo.crossing | hi.crossing << 4};
}

// Eight segments all in piece `piece`, of varying extinction: integrateFourWith<0>'s arithmetic in that case
// (broadcast coefficients), the same expressions lane by lane, so the same bits.
inline LaneMasks integrateEightInPiece(const PieceCoefficients& tables, int piece, const double* s0p,
                                       const double* s1p, const double* lengthp, Rgba* out) {
    const Double4Pair s0(_mm256_loadu_pd(s0p), _mm256_loadu_pd(s0p + 4));
    const Double4Pair s1(_mm256_loadu_pd(s1p), _mm256_loadu_pd(s1p + 4));
    const Double4Pair length(_mm256_loadu_pd(lengthp), _mm256_loadu_pd(lengthp + 4));
    auto coefficient = [&](int j) { return Double4Pair(tables.coefficient[j][piece]); };
    const Double4Pair ps0 = coefficient(0), tau0 = coefficient(1), dtau = coefficient(2);
    const Double4Pair d0 = s0 - ps0, d1 = s1 - ps0;
    const __m256d zero = _mm256_setzero_pd();
    auto clampToZero = [&](Double4Pair x) {
        return Double4Pair(_mm256_blendv_pd(x.lo, zero, _mm256_cmp_pd(x.lo, zero, _CMP_LT_OQ)),
                           _mm256_blendv_pd(x.hi, zero, _mm256_cmp_pd(x.hi, zero, _CMP_LT_OQ)));
    };
    const Double4Pair tauF = clampToZero(tau0 + d0 * dtau), tauB = clampToZero(tau0 + d1 * dtau);
    const Double4Pair a = tauF * length, b = Double4Pair(0.5) * (tauB - tauF) * length;
    const PsiTermsOf<Double4Pair> t = psiTermsThinOf(a, b);
    __m128 channel[2][4];
    for (int c = 0; c < 3; ++c) {
        const Double4Pair base = coefficient(3 + c), slope = coefficient(6 + c);
        const Double4Pair front = base + d0 * slope, back = base + d1 * slope;
        const Double4Pair v = front * t.oneMinusPsi + back * t.psiMinusZeta;
        channel[0][c] = _mm256_cvtpd_ps(v.lo);
        channel[1][c] = _mm256_cvtpd_ps(v.hi);
    }
    channel[0][3] = _mm256_cvtpd_ps(t.oneMinusZeta.lo);
    channel[1][3] = _mm256_cvtpd_ps(t.oneMinusZeta.hi);
    float* o = &out[0].r;
    for (int h = 0; h < 2; ++h) {
        _MM_TRANSPOSE4_PS(channel[h][0], channel[h][1], channel[h][2], channel[h][3]);  // four (r, g, b, a)
        for (int j = 0; j < 4; ++j) _mm_storeu_ps(o + 16 * h + 4 * j, channel[h][j]);
    }
    // No lane crosses a breakpoint.
    return pairedMasks(laneMasksOf(a.lo, b.lo, length.lo, 0), laneMasksOf(a.hi, b.hi, length.hi, 0));
}

inline __m256 narrowEight(const double* p) {
    return _mm256_set_m128(_mm256_cvtpd_ps(_mm256_loadu_pd(p + 4)), _mm256_cvtpd_ps(_mm256_loadu_pd(p)));
}

// Eight results, lane j's (r, g, b, a) into out[j]: the 8 x 4 transpose.
inline void storeEight(const PlateauResult<Float8>& c, Rgba* out) {
    const __m256 rg0 = _mm256_unpacklo_ps(c.r.v, c.g.v), rg1 = _mm256_unpackhi_ps(c.r.v, c.g.v);
    const __m256 ba0 = _mm256_unpacklo_ps(c.b.v, c.a.v), ba1 = _mm256_unpackhi_ps(c.b.v, c.a.v);
    const __m256 q0 = _mm256_shuffle_ps(rg0, ba0, _MM_SHUFFLE(1, 0, 1, 0)), q1 = _mm256_shuffle_ps(rg0, ba0, _MM_SHUFFLE(3, 2, 3, 2));
    const __m256 q2 = _mm256_shuffle_ps(rg1, ba1, _MM_SHUFFLE(1, 0, 1, 0)), q3 = _mm256_shuffle_ps(rg1, ba1, _MM_SHUFFLE(3, 2, 3, 2));
    float* o = &out[0].r;
    _mm256_storeu_ps(o, _mm256_permute2f128_ps(q0, q1, 0x20));
    _mm256_storeu_ps(o + 8, _mm256_permute2f128_ps(q2, q3, 0x20));
    _mm256_storeu_ps(o + 16, _mm256_permute2f128_ps(q0, q1, 0x31));
    _mm256_storeu_ps(o + 24, _mm256_permute2f128_ps(q2, q3, 0x31));
}

// The lanes thin on a plateau of extinction tau (onThinPlateau).
inline unsigned thinLanes(Float8 tau, Float8 length) {
    return static_cast<unsigned>(_mm256_movemask_ps(_mm256_and_ps(
        _mm256_cmp_ps(length.v, _mm256_setzero_ps(), _CMP_GT_OQ), _mm256_cmp_ps((tau * length).v, _mm256_set1_ps(kThinPlateau), _CMP_LT_OQ))));
}
// Eight segments on plateaus (pieces of constant extinction), lane j on the piece whose PlateauPiece floats are
// lane j of piece[0 .. 8), from their float scalars and lengths: integratePlateauOf in eight float lanes. Returns
// the lanes that are not thin in float, whose results the caller replaces.
inline unsigned integratePlateauFloats(const Float8 (&piece)[8], Float8 s0, Float8 s1, Float8 length, Rgba* out) {
    const Float8 rgb0[3] = {piece[2], piece[3], piece[4]}, drgb[3] = {piece[5], piece[6], piece[7]};
    storeEight(integratePlateauOf(piece[0], piece[1], rgb0, drgb, s0, s1, length), out);
    return ~thinLanes(piece[0], length) & 255u;
}
// The same from the batch's arrays (the scalars and lengths were floats before the batch widened them, so narrowing
// them is exact).
inline unsigned integratePlateauEight(const Float8 (&piece)[8], const double* s0p, const double* s1p,
                                      const double* lengthp, Rgba* out) {
    return integratePlateauFloats(piece, narrowEight(s0p), narrowEight(s1p), narrowEight(lengthp), out);
}

// Eight segments all in piece `piece`, of constant extinction: integratePlateauEight. Lanes not thin in float are
// left to the others: the quadrature pass where thick in double as the one-by-one integrator judges it, else one
// by one.
inline LaneMasks integrateEightPlateau(const PieceCoefficients& tables, int piece, const double* s0p,
                                       const double* s1p, const double* lengthp, Rgba* out) {
    const float* f = &tables.plateau[piece].tau;
    const Float8 numbers[8] = {Float8(f[0]), Float8(f[1]), Float8(f[2]), Float8(f[3]),
                               Float8(f[4]), Float8(f[5]), Float8(f[6]), Float8(f[7])};
    const unsigned others = integratePlateauEight(numbers, s0p, s1p, lengthp, out);
    if (!others) return {0, {0, 0, 0}};
    // Classified as the double kernels do (the one-by-one integrator's double a); the thin plateau lanes'
    // results stand.
    const __m256d tau64 = _mm256_set1_pd(std::max(tables.coefficient[1][piece], 0.0));
    const __m256d a0 = _mm256_mul_pd(tau64, _mm256_loadu_pd(lengthp)), a1 = _mm256_mul_pd(tau64, _mm256_loadu_pd(lengthp + 4));
    LaneMasks m = pairedMasks(laneMasksOf(a0, _mm256_setzero_pd(), _mm256_loadu_pd(lengthp), 0),
                              laneMasksOf(a1, _mm256_setzero_pd(), _mm256_loadu_pd(lengthp + 4), 0));
    m.general = others;
    for (unsigned& q : m.quadrature) q &= others;
    return m;
}

// Each of eight float scalars' piece, counted against each breakpoint's float ceiling: for float scalars the
// double comparison (pieceOf) exactly.
inline __m256i pieceOfEight(const PieceCoefficients& tables, __m256 s) {
    __m256i k = _mm256_setzero_si256();
    for (int j = 0; j < tables.breakpoints; ++j)  // a true comparison is all ones: minus one is plus one
        k = _mm256_sub_epi32(k, _mm256_castps_si256(_mm256_cmp_ps(s, _mm256_set1_ps(tables.breakpointCeiling[j]), _CMP_GE_OQ)));
    return k;
}
// Eight segments, lane j within piece k[j], in single precision: integratePlateauOf on the plateau lanes,
// integrateRampOf on the others, each with its piece's numbers (looked up), into c. Returns the lanes thin in
// float (onThinPlateau, onThinRamp): the ones whose result stands.
// (Always inlined: out of line its eight-lane arguments go through memory.)
[[gnu::always_inline]] inline unsigned integrateThinEight(const PieceCoefficients& tables, __m256i k, Float8 s0, Float8 s1,
                                                          Float8 length, PlateauResult<Float8>& c) {
    const unsigned constant =
        static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_sub_epi32(_mm256_setzero_si256(), pieceLookup8(tables.constantExtinction, k)))));
    Float8 f[8];
    for (int j = 0; j < 8; ++j) f[j] = pieceLookup8(tables.plateauField[j], k);
    const Float8 rgb0[3] = {f[2], f[3], f[4]}, drgb[3] = {f[5], f[6], f[7]};
    unsigned thin = 0;
    if (constant) {
        c = integratePlateauOf(f[0], f[1], rgb0, drgb, s0, s1, length);
        thin = thinLanes(f[0], length) & constant;
    }
    if (constant != 255u) {
        Float8 exponent;
        const PlateauResult<Float8> r = integrateRampOf(Float8(pieceLookup8(tables.rampField[0], k)), Float8(pieceLookup8(tables.rampField[1], k)),
                                                        Float8(pieceLookup8(tables.rampField[2], k)), f[1], rgb0, drgb, s0, s1,
                                                        length, exponent);
        const unsigned ramp = ~constant & 255u;
        if (!constant) {
            c = r;
        } else {
            const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
            const __m256 take = _mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(static_cast<int>(ramp)), bit), bit));
            c.r = _mm256_blendv_ps(c.r.v, r.r.v, take);
            c.g = _mm256_blendv_ps(c.g.v, r.g.v, take);
            c.b = _mm256_blendv_ps(c.b.v, r.b.v, take);
            c.a = _mm256_blendv_ps(c.a.v, r.a.v, take);
        }
        const unsigned thinRamp = static_cast<unsigned>(_mm256_movemask_ps(
            _mm256_and_ps(_mm256_cmp_ps(length.v, _mm256_setzero_ps(), _CMP_GT_OQ),
                          _mm256_cmp_ps(exponent.v, _mm256_set1_ps(kThinRamp), _CMP_LT_OQ))));
        thin |= thinRamp & ramp;
    }
    return thin;
}
#if !UGVR_INTEGRATE_AVX512
// integrateAcrossPlateaus on eight segments at once (AVX2), each given by its record's index, into result: the same
// expressions lane by lane (each part through integrateThinEight, as integrateAcrossSixteen's through
// integrateThinSixteen), the same bits. Returns the lanes it could not do (not one breakpoint crossed, or a part
// not thin in float), which the caller does one by one.
inline unsigned integrateAcrossEight(const PieceCoefficients& tables, const RaySegment* seg, const std::uint32_t* index,
                                     Rgba* result) {
    constexpr int kFloats = sizeof(RaySegment) / sizeof(float);
    const __m256i at = _mm256_mullo_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(index)), _mm256_set1_epi32(kFloats));
    const float* base = reinterpret_cast<const float*>(seg);
    auto gather = [&](int field) { return gatherAvx2<kBatch * kFloats>(base, _mm256_add_epi32(at, _mm256_set1_epi32(field)), allLanesPs()); };
    const Float8 sf = gather(3), sb = gather(4), length = gather(2) - gather(1);
    const __m256i kf = pieceOfEight(tables, sf.v), kb = pieceOfEight(tables, sb.v);
    const __m256i kd = _mm256_sub_epi32(kf, kb);
    const unsigned adjacent = static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(
        _mm256_or_si256(_mm256_cmpeq_epi32(kd, _mm256_set1_epi32(1)), _mm256_cmpeq_epi32(kd, _mm256_set1_epi32(-1))))));
    const Float8 split = pieceLookup8(tables.breakpointFloat, _mm256_min_epi32(kf, kb));
    const Float8 front = length * Float8(_mm256_div_ps(magnitude(split - sf).v, magnitude(sb - sf).v));
    const Float8 back = length - front;
    PlateauResult<Float8> c0, c1;
    const unsigned thinF = integrateThinEight(tables, kf, sf, split, front, c0);
    const unsigned thinB = integrateThinEight(tables, kb, split, sb, back, c1);
    auto constantOf = [&](__m256i k) {
        return static_cast<unsigned>(_mm256_movemask_ps(
            _mm256_castsi256_ps(_mm256_sub_epi32(_mm256_setzero_si256(), pieceLookup8(tables.constantExtinction, k)))));
    };
    // Both plateaus: thin for the larger extinction over the whole length (onThinPlateau); else each part's own.
    const unsigned bothPlateaus = constantOf(kf) & constantOf(kb);
    unsigned plateauThin = 0;
    if (bothPlateaus)
        plateauThin = thinLanes(_mm256_max_ps(pieceLookup8(tables.plateauField[0], kf), pieceLookup8(tables.plateauField[0], kb)), length);
    const unsigned done = adjacent & ((bothPlateaus & plateauThin) | (~bothPlateaus & thinF & thinB));
    const Float8 t = Float8(1.0f) - c0.a;
    storeEight(PlateauResult<Float8>{c0.r + t * c1.r, c0.g + t * c1.g, c0.b + t * c1.b, c0.a + t * c1.a}, result);
    return ~done & 255u;
}
#endif
#if UGVR_INTEGRATE_AVX512
// integrateFourWith<0> on eight segments at once (AVX-512): the same expressions lane by lane, each lane's piece
// counted and its numbers looked up as there (pieceLookup), so the same bits; the hint follows lane 7's piece, as
// integrateFourWith's second group of four leaves it.
inline LaneMasks integrateEightWith(const PieceCoefficients& tables, const double* s0p, const double* s1p,
                                    const double* lengthp, Rgba* out, int& hint) {
    const Double8 s0 = _mm512_loadu_pd(s0p), s1 = _mm512_loadu_pd(s1p), length = _mm512_loadu_pd(lengthp);
    const __m512d lower = _mm512_set1_pd(tables.lower[hint]), upper = _mm512_set1_pd(tables.upper[hint]);
    auto inHint = [&](Double8 x) {
        return laneBits(static_cast<__mmask8>(_mm512_cmp_pd_mask(x.v, lower, _CMP_GE_OQ) & _mm512_cmp_pd_mask(x.v, upper, _CMP_LT_OQ)));
    };
    const bool uniform = (inHint(s0) & inHint(s1)) == 255u;
    const int uniformPiece = hint;
    unsigned crossing = 0;
    __m512i k0 = _mm512_setzero_si512();
    if (!uniform) {
        __m512i k1 = _mm512_setzero_si512();
        const __m512i one = _mm512_set1_epi64(1);
        for (int j = 0; j < tables.breakpoints; ++j) {
            const __m512d bp = _mm512_set1_pd(tables.breakpoint[j]);
            k0 = _mm512_mask_add_epi64(k0, _mm512_cmp_pd_mask(s0.v, bp, _CMP_GE_OQ), k0, one);
            k1 = _mm512_mask_add_epi64(k1, _mm512_cmp_pd_mask(s1.v, bp, _CMP_GE_OQ), k1, one);
        }
        crossing = laneBits(_mm512_cmpneq_epi64_mask(k0, k1));
        hint = static_cast<int>(_mm_extract_epi64(_mm512_extracti64x2_epi64(k0, 3), 1));
    }
    auto lookup = [&](int j) -> Double8 {
        const double* c = tables.coefficient[j];
        return uniform ? _mm512_set1_pd(c[uniformPiece]) : _mm512_permutex2var_pd(_mm512_load_pd(c), k0, _mm512_load_pd(c + 8));
    };
    const Double8 ps0 = lookup(0), tau0 = lookup(1), dtau = lookup(2);
    const Double8 d0 = s0 - ps0, d1 = s1 - ps0;
    const __m512d zero = _mm512_setzero_pd();
    Double8 tauF = tau0 + d0 * dtau, tauB = tau0 + d1 * dtau;
    tauF = _mm512_mask_mov_pd(tauF.v, _mm512_cmp_pd_mask(tauF.v, zero, _CMP_LT_OQ), zero);
    tauB = _mm512_mask_mov_pd(tauB.v, _mm512_cmp_pd_mask(tauB.v, zero, _CMP_LT_OQ), zero);
    const Double8 a = tauF * length, b = Double8(0.5) * (tauB - tauF) * length;
    const PsiTermsOf<Double8> t = uniform && tables.coefficient[2][uniformPiece] == 0 ? psiTermsThinConstantOf(a) : psiTermsThinOf(a, b);
    __m256 channel[4];
    for (int c = 0; c < 3; ++c) {
        const Double8 base = lookup(3 + c), slope = lookup(6 + c);
        const Double8 front = base + d0 * slope, back = base + d1 * slope;
        channel[c] = _mm512_cvtpd_ps((front * t.oneMinusPsi + back * t.psiMinusZeta).v);
    }
    channel[3] = _mm512_cvtpd_ps(t.oneMinusZeta.v);
    // laneMasksOf, eight lanes.
    const __m512d r = _mm512_add_pd(a.v, _mm512_abs_pd(b.v));
    auto below = [&](double limit) { return laneBits(_mm512_cmp_pd_mask(r, _mm512_set1_pd(limit), _CMP_LT_OQ)); };
    const unsigned thick = laneBits(_mm512_cmp_pd_mask(r, _mm512_set1_pd(kThinPiece), _CMP_GE_OQ));
    const unsigned empty = laneBits(_mm512_cmp_pd_mask(length.v, zero, _CMP_NGT_UQ));
    const unsigned quadrature = thick & ~(crossing | empty) & below(kQuadPiece);
    const unsigned onePanel = below(kOnePanelBelow), twoPanels = below(kTwoPanelsBelow);
    LaneMasks masks{crossing | thick | empty, {quadrature & onePanel, quadrature & twoPanels & ~onePanel, quadrature & ~twoPanels},
                    crossing};
    // Lanes on a thin plateau take the single-precision formula (integratePlateauOf), as in integrateFourWith.
    const unsigned constant = laneBits(_mm512_cmp_pd_mask(dtau.v, zero, _CMP_EQ_OQ)) & ~crossing;
    if (constant) {
        const __m256i piece32 = _mm512_cvtepi64_epi32(k0);
        auto field = [&](int f) -> Float8 {
            return uniform ? _mm256_set1_ps(tables.plateauField[f][uniformPiece]) : pieceLookup8(tables.plateauField[f], piece32);
        };
        const Float8 tau32 = field(0), length32 = _mm512_cvtpd_ps(length.v);
        const unsigned thin = laneBits(static_cast<__mmask8>(_mm256_cmp_ps_mask(length32.v, _mm256_setzero_ps(), _CMP_GT_OQ) &
                                                            _mm256_cmp_ps_mask((tau32 * length32).v, _mm256_set1_ps(kThinPlateau), _CMP_LT_OQ)));
        if (const unsigned plateau = constant & thin) {
            const Float8 rgb0[3] = {field(2), field(3), field(4)}, drgb[3] = {field(5), field(6), field(7)};
            const PlateauResult<Float8> c = integratePlateauOf(tau32, field(1), rgb0, drgb, Float8(_mm512_cvtpd_ps(s0.v)),
                                                               Float8(_mm512_cvtpd_ps(s1.v)), length32);
            const __mmask8 m = static_cast<__mmask8>(plateau);
            channel[0] = _mm256_mask_blend_ps(m, channel[0], c.r.v);
            channel[1] = _mm256_mask_blend_ps(m, channel[1], c.g.v);
            channel[2] = _mm256_mask_blend_ps(m, channel[2], c.b.v);
            channel[3] = _mm256_mask_blend_ps(m, channel[3], c.a.v);
            masks.general &= ~plateau;
            for (unsigned& q : masks.quadrature) q &= ~plateau;
        }
    }
    storeEight(PlateauResult<Float8>{channel[0], channel[1], channel[2], channel[3]}, out);
    return masks;
}
#endif

// Eight segments: where all lie on the hint's plateau, integrateEightPlateau. Else each lane's piece is counted and
// every lane within one piece and thin in float takes the float result (integrateThinEight, plateau or ramp: the
// one-by-one integrator's choice); where that is all eight, but for lanes across a breakpoint (left to the crossing
// pass) and lanes of no length, the group is done (plateaus next to each other differ in colour only, and a ramp's
// segments are nearly all thin), else the double kernels do it and those lanes keep
// the float result: with AVX-512 integrateEightWith, else both groups of four at once where all lie in the hint's
// piece, integrateFourWith on each in turn otherwise.
inline LaneMasks integrateEightAvx2(const PieceCoefficients& tables, const double* s0, const double* s1,
                                    const double* length, Rgba* out, int& hint) {
    const __m256d lower = _mm256_set1_pd(tables.lower[hint]), upper = _mm256_set1_pd(tables.upper[hint]);
    auto inHint = [&](const double* p) {
        const __m256d x = _mm256_loadu_pd(p), y = _mm256_loadu_pd(p + 4);
        return _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(x, lower, _CMP_GE_OQ), _mm256_cmp_pd(x, upper, _CMP_LT_OQ)),
                             _mm256_and_pd(_mm256_cmp_pd(y, lower, _CMP_GE_OQ), _mm256_cmp_pd(y, upper, _CMP_LT_OQ)));
    };
    const bool inHintPiece = laneMask(_mm256_and_pd(inHint(s0), inHint(s1))) == 15;
    if (inHintPiece && tables.coefficient[2][hint] == 0) return integrateEightPlateau(tables, hint, s0, s1, length, out);
    const __m256 s0f = narrowEight(s0), s1f = narrowEight(s1);
    // Each lane's piece: the hint's where all eight lie in it (a ramp's runs), else counted.
    __m256i k0 = _mm256_set1_epi32(hint);
    unsigned inPiece = 255u;
    if (!inHintPiece) {
        k0 = pieceOfEight(tables, s0f);
        inPiece = static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(k0, pieceOfEight(tables, s1f)))));
    }
    PlateauResult<Float8> c;
    const Float8 length32 = narrowEight(length);
    const unsigned thin = integrateThinEight(tables, k0, s0f, s1f, length32, c) & inPiece;
    // Where the others all cross a breakpoint (the crossing pass takes them) or have no length (nothing), the group
    // is done without the double kernels.
    const __m256 empty = _mm256_cmp_ps(length32.v, _mm256_setzero_ps(), _CMP_NGT_UQ);
    const unsigned emptyLanes = static_cast<unsigned>(_mm256_movemask_ps(empty));
    const unsigned crossing = ~(inPiece | emptyLanes) & 255u;
    if ((thin | crossing | emptyLanes) == 255u) {
        if (emptyLanes) {  // (never thin: that needs some length)
            const __m256 zero = _mm256_setzero_ps();
            c = PlateauResult<Float8>{_mm256_blendv_ps(c.r.v, zero, empty), _mm256_blendv_ps(c.g.v, zero, empty),
                                      _mm256_blendv_ps(c.b.v, zero, empty), _mm256_blendv_ps(c.a.v, zero, empty)};
        }
        storeEight(c, out);
        hint = _mm256_extract_epi32(k0, 7);
        return {crossing, {0, 0, 0}, crossing};
    }
#if UGVR_INTEGRATE_AVX512
    LaneMasks m = integrateEightWith(tables, s0, s1, length, out, hint);
#else
    LaneMasks m;
    if (inHintPiece) {
        m = integrateEightInPiece(tables, hint, s0, s1, length, out);
    } else {
        const LaneMasks lo = integrateFourWith<0>(tables, _mm256_loadu_pd(s0), _mm256_loadu_pd(s1), _mm256_loadu_pd(length),
                                                  out, hint);
        const LaneMasks hi = integrateFourWith<0>(tables, _mm256_loadu_pd(s0 + 4), _mm256_loadu_pd(s1 + 4),
                                                  _mm256_loadu_pd(length + 4), out + 4, hint);
        m = pairedMasks(lo, hi);
    }
#endif
    if (thin) {
        alignas(32) float r[4][8];
        _mm256_store_ps(r[0], c.r.v);
        _mm256_store_ps(r[1], c.g.v);
        _mm256_store_ps(r[2], c.b.v);
        _mm256_store_ps(r[3], c.a.v);
        for (unsigned t = thin; t; t &= t - 1) {
            const int j = __builtin_ctz(t);
            out[j] = Rgba{r[0][j], r[1][j], r[2][j], r[3][j]};
        }
        m.general &= ~thin;
        for (unsigned& q : m.quadrature) q &= ~thin;
    }
    return m;
}

// Eight segments' scalars and lengths from their 20-byte records into the batch's arrays (the scalar loop's
// values). Field f of record j is float 5 j + f of the 40: in register (5 j + f) / 8, lane (5 j + f) % 8, and
// since 5 j mod 8 runs over all eight lanes, four blends gather a field's eight values into one register (each
// lane from its register) and one permute puts them in record order: five operations a field, where the scalar
// loop takes about a dozen instructions a segment.
template <int Field>
inline __m256 recordField(const __m256 (&r)[5]) {
    constexpr auto laneMask = [](int reg) {
        int mask = 0;
        for (int j = 0; j < 8; ++j)
            if ((5 * j + Field) / 8 == reg) mask |= 1 << ((5 * j + Field) % 8);
        return mask;
    };
    __m256 v = r[0];
    v = _mm256_blend_ps(v, r[1], laneMask(1));
    v = _mm256_blend_ps(v, r[2], laneMask(2));
    v = _mm256_blend_ps(v, r[3], laneMask(3));
    v = _mm256_blend_ps(v, r[4], laneMask(4));
    constexpr auto lane = [](int j) { return (5 * j + Field) % 8; };
    return _mm256_permutevar8x32_ps(v, _mm256_setr_epi32(lane(0), lane(1), lane(2), lane(3), lane(4), lane(5), lane(6), lane(7)));
}
inline void unpackEightAvx2(const RaySegment* seg, double* s0, double* s1, double* length) {
    const float* p = reinterpret_cast<const float*>(seg);
    const __m256 r[5] = {_mm256_loadu_ps(p), _mm256_loadu_ps(p + 8), _mm256_loadu_ps(p + 16), _mm256_loadu_ps(p + 24),
                         _mm256_loadu_ps(p + 32)};
    auto store = [](double* to, __m256 v) {
        _mm256_storeu_pd(to, _mm256_cvtps_pd(_mm256_castps256_ps128(v)));
        _mm256_storeu_pd(to + 4, _mm256_cvtps_pd(_mm256_extractf128_ps(v, 1)));
    };
    store(length, _mm256_sub_ps(recordField<2>(r), recordField<1>(r)));
    store(s0, recordField<3>(r));
    store(s1, recordField<4>(r));
}

// Up to four segments given by index (count of them; the rest of the lanes repeat the first), by quadrature.
template <int Panels>
inline void integrateFourQuadrature(const PieceCoefficients& tables, const double* s0, const double* s1,
                                    const double* length, const std::uint32_t* index, std::size_t count, Rgba* o,
                                    int& hint) {
    alignas(16) std::int32_t lanes[4];
    for (std::size_t j = 0; j < 4; ++j) lanes[j] = static_cast<std::int32_t>(index[j < count ? j : 0]);
    const __m128i at = _mm_load_si128(reinterpret_cast<const __m128i*>(lanes));
    Rgba result[4];
#if UGVR_INTEGRATE_AVX512
    integrateFourWith<Panels>(tables, _mm256_i32gather_pd(s0, at, 8), _mm256_i32gather_pd(s1, at, 8),
                              _mm256_i32gather_pd(length, at, 8), result, hint);
#else
    integrateFourWith<Panels>(tables, gatherAvx2<kBatch>(s0, at, allLanesPd()), gatherAvx2<kBatch>(s1, at, allLanesPd()),
                              gatherAvx2<kBatch>(length, at, allLanesPd()), result, hint);
#endif
    for (std::size_t j = 0; j < count; ++j) o[index[j]] = result[j];
}

// Eight segments straight from their records, where all eight lie in the hint's piece, a plateau, and are thin in
// float (most groups of the shared scenes): integratePlateauFloats' arithmetic on the records' own floats, without
// widening them into the batch's arrays and narrowing them back, and the piece tested in float against its bounds'
// float ceilings (pieceOfSegment's double comparisons exactly). The same bits as the general way. False, nothing
// written, where any of the eight is not so; the group then goes the general way.
inline bool integratePlateauRecords(const PieceCoefficients& tables, int hint, const RaySegment* seg, Rgba* out) {
    if (tables.coefficient[2][hint] != 0) return false;
    const float* p = reinterpret_cast<const float*>(seg);
    const __m256 r[5] = {_mm256_loadu_ps(p), _mm256_loadu_ps(p + 8), _mm256_loadu_ps(p + 16), _mm256_loadu_ps(p + 24),
                         _mm256_loadu_ps(p + 32)};
    const __m256 s0 = recordField<3>(r), s1 = recordField<4>(r);
    const __m256 lower = _mm256_set1_ps(tables.lowerCeiling[hint]), upper = _mm256_set1_ps(tables.upperCeiling[hint]);
    auto inPiece = [&](__m256 s) {
        return _mm256_andnot_ps(_mm256_cmp_ps(s, upper, _CMP_GE_OQ), _mm256_cmp_ps(s, lower, _CMP_GE_OQ));
    };
    if (_mm256_movemask_ps(_mm256_and_ps(inPiece(s0), inPiece(s1))) != 255) return false;
    const float* f = &tables.plateau[hint].tau;
    const Float8 tau(f[0]), length = _mm256_sub_ps(recordField<2>(r), recordField<1>(r));
    if (thinLanes(tau, length) != 255) return false;
    const Float8 rgb0[3] = {Float8(f[2]), Float8(f[3]), Float8(f[4])}, drgb[3] = {Float8(f[5]), Float8(f[6]), Float8(f[7])};
    storeEight(integratePlateauOf(tau, Float8(f[1]), rgb0, drgb, Float8(s0), Float8(s1), length), out);
    return true;
}

#if UGVR_INTEGRATE_AVX512
// integratePlateauRecords on sixteen records at once (AVX-512): the same tests and arithmetic lane by lane, the
// same bits; false, nothing written, where any of the sixteen is not thin on the hint's plateau.
template <int Field>
inline __m512 recordFieldSixteen(const __m512 (&r)[5]) {
    // Field f of record j is float 5 j + f of the 80: register (5 j + f) / 16, lane (5 j + f) % 16; 5 j mod 16
    // runs over all sixteen lanes, so four blends and one permute gather a field (as recordField does for eight).
    constexpr auto laneMask = [](int reg) {
        unsigned mask = 0;
        for (int j = 0; j < 16; ++j)
            if ((5 * j + Field) / 16 == reg) mask |= 1u << ((5 * j + Field) % 16);
        return static_cast<__mmask16>(mask);
    };
    __m512 v = r[0];
    v = _mm512_mask_blend_ps(laneMask(1), v, r[1]);
    v = _mm512_mask_blend_ps(laneMask(2), v, r[2]);
    v = _mm512_mask_blend_ps(laneMask(3), v, r[3]);
    v = _mm512_mask_blend_ps(laneMask(4), v, r[4]);
    constexpr auto lane = [](int j) { return (5 * j + Field) % 16; };
    return _mm512_permutexvar_ps(_mm512_setr_epi32(lane(0), lane(1), lane(2), lane(3), lane(4), lane(5), lane(6), lane(7), lane(8),
                                                   lane(9), lane(10), lane(11), lane(12), lane(13), lane(14), lane(15)),
                                 v);
}
// Sixteen results, lane j's (r, g, b, a) into out[j]: the 16 x 4 transpose, in 128-bit lanes as storeEight's and
// then across them (twenty instructions where two storeEight took forty).
inline void storeSixteen(const PlateauResult<Float16>& c, Rgba* out) {
    const __m512 rg0 = _mm512_unpacklo_ps(c.r.v, c.g.v), rg1 = _mm512_unpackhi_ps(c.r.v, c.g.v);
    const __m512 ba0 = _mm512_unpacklo_ps(c.b.v, c.a.v), ba1 = _mm512_unpackhi_ps(c.b.v, c.a.v);
    // Pixels 0 4 8 12, 1 5 9 13, 2 6 10 14 and 3 7 11 15, one a 128-bit lane.
    const __m512 q0 = _mm512_shuffle_ps(rg0, ba0, _MM_SHUFFLE(1, 0, 1, 0)), q1 = _mm512_shuffle_ps(rg0, ba0, _MM_SHUFFLE(3, 2, 3, 2));
    const __m512 q2 = _mm512_shuffle_ps(rg1, ba1, _MM_SHUFFLE(1, 0, 1, 0)), q3 = _mm512_shuffle_ps(rg1, ba1, _MM_SHUFFLE(3, 2, 3, 2));
    // 0 4 1 5, 2 6 3 7, 8 12 9 13, 10 14 11 15.
    const __m512 t0 = _mm512_shuffle_f32x4(q0, q1, _MM_SHUFFLE(1, 0, 1, 0)), t1 = _mm512_shuffle_f32x4(q2, q3, _MM_SHUFFLE(1, 0, 1, 0));
    const __m512 t2 = _mm512_shuffle_f32x4(q0, q1, _MM_SHUFFLE(3, 2, 3, 2)), t3 = _mm512_shuffle_f32x4(q2, q3, _MM_SHUFFLE(3, 2, 3, 2));
    float* o = &out[0].r;
    _mm512_storeu_ps(o, _mm512_shuffle_f32x4(t0, t1, _MM_SHUFFLE(2, 0, 2, 0)));
    _mm512_storeu_ps(o + 16, _mm512_shuffle_f32x4(t0, t1, _MM_SHUFFLE(3, 1, 3, 1)));
    _mm512_storeu_ps(o + 32, _mm512_shuffle_f32x4(t2, t3, _MM_SHUFFLE(2, 0, 2, 0)));
    _mm512_storeu_ps(o + 48, _mm512_shuffle_f32x4(t2, t3, _MM_SHUFFLE(3, 1, 3, 1)));
}
// Each lane's piece of two sixteen-lane float scalars, counted against each breakpoint's float ceiling (for float
// scalars the double comparison, pieceOf, exactly).
inline void piecesOfSixteen(const PieceCoefficients& tables, __m512 s0, __m512 s1, __m512i& k0, __m512i& k1) {
    k0 = k1 = _mm512_setzero_si512();
    const __m512i one = _mm512_set1_epi32(1);
    for (int j = 0; j < tables.breakpoints; ++j) {
        const __m512 bp = _mm512_set1_ps(tables.breakpointCeiling[j]);
        k0 = _mm512_mask_add_epi32(k0, _mm512_cmp_ps_mask(s0, bp, _CMP_GE_OQ), k0, one);
        k1 = _mm512_mask_add_epi32(k1, _mm512_cmp_ps_mask(s1, bp, _CMP_GE_OQ), k1, one);
    }
}
// Sixteen segments (or parts), lane j within piece k[j] from scalar x to y over `length`, in single precision: the
// plateau formula on the lanes whose piece is a plateau (`constant`), the ramp formula on the others, each
// with its piece's numbers permuted from the 16-entry tables. thin gets the lanes thin in float by their own
// test (onThinPlateau, onThinRamp; `positive`: length > 0), tau the plateau extinction of each lane's piece.
// (Always inlined: out of line its sixteen-lane arguments go through memory, 2 % of the close-up's frame time.)
[[gnu::always_inline]] inline PlateauResult<Float16> integrateThinSixteen(const PieceCoefficients& tables, __m512i k,
                                                                         unsigned constant, Float16 x, Float16 y,
                                                                         Float16 length, __mmask16 positive,
                                                                         unsigned& thin, Float16& tau) {
    auto field = [&](const float* table) { return Float16(_mm512_permutexvar_ps(k, _mm512_load_ps(table))); };
    tau = field(tables.plateauField[0]);
    const Float16 ps0 = field(tables.plateauField[1]);
    const Float16 rgb0[3] = {field(tables.plateauField[2]), field(tables.plateauField[3]), field(tables.plateauField[4])};
    const Float16 drgb[3] = {field(tables.plateauField[5]), field(tables.plateauField[6]), field(tables.plateauField[7])};
    PlateauResult<Float16> c;
    thin = 0;
    if (constant) {
        c = integratePlateauOf(tau, ps0, rgb0, drgb, x, y, length);
        thin = constant & laneBits(static_cast<__mmask16>(
                              positive & _mm512_cmp_ps_mask((tau * length).v, _mm512_set1_ps(kThinPlateau), _CMP_LT_OQ)));
    }
    if (constant != 0xFFFFu) {
        Float16 exponent;
        const PlateauResult<Float16> r = integrateRampOf(field(tables.rampField[0]), field(tables.rampField[1]),
                                                         field(tables.rampField[2]), ps0, rgb0, drgb, x, y, length, exponent);
        const unsigned others = ~constant & 0xFFFFu;
        thin |= others & laneBits(static_cast<__mmask16>(
                             positive & _mm512_cmp_ps_mask(exponent.v, _mm512_set1_ps(kThinRamp), _CMP_LT_OQ)));
        if (!constant) {
            c = r;
        } else {
            const __mmask16 take = static_cast<__mmask16>(others);
            c.r = _mm512_mask_mov_ps(c.r.v, take, r.r.v);
            c.g = _mm512_mask_mov_ps(c.g.v, take, r.g.v);
            c.b = _mm512_mask_mov_ps(c.b.v, take, r.b.v);
            c.a = _mm512_mask_mov_ps(c.a.v, take, r.a.v);
        }
    }
    return c;
}
inline unsigned integrateThinRecordsSixteen(const PieceCoefficients& tables, int& hint, const RaySegment* seg, Rgba* out,
                                            unsigned& crossingLanes) {
    const float* p = reinterpret_cast<const float*>(seg);
    const __m512 r[5] = {_mm512_loadu_ps(p), _mm512_loadu_ps(p + 16), _mm512_loadu_ps(p + 32), _mm512_loadu_ps(p + 48),
                         _mm512_loadu_ps(p + 64)};
    const __m512 s0 = recordFieldSixteen<3>(r), s1 = recordFieldSixteen<4>(r);
    // Each lane's piece: the hint's where all sixteen lie in it (most groups), else counted (piecesOfSixteen).
    const __m512 lower = _mm512_set1_ps(tables.lowerCeiling[hint]), upper = _mm512_set1_ps(tables.upperCeiling[hint]);
    auto inPiece = [&](__m512 s) {
        return laneBits(static_cast<__mmask16>(_mm512_cmp_ps_mask(s, lower, _CMP_GE_OQ) & ~_mm512_cmp_ps_mask(s, upper, _CMP_GE_OQ)));
    };
    __m512i k = _mm512_set1_epi32(hint);
    unsigned crossing = 0;
    if ((inPiece(s0) & inPiece(s1)) != 0xFFFFu) {
        __m512i k1;
        piecesOfSixteen(tables, s0, s1, k, k1);
        crossing = laneBits(_mm512_cmpneq_epi32_mask(k, k1));  // these lanes are left (their results are not used)
    }
    const Float16 length = _mm512_sub_ps(recordFieldSixteen<2>(r), recordFieldSixteen<1>(r));
    const unsigned constant = laneBits(_mm512_cmpneq_epi32_mask(_mm512_permutexvar_epi32(k, _mm512_load_si512(tables.constantExtinction)),
                                                                _mm512_setzero_si512()));
    const __mmask16 positive = _mm512_cmp_ps_mask(length.v, _mm512_setzero_ps(), _CMP_GT_OQ);
    unsigned done;
    Float16 tau;
    const PlateauResult<Float16> c = integrateThinSixteen(tables, k, constant, Float16(s0), Float16(s1), length, positive, done, tau);
    storeSixteen(c, out);
    if (!crossing) hint = _mm_extract_epi32(_mm512_extracti32x4_epi32(k, 3), 3);
    crossingLanes = crossing;
    return ~(done & ~crossing) & 0xFFFFu;
}

// integrateAcrossPlateaus on sixteen segments at once (AVX-512), each given by its record's index, into result:
// the same expressions lane by lane, the same bits. Returns the lanes it could not do (not one breakpoint crossed,
// or a part not thin in float), which the caller does one by one.
inline unsigned integrateAcrossSixteen(const PieceCoefficients& tables, const RaySegment* seg, const std::uint32_t* index,
                                       Rgba (&result)[16]) {
    const __m512i at = _mm512_mullo_epi32(_mm512_loadu_si512(index), _mm512_set1_epi32(sizeof(RaySegment) / sizeof(float)));
    const float* base = reinterpret_cast<const float*>(seg);
    auto gather = [&](int field) { return _mm512_i32gather_ps(_mm512_add_epi32(at, _mm512_set1_epi32(field)), base, 4); };
    static_assert(offsetof(RaySegment, depthIn) == 4 && offsetof(RaySegment, depthOut) == 8 &&
                  offsetof(RaySegment, scalarIn) == 12 && offsetof(RaySegment, scalarOut) == 16);
    const Float16 sf = gather(3), sb = gather(4), length = _mm512_sub_ps(gather(2), gather(1));
    __m512i kf, kb;
    piecesOfSixteen(tables, sf.v, sb.v, kf, kb);
    const __m512i one = _mm512_set1_epi32(1);
    const __m512i kd = _mm512_sub_epi32(kf, kb);
    const unsigned adjacent = laneBits(static_cast<__mmask16>(_mm512_cmpeq_epi32_mask(kd, one) |
                                                             _mm512_cmpeq_epi32_mask(kd, _mm512_set1_epi32(-1))));
    const __m512i low = _mm512_min_epi32(kf, kb);
    const Float16 split = _mm512_permutexvar_ps(low, _mm512_load_ps(tables.breakpointFloat));
    const Float16 front = length * Float16(_mm512_div_ps(_mm512_abs_ps((split - sf).v), _mm512_abs_ps((sb - sf).v)));
    const Float16 back = length - front;
    auto constantOf = [&](__m512i k) {
        return laneBits(_mm512_cmpneq_epi32_mask(_mm512_permutexvar_epi32(k, _mm512_load_si512(tables.constantExtinction)),
                                                 _mm512_setzero_si512()));
    };
    const unsigned constantF = constantOf(kf), constantB = constantOf(kb);
    const __mmask16 positiveFront = _mm512_cmp_ps_mask(front.v, _mm512_setzero_ps(), _CMP_GT_OQ);
    const __mmask16 positiveBack = _mm512_cmp_ps_mask(back.v, _mm512_setzero_ps(), _CMP_GT_OQ);
    unsigned thinF, thinB;
    Float16 tauF, tauB;
    const PlateauResult<Float16> c0 = integrateThinSixteen(tables, kf, constantF, sf, split, front, positiveFront, thinF, tauF);
    const PlateauResult<Float16> c1 = integrateThinSixteen(tables, kb, constantB, split, sb, back, positiveBack, thinB, tauB);
    // Both plateaus: thin for the larger extinction over the whole length (onThinPlateau); else each part's own.
    const unsigned bothPlateaus = constantF & constantB;
    const unsigned plateauThin = laneBits(static_cast<__mmask16>(
        _mm512_cmp_ps_mask(length.v, _mm512_setzero_ps(), _CMP_GT_OQ) &
        _mm512_cmp_ps_mask((Float16(_mm512_max_ps(tauF.v, tauB.v)) * length).v, _mm512_set1_ps(kThinPlateau), _CMP_LT_OQ)));
    const unsigned done = adjacent & ((bothPlateaus & plateauThin) | (~bothPlateaus & thinF & thinB));
    const Float16 t = Float16(1.0f) - c0.a;
    storeSixteen(PlateauResult<Float16>{c0.r + t * c1.r, c0.g + t * c1.g, c0.b + t * c1.b, c0.a + t * c1.a}, result);
    return ~done & 0xFFFFu;
}
#endif



// One batch through a vector kernel of `Lanes` lanes: group(i, out) integrates segments i .. i + Lanes into out and
// says which it could not do; the thick ones in one piece go to a second pass, quadrature<Panels>(index, count)
// over up to Lanes of their indices, one list per panel count; those across a breakpoint to across(index), the
// caller's crossing pass after this; the rest are redone one by one. done(i): group i is done already (a pass
// before this one), not asked.
template <std::size_t Lanes, class Group, class Quadrature, class Across, class Done>
void integrateBatchLanes(const TransferFunction& tf, double* s0, double* s1, double* length, std::size_t n, Rgba* o,
                         int& piece, Group group, Quadrature quadratureOf, Across across, Done done) {
    std::uint32_t quadrature[3][kBatch];  // thick segments in one piece by panel count, for the second pass
    std::size_t quadratureCount[3] = {0, 0, 0};
    for (std::size_t i = 0; i < n; i += Lanes) {
        if (done(i)) continue;
        LaneMasks m;
        if (i + Lanes <= n) {
            m = group(i, o + i);
        } else {  // the last, partial group: padded, only the real ones kept
            for (std::size_t j = n; j < i + Lanes; ++j) s0[j] = s1[j] = length[j] = 0;
            Rgba rest[Lanes];
            m = group(i, rest);
            const unsigned real = (1u << (n - i)) - 1;
            m.general &= real;
            m.crossing &= real;
            for (unsigned& q : m.quadrature) q &= real;
            std::copy(rest, rest + (n - i), o + i);
        }
        if (m.general == 0) continue;  // all done (the quadrature lanes are among the general ones)
        for (int p = 0; p < 3; ++p)
            for (unsigned q = m.quadrature[p]; q; q &= q - 1)
                quadrature[p][quadratureCount[p]++] = static_cast<std::uint32_t>(i + static_cast<std::size_t>(__builtin_ctz(q)));
        for (unsigned c = m.general & m.crossing; c; c &= c - 1)
            across(static_cast<std::uint32_t>(i + static_cast<std::size_t>(__builtin_ctz(c))));
        for (unsigned g = m.general & ~(m.quadrature[0] | m.quadrature[1] | m.quadrature[2] | m.crossing); g; g &= g - 1) {
            const std::size_t j = i + static_cast<std::size_t>(__builtin_ctz(g));
            o[j] = integrateSegment(tf, s0[j], s1[j], length[j], piece);
        }
    }
    auto pass = [&]<int Panels>(const std::uint32_t* index, std::size_t count) {
        for (std::size_t q = 0; q < count; q += Lanes)
            quadratureOf.template operator()<Panels>(index + q, std::min<std::size_t>(Lanes, count - q));
    };
    pass.template operator()<1>(quadrature[0], quadratureCount[0]);
    pass.template operator()<2>(quadrature[1], quadratureCount[1]);
    pass.template operator()<4>(quadrature[2], quadratureCount[2]);
}

// One batch, eight segments at a time: from the records where all eight are thin on the hint's plateau
// (integratePlateauRecords), else unpacked into the arrays (unpackEightAvx2) for integrateEightAvx2; the
// quadrature pass four at a time; then the crossing pass over the segments across a breakpoint, from their
// records. The last, partial group is in the arrays already.
void integrateBatchAvx2(const PieceCoefficients& tables, const TransferFunction& tf, const RaySegment* seg,
                        double* s0, double* s1, double* length, std::size_t n, Rgba* o, int& piece) {
    int hint = std::clamp(piece, 0, tables.breakpoints);  // the vector path's piece hint
#if UGVR_INTEGRATE_AVX512
    // First the batch's whole sixteens from the records, in one loop, the lanes thin in float written: per group of
    // eight the lanes left and which of them cross a breakpoint. (Asked group by group from the loop below, through
    // its out-of-line group call and the masks it returns through memory, the asking cost a third as much as the
    // kernel.) Then the groups with lanes left go on below.
    std::uint8_t leftOf[kBatch / 8], crossingOf[kBatch / 8];
    const std::size_t sixteens = n / 16 * 16;
    for (std::size_t i = 0; i < sixteens; i += 16) {
        unsigned crossing;
        const unsigned left = integrateThinRecordsSixteen(tables, hint, seg + i, o + i, crossing);
        leftOf[i / 8] = static_cast<std::uint8_t>(left);
        leftOf[i / 8 + 1] = static_cast<std::uint8_t>(left >> 8);
        crossingOf[i / 8] = static_cast<std::uint8_t>(crossing);
        crossingOf[i / 8 + 1] = static_cast<std::uint8_t>(crossing >> 8);
    }
#endif
    // Segments across a breakpoint, for the crossing pass after the batch (integrateAcrossSixteen or
    // integrateAcrossEight), padded to its lanes.
    std::uint32_t across[kBatch + 16];
    std::size_t acrossCount = 0;
    integrateBatchLanes<8>(
        tf, s0, s1, length, n, o, piece,
        [&](std::size_t i, Rgba* out) {
#if UGVR_INTEGRATE_AVX512
            // Where one or two of a group's eight are left (breakpoints crossed, thick), those one by one, else the
            // group goes the eight-lane ways (which write all eight again, the same bits where they were right).
            // The lanes across a breakpoint wait for the crossing pass (integrateAcrossSixteen) where the group
            // is done otherwise.
            if (i < sixteens) {
                const unsigned left = leftOf[i / 8], crossing = crossingOf[i / 8];
                if (__builtin_popcount(left & ~crossing) <= 2) {
                    for (unsigned c = crossing; c; c &= c - 1)
                        across[acrossCount++] = static_cast<std::uint32_t>(i + static_cast<std::size_t>(__builtin_ctz(c)));
                    if ((left & ~crossing) == 0) return LaneMasks{0, {0, 0, 0}};
                    unpackEightAvx2(seg + i, s0 + i, s1 + i, length + i);
                    return LaneMasks{left & ~crossing, {0, 0, 0}};
                }
            }
#endif
            if (i + 8 <= n) {
                if (integratePlateauRecords(tables, hint, seg + i, out)) return LaneMasks{0, {0, 0, 0}};
                unpackEightAvx2(seg + i, s0 + i, s1 + i, length + i);
            }
            return integrateEightAvx2(tables, s0 + i, s1 + i, length + i, out, hint);
        },
        [&]<int Panels>(const std::uint32_t* index, std::size_t count) {
            for (std::size_t q = 0; q < count; q += 4)
                integrateFourQuadrature<Panels>(tables, s0, s1, length, index + q, std::min<std::size_t>(4, count - q),
                                                o, hint);
        },
        [&](std::uint32_t index) { across[acrossCount++] = index; },
        [&](std::size_t i) {
#if UGVR_INTEGRATE_AVX512
            return i < sixteens && leftOf[i / 8] == 0;
#else
            (void)i;
            return false;
#endif
        });
#if UGVR_INTEGRATE_AVX512
    // The crossing pass: sixteen at a time (the last sixteen padded with its first), the lanes it cannot do one by one.
    for (std::size_t q = 0; q < acrossCount; q += 16) {
        const std::size_t count = std::min<std::size_t>(16, acrossCount - q);
        for (std::size_t j = count; j < 16; ++j) across[q + j] = across[q];
        Rgba result[16];
        const unsigned left = integrateAcrossSixteen(tables, seg, across + q, result);
        for (std::size_t j = 0; j < count; ++j) {
            const std::uint32_t g = across[q + j];
            o[g] = (left >> j) & 1u ? integrateSegment(tf, seg[g].scalarIn, seg[g].scalarOut, seg[g].depthOut - seg[g].depthIn, piece)
                                    : result[j];
        }
    }
#else
    // The crossing pass, eight at a time (the last eight padded with its first), the lanes it cannot do one by one.
    for (std::size_t q = 0; q < acrossCount; q += 8) {
        const std::size_t count = std::min<std::size_t>(8, acrossCount - q);
        for (std::size_t j = count; j < 8; ++j) across[q + j] = across[q];
        Rgba result[8];
        const unsigned left = integrateAcrossEight(tables, seg, across + q, result);
        for (std::size_t j = 0; j < count; ++j) {
            const std::uint32_t g = across[q + j];
            o[g] = (left >> j) & 1u ? integrateSegment(tf, seg[g].scalarIn, seg[g].scalarOut, seg[g].depthOut - seg[g].depthIn, piece)
                                    : result[j];
        }
    }
#endif
}

} // namespace

void integrateBatch(const PieceCoefficients& tables, const TransferFunction& tf, const RaySegment* seg, double* s0,
                    double* s1, double* length, std::size_t n, Rgba* o, int& piece) {
    integrateBatchAvx2(tables, tf, seg, s0, s1, length, n, o, piece);
}

} // namespace ugvr::UGVR_ISA_NAMESPACE

#undef UGVR_INTEGRATE_AVX2
#undef UGVR_INTEGRATE_AVX512
