#pragma once
// Emission-absorption integration of one ray segment (SCENE.md, the optical model): the scalar is linear
// along the segment, the transfer function piecewise linear; the segment is split where the scalar crosses a
// breakpoint and each piece has a closed form. Exact up to ~1e-10 (see psiTerms).
#include <array>

#include "ugvr/transfer_function.h"

namespace ugvr {

// A composited stretch of a ray: premultiplied colour and opacity (1 - transmittance). Opacity rather than
// transmittance is kept so that thin, nearly transparent segments keep their relative precision in float.
struct Rgba {
    float r = 0, g = 0, b = 0, a = 0;
};

// front over back, premultiplied.
inline Rgba over(const Rgba& front, const Rgba& back) {
    const float t = 1.0f - front.a;
    return {front.r + t * back.r, front.g + t * back.g, front.b + t * back.b, front.a + t * back.a};
}

// The three numbers the closed form needs for one piece with extinction tau_f -> tau_b over length L,
// expressed through a = tau_f L and b = (tau_b - tau_f) L / 2 (so that the optical depth is a + b):
//   oneMinusPsi = 1 - Psi, psiMinusZeta = Psi - zeta, oneMinusZeta = 1 - zeta,
// with zeta = exp(-(a + b)) and Psi = integral_0^1 exp(-a u - b u^2) du. Small optical depths use a power
// series (no cancellation), larger ones erfcx (b > 0) or Dawson's function (b < 0) from libcerf.
struct PsiTerms {
    double oneMinusPsi, psiMinusZeta, oneMinusZeta;
};
PsiTerms psiTerms(double a, double b);

// Integrates the segment of length `length` along which the scalar goes linearly from s0 (front) to s1 (back).
Rgba integrateSegment(const TransferFunction& tf, double s0, double s1, double length);
// The same in double precision throughout (premultiplied r, g, b and opacity), for the reference renderer.
std::array<double, 4> integrateSegmentDouble(const TransferFunction& tf, double s0, double s1, double length);

} // namespace ugvr
