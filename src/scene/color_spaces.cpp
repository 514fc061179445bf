// Colour-space conversions and interpolation with vtkColorTransferFunction's conventions (the reference for
// ParaView's maps): sRGB with its piecewise gamma, XYZ for illuminant D65 with VTK's 4-digit matrices and white
// point (0.9505, 1, 1.089), CIELAB with 7.787 for the linear segment, and Kenneth Moreland's Msh space
// ("Diverging Color Maps for Scientific Visualization", 2009) for diverging maps.
#include "color_spaces.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace ugvr::colorspace {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::array<double, 3> kWhite{0.9505, 1.0, 1.089};

double srgbToLinear(double c) { return c > 0.04045 ? std::pow((c + 0.055) / 1.055, 2.4) : c / 12.92; }
double linearToSrgb(double c) { return c > 0.0031308 ? 1.055 * std::pow(c, 1 / 2.4) - 0.055 : 12.92 * c; }

// CIELAB's f(t) and its inverse, with the linear segment below (6/29)^3.
double labF(double t) { return t > 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; }
double labFInverse(double f) {
    const double cube = f * f * f;
    return cube > 0.008856 ? cube : (f - 16.0 / 116.0) / 7.787;
}

std::array<double, 3> rgbToXyz(const Rgb& rgb) {
    const double r = srgbToLinear(rgb[0]), g = srgbToLinear(rgb[1]), b = srgbToLinear(rgb[2]);
    return {r * 0.4124 + g * 0.3576 + b * 0.1805, r * 0.2126 + g * 0.7152 + b * 0.0722,
            r * 0.0193 + g * 0.1192 + b * 0.9505};
}

// Out-of-gamut colours are brought back as VTK does: scaled down by the largest component above 1, then
// negative components set to 0.
Rgb xyzToRgb(const std::array<double, 3>& xyz) {
    const double x = xyz[0], y = xyz[1], z = xyz[2];
    Rgb c{linearToSrgb(x * 3.2406 + y * -1.5372 + z * -0.4986), linearToSrgb(x * -0.9689 + y * 1.8758 + z * 0.0415),
          linearToSrgb(x * 0.0557 + y * -0.2040 + z * 1.0570)};
    const double top = std::max({c[0], c[1], c[2]});
    if (top > 1)
        for (double& k : c) k /= top;
    for (double& k : c) k = std::max(k, 0.0);
    return c;
}

// Msh: magnitude, saturation (angle from the L axis) and hue (angle in the a-b plane) of a Lab colour.
std::array<double, 3> labToMsh(const std::array<double, 3>& lab) {
    const double m = std::sqrt(lab[0] * lab[0] + lab[1] * lab[1] + lab[2] * lab[2]);
    const double s = m > 0.001 ? std::acos(lab[0] / m) : 0.0;
    const double h = s > 0.001 ? std::atan2(lab[2], lab[1]) : 0.0;
    return {m, s, h};
}
std::array<double, 3> mshToLab(const std::array<double, 3>& msh) {
    return {msh[0] * std::cos(msh[1]), msh[0] * std::sin(msh[1]) * std::cos(msh[2]),
            msh[0] * std::sin(msh[1]) * std::sin(msh[2])};
}

// a1 - a2 brought into [-pi, pi] (VTK's formulation, whose result for a difference beyond pi is kept).
double signedAngleDiff(double a1, double a2) {
    double d = a1 - a2;
    if (d >= 0) {
        while (d >= 2 * kPi) d -= 2 * kPi;
        if (d > kPi) d = 2 * kPi - d;
    } else {
        while (d <= -2 * kPi) d += 2 * kPi;
        if (d < -kPi) d += 2 * kPi;
    }
    return d;
}

// A hue for an unsaturated end (whose own hue means nothing) so that the way from the saturated colour
// `msh` changes at a perceptually even rate.
double adjustedHue(const std::array<double, 3>& msh, double unsatM) {
    if (msh[0] >= unsatM - 0.1) return msh[2];
    const double spin = msh[1] * std::sqrt(unsatM * unsatM - msh[0] * msh[0]) / (msh[0] * std::sin(msh[1]));
    return msh[2] > -0.3 * kPi ? msh[2] + spin : msh[2] - spin;
}

Rgb interpolateDiverging(const Rgb& a, const Rgb& b, double t) {
    auto m1 = labToMsh(rgbToLab(a)), m2 = labToMsh(rgbToLab(b));
    // Two distinct saturated ends: pass through white (of at least M = 88) half way.
    if (m1[1] > 0.05 && m2[1] > 0.05 && std::abs(signedAngleDiff(m1[2], m2[2])) > 0.33 * kPi) {
        const double mid = std::max({m1[0], m2[0], 88.0});
        if (t < 0.5) {
            m2 = {mid, 0, 0};
            t = 2 * t;
        } else {
            m1 = {mid, 0, 0};
            t = 2 * t - 1;
        }
    }
    if (m1[1] < 0.05 && m2[1] > 0.05)
        m1[2] = adjustedHue(m2, m1[0]);
    else if (m2[1] < 0.05 && m1[1] > 0.05)
        m2[2] = adjustedHue(m1, m2[0]);
    const std::array<double, 3> m{(1 - t) * m1[0] + t * m2[0], (1 - t) * m1[1] + t * m2[1],
                                  m1[2] + t * signedAngleDiff(m2[2], m1[2])};
    return labToRgb(mshToLab(m));
}

