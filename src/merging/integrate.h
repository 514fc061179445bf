#pragma once
// Emission-absorption integration of one ray segment (docs/scene-format.md, the optical model): the scalar is linear
// along the segment, the transfer function piecewise linear; the segment is split where the scalar crosses a
// breakpoint and each piece has a closed form. Exact up to ~1e-10 (see psiTerms).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <optional>

#include "ugvr/isa.h"
#include "projection/ray_segment.h"
#include "ugvr/rgba.h"
#include "ugvr/transfer_function.h"

namespace ugvr {


// The three numbers the closed form needs for one piece with extinction tau_f -> tau_b over length L,
// expressed through a = tau_f L and b = (tau_b - tau_f) L / 2 (so that the optical depth is a + b):
//   oneMinusPsi = 1 - Psi, psiMinusZeta = Psi - zeta, oneMinusZeta = 1 - zeta,
// with zeta = exp(-(a + b)) and Psi = integral_0^1 exp(-a u - b u^2) du. Small optical depths use a power
// series (no cancellation), middling ones quadrature (psiTermsQuadratureOf), larger ones erfcx (b > 0) or
// Dawson's function (b < 0) from libcerf.
struct PsiTerms {
    double oneMinusPsi, psiMinusZeta, oneMinusZeta;
};
PsiTerms psiTermsGeneral(double a, double b);

// Below this bound on the exponent r = a + |b| the fifth-order series is exact to r^6/720 < 1.1e-12. It covers
// nearly every segment of real meshes (ONERA M6: 99.9 % of those within one piece), so the common case needs no
// exp, erfcx or Dawson call and vectorises.
inline constexpr double kThinPiece = 0.03;

// The series, shared by the one-segment and the batched integrators so that both give the same bits: written
// once for any T with +, -, * and construction from double (double here, a vector of doubles in the batched
// integrator), so that every lane evaluates the very same expression.
template <class T>
struct PsiTermsOf {
    T oneMinusPsi, psiMinusZeta, oneMinusZeta;
};
// Constant extinction in single precision: the plateau of a transfer function, where most of a view's segments
// lie, integrated in float (eight lanes where the double kernels have four). The series to the order float
// needs below kThinPlateau: truncation below a^4/360 = 2.3e-9 relative, under float's rounding, so a segment's
// colour and opacity are good to a few parts in 1e7 (tested against the double integrator), far inside 1/255.
// Written once for any T, float or a vector of floats, so that every kernel gives the same bits.
inline constexpr float kThinPlateau = 0.03f;
// One plateau piece's numbers in float: extinction (not below 0, as TransferFunction::evaluate clamps it),
// scalar origin, colour and its slope.
struct PlateauPiece {
    float tau, s0, rgb0[3], drgb[3];
};
inline PlateauPiece plateauPiece(const TransferFunction::Linear& p) {
    return {static_cast<float>(std::max(p.tau0, 0.0)),
            static_cast<float>(p.s0),
            {static_cast<float>(p.rgb0[0]), static_cast<float>(p.rgb0[1]), static_cast<float>(p.rgb0[2])},
            {static_cast<float>(p.drgb[0]), static_cast<float>(p.drgb[1]), static_cast<float>(p.drgb[2])}};
}
// The segment goes the single-precision way: a piece of constant extinction (dtau == 0), some length, and thin in
// float. Every kernel decides by this one test (others are thick, empty or of varying extinction: double).
inline bool onThinPlateau(float tau, float length) { return length > 0 && tau * length < kThinPlateau; }
// The smallest float at or above x: for a float s, s >= x exactly when s >= floatCeiling(x) (so the vector kernel
// can count a float scalar's piece with float comparisons and get pieceOf's answer).
inline float floatCeiling(double x) {
    const float f = static_cast<float>(x);
    return double(f) < x ? std::nextafter(f, INFINITY) : f;
}
// Colour and opacity of a segment on a plateau piece (scalars s0 -> s1 over `length`), lane by lane in the vector
// kernels.
template <class T>
struct PlateauResult {
    T r, g, b, a;
};

// Varying extinction (a ramp of the opacity) in single precision too, where thin in float (r = a + |b| <
// kThinRamp): the series in float (psiTermsRampOf), so the colour and opacity are good to a few parts in 1e7 of
// the opacity, like the plateaus' (tested against the double integrator). A fifth of the close-up's segments lie on ramps, nearly all of them this thin; in float
// they go sixteen (AVX-512) or eight at a time with the plateaus instead of four or eight in double.
inline constexpr float kThinRamp = 0.03f;
// One ramp piece's numbers in float. The extinction is taken from the piece's end where it is least, so that
// both terms of least + (s - origin) dtau are of one sign: from the piece's own origin a steep ramp's extinction
// near its low end is a difference of two large numbers, which float would leave good to 1e-5 only. The colour
// from the piece's origin, as on the plateaus.
struct RampPiece {
    float tauOrigin, tauLeast, dtau, s0, rgb0[3], drgb[3];
};
inline RampPiece rampPiece(const TransferFunction& tf, int k) {
    const TransferFunction::Linear& p = tf.piece(k);
    // The end in float, and the extinction there for that float: a segment's s - origin is then (nearly) exact,
    // where a rounded origin would be off by its rounding, a large part of a small difference.
    float origin = static_cast<float>(p.s0);
    if (k > 0 && k < tf.breakpointCount()) origin = static_cast<float>(p.dtau > 0 ? tf.breakpoint(k - 1) : tf.breakpoint(k));
    const double least = std::max(p.tau0 + (double(origin) - p.s0) * p.dtau, 0.0);
    return {origin,
            static_cast<float>(least),
            static_cast<float>(p.dtau),
            static_cast<float>(p.s0),
            {static_cast<float>(p.rgb0[0]), static_cast<float>(p.rgb0[1]), static_cast<float>(p.rgb0[2])},
            {static_cast<float>(p.drgb[0]), static_cast<float>(p.drgb[1]), static_cast<float>(p.drgb[2])}};
}
// A ramp segment goes the single-precision way: some length, and thin in float. Every kernel decides by this one
// test, after the piece (as for the plateaus); the rest goes the double way.
inline bool onThinRamp(float length, float exponent) { return length > 0 && exponent < kThinRamp; }


// Above kThinPiece and below this bound on r = a + |b|, Psi comes from Gauss-Legendre quadrature of
// exp(-a u - b u^2) over [0, 1] (8 points on each of 1, 2 or 4 equal panels: quadraturePanels) and zeta from a
// polynomial exp: both written once for any T (as the series), so that the batched integrator evaluates them
// eight lanes at a time with the same bits. The rule is exact for polynomials of degree 15 on each panel; its
// error, worst where b dominates, stays below 1e-12 (measured 5e-13) up to r = 2 on one panel, and halving the
// panel divides the error's bound by about 2^17 while doubling r multiplies it by 2^8: two panels to r = 4, four
// to r = 8 (tested). Where the series it replaces applied it was good to 3e-10; beyond r = 2 it replaces erfcx
// and Dawson's function, one segment at a time. ONERA M6's close-up with a dense transfer function has two
// thirds of its segments here, its full view a half.
inline constexpr double kQuadPiece = 8.0;
inline constexpr double kOnePanelBelow = 2.0, kTwoPanelsBelow = 4.0;  // four panels from there to kQuadPiece
inline int quadraturePanels(double r) { return r < kOnePanelBelow ? 1 : (r < kTwoPanelsBelow ? 2 : 4); }



// Nodes (1 + x_i) / 2 and weights w_i / 2 of the 8-point Gauss-Legendre rule on [-1, 1], moved to [0, 1].
inline constexpr double kGaussNode[8] = {0.01985507175123188416, 0.1016667612931866302, 0.23723379504183550709,
                                         0.40828267875217509753, 0.59171732124782490247, 0.76276620495816449291,
                                         0.8983332387068133698,  0.98014492824876811584};
inline constexpr double kGaussWeight[8] = {0.050614268145188129576, 0.11119051722668723527, 0.15685332293894364367,
                                           0.18134189168918099148,  0.18134189168918099148, 0.15685332293894364367,
                                           0.11119051722668723527,  0.050614268145188129576};

// The series, the quadrature and the float integrals, written once for any T: here for double and float, and
// again inside each vector kernel's namespace for its lane types (integrate_kernel.inl), so that the kernels'
// instantiations are compiled for their instruction set and inline their lanes' operators.
#include "merging/integration_series.inl"

inline PsiTerms psiTermsThin(double a, double b) {
    const PsiTermsOf<double> t = psiTermsThinOf(a, b);
    return {t.oneMinusPsi, t.psiMinusZeta, t.oneMinusZeta};
}


inline PsiTerms psiTerms(double a, double b) {
    if (a + std::fabs(b) >= kThinPiece) return psiTermsGeneral(a, b);
    return psiTermsThin(a, b);
}

// Integrates the segment of length `length` along which the scalar goes linearly from s0 (front) to s1 (back),
// in double precision (premultiplied r, g, b and opacity).
std::array<double, 4> integrateSegmentDouble(const TransferFunction& tf, double s0, double s1, double length);

// The merger's version: the same, with the common case (no breakpoint crossed) inline, rounded to float; a thin
// segment on a plateau (constant extinction) in single precision throughout (integratePlateauOf).
// `piece` is a hint carried from one call to the next (any valid piece index to start with): the piece of the
// previous segment, checked first because neighbouring segments mostly share it; it is updated.
// The one piece holding both s0 and s1, or -1 when a breakpoint lies between them; `hint` (any valid piece
// index to start with) is checked first and follows the answer.
inline int pieceOfSegment(const TransferFunction& tf, double s0, double s1, int& hint) {
    if (tf.inPiece(hint, s0) && tf.inPiece(hint, s1)) return hint;
    const int k = tf.pieceOf(s0);
    if (k != tf.pieceOf(s1)) return -1;
    hint = k;
    return k;
}

// A segment that crosses one breakpoint (most of the crossings of the shared scenes): split there in float and
// both parts integrated and composited in single precision, as thin segments within a piece are, where both parts
// are thin in float; nothing where that does not hold. Between two plateau pieces (a colour breakpoint inside the
// opacity's plateau) thin in float for the larger extinction over the whole length; where a ramp takes part, each
// part by its own piece's test. (Every kernel leaves crossings to integrateSegment.)
inline std::optional<Rgba> integrateAcrossPlateaus(const TransferFunction& tf, double s0, double s1, double length) {
    const int kf = tf.pieceOf(s0), kb = tf.pieceOf(s1);
    if (kf - kb != 1 && kb - kf != 1) return std::nullopt;
    const float length32 = static_cast<float>(length);
    const float sf = static_cast<float>(s0), sb = static_cast<float>(s1);
    const float split = static_cast<float>(tf.breakpoint(std::min(kf, kb)));
    const float front = length32 * (std::fabs(split - sf) / std::fabs(sb - sf));
    PlateauResult<float> c0, c1;
    if (tf.piece(kf).dtau == 0 && tf.piece(kb).dtau == 0) {
        const PlateauPiece f = plateauPiece(tf.piece(kf)), b = plateauPiece(tf.piece(kb));
        if (!onThinPlateau(std::max(f.tau, b.tau), length32)) return std::nullopt;
        c0 = integratePlateauOf(f.tau, f.s0, f.rgb0, f.drgb, sf, split, front);
        c1 = integratePlateauOf(b.tau, b.s0, b.rgb0, b.drgb, split, sb, length32 - front);
    } else {
        // One part, in piece k from scalar x to y over part: false where not thin in float.
        auto part = [&](int k, float x, float y, float partLength, PlateauResult<float>& c) {
            if (tf.piece(k).dtau == 0) {
                const PlateauPiece p = plateauPiece(tf.piece(k));
                c = integratePlateauOf(p.tau, p.s0, p.rgb0, p.drgb, x, y, partLength);
                return onThinPlateau(p.tau, partLength);
            }
            const RampPiece p = rampPiece(tf, k);
            float exponent;
            c = integrateRampOf(p.tauOrigin, p.tauLeast, p.dtau, p.s0, p.rgb0, p.drgb, x, y, partLength, exponent);
            return onThinRamp(partLength, exponent);
        };
        if (!part(kf, sf, split, front, c0) || !part(kb, split, sb, length32 - front, c1)) return std::nullopt;
    }
    const float t = 1.0f - c0.a;
    return Rgba{c0.r + t * c1.r, c0.g + t * c1.g, c0.b + t * c1.b, c0.a + t * c1.a};
}

inline Rgba integrateSegment(const TransferFunction& tf, double s0, double s1, double length, int& piece) {
    if (!(length > 0)) return {};
    const int k = pieceOfSegment(tf, s0, s1, piece);
    if (k < 0) {
        if (const std::optional<Rgba> c = integrateAcrossPlateaus(tf, s0, s1, length)) return *c;
        const std::array<double, 4> c = integrateSegmentDouble(tf, s0, s1, length);
        return {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]), static_cast<float>(c[3])};
    }
    if (tf.piece(k).dtau == 0) {
        const PlateauPiece p = plateauPiece(tf.piece(k));
        const float length32 = static_cast<float>(length);
        if (onThinPlateau(p.tau, length32)) {
            const PlateauResult<float> c = integratePlateauOf(p.tau, p.s0, p.rgb0, p.drgb, static_cast<float>(s0),
                                                              static_cast<float>(s1), length32);
            return {c.r, c.g, c.b, c.a};
        }
    } else {
        const RampPiece p = rampPiece(tf, k);
        const float length32 = static_cast<float>(length);
        float exponent;
        const PlateauResult<float> c = integrateRampOf(p.tauOrigin, p.tauLeast, p.dtau, p.s0, p.rgb0, p.drgb, static_cast<float>(s0),
                                                       static_cast<float>(s1), length32, exponent);
        if (onThinRamp(length32, exponent)) return {c.r, c.g, c.b, c.a};
    }
    std::array<double, 3> cf, cb;
    double tauF, tauB;
    tf.evaluate(k, s0, cf, tauF);
    tf.evaluate(k, s1, cb, tauB);
    if (tauF == 0 && tauB == 0) return {};
    const PsiTerms t = psiTerms(tauF * length, 0.5 * (tauB - tauF) * length);
    return {static_cast<float>(cf[0] * t.oneMinusPsi + cb[0] * t.psiMinusZeta),
            static_cast<float>(cf[1] * t.oneMinusPsi + cb[1] * t.psiMinusZeta),
            static_cast<float>(cf[2] * t.oneMinusPsi + cb[2] * t.psiMinusZeta), static_cast<float>(t.oneMinusZeta)};
}
inline Rgba integrateSegment(const TransferFunction& tf, double s0, double s1, double length) {
    int piece = 0;
    return integrateSegment(tf, s0, s1, length, piece);
}

