// Warnings that explain an empty or flat picture (include/ugvr/scene_checks.h).
#include "ugvr/scene_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ugvr/surface.h"
#include "ugvr/transfer_function.h"

namespace ugvr {
namespace {

std::string percent(double share) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f %%", 100 * share);
    return buf;
}
std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

double extinction(const TransferFunction& tf, double s) {
    std::array<double, 3> rgb{};
    double tau = 0;
    tf.evaluate(tf.pieceOf(s), s, rgb, tau);
    return tau;
}

} // namespace

std::vector<std::string> checkTransferFunction(const TetMesh& mesh, const TransferFunctionSpec& spec) {
    std::vector<std::string> out;
    if (mesh.scalars.empty()) return out;
    const TransferFunction tf(spec);
    double tfLo = spec.color.front().s, tfHi = spec.color.back().s;
    tfLo = std::min(tfLo, spec.opacity.front().s);
    tfHi = std::max(tfHi, spec.opacity.back().s);
    std::size_t zero = 0, inside = 0;
    for (double s : mesh.scalars) {
        zero += extinction(tf, s) == 0;
        inside += s >= tfLo && s <= tfHi;
    }
    const double n = static_cast<double>(mesh.scalars.size());
    const std::string field = "field '" + mesh.fieldName + "'";
    if (zero > SceneCheckLimits::kZeroOpacityShare * n)
        out.push_back("the transfer function's opacity is zero over " + percent(zero / n) + " of " + field +
                      "'s values, so the image will be nearly empty: raise the opacity points where the values lie "
                      "(`ugvr info` shows the field's histogram), or leave out --scene for an automatic ramp");
    // One point is a constant function on purpose; a range that misses the values is a flat colour by mistake.
    if (tfHi > tfLo && inside < SceneCheckLimits::kInRangeShare * n)
        out.push_back("the transfer function's range " + num(tfLo) + " .. " + num(tfHi) + " holds " + percent(inside / n) +
                      " of " + field + "'s values (" + num(mesh.scalarMin) + " .. " + num(mesh.scalarMax) +
                      "), so the image will be one flat colour: move its points over the field's range, or give --range " +
                      num(mesh.scalarMin) + "," + num(mesh.scalarMax));
    return out;
}

double firstCellOpaqueShare(const TetMesh& mesh, const TransferFunctionSpec& spec) {
    if (mesh.tets.empty()) return 0;
    return firstCellOpaqueShare(extractBoundary(mesh, BoundaryFaces::All), spec);
}

double firstCellOpaqueShare(const SurfaceMesh& boundary, const TransferFunctionSpec& spec) {
    if (boundary.triangles.empty()) return 0;
    const TransferFunction tf(spec);
    // A regular tetrahedron of face area A stands sqrt(8 A / (3 sqrt 3)) high on it.
    const double heightPerSqrtArea = std::sqrt(8.0 / (3.0 * std::sqrt(3.0)));
    double area = 0, opaqueArea = 0;
    for (std::size_t t = 0; t < boundary.triangleCount(); ++t) {
        const auto& v = boundary.triangles[t];
        auto p = [&](int k) { return Vec3{boundary.x[v[k]], boundary.y[v[k]], boundary.z[v[k]]}; };
        const double a = 0.5 * length(cross(p(1) - p(0), p(2) - p(0)));
        const double s = !boundary.triangleScalars.empty() ? boundary.triangleScalars[t]
                         : !boundary.pointScalars.empty()
                             ? (boundary.pointScalars[v[0]] + boundary.pointScalars[v[1]] + boundary.pointScalars[v[2]]) / 3
                             : 0.0;
        const double opacity = 1 - std::exp(-extinction(tf, s) * heightPerSqrtArea * std::sqrt(a));
        area += a;
        if (opacity >= SceneCheckLimits::kOpaque) opaqueArea += a;
    }
    return area > 0 ? opaqueArea / area : 0;
}

std::vector<std::string> checkFirstCellOpacity(const TetMesh& mesh, const TransferFunctionSpec& tf) {
    if (mesh.tets.empty()) return {};
    return checkFirstCellOpacity(extractBoundary(mesh, BoundaryFaces::All), tf);
}

std::vector<std::string> checkFirstCellOpacity(const SurfaceMesh& boundary, const TransferFunctionSpec& tf) {
    const double share = firstCellOpaqueShare(boundary, tf);
    if (share <= SceneCheckLimits::kFirstCellOpaqueShare) return {};
    return {percent(share) + " of the mesh's boundary is opaque within its first cell, so the image will show only the "
            "volume's outer skin: lower the opacity points there or raise transfer_function.unit_distance (now " +
            num(tf.unitDistance) + ")"};
}

double backgroundShare(const Image& image) {
    if (image.pixels.empty()) return 1;
    const auto background = std::count_if(image.pixels.begin(), image.pixels.end(), [](const Rgba& p) { return p.a < 0.5f / 255; });
    return static_cast<double>(background) / static_cast<double>(image.pixels.size());
}

std::vector<std::string> checkImage(const Image& image) {
    const double share = backgroundShare(image);
    if (share <= SceneCheckLimits::kBackgroundShare) return {};
    return {"the image is " + percent(share) + " background: the volume is out of view or transparent; leave out --scene "
            "(or --view iso) for a camera that frames the mesh, or raise the opacity (`ugvr info` shows the field's values)"};
}

} // namespace ugvr
