#include "ugvr/view.h"

#include <cmath>

namespace ugvr {

View makeView(const CameraSpec& camera, int width, int height) {
    View v;
    v.width = width;
    v.height = height;
    v.parallel = camera.parallel;
    v.eye = camera.position;
    const Vec3 n = normalize(camera.position - camera.focalPoint);
    v.right = normalize(cross(camera.viewUp, n));
    v.up = cross(n, v.right);
    v.forward = -n;
    const double aspect = static_cast<double>(width) / height;
    if (camera.parallel) {
        v.tanY = camera.parallelScale;
        v.tanX = camera.parallelScale * aspect;
    } else {
        v.tanY = std::tan(camera.viewAngleDeg * (3.14159265358979323846 / 360.0));
        v.tanX = v.tanY * aspect;
    }
    v.columnX.resize(width);
    v.rowY.resize(height);
    for (int i = 0; i < width; ++i) v.columnX[i] = (2.0 * (i + 0.5) / width - 1.0) * v.tanX;
    for (int j = 0; j < height; ++j) v.rowY[j] = (1.0 - 2.0 * (j + 0.5) / height) * v.tanY;
    return v;
}

double View::depthScale(int i, int j) const {
    if (parallel) return 1.0;
    const double X = columnX[i], Y = rowY[j];
    return std::sqrt(X * X + Y * Y + 1.0);
}

void View::pixelRay(int i, int j, Vec3& origin, Vec3& direction) const {
    const double X = columnX[i], Y = rowY[j];
    if (parallel) {
        origin = eye + X * right + Y * up;
        direction = forward;
    } else {
        origin = eye;
        direction = forward + X * right + Y * up;
    }
}

} // namespace ugvr
