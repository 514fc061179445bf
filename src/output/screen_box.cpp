// Projection of a bounding box to pixels (screen_box.h), with the pixel conventions of makeView: pixel
// column i's centre at x_ndc = 2 (i + 0.5) / W - 1, row j's at y_ndc = 1 - 2 (j + 0.5) / H.
#include "output/screen_box.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ugvr {

draw::Rect projectedBox(const Bounds& box, const View& view) {
    const draw::Rect whole{0, 0, view.width, view.height};
    double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
    for (int corner = 0; corner < 8; ++corner) {
        const Vec3 p{(corner & 1 ? box.hi : box.lo)[0], (corner & 2 ? box.hi : box.lo)[1], (corner & 4 ? box.hi : box.lo)[2]};
        const Vec3 c = view.toCamera(p);
        double xn = c.x / view.tanX, yn = c.y / view.tanY;
        if (!view.parallel) {
            if (!(c.z > 0)) return whole;
            xn /= c.z;
            yn /= c.z;
        }
        const double col = (xn + 1) / 2 * view.width, row = (1 - yn) / 2 * view.height;
        x0 = std::min(x0, col), x1 = std::max(x1, col), y0 = std::min(y0, row), y1 = std::max(y1, row);
    }
    // Far beyond the image the exact numbers do not matter; keep them within int.
    auto clampInt = [](double v) { return static_cast<int>(std::clamp(v, -1e9, 1e9)); };
    return {clampInt(std::floor(x0)), clampInt(std::floor(y0)), clampInt(std::ceil(x1)), clampInt(std::ceil(y1))};
}

} // namespace ugvr
