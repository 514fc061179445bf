// Camera paths: orbits with azimuth and elevation (after vtkCamera's Azimuth and Elevation) and keyframed
// paths through a Catmull-Rom spline.
#include "ugvr/camera_path.h"

#include <algorithm>
#include <cmath>

#include "ugvr/error.h"

namespace ugvr {

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

// Rodrigues' rotation of v about the unit axis k by `angle` radians (right-handed).
Vec3 rotate(const Vec3& v, const Vec3& k, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return c * v + s * cross(k, v) + (dot(k, v) * (1 - c)) * k;
}

// A cubic Hermite segment from p0 (tangent m0) at t = 0 to p1 (tangent m1) at t = 1; tangents per unit t.
template <class T>
T hermite(const T& p0, const T& m0, const T& p1, const T& m1, double t) {
    const double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * p1 + (t3 - t2) * m1;
}

// Catmull-Rom tangent at key i per frame, of the quantity `get` picks.
template <class Get>
Vec3 tangent(const std::vector<CameraKey>& keys, std::size_t i, Get get) {
    const std::size_t lo = i == 0 ? 0 : i - 1, hi = std::min(i + 1, keys.size() - 1);
    return (1.0 / (keys[hi].frame - keys[lo].frame)) * (get(keys[hi].camera) - get(keys[lo].camera));
}

} // namespace

CameraSpec orbitFrameCamera(const CameraSpec& camera, const OrbitSpec& orbit, int frame) {
    CameraSpec out = camera;
    const double azimuth = (orbit.fullTurn ? 360.0 / orbit.frames : orbit.azimuthDeg) * frame * kDegree;
    const double elevation = orbit.elevationDeg * frame * kDegree;
    Vec3 v = camera.position - camera.focalPoint;
    if (azimuth != 0) v = rotate(v, normalize(camera.viewUp), azimuth);
    if (elevation != 0) {
        // The image's horizontal axis of the turned camera, as makeView computes it: right = view_up x n.
        const Vec3 right = normalize(cross(camera.viewUp, normalize(v)));
        v = rotate(v, -right, elevation);
    }
    out.position = camera.focalPoint + v;
    return out;
}

CameraSpec cameraOnPath(const std::vector<CameraKey>& keys, double frame) {
    if (keys.empty()) throw InputError("camera_path: no keys");
    if (frame <= keys.front().frame) return keys.front().camera;
    if (frame >= keys.back().frame) return keys.back().camera;
    const std::size_t i =
        static_cast<std::size_t>(std::upper_bound(keys.begin(), keys.end(), frame,
                                                  [](double f, const CameraKey& k) { return f < k.frame; }) -
                                 keys.begin()) - 1;
    const CameraKey &a = keys[i], &b = keys[i + 1];
    const double span = b.frame - a.frame, t = (frame - a.frame) / span;
    if (t == 0) return a.camera;
    CameraSpec out = a.camera;
    auto spline = [&](auto get) {
        return hermite(get(a.camera), span * tangent(keys, i, get), get(b.camera), span * tangent(keys, i + 1, get), t);
    };
    out.position = spline([](const CameraSpec& c) { return c.position; });
    out.focalPoint = spline([](const CameraSpec& c) { return c.focalPoint; });
    out.viewUp = spline([](const CameraSpec& c) { return c.viewUp; });
    out.viewAngleDeg = (1 - t) * a.camera.viewAngleDeg + t * b.camera.viewAngleDeg;
    out.parallelScale = (1 - t) * a.camera.parallelScale + t * b.camera.parallelScale;
    return out;
}

CameraSpec frameCamera(const Scene& scene, int frame) {
    if (!scene.cameraPath.empty()) return cameraOnPath(scene.cameraPath, frame);
    return orbitFrameCamera(scene.camera, scene.orbit, frame);
}

void validateFrameCameras(const Scene& scene, const std::string& name) {
    if (scene.cameraPath.empty() && scene.orbit.azimuthDeg == 0 && scene.orbit.elevationDeg == 0 && !scene.orbit.fullTurn)
        return;  // every frame is the scene's own camera, checked by validateScene
    const std::string key = scene.cameraPath.empty() ? "orbit" : "camera_path";
    for (int k = 0; k < scene.orbit.frames; ++k) {
        const CameraSpec c = frameCamera(scene, k);
        const Vec3 view = c.focalPoint - c.position;
        const double dist = length(view);
        const double scale = std::max({1.0, length(c.position), length(c.focalPoint)});
        auto fail = [&](const std::string& what) {
            throw InputError(name + ": key " + key + ": frame " + std::to_string(k) + ": " + what);
        };
        if (!(dist > 1e-12 * scale)) fail("the eye comes to the focal point");
        const double upLen = length(c.viewUp);
        if (!(upLen > 0) || !(length(cross((1.0 / dist) * view, (1.0 / upLen) * c.viewUp)) > 1e-9))
            fail("view_up is parallel to the view direction (an elevation of +-90 degrees looks along view_up)");
    }
}

} // namespace ugvr
