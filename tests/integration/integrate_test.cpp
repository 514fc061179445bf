// The segment integrator against high-resolution numerical quadrature of the optical model itself.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "merging/integrate.h"
#include "ugvr/isa.h"
#include "ugvr/transfer_function.h"

namespace ugvr {
namespace {

// Composite-Simpson evaluation of the emission-absorption integral along a segment, straight from the optical model (docs/scene-format.md):
// colour = int C(s(t)) tau(s(t)) exp(-int_0^t tau) dt, opacity = 1 - exp(-int tau).
std::array<double, 4> quadrature(const TransferFunction& tf, double s0, double s1, double L, int steps = 200000) {
    auto at = [&](double t, std::array<double, 3>& c, double& tau) {
        const double s = s0 + (s1 - s0) * (t / L);
        tf.evaluate(tf.pieceOf(s), s, c, tau);
    };
    const double h = L / steps;
    double optical = 0;  // running integral of tau (trapezoid on the fine grid, refined by Simpson below)
    std::array<double, 3> col{0, 0, 0};
    std::array<double, 3> cPrev;
    double tauPrev;
    at(0, cPrev, tauPrev);
    for (int i = 0; i < steps; ++i) {
        // Simpson on [t, t + h] for both the emission and the optical depth.
        std::array<double, 3> cMid, cEnd;
        double tauMid, tauEnd;
        at((i + 0.5) * h, cMid, tauMid);
        at((i + 1) * h, cEnd, tauEnd);
        const double depthMid = optical + h / 2 * (tauPrev + tauMid) / 2;  // trapezoid to the midpoint
        const double depthEnd = optical + h / 6 * (tauPrev + 4 * tauMid + tauEnd);
        for (int c = 0; c < 3; ++c)
            col[c] += h / 6 *
                      (cPrev[c] * tauPrev * std::exp(-optical) + 4 * cMid[c] * tauMid * std::exp(-depthMid) +
                       cEnd[c] * tauEnd * std::exp(-depthEnd));
        optical = depthEnd;
        cPrev = cEnd;
        tauPrev = tauEnd;
    }
    return {col[0], col[1], col[2], 1 - std::exp(-optical)};
}

double psiQuadrature(double a, double b) {
    const int n = 200000;
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
        const double u = double(i) / n;
        const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        sum += w * std::exp(-a * u - b * u * u);
    }
    return sum / (3.0 * n);
}

TEST(PsiTerms, MatchesQuadratureAcrossRegimes) {
    // Series (small depth), erfcx (increasing extinction), Dawson (decreasing), near-constant.
    const double as[] = {0, 1e-6, 1e-3, 0.02, 0.1, 0.3, 0.49, 0.6, 1, 3, 10, 40};
    for (double a : as)
        for (double ratio : {-0.5, -0.3, -1e-10, 0.0, 1e-10, 0.2, 1.0, 5.0}) {
            double b = ratio * a;
            if (a == 0) b = ratio > 0 ? ratio : 0;  // a = 0 needs b >= 0 (extinction >= 0)
            const PsiTerms t = psiTerms(a, b);
            const double psi = psiQuadrature(a, b);
            EXPECT_NEAR(1 - t.oneMinusPsi, psi, 2e-9 + 1e-9 * psi) << "a=" << a << " b=" << b;
            EXPECT_NEAR(t.oneMinusZeta, 1 - std::exp(-(a + b)), 1e-12) << "a=" << a << " b=" << b;
            EXPECT_NEAR(t.psiMinusZeta, psi - std::exp(-(a + b)), 2e-9) << "a=" << a << " b=" << b;
        }
}

TEST(PsiTerms, ContinuousWhereTheMethodsChange) {
    // Where the integrator switches method (series -> quadrature at kThinPiece, more panels at 2 and 4, closed
    // forms at kQuadPiece) both sides must agree.
    for (double limit : {kThinPiece, 2.0, 4.0, kQuadPiece})
        for (double ratio : {-0.45, -0.2, -1e-12, 0.0, 1e-12, 0.7, 3.0, 100.0}) {
            const double a = limit / (1 + std::fabs(ratio));
            const PsiTerms lo = psiTerms(a * (1 - 1e-12), ratio * a * (1 - 1e-12));
            const PsiTerms hi = psiTerms(a * (1 + 1e-12), ratio * a * (1 + 1e-12));
            EXPECT_NEAR(lo.oneMinusPsi, hi.oneMinusPsi, 1e-11) << limit << " " << ratio;
            EXPECT_NEAR(lo.psiMinusZeta, hi.psiMinusZeta, 1e-11) << limit << " " << ratio;
            EXPECT_NEAR(lo.oneMinusZeta, hi.oneMinusZeta, 1e-11) << limit << " " << ratio;
        }
}

TEST(PsiTerms, QuadratureIsExactOverItsRange) {
    // Across [kThinPiece, kQuadPiece) and every slope of the extinction, against Simpson's rule on 200,000
    // intervals and the library's expm1: to 1e-12 (the worst, 5e-13, where b dominates near the panel limits).
    for (double r = kThinPiece; r < kQuadPiece; r *= 1.29)
        for (double ratio : {-0.5, -0.3, -0.05, 0.0, 0.05, 0.4, 2.0, 30.0, 1e3, 1e6}) {
            const double a = r / (1 + std::fabs(ratio)), b = ratio * a;
            const PsiTerms t = psiTerms(a, b);
            const double psi = psiQuadrature(a, b), zeta = std::exp(-(a + b));
            EXPECT_NEAR(t.oneMinusPsi, 1 - psi, 1e-12) << "a=" << a << " b=" << b;
            EXPECT_NEAR(t.psiMinusZeta, psi - zeta, 1e-12) << "a=" << a << " b=" << b;
            EXPECT_NEAR(t.oneMinusZeta, -std::expm1(-(a + b)), 1e-14) << "a=" << a << " b=" << b;
        }
    for (double x = -12; x <= 0; x += 0.0137) EXPECT_NEAR(expSmallNegative(x), std::exp(x), 1e-14 * std::exp(x)) << x;
}

TransferFunction manyPointTf() {
    TransferFunctionSpec spec;
    spec.color = {{-1.0, {0.2, 0.3, 0.8}}, {-0.4, {0.5, 0.7, 1.0}}, {0.0, {0.9, 0.9, 0.9}}, {0.4, {1.0, 0.6, 0.5}},
                  {1.0, {0.7, 0.0, 0.1}}};
    spec.opacity = {{-1.0, 1.0}, {-0.5, 0.35}, {-0.15, 0.002}, {0.15, 0.002}, {0.5, 0.35}, {0.97, 1.0}};
    spec.unitDistance = 0.05;
    return TransferFunction(spec);
}

TEST(IntegrateSegment, MatchesQuadratureWithManyControlPoints) {
    const TransferFunction tf = manyPointTf();
    struct Case {
        double s0, s1, L;
    } cases[] = {{-1.2, 1.2, 0.05},  {1.2, -1.2, 0.05},  {-0.3, -0.2, 0.01}, {0.1, 0.12, 2.0},
                 {-0.9, 0.8, 0.002}, {0.6, -0.6, 0.4},   {-1.5, -1.3, 0.1},  {0.97, 0.3, 0.03},
                 {0.0, 0.0, 1.0},    {-0.45, -0.45, 0.2}};
    for (const Case& c : cases) {
        const auto exact = integrateSegmentDouble(tf, c.s0, c.s1, c.L);
        const auto q = quadrature(tf, c.s0, c.s1, c.L);
        for (int k = 0; k < 4; ++k)
            EXPECT_NEAR(exact[k], q[k], 1e-7) << "s0=" << c.s0 << " s1=" << c.s1 << " L=" << c.L << " channel " << k;
    }
}

TEST(IntegrateSegment, ConstantOpacityHasTheClosedForm) {
    TransferFunctionSpec spec;
    spec.color = {{0, {0.25, 0.5, 1.0}}};
    spec.opacity = {{0, 0.8}};
    spec.unitDistance = 0.5;
    const TransferFunction tf(spec);
    const double L = 0.37;
    const auto c = integrateSegmentDouble(tf, -3, 5, L);
    const double alpha = 1 - std::exp(-0.8 * L / 0.5);
    EXPECT_NEAR(c[3], alpha, 1e-14);
    EXPECT_NEAR(c[0], 0.25 * alpha, 1e-14);
    EXPECT_NEAR(c[2], 1.0 * alpha, 1e-14);
}

TEST(IntegrateSegment, SplittingIsAssociative) {
    // Integrating a segment whole equals compositing its two halves (the merger relies on it).
    const TransferFunction tf = manyPointTf();
    const double s0 = -0.8, s1 = 0.9, L = 0.3;
    const auto whole = integrateSegmentDouble(tf, s0, s1, L);
    const double sm = 0.5 * (s0 + s1);
    const auto f = integrateSegmentDouble(tf, s0, sm, L / 2);
    const auto b = integrateSegmentDouble(tf, sm, s1, L / 2);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(whole[k], f[k] + (1 - f[3]) * b[k], 1e-12);
}

TEST(TransferFunction, MergesBreakpointsAndHoldsEnds) {
    const TransferFunction tf = manyPointTf();
    EXPECT_EQ(tf.breakpointCount(), 10);  // -1, -0.5, -0.4, -0.15, 0, 0.15, 0.4, 0.5, 0.97, 1.0
    std::array<double, 3> c;
    double tau;
    tf.evaluate(tf.pieceOf(-5), -5, c, tau);
    EXPECT_DOUBLE_EQ(tau, 1.0 / 0.05);
    EXPECT_DOUBLE_EQ(c[0], 0.2);
    tf.evaluate(tf.pieceOf(0.0), 0.0, c, tau);
    EXPECT_NEAR(tau, 0.002 / 0.05, 1e-12);
    EXPECT_NEAR(c[1], 0.9, 1e-12);
}

TEST(TransferFunction, InPieceAgreesWithPieceOf) {
    // The integrator's piece hint trusts inPiece(k, s) to mean pieceOf(s) == k, breakpoints and ends included.
    const TransferFunction tf = manyPointTf();
    std::vector<double> probes = {-INFINITY, INFINITY, NAN, -1e300, 1e300, 0.0, -0.0};
    for (int k = 0; k < tf.breakpointCount(); ++k) {
        const double b = tf.breakpoint(k);
        probes.insert(probes.end(), {b, std::nextafter(b, -INFINITY), std::nextafter(b, INFINITY)});
    }
    for (int i = 0; i <= 1000; ++i) probes.push_back(-1.5 + 3.0 * i / 1000);
    for (double s : probes)
        for (int k = 0; k <= tf.breakpointCount(); ++k) {
            if (tf.inPiece(k, s)) {
                EXPECT_EQ(tf.pieceOf(s), k) << "s=" << s;
            }
            if (std::isfinite(s)) {
                EXPECT_EQ(tf.inPiece(k, s), tf.pieceOf(s) == k) << "s=" << s << " piece " << k;
            }
        }
}

TEST(IntegrateSegment, PieceHintNeverChangesTheResult) {
    // A stale hint (any piece) must give bit-identical colours to a fresh search.
    const TransferFunction tf = manyPointTf();
    int hint = 0;
    std::uint64_t state = 12345;
    auto uniform = [&] {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return double(state >> 11) * 0x1.0p-53;
    };
    for (int i = 0; i < 20000; ++i) {
        const double s0 = -1.3 + 2.6 * uniform(), s1 = (i % 3 == 0) ? s0 : s0 + 0.2 * (uniform() - 0.5);
        const double L = 0.001 + 0.5 * uniform() * uniform();
        const Rgba withHint = integrateSegment(tf, s0, s1, L, hint);
        const Rgba fresh = integrateSegment(tf, s0, s1, L);
        ASSERT_EQ(withHint.r, fresh.r);
        ASSERT_EQ(withHint.g, fresh.g);
        ASSERT_EQ(withHint.b, fresh.b);
        ASSERT_EQ(withHint.a, fresh.a);
        ASSERT_TRUE(tf.inPiece(hint, s0) || tf.pieceOf(s0) != tf.pieceOf(s1)) << "the hint follows the segments";
    }
}

// A transfer function with `points` opacity control points (and a few colour ones): up to 15 breakpoints the
// AVX-512 batch looks pieces up in registers, beyond that it takes the portable path.
TransferFunction wavyTf(int points) {
    TransferFunctionSpec spec;
    spec.color = {{-1.0, {0.2, 0.3, 0.8}}, {0.0, {0.9, 0.9, 0.9}}, {1.0, {0.7, 0.0, 0.1}}};
    for (int i = 0; i < points; ++i) {
        const double s = points == 1 ? 0.0 : -1.2 + 2.4 * i / (points - 1);
        spec.opacity.push_back({s, 0.5 + 0.45 * std::sin(3.0 * i)});
    }
    spec.unitDistance = 0.05;
    return TransferFunction(spec);
}

// The shared scenes' shape: opaque at both ends, a translucent plateau of constant opacity in the middle (where the
// batch takes psiTermsThinConstantOf).
TransferFunction plateauTf() {
    TransferFunctionSpec spec;
    spec.color = {{-1.08, {0.23, 0.3, 0.75}}, {-0.4, {0.55, 0.69, 1.0}}, {0.0, {0.87, 0.87, 0.87}},
                  {0.4, {0.96, 0.6, 0.48}}, {0.97, {0.71, 0.02, 0.15}}};
    spec.opacity = {{-1.08, 1.0}, {-0.5, 0.35}, {-0.15, 0.002}, {0.15, 0.002}, {0.5, 0.35}, {0.97, 1.0}};
    spec.unitDistance = 0.05;
    return TransferFunction(spec);
}

TEST(PsiTerms, ConstantExtinctionSeriesIsTheSeriesWithBZero) {
    std::uint64_t state = 7;
    for (int i = 0; i < 100000; ++i) {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        const double a = i == 0 ? 0.0 : kThinPiece * std::pow(double(state >> 11) * 0x1.0p-53, 1.0 + i % 7);
        const PsiTermsOf<double> general = psiTermsThinOf(a, 0.0), constant = psiTermsThinConstantOf(a);
        ASSERT_EQ(general.oneMinusPsi, constant.oneMinusPsi) << a;
        ASSERT_EQ(general.psiMinusZeta, constant.psiMinusZeta) << a;
        ASSERT_EQ(general.oneMinusZeta, constant.oneMinusZeta) << a;
    }
}

TransferFunction densePlateauTf() {  // bench/scenes' dense scenes' shape: a plateau of opacity 0.3
    TransferFunctionSpec spec;
    // Two plateau pieces meet at the colour's breakpoint -0.1, which float rounds down (to -0.100000001).
    spec.color = {{-1.08, {0.23, 0.3, 0.75}}, {-0.1, {0.87, 0.87, 0.87}}, {0.97, {0.71, 0.02, 0.15}}};
    spec.opacity = {{-1.08, 1.0}, {-0.15, 0.3}, {0.15, 0.3}, {0.97, 1.0}};
    spec.unitDistance = 0.05;
    return TransferFunction(spec);
}

TEST(IntegrateSegment, PlateauInSinglePrecisionStaysWithinRoundingOfDouble) {
    // Thin segments on a plateau take the float formula (integratePlateauOf), and so do those across the
    // breakpoint between two plateau pieces; against the double integrator, every channel within a few float
    // roundings, over optical depths from 1e-10 to kThinPlateau.
    double worst = 0;
    auto compare = [&](const TransferFunction& tf, float s0, float s1, float length) {
        const Rgba one = integrateSegment(tf, s0, s1, length);
        const std::array<double, 4> exact = integrateSegmentDouble(tf, s0, s1, length);
        const float got[4] = {one.r, one.g, one.b, one.a};
        for (int c = 0; c < 4; ++c) {
            ASSERT_GT(exact[c], 0);
            const double relative = std::fabs(got[c] - exact[c]) / exact[c];
            worst = std::max(worst, relative);
            ASSERT_LT(relative, 1e-6) << "channel " << c << " s " << s0 << " -> " << s1 << " length " << length;
        }
    };
    int tested = 0, crossing = 0;
    for (const TransferFunction& tf : {plateauTf(), densePlateauTf()}) {
        std::uint64_t state = 2024;
        auto uniform = [&] {
            state = state * 6364136223846793005ull + 1442695040888963407ull;
            return double(state >> 11) * 0x1.0p-53;
        };
        for (int k = 0; k <= tf.breakpointCount(); ++k) {
            if (tf.piece(k).dtau != 0 || k == 0 || k == tf.breakpointCount()) continue;
            const double lo = tf.breakpoint(k - 1), hi = tf.breakpoint(k);
            const float tau = plateauPiece(tf.piece(k)).tau;
            for (int i = 0; i < 20000; ++i) {
                const float s0 = static_cast<float>(lo + (hi - lo) * (0.001 + 0.998 * uniform()));
                const float s1 = static_cast<float>(lo + (hi - lo) * (0.001 + 0.998 * uniform()));
                const float length = static_cast<float>(std::pow(10.0, -10 + 10 * uniform()) * kThinPlateau / tau);
                if (!onThinPlateau(tau, length)) continue;
                ++tested;
                ASSERT_NO_FATAL_FAILURE(compare(tf, s0, s1, length));
            }
        }
        // Across the breakpoint between two plateau pieces (integrateAcrossPlateaus), both ways.
        for (int k = 1; k + 1 < tf.breakpointCount(); ++k) {
            if (tf.piece(k).dtau != 0 || tf.piece(k + 1).dtau != 0) continue;
            const double lo = tf.breakpoint(k - 1), mid = tf.breakpoint(k), hi = tf.breakpoint(k + 1);
            const float tau = plateauPiece(tf.piece(k)).tau;
            for (int i = 0; i < 20000; ++i) {
                float s0 = static_cast<float>(lo + (mid - lo) * uniform()), s1 = static_cast<float>(mid + (hi - mid) * uniform());
                if (i % 2) std::swap(s0, s1);
                const float length = static_cast<float>(std::pow(10.0, -8 + 8 * uniform()) * kThinPlateau / tau);
                if (tf.pieceOf(s0) == tf.pieceOf(s1) || !integrateAcrossPlateaus(tf, s0, s1, length)) continue;
                ++crossing;
                ASSERT_NO_FATAL_FAILURE(compare(tf, s0, s1, length));
            }
        }
    }
    EXPECT_GT(tested, 50000);
    EXPECT_GT(crossing, 20000);
    char worstText[32];
    std::snprintf(worstText, sizeof worstText, "%.3g", worst);
    RecordProperty("worst_relative_error", worstText);
}

TEST(IntegrateSegment, RampInSinglePrecisionStaysWithinRoundingOfDouble) {
    // Thin segments on a ramp (varying extinction) take the float formula (integrateRampOf); against the double
    // integrator, every channel within a few float roundings of the opacity, over exponents from 1e-10 to
    // kThinRamp, with the extinction rising and falling along the segment; and across a breakpoint.
    double worst = 0;
    // Relative to the opacity: a premultiplied channel's scale (a channel near zero inside the piece, such as
    // manyPointTf's green near 1, is a difference of its ends' colours, good to float's rounding of those, not of
    // itself).
    auto compare = [&](const TransferFunction& tf, float s0, float s1, float length) {
        const Rgba one = integrateSegment(tf, s0, s1, length);
        const std::array<double, 4> exact = integrateSegmentDouble(tf, s0, s1, length);
        const float got[4] = {one.r, one.g, one.b, one.a};
        ASSERT_GT(exact[3], 0);
        for (int c = 0; c < 4; ++c) {
            const double relative = std::fabs(got[c] - exact[c]) / exact[3];
            worst = std::max(worst, relative);
            ASSERT_LT(relative, 1e-6) << "channel " << c << " s " << s0 << " -> " << s1 << " length " << length;
        }
    };
    int tested = 0, crossing = 0;
    for (const TransferFunction& tf : {plateauTf(), densePlateauTf(), manyPointTf()}) {
        std::uint64_t state = 4711;
        auto uniform = [&] {
            state = state * 6364136223846793005ull + 1442695040888963407ull;
            return double(state >> 11) * 0x1.0p-53;
        };
        for (int k = 1; k < tf.breakpointCount(); ++k) {
            if (tf.piece(k).dtau == 0) continue;
            const double lo = tf.breakpoint(k - 1), hi = tf.breakpoint(k);
            const RampPiece q = rampPiece(tf, k);
            for (int i = 0; i < 20000; ++i) {
                const float s0 = static_cast<float>(lo + (hi - lo) * (0.001 + 0.998 * uniform()));
                const float s1 = static_cast<float>(lo + (hi - lo) * (0.001 + 0.998 * uniform()));
                const float tauMax = std::max(q.tauLeast + (s0 - q.tauOrigin) * q.dtau, q.tauLeast + (s1 - q.tauOrigin) * q.dtau);
                const float length = static_cast<float>(std::pow(10.0, -10 + 10 * uniform()) * kThinRamp / tauMax);
                float exponent;
                (void)integrateRampOf(q.tauOrigin, q.tauLeast, q.dtau, q.s0, q.rgb0, q.drgb, s0, s1, length, exponent);
                if (!onThinRamp(length, exponent)) continue;
                ++tested;
                ASSERT_NO_FATAL_FAILURE(compare(tf, s0, s1, length));
            }
        }
        // Across a breakpoint where a ramp takes part (integrateAcrossPlateaus, each part thin by its own test),
        // both ways.
        for (int k = 1; k + 1 < tf.breakpointCount(); ++k) {
            if (tf.piece(k).dtau == 0 && tf.piece(k + 1).dtau == 0) continue;
            const double lo = tf.breakpoint(k - 1), mid = tf.breakpoint(k), hi = tf.breakpoint(k + 1);
            for (int i = 0; i < 20000; ++i) {
                float s0 = static_cast<float>(mid - (mid - lo) * uniform() * 0.2), s1 = static_cast<float>(mid + (hi - mid) * uniform() * 0.2);
                if (i % 2) std::swap(s0, s1);
                const float length = static_cast<float>(std::pow(10.0, -8 + 7 * uniform()));
                if (tf.pieceOf(s0) == tf.pieceOf(s1) || !integrateAcrossPlateaus(tf, s0, s1, length)) continue;
                ++crossing;
                ASSERT_NO_FATAL_FAILURE(compare(tf, s0, s1, length));
            }
        }
    }
    EXPECT_GT(tested, 100000);
    EXPECT_GT(crossing, 20000);
    char worstText[32];
    std::snprintf(worstText, sizeof worstText, "%.3g", worst);
    RecordProperty("worst_relative_error", worstText);
}

TEST(IntegrateSegment, FloatCeilingComparesFloatsAsTheDoubleDoes) {
    // The vector kernel counts pieces with float comparisons against floatCeiling(breakpoint).
    std::vector<double> xs = {-0.1, 0.1, 0.15, -0.15, 0.7, 0.3, 0.0, -0.0, 1e-40, -1e-40, 1.0 / 3, 0.97, -1.08, 1e30};
    std::uint64_t state = 5;
    for (int i = 0; i < 2000; ++i) {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        xs.push_back((double(state >> 11) * 0x1.0p-53 - 0.5) * std::pow(10.0, i % 9 - 4));
    }
    for (double x : xs) {
        const float c = floatCeiling(x);
        ASSERT_GE(double(c), x);
        ASSERT_LT(double(std::nextafter(c, -INFINITY)), x) << x;
        float s = std::nextafter(std::nextafter(static_cast<float>(x), -INFINITY), -INFINITY);
        for (int k = 0; k < 5; ++k, s = std::nextafter(s, INFINITY)) ASSERT_EQ(s >= x, s >= c) << x << " " << s;
    }
}

TEST(IntegrateSegment, BatchedGivesTheSameBitsAsOneByOne) {
    // integrateSegments (the merger's path) against integrateSegment over segments of every kind: thin, thick,
    // crossing breakpoints, constant scalar, beyond the ends, zero and negative length, runs within one piece,
    // more than one batch and a last partial group of eight; for transfer functions with 1 to 33 breakpoints.
    const TransferFunction tfs[] = {manyPointTf(), wavyTf(1),   wavyTf(13),       wavyTf(15),
                                    wavyTf(16),    wavyTf(33), plateauTf(), densePlateauTf()};
    for (const TransferFunction& tf : tfs) {
        std::uint64_t state = 99;
        auto uniform = [&] {
            state = state * 6364136223846793005ull + 1442695040888963407ull;
            return double(state >> 11) * 0x1.0p-53;
        };
        // Piece k's scalars, the outer pieces cut one unit beyond the end breakpoints.
        auto pieceRange = [&](int k) {
            return std::pair{k > 0 ? tf.breakpoint(k - 1) : tf.breakpoint(0) - 1.0,
                             k < tf.breakpointCount() ? tf.breakpoint(k) : tf.breakpoint(k - 1) + 1.0};
        };
        std::vector<RaySegment> segments;
        for (int i = 0; i < 3003; ++i) {
            const float s0 = static_cast<float>(-1.6 + 3.2 * uniform());
            const float s1 = i % 4 == 0 ? s0 : static_cast<float>(s0 + (i % 7 == 0 ? 1.0 : 0.05) * (uniform() - 0.5));
            const float in = static_cast<float>(uniform());
            const double scale = i % 5 == 0 ? 1.0 : (i % 5 == 1 ? 1e-4 : 1e-2);
            float out = static_cast<float>(in + scale * uniform());
            if (i % 97 == 0) out = in;
            if (i % 89 == 0) out = in - 0.1f;
            segments.push_back({static_cast<std::uint32_t>(i), in, out, s0, s1});
        }
        // Runs of segments within one piece, as neighbouring pixels give (the vector path's piece hint), for
        // every piece, thin and thick.
        for (int k = 0; k <= tf.breakpointCount(); ++k) {
            const auto [lo, hi] = pieceRange(k);
            for (int i = 0; i < 40; ++i) {
                const float s0 = static_cast<float>(lo + (hi - lo) * (0.05 + 0.9 * uniform()));
                const float s1 = static_cast<float>(lo + (hi - lo) * (0.05 + 0.9 * uniform()));
                const float in = static_cast<float>(uniform());
                segments.push_back({0, in, static_cast<float>(in + (i % 3 == 0 ? 0.5 : 1e-3) * uniform()), s0, s1});
            }
        }
        // Scalars exactly on every breakpoint, from both sides.
        for (int k = 0; k < tf.breakpointCount(); ++k) {
            const float bp = static_cast<float>(tf.breakpoint(k));
            segments.push_back({0, 0.5f, 0.51f, bp, bp});
            segments.push_back({0, 0.5f, 0.5001f, bp, std::nextafter(bp, 2.0f)});
            segments.push_back({0, 0.5f, 0.5001f, std::nextafter(bp, -2.0f), bp});
        }
        // On every plateau, lengths at the edge of the float formula's test (onThinPlateau), where the single- and
        // double-precision paths part, in runs of eight (the plateau kernel) and alone.
        for (int k = 0; k <= tf.breakpointCount(); ++k) {
            const float tau = plateauPiece(tf.piece(k)).tau;
            if (tf.piece(k).dtau != 0 || !(tau > 0)) continue;
            const auto [lo, hi] = pieceRange(k);
            float edge = kThinPlateau / tau;
            for (int step = 0; step < 4; ++step) edge = std::nextafter(edge, 0.0f);
            for (int step = 0; step < 8; ++step, edge = std::nextafter(edge, 1e30f)) {
                const float s0 = static_cast<float>(lo + (hi - lo) * (0.1 + 0.8 * uniform()));
                const float s1 = static_cast<float>(lo + (hi - lo) * (0.1 + 0.8 * uniform()));
                segments.push_back({0, 0.0f, edge, s0, s1});
            }
            segments.push_back({0, 0.0f, 1e-3f, static_cast<float>(hi + 1.0), static_cast<float>(hi + 1.0)});
        }
        // Groups of eight on the two plateau pieces either side of a breakpoint, scalars on it and a float either
        // side (the kernel for groups that straddle pieces counts them in float).
        for (int k = 0; k < tf.breakpointCount(); ++k) {
            if (tf.piece(k).dtau != 0 || tf.piece(k + 1).dtau != 0) continue;
            const float near = static_cast<float>(tf.breakpoint(k));
            const float values[5] = {std::nextafter(std::nextafter(near, -2.0f), -2.0f), std::nextafter(near, -2.0f), near,
                                     std::nextafter(near, 2.0f), std::nextafter(std::nextafter(near, 2.0f), 2.0f)};
            for (int i = 0; i < 40; ++i) {
                const float v = values[(i * 3 + i / 5) % 5];
                segments.push_back({0, 0.25f, 0.25f + 1e-4f * static_cast<float>(1 + i % 7), v, v});
            }
        }
        // Groups of eight thin segments on one plateau piece, one scalar on the piece's edge (on the breakpoint or a
        // float either side): groups taken straight from their records test their piece in float
        // (integratePlateauRecords). Each follows a group that leaves the vector path's piece hint on that piece
        // (all eight in it, one thick, so that it goes the general way).
        while (segments.size() % 8 != 0) segments.push_back({0, 0.0f, 0.0f, 0.0f, 0.0f});
        for (int k = 0; k < tf.breakpointCount(); ++k) {
            const float near = static_cast<float>(tf.breakpoint(k));
            const float edges[3] = {std::nextafter(near, -2.0f), near, std::nextafter(near, 2.0f)};
            for (const int piece : {k, k + 1}) {
                const float tau = plateauPiece(tf.piece(piece)).tau;
                if (tf.piece(piece).dtau != 0 || !(tau > 0)) continue;
                const auto [lo, hi] = pieceRange(piece);
                auto inside = [&] { return static_cast<float>(lo + (hi - lo) * (0.2 + 0.6 * uniform())); };
                for (const float edge : edges)
                    for (int lane = 0; lane < 8; ++lane) {
                        for (int j = 0; j < 8; ++j)
                            segments.push_back({0, 0.0f, j == 0 ? 2 * kThinPlateau / tau : 1e-4f, inside(), inside()});
                        for (int j = 0; j < 8; ++j) {
                            const bool front = j != lane || lane % 2 == 0, back = j != lane || lane % 4 < 2;
                            segments.push_back({0, 0.0f, 1e-4f, front ? inside() : edge, back ? inside() : edge});
                        }
                    }
            }
        }
        // Runs of thin segments across one breakpoint, both ways, and across two, mixed with ones in a piece and thick
        // ones: the crossing pass (integrateAcrossEight, integrateAcrossSixteen) and its lanes left one by one.
        for (int k = 0; k < tf.breakpointCount(); ++k) {
            const double bp = tf.breakpoint(k);
            const double left = k > 0 ? tf.breakpoint(k - 1) : bp - 1.0;
            const double right = k + 1 < tf.breakpointCount() ? tf.breakpoint(k + 1) : bp + 1.0;
            for (int i = 0; i < 48; ++i) {
                const double u = 0.05 + 0.9 * uniform(), v = 0.05 + 0.9 * uniform();
                float s0 = static_cast<float>(left + (bp - left) * u), s1 = static_cast<float>(bp + (right - bp) * v);
                if (i % 2) std::swap(s0, s1);
                if (i % 11 == 0 && k + 1 < tf.breakpointCount()) s1 = static_cast<float>(tf.breakpoint(k + 1) + 0.01);
                if (i % 13 == 0) s1 = s0;
                const float in = static_cast<float>(uniform());
                const float length = i % 17 == 0 ? 0.7f : (i % 5 == 0 ? 1e-2f : 1e-4f);
                segments.push_back({0, in, in + length, s0, s1});
            }
        }
        // Every kernel the processor can run, through the dispatch table.
        std::vector<std::pair<Isa, std::vector<Rgba>>> batched;
        for (const Isa kernel : supportedIsas()) {
            std::vector<Rgba> out(segments.size());
            int hint = 0;
            integrateSegments(tf, segments.data(), segments.size(), out.data(), hint, kernel);
            batched.emplace_back(kernel, std::move(out));
        }
        int thin = 0, ranges[5] = {0, 0, 0, 0, 0};
        for (std::size_t i = 0; i < segments.size(); ++i) {
            const RaySegment& g = segments[i];
            const Rgba one = integrateSegment(tf, g.scalarIn, g.scalarOut, g.depthOut - g.depthIn);
            for (const auto& [kernel, out] : batched) {
                const auto what = [&, kernel = kernel] {
                    return testing::Message() << i << " with " << tf.breakpointCount() << " breakpoints, kernel "
                                              << isaName(kernel);
                };
                ASSERT_EQ(out[i].r, one.r) << what();
                ASSERT_EQ(out[i].g, one.g) << what();
                ASSERT_EQ(out[i].b, one.b) << what();
                ASSERT_EQ(out[i].a, one.a) << what();
            }
            thin += one.a > 0 && one.a < kThinPiece / 2;
            const int k = tf.pieceOf(g.scalarIn);
            if (k == tf.pieceOf(g.scalarOut) && g.depthOut > g.depthIn) {
                std::array<double, 3> c;
                double tauF, tauB;
                tf.evaluate(k, g.scalarIn, c, tauF);
                tf.evaluate(k, g.scalarOut, c, tauB);
                const double L = g.depthOut - g.depthIn, r = tauF * L + 0.5 * std::fabs(tauB - tauF) * L;
                ++ranges[r < kThinPiece ? 0 : r < 2 ? 1 : r < 4 ? 2 : r < kQuadPiece ? 3 : 4];
            }
        }
        EXPECT_GT(thin, 500) << "the fast path was exercised, " << tf.breakpointCount() << " breakpoints";
        for (int k = 1; k < 5; ++k)  // quadrature on 1, 2 and 4 panels, the closed forms
            EXPECT_GT(ranges[k], 40) << "range " << k << " exercised, " << tf.breakpointCount() << " breakpoints";
    }
}

TEST(PsiTerms, SeriesIsExactUpToItsLimit) {
    // Just below kThinPiece the series must match quadrature to its error bound (r^6/720 ~ 1e-12), and the
    // erfcx / Dawson / exp forms used just above it to theirs (3e-10): no step in the image at the switch.
    for (double ratio : {-0.45, -0.2, 0.0, 0.3, 1.0, 4.0}) {
        const double r = kThinPiece * (1 - 1e-9);
        const double a = r / (1 + std::fabs(ratio)), b = ratio * a;
        const PsiTerms series = psiTermsThin(a, b), closed = psiTermsGeneral(a, b);
        EXPECT_NEAR(series.oneMinusPsi, 1 - psiQuadrature(a, b), 1.2e-12) << ratio;
        EXPECT_NEAR(series.oneMinusZeta, -std::expm1(-(a + b)), 5e-15) << ratio;  // d^7/5040
        EXPECT_NEAR(series.oneMinusPsi, closed.oneMinusPsi, 3e-10) << ratio;
        EXPECT_NEAR(series.psiMinusZeta, closed.psiMinusZeta, 3e-10) << ratio;
    }
}

} // namespace
} // namespace ugvr
