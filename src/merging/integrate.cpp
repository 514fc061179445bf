#include "merging/integrate.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <cmath>
#include <cstddef>
#include <memory>
#include <optional>

#include "merging/piece_coefficients.h"

extern "C" {
// libcerf (Debian libcerf-dev). Declared here rather than through <cerf.h>, whose complex-valued C
// declarations do not compile as C++.
double erfcx(double x);
double dawson(double x);
}

namespace ugvr {

// The vector kernel's unpacker (unpackEightAvx2) reads a record as five floats in this order.
static_assert(sizeof(RaySegment) == 5 * sizeof(float) && offsetof(RaySegment, depthIn) == 4 &&
              offsetof(RaySegment, depthOut) == 8 && offsetof(RaySegment, scalarIn) == 12 &&
              offsetof(RaySegment, scalarOut) == 16);

PsiTerms psiTermsGeneral(double a, double b) {
    const double r = a + std::fabs(b);
    if (r < kQuadPiece) {
        const int panels = quadraturePanels(r);
        const PsiTermsOf<double> t = panels == 1   ? psiTermsQuadratureOf<1>(a, b)
                                     : panels == 2 ? psiTermsQuadratureOf<2>(a, b)
                                                   : psiTermsQuadratureOf<4>(a, b);
        return {t.oneMinusPsi, t.psiMinusZeta, t.oneMinusZeta};
    }
    if (b == 0) {
        // Constant extinction (common: both ends on one plateau of the opacity function): Psi = (1 - e^-a)/a.
        const double oneMinusZeta = -std::expm1(-a);
        const double oneMinusPsi = 1.0 - oneMinusZeta / a;
        return {oneMinusPsi, oneMinusZeta - oneMinusPsi, oneMinusZeta};
    }
    const double depth = a + b;  // optical depth of the piece, >= a/2 >= 0
    const double oneMinusZeta = -std::expm1(-depth);
    const double zeta = std::exp(-depth);
    double psi;
    if (std::fabs(b) <= 1e-9 * a) {
        // Constant extinction (to first order): Psi = (1 - e^-a)/a, plus the first-order term in b.
        const double e = std::exp(-a);
        const double base = -std::expm1(-a) / a;
        // d Psi / d b at b = 0 = -integral u^2 e^{-a u} du = -(2 - e^{-a}(a^2 + 2a + 2)) / a^3
        const double slope = -(2.0 - e * (a * a + 2 * a + 2)) / (a * a * a);
        psi = base + slope * b;
    } else if (b > 0) {
        const double sb = std::sqrt(b);
        const double x1 = a / (2 * sb);
        psi = (0.88622692545275801365 / sb) * (erfcx(x1) - zeta * erfcx(x1 + sb));  // sqrt(pi)/2
    } else {
        const double sb = std::sqrt(-b);
        const double x0 = a / (2 * sb);
        psi = (dawson(x0) - zeta * dawson(x0 - sb)) / sb;
    }
    const double oneMinusPsi = 1.0 - psi;
    return {oneMinusPsi, oneMinusZeta - oneMinusPsi, oneMinusZeta};
}

namespace {

// One piece: colour = C_f (1 - Psi) + C_b (Psi - zeta), opacity 1 - zeta.
inline void integratePiece(const TransferFunction& tf, int piece, double sf, double sb, double len, double out[4]) {
    std::array<double, 3> cf, cb;
    double tf_, tb_;
    tf.evaluate(piece, sf, cf, tf_);
    tf.evaluate(piece, sb, cb, tb_);
    if (tf_ == 0 && tb_ == 0) {
        out[0] = out[1] = out[2] = out[3] = 0;
        return;
    }
    const PsiTerms t = psiTerms(tf_ * len, 0.5 * (tb_ - tf_) * len);
    for (int c = 0; c < 3; ++c) out[c] = cf[c] * t.oneMinusPsi + cb[c] * t.psiMinusZeta;
    out[3] = t.oneMinusZeta;
}

} // namespace

std::array<double, 4> integrateSegmentDouble(const TransferFunction& tf, double s0, double s1, double length) {
    std::array<double, 4> acc{0, 0, 0, 0};
    if (!(length > 0)) return acc;
    const int k0 = tf.pieceOf(s0);
    const int k1 = tf.pieceOf(s1);
    double piece[4];
    if (k0 == k1) {
        integratePiece(tf, k0, s0, s1, length, piece);
        return {piece[0], piece[1], piece[2], piece[3]};
    }
    // The scalar crosses breakpoints: split there and composite the pieces front to back.
    const double lengthPerScalar = length / std::fabs(s1 - s0);
    double sFront = s0;
    auto add = [&](int k, double sf, double sb) {
        integratePiece(tf, k, sf, sb, std::fabs(sb - sf) * lengthPerScalar, piece);
        const double t = 1.0 - acc[3];
        for (int c = 0; c < 4; ++c) acc[c] += t * piece[c];
    };
    if (k1 > k0) {  // increasing scalar: breakpoints s_{k0} .. s_{k1-1}
        for (int k = k0; k < k1; ++k) {
            const double sb = tf.breakpoint(k);
            add(k, sFront, sb);
            sFront = sb;
        }
        add(k1, sFront, s1);
    } else {  // decreasing scalar: breakpoints s_{k0-1} down to s_{k1}
        for (int k = k0; k > k1; --k) {
            const double sb = tf.breakpoint(k - 1);
            add(k, sFront, sb);
            sFront = sb;
        }
        add(k1, sFront, s1);
    }
    return acc;
}


namespace {

constexpr std::size_t kBatch = 256;

// One batch, portably.
void integrateBatchPortable(const TransferFunction& tf, const double* s0, const double* s1, const double* length,
                            std::size_t n, Rgba* o, int& piece) {
    int pieces[kBatch];
    unsigned char general[kBatch];
    // 1. Each segment's piece (the hint first), -1 where it crosses a breakpoint.
    for (std::size_t i = 0; i < n; ++i) pieces[i] = pieceOfSegment(tf, s0[i], s1[i], piece);
    // 2. Every segment as if it were one thin piece: integrateSegment's arithmetic, branch-free. Runs of
    // segments in one piece (most segments share their neighbour's) take the piece's coefficients as
    // constants, which vectorises without gathers.
    for (std::size_t runBegin = 0; runBegin < n;) {
        std::size_t runEnd = runBegin + 1;
        while (runEnd < n && pieces[runEnd] == pieces[runBegin]) ++runEnd;
        const TransferFunction::Linear& p = tf.piece(pieces[runBegin] < 0 ? 0 : pieces[runBegin]);
        const double ps0 = p.s0, tau0 = p.tau0, dtau = p.dtau;
        const double r0 = p.rgb0[0], g0 = p.rgb0[1], b0 = p.rgb0[2], dr = p.drgb[0], dg = p.drgb[1], db = p.drgb[2];
        const bool crossing = pieces[runBegin] < 0;
        if (!crossing && dtau == 0) {
            // A plateau: single precision where thin (integratePlateauOf), the rest one by one.
            const PlateauPiece q = plateauPiece(p);
            for (std::size_t i = runBegin; i < runEnd; ++i) {
                const float length32 = static_cast<float>(length[i]);
                const PlateauResult<float> c = integratePlateauOf(q.tau, q.s0, q.rgb0, q.drgb, static_cast<float>(s0[i]),
                                                                  static_cast<float>(s1[i]), length32);
                o[i] = Rgba{c.r, c.g, c.b, c.a};
                general[i] = static_cast<unsigned char>(!onThinPlateau(q.tau, length32));
            }
            runBegin = runEnd;
            continue;
        }
        const RampPiece q = rampPiece(tf, crossing ? 0 : pieces[runBegin]);
        for (std::size_t i = runBegin; i < runEnd; ++i) {
            if (!crossing) {  // a ramp: single precision where thin (integrateRampOf)
                const float length32 = static_cast<float>(length[i]);
                float exponent;
                const PlateauResult<float> c = integrateRampOf(q.tauOrigin, q.tauLeast, q.dtau, q.s0, q.rgb0, q.drgb, static_cast<float>(s0[i]),
                                                               static_cast<float>(s1[i]), length32, exponent);
                if (onThinRamp(length32, exponent)) {
                    o[i] = Rgba{c.r, c.g, c.b, c.a};
                    general[i] = 0;
                    continue;
                }
            }
            const double d0 = s0[i] - ps0, d1 = s1[i] - ps0;
            double tauF = tau0 + d0 * dtau, tauB = tau0 + d1 * dtau;
            tauF = tauF < 0 ? 0.0 : tauF;
            tauB = tauB < 0 ? 0.0 : tauB;
            const double a = tauF * length[i], b = 0.5 * (tauB - tauF) * length[i];
            const PsiTermsOf<double> t = psiTermsThinOf(a, b);
            const double rf = r0 + d0 * dr, gf = g0 + d0 * dg, bf = b0 + d0 * db;
            const double rb = r0 + d1 * dr, gb = g0 + d1 * dg, bb = b0 + d1 * db;
            o[i] = Rgba{static_cast<float>(rf * t.oneMinusPsi + rb * t.psiMinusZeta),
                        static_cast<float>(gf * t.oneMinusPsi + gb * t.psiMinusZeta),
                        static_cast<float>(bf * t.oneMinusPsi + bb * t.psiMinusZeta), static_cast<float>(t.oneMinusZeta)};
            general[i] = static_cast<unsigned char>(crossing | !(length[i] > 0) | (a + std::fabs(b) >= kThinPiece));
        }
        runBegin = runEnd;
    }
    // 3. The others: breakpoints crossed, thick pieces, empty segments.
    for (std::size_t i = 0; i < n; ++i)
        if (general[i]) o[i] = integrateSegment(tf, s0[i], s1[i], length[i]);
}

using detail::PieceCoefficients;

} // namespace

#define UGVR_DECLARE_INTEGRATE_BATCH(ns)                                                                             \
    namespace ns {                                                                                                     \
    void integrateBatch(const detail::PieceCoefficients&, const TransferFunction&, const RaySegment*, double*, double*, \
                        double*, std::size_t, Rgba*, int&);                                                            \
    }
#if UGVR_KERNELS_AVX2
UGVR_DECLARE_INTEGRATE_BATCH(avx2)
#endif
#if UGVR_KERNELS_AVX512
UGVR_DECLARE_INTEGRATE_BATCH(avx512)
#endif
#undef UGVR_DECLARE_INTEGRATE_BATCH

IntegrateBatchKernel integrateBatchKernel(Isa isa) {
    switch (isa) {
    case Isa::Scalar: return nullptr;
#if UGVR_KERNELS_AVX2
    case Isa::Avx2: return avx2::integrateBatch;
#endif
#if UGVR_KERNELS_AVX512
    case Isa::Avx512: return avx512::integrateBatch;
#endif
    default: break;
    }
    throw std::logic_error(std::string("integration kernel for ") + isaName(isa) + " not compiled in");
}

IntegrationTables::IntegrationTables(const TransferFunction& tf) : tf_(&tf) {
    // The vector kernels look pieces up in lane tables of at most kMaxPieces pieces; more take the portable path.
    if (tf.breakpointCount() < PieceCoefficients::kMaxPieces) pieces_ = std::make_unique<detail::PieceCoefficients>(tf);
}
IntegrationTables::~IntegrationTables() = default;
IntegrationTables::IntegrationTables(IntegrationTables&&) noexcept = default;
IntegrationTables& IntegrationTables::operator=(IntegrationTables&&) noexcept = default;

void integrateSegments(const TransferFunction& tf, const RaySegment* segments, std::size_t count, Rgba* out,
                       int& piece, Isa isa) {
    integrateSegments(IntegrationTables(tf), segments, count, out, piece, isa);
}

void integrateSegments(const IntegrationTables& tables, const RaySegment* segments, std::size_t count, Rgba* out,
                       int& piece, Isa isa) {
    const TransferFunction& tf = tables.transferFunction();
    const PieceCoefficients* const coefficients = tables.pieces_.get();
    const IntegrateBatchKernel vector = coefficients ? integrateBatchKernel(isa) : nullptr;
    alignas(64) double s0[kBatch], s1[kBatch], length[kBatch];
    for (std::size_t base = 0; base < count; base += kBatch) {
        const std::size_t n = std::min(kBatch, count - base);
        const RaySegment* seg = segments + base;
        // The vector kernels unpack the full groups of eight themselves.
        const std::size_t unpacked = vector ? n / 8 * 8 : 0;
        for (std::size_t i = unpacked; i < n; ++i) {
            s0[i] = seg[i].scalarIn;
            s1[i] = seg[i].scalarOut;
            length[i] = seg[i].depthOut - seg[i].depthIn;
        }
        if (vector)
            vector(*coefficients, tf, seg, s0, s1, length, n, out + base, piece);
        else
            integrateBatchPortable(tf, s0, s1, length, n, out + base, piece);
    }
}

} // namespace ugvr
