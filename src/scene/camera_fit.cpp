// Cameras fitted to a box and vtkCamera's adjustments (include/ugvr/camera_fit.h).
#include "ugvr/camera_fit.h"

#include <algorithm>
#include <cmath>

#include "ugvr/error.h"

namespace ugvr {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kIsoElevationDeg = 30, kIsoAzimuthDeg = 45;

// Rodrigues' rotation of v about the unit axis k by `radians` (right-handed).
Vec3 rotate(Vec3 v, Vec3 k, double radians) {
    const double c = std::cos(radians), s = std::sin(radians);
    return c * v + s * cross(k, v) + (dot(k, v) * (1 - c)) * k;
}

// From the focal point towards the eye, unit length.
Vec3 eyeDirection(AxisView view) {
    switch (view) {
        case AxisView::PlusX: return {1, 0, 0};
        case AxisView::MinusX: return {-1, 0, 0};
        case AxisView::PlusY: return {0, 1, 0};
        case AxisView::MinusY: return {0, -1, 0};
        case AxisView::PlusZ: return {0, 0, 1};
        case AxisView::MinusZ: return {0, 0, -1};
        case AxisView::Iso: break;
    }
    const double e = kIsoElevationDeg * kPi / 180, a = kIsoAzimuthDeg * kPi / 180;
    return {-std::cos(e) * std::sin(a), -std::cos(e) * std::cos(a), std::sin(e)};
}

} // namespace

AxisView parseAxisView(const std::string& text, const std::string& what) {
    static const std::pair<const char*, AxisView> kNames[] = {
        {"+x", AxisView::PlusX}, {"-x", AxisView::MinusX}, {"+y", AxisView::PlusY}, {"-y", AxisView::MinusY},
        {"+z", AxisView::PlusZ}, {"-z", AxisView::MinusZ}, {"iso", AxisView::Iso}};
    for (const auto& [name, view] : kNames)
        if (text == name) return view;
    throw UsageError(what + " " + text + ": expected +x, -x, +y, -y, +z, -z or iso");
}

CameraSpec fitCamera(const Bounds& box, AxisView view, int width, int height, double viewAngleDeg) {
    const Vec3 lo{box.lo[0], box.lo[1], box.lo[2]}, hi{box.hi[0], box.hi[1], box.hi[2]};
    const Vec3 center = 0.5 * (lo + hi);
    // A flat or empty box still needs a sphere to fit: at least a millionth of the largest coordinate, or 1.
    const double scale = std::max({std::abs(lo.x), std::abs(lo.y), std::abs(lo.z), std::abs(hi.x), std::abs(hi.y), std::abs(hi.z)});
    const double radius = std::max(0.5 * length(hi - lo), scale > 0 ? 1e-6 * scale : 1.0);
    const double halfV = 0.5 * viewAngleDeg * kPi / 180;
    const double halfH = std::atan(std::tan(halfV) * width / std::max(height, 1));
    const double distance = radius / std::sin(std::min(halfV, halfH));
    const Vec3 d = eyeDirection(view);
    CameraSpec c;
    c.focalPoint = center;
    c.position = center + distance * d;
    c.viewUp = std::abs(d.z) > 0.999 ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
    c.viewAngleDeg = viewAngleDeg;
    c.parallelScale = radius;
    return c;
}

void zoomCamera(CameraSpec& camera, double factor) {
    if (!(factor > 0) || !std::isfinite(factor)) throw UsageError("zoom factor must be a finite number > 0");
    if (factor == 1) return;
    if (camera.parallel) camera.parallelScale /= factor;
    else camera.viewAngleDeg = std::clamp(camera.viewAngleDeg / factor, 1e-6, 179.0);
}

void azimuthCamera(CameraSpec& camera, double degrees) {
    if (degrees == 0) return;
    camera.position = camera.focalPoint + rotate(camera.position - camera.focalPoint, normalize(camera.viewUp), degrees * kPi / 180);
}

void elevationCamera(CameraSpec& camera, double degrees) {
    if (degrees == 0) return;
    const Vec3 forward = normalize(camera.focalPoint - camera.position);
    const Vec3 right = normalize(cross(forward, camera.viewUp));
    const double radians = degrees * kPi / 180;
    const Vec3 up = rotate(normalize(camera.viewUp), -1.0 * right, radians);
    camera.position = camera.focalPoint + rotate(camera.position - camera.focalPoint, -1.0 * right, radians);
    const Vec3 newForward = normalize(camera.focalPoint - camera.position);
    camera.viewUp = normalize(cross(cross(newForward, up), newForward));
}

} // namespace ugvr
