// Function templates of the exact integrator written once for any T with +, -, * and construction from a
// number (double, float, or a vector kernel's lanes), so that every kernel evaluates the very same expressions
// and gets the same bits. Included by merging/integrate.h into namespace ugvr, and by integrate_kernel.inl into
// each vector kernel's namespace (ugvr::avx2, ugvr::avx512). No include guard on purpose.

// 1 - exp(-d) to sixth order, error < d^7/5040: zeta's part of both thin series, one expression for the same bits.
template <class T>
inline T oneMinusExpThin(T d) {
    return d * (T(1.0) - d * (T(1.0 / 2) - d * (T(1.0 / 6) - d * (T(1.0 / 24) - d * (T(1.0 / 120) - d * T(1.0 / 720))))));
}
template <class T>
inline PsiTermsOf<T> psiTermsThinOf(T a, T b) {
    // 1 - Psi = sum_n (-1)^(n+1)/n! integral_0^1 (a u + b u^2)^n du = sum_n (-1)^(n+1) sum_k C(n,k)/(n! (n+k+1))
    // a^(n-k) b^k, here to fifth order, the smallest terms first.
    const T a2 = a * a, ab = a * b, b2 = b * b;
    const T t1 = a * T(1.0 / 2) + b * T(1.0 / 3);
    const T t2 = a2 * T(1.0 / 6) + ab * T(1.0 / 4) + b2 * T(1.0 / 10);
    const T t3 = a * (a2 * T(1.0 / 24) + ab * T(1.0 / 10)) + b * (ab * T(1.0 / 12) + b2 * T(1.0 / 42));
    const T t4 = a2 * (a2 * T(1.0 / 120) + ab * T(1.0 / 36) + b2 * T(1.0 / 28)) + b2 * (ab * T(1.0 / 48) + b2 * T(1.0 / 216));
    const T t5 = a * (a2 * (a2 * T(1.0 / 720) + ab * T(1.0 / 168) + b2 * T(1.0 / 96))) +
                 b * (b2 * (a2 * T(1.0 / 108) + ab * T(1.0 / 240) + b2 * T(1.0 / 1320)));
    const T oneMinusPsi = (((t5 - t4) + t3) - t2) + t1;
    const T oneMinusZeta = oneMinusExpThin(a + b);
    return {oneMinusPsi, oneMinusZeta - oneMinusPsi, oneMinusZeta};
}
// psiTermsThinOf(a, +0), bit for bit, in a third of the operations: with b = +0 every product with b is +0 and
// adding it leaves a non-negative sum unchanged, so dropping those terms leaves the others' roundings as they
// were. For segments within a piece of constant extinction (the translucent plateaus of real transfer functions,
// where most of a view's segments lie), a >= 0.
template <class T>
inline PsiTermsOf<T> psiTermsThinConstantOf(T a) {
    const T a2 = a * a;
    const T t1 = a * T(1.0 / 2);
    const T t2 = a2 * T(1.0 / 6);
    const T t3 = a * (a2 * T(1.0 / 24));
    const T t4 = a2 * (a2 * T(1.0 / 120));
    const T t5 = a * (a2 * (a2 * T(1.0 / 720)));
    const T oneMinusPsi = (((t5 - t4) + t3) - t2) + t1;
    const T oneMinusZeta = oneMinusExpThin(a);
    return {oneMinusPsi, oneMinusZeta - oneMinusPsi, oneMinusZeta};
}
// 1 - exp(-d) for the float series, d < 0.03: d (1 - d/2 + d^2/6 - d^3/24 + d^4/120), the bracket in Estrin's
// order, (1 - d/2) + d^2 ((1/6 - d/24) + d^2/120), so that its chain of dependent operations is six long instead
// of nine (this is the sixteen-record path's longest chain). d2 is d * d.
template <class T>
inline T oneMinusExpFloat(T d, T d2) {
    return d * ((T(1.0f) - d * T(0.5f)) + d2 * ((T(1.0f / 6) - d * T(1.0f / 24)) + d2 * T(1.0f / 120)));
}
template <class T>
inline PsiTermsOf<T> psiTermsPlateauOf(T a) {
    const T a2 = a * a;
    const T t1 = a * T(0.5f), t2 = a2 * T(1.0f / 6), t3 = a * (a2 * T(1.0f / 24)), t4 = a2 * (a2 * T(1.0f / 120));
    const T oneMinusPsi = ((t3 - t4) - t2) + t1;
    const T oneMinusZeta = oneMinusExpFloat(a, a2);
    return {oneMinusPsi, oneMinusZeta - oneMinusPsi, oneMinusZeta};
}
template <class T>
inline PlateauResult<T> integratePlateauOf(T tau, T ps0, const T (&rgb0)[3], const T (&drgb)[3], T s0, T s1, T length) {
    const PsiTermsOf<T> t = psiTermsPlateauOf(tau * length);
    const T d0 = s0 - ps0, d1 = s1 - ps0;
    T c[3];
    for (int k = 0; k < 3; ++k) c[k] = (rgb0[k] + d0 * drgb[k]) * t.oneMinusPsi + (rgb0[k] + d1 * drgb[k]) * t.psiMinusZeta;
    return {c[0], c[1], c[2], t.oneMinusZeta};
}
// psiTermsThinOf to the order float needs below kThinRamp (as psiTermsPlateauOf for b = 0): the fourth, whose
// truncation r^5/600 is below 1e-9 relative there, far under float's rounding.
template <class T>
inline PsiTermsOf<T> psiTermsRampOf(T a, T b) {
    const T a2 = a * a, ab = a * b, b2 = b * b;
    const T t1 = a * T(0.5f) + b * T(1.0f / 3);
    const T t2 = a2 * T(1.0f / 6) + ab * T(0.25f) + b2 * T(0.1f);
    const T t3 = a * (a2 * T(1.0f / 24) + ab * T(0.1f)) + b * (ab * T(1.0f / 12) + b2 * T(1.0f / 42));
    const T t4 = a2 * (a2 * T(1.0f / 120) + ab * T(1.0f / 36) + b2 * T(1.0f / 28)) + b2 * (ab * T(1.0f / 48) + b2 * T(1.0f / 216));
    const T oneMinusPsi = ((t3 - t4) - t2) + t1;
    const T d = a + b;
    const T oneMinusZeta = oneMinusExpFloat(d, d * d);
    return {oneMinusPsi, oneMinusZeta - oneMinusPsi, oneMinusZeta};
}
inline float zeroBelow(float x) { return x < 0.0f ? 0.0f : x; }
inline float magnitude(float x) { return std::fabs(x); }
// The segment's colour and opacity on a ramp, lane by lane in the vector kernels; `exponent` gets r = a + |b| for
// onThinRamp. (Where the extinction is zero at both ends the result is zero, as the double integrator's.)
template <class T>
inline PlateauResult<T> integrateRampOf(T tauOrigin, T tauLeast, T dtau, T ps0, const T (&rgb0)[3], const T (&drgb)[3], T s0,
                                        T s1, T length, T& exponent) {
    const T tauF = zeroBelow(tauLeast + (s0 - tauOrigin) * dtau), tauB = zeroBelow(tauLeast + (s1 - tauOrigin) * dtau);
    const T a = tauF * length, b = T(0.5f) * (tauB - tauF) * length;
    exponent = a + magnitude(b);
    const PsiTermsOf<T> t = psiTermsRampOf(a, b);
    const T d0 = s0 - ps0, d1 = s1 - ps0;
    T c[3];
    for (int k = 0; k < 3; ++k) c[k] = (rgb0[k] + d0 * drgb[k]) * t.oneMinusPsi + (rgb0[k] + d1 * drgb[k]) * t.psiMinusZeta;
    return {c[0], c[1], c[2], t.oneMinusZeta};
}
inline double roundToInteger(double x) { return std::nearbyint(x); }
inline double timesPowerOfTwo(double x, double n) { return std::ldexp(x, static_cast<int>(n)); }
// exp(x[i]) for N values in [-12, 0]: x = n ln2 + r (Cody-Waite, |r| <= ln2 / 2), Taylor to r^11 (truncation
// below 7e-15 relative, ample for the 1e-12 the quadrature aims at), times 2^n (exact). The N evaluations
// advance together, step by step, so that their Horner chains overlap instead of waiting on each other.
template <class T, int N>
inline void expSmallNegative(T (&x)[N]) {
    constexpr double c[12] = {1.0 / 39916800.0, 1.0 / 3628800.0, 1.0 / 362880.0, 1.0 / 40320.0,
                              1.0 / 5040.0,     1.0 / 720.0,     1.0 / 120.0,    1.0 / 24.0,
                              1.0 / 6.0,        0.5,             1.0,            1.0};
    T n[N], r[N], p[N];
    for (int i = 0; i < N; ++i) {
        n[i] = roundToInteger(x[i] * T(1.4426950408889634));
        r[i] = (x[i] - n[i] * T(0.693145751953125)) - n[i] * T(1.42860682030941723212e-6);
        p[i] = T(c[0]);
    }
    for (int k = 1; k < 12; ++k)
        for (int i = 0; i < N; ++i) p[i] = p[i] * r[i] + T(c[k]);
    for (int i = 0; i < N; ++i) x[i] = timesPowerOfTwo(p[i], n[i]);
}
inline double expSmallNegative(double x) {
    double v[1] = {x};
    expSmallNegative(v);
    return v[0];
}
template <int Panels, class T>
inline PsiTermsOf<T> psiTermsQuadratureOf(T a, T b) {
    T psi = T(0.0), zeta = T(0.0);
    // exp(-(a u + b u^2)) at panel p's nodes, and with the first panel (N = 9) zeta = exp(-(a + b)).
    auto panel = [&]<int N>(int p) {
        T e[N];
        for (int i = 0; i < 8; ++i) {
            const double u = (p + kGaussNode[i]) / Panels;
            e[i] = T(0.0) - (a * T(u) + b * T(u * u));
        }
        if constexpr (N == 9) e[8] = T(0.0) - (a + b);
        expSmallNegative(e);
        for (int i = 0; i < 8; ++i) psi = psi + T(kGaussWeight[i] / Panels) * e[i];
        if constexpr (N == 9) zeta = e[8];
    };
    panel.template operator()<9>(0);
    for (int p = 1; p < Panels; ++p) panel.template operator()<8>(p);
    return {T(1.0) - psi, psi - zeta, T(1.0) - zeta};
}