// Integrates `count` segments into out[0 .. count), each exactly as integrateSegment would (the same bits): the
// common case (one piece, thin) runs over arrays so that the compiler vectorises it, the rest one by one.
// `piece` is the hint as for integrateSegment.
// `isa` picks the vector kernel (Scalar: the portable loop): all give the same bits; the choice is there for the
// tests and the kernel benchmarks.
namespace detail {
struct PieceCoefficients;
}
// One instruction set's vector kernel for a batch of at most 256 segments (integrate_kernel.inl); null for Scalar.
using IntegrateBatchKernel = void (*)(const detail::PieceCoefficients& tables, const TransferFunction& tf,
                                      const RaySegment* segments, double* s0, double* s1, double* length,
                                      std::size_t count, Rgba* out, int& piece);
IntegrateBatchKernel integrateBatchKernel(Isa isa);
// What the batched integrator tabulates from a transfer function (the vector kernel's pieces as lane tables), built
// once (a merger's per frame) rather than for every batch. Refers to `tf`, which must outlive it.
class IntegrationTables {
public:
    explicit IntegrationTables(const TransferFunction& tf);
    ~IntegrationTables();
    IntegrationTables(IntegrationTables&&) noexcept;
    IntegrationTables& operator=(IntegrationTables&&) noexcept;
    [[nodiscard]] const TransferFunction& transferFunction() const { return *tf_; }

private:
    friend void integrateSegments(const IntegrationTables&, const RaySegment*, std::size_t, Rgba*, int&, Isa);
    const TransferFunction* tf_;
    std::unique_ptr<detail::PieceCoefficients> pieces_;  // null where the portable path integrates
};
void integrateSegments(const IntegrationTables& tables, const RaySegment* segments, std::size_t count, Rgba* out,
                       int& piece, Isa isa = activeIsa());
// The same, tabulating `tf` for this call.
void integrateSegments(const TransferFunction& tf, const RaySegment* segments, std::size_t count, Rgba* out,
                       int& piece, Isa isa = activeIsa());

} // namespace ugvr