Rgb interpolateHsv(const Rgb& a, const Rgb& b, double t, bool wrap) {
    auto h1 = rgbToHsv(a), h2 = rgbToHsv(b);
    if (wrap && std::abs(h1[0] - h2[0]) > 0.5) (h1[0] > h2[0] ? h1[0] : h2[0]) -= 1.0;
    std::array<double, 3> h{(1 - t) * h1[0] + t * h2[0], (1 - t) * h1[1] + t * h2[1], (1 - t) * h1[2] + t * h2[2]};
    if (h[0] < 0) h[0] += 1.0;
    return hsvToRgb(h);
}

} // namespace

std::optional<Space> parseSpace(const std::string& name) {
    std::string s;
    for (char c : name) s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (s == "rgb") return Space::RGB;
    if (s == "hsv") return Space::HSV;
    if (s == "lab" || s == "cielab") return Space::Lab;
    if (s == "diverging") return Space::Diverging;
    if (s == "step") return Space::Step;
    return std::nullopt;
}

const char* spaceName(Space space) {
    switch (space) {
        case Space::RGB: return "RGB";
        case Space::HSV: return "HSV";
        case Space::Lab: return "Lab";
        case Space::Diverging: return "Diverging";
        case Space::Step: return "Step";
    }
    return "?";
}

std::array<double, 3> rgbToLab(const Rgb& rgb) {
    const auto xyz = rgbToXyz(rgb);
    const double fx = labF(xyz[0] / kWhite[0]), fy = labF(xyz[1] / kWhite[1]), fz = labF(xyz[2] / kWhite[2]);
    return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

Rgb labToRgb(const std::array<double, 3>& lab) {
    const double fy = (lab[0] + 16) / 116, fx = lab[1] / 500 + fy, fz = fy - lab[2] / 200;
    return xyzToRgb({kWhite[0] * labFInverse(fx), kWhite[1] * labFInverse(fy), kWhite[2] * labFInverse(fz)});
}

std::array<double, 3> rgbToHsv(const Rgb& c) {
    const double top = std::max({c[0], c[1], c[2]}), bottom = std::min({c[0], c[1], c[2]});
    const double v = top, s = top > 0 ? (top - bottom) / top : 0.0;
    if (!(s > 0)) return {0, s, v};
    const double span = top - bottom;
    double h;
    if (c[0] == top)
        h = (c[1] - c[2]) / (6 * span);
    else if (c[1] == top)
        h = 1.0 / 3 + (c[2] - c[0]) / (6 * span);
    else
        h = 2.0 / 3 + (c[0] - c[1]) / (6 * span);
    if (h < 0) h += 1.0;
    return {h, s, v};
}

Rgb hsvToRgb(const std::array<double, 3>& hsv) {
    const double h = hsv[0], s = hsv[1], v = hsv[2];
    // The fully saturated colour of hue h, one sextant at a time (a sextant's upper end belongs to it).
    Rgb c;
    if (h > 1.0 / 6 && h <= 1.0 / 3)
        c = {(1.0 / 3 - h) * 6, 1, 0};
    else if (h > 1.0 / 3 && h <= 0.5)
        c = {0, 1, (h - 1.0 / 3) * 6};
    else if (h > 0.5 && h <= 2.0 / 3)
        c = {0, (2.0 / 3 - h) * 6, 1};
    else if (h > 2.0 / 3 && h <= 5.0 / 6)
        c = {(h - 2.0 / 3) * 6, 0, 1};
    else if (h > 5.0 / 6 && h <= 1.0)
        c = {1, 0, (1 - h) * 6};
    else
        c = {1, h * 6, 0};
    for (double& k : c) k = (s * k + (1 - s)) * v;
    return c;
}

Rgb interpolate(Space space, const Rgb& a, const Rgb& b, double t, bool hsvWrap) {
    switch (space) {
        case Space::RGB: return {(1 - t) * a[0] + t * b[0], (1 - t) * a[1] + t * b[1], (1 - t) * a[2] + t * b[2]};
        case Space::Step: return b;
        case Space::HSV: return interpolateHsv(a, b, t, hsvWrap);
        case Space::Lab: {
            const auto l1 = rgbToLab(a), l2 = rgbToLab(b);
            return labToRgb({(1 - t) * l1[0] + t * l2[0], (1 - t) * l1[1] + t * l2[1], (1 - t) * l1[2] + t * l2[2]});
        }
        case Space::Diverging: return interpolateDiverging(a, b, t);
    }
    return a;
}

} // namespace ugvr::colorspace
