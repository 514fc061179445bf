// The automatic scene (include/ugvr/auto_scene.h, docs/scene-format.md "The automatic scene").
#include "ugvr/auto_scene.h"

#include <algorithm>
#include <cmath>

#include "ugvr/camera_fit.h"
#include "ugvr/error.h"
#include "ugvr/field_stats.h"

namespace ugvr {
namespace {

double roundSignificant(double v, int digits) {
    if (!(v > 0) || !std::isfinite(v)) return v;
    const double scale = std::pow(10.0, digits - 1 - static_cast<int>(std::floor(std::log10(v))));
    return std::round(v * scale) / scale;
}

struct Sphere {
    Vec3 center;
    double radius = 1;
};
Sphere boundingSphere(const Bounds& b) {
    const Vec3 lo{b.lo[0], b.lo[1], b.lo[2]}, hi{b.hi[0], b.hi[1], b.hi[2]};
    return {0.5 * (lo + hi), std::max(0.5 * length(hi - lo), 1e-300)};
}

// The field's values inside the sphere and the volume each stands for (all of them when none lies inside).
void valuesInside(const TetMesh& mesh, const Sphere& sphere, std::vector<double>& values, std::vector<double>& weights) {
    const std::vector<double> w = fieldVolumeWeights(mesh);
    const bool perPoint = mesh.association == FieldAssociation::Point;
    const double r2 = sphere.radius * sphere.radius * (1 + 1e-9);  // the box's corners lie on the sphere
    for (std::size_t i = 0; i < mesh.scalars.size(); ++i) {
        Vec3 p;
        if (perPoint) {
            p = {mesh.x[i], mesh.y[i], mesh.z[i]};
        } else {
            const auto& t = mesh.tets[i];
            for (int k = 0; k < 4; ++k) p = p + 0.25 * Vec3{mesh.x[t[k]], mesh.y[t[k]], mesh.z[t[k]]};
        }
        const Vec3 d = p - sphere.center;
        if (dot(d, d) > r2 || !(w[i] > 0)) continue;
        values.push_back(mesh.scalars[i]);
        weights.push_back(w[i]);
    }
    if (!values.empty()) return;
    values = mesh.scalars;
    weights = w;
}

// The plateau's bins [first, last]: the fullest bin and its fuller neighbour added until they hold `share`.
std::pair<int, int> plateauBins(const FieldHistogram& h, double share) {
    int first = h.modeBin(), last = first;
    double held = h.weights[static_cast<std::size_t>(first)];
    while (held < share * h.total && (first > 0 || last < h.bins() - 1)) {
        const double below = first > 0 ? h.weights[static_cast<std::size_t>(first - 1)] : -1;
        const double above = last < h.bins() - 1 ? h.weights[static_cast<std::size_t>(last + 1)] : -1;
        if (above > below) held += h.weights[static_cast<std::size_t>(++last)];
        else held += h.weights[static_cast<std::size_t>(--first)];
    }
    return {first, last};
}

// The ramp of peak 1 at s.
double rampAt(const std::vector<OpacityPoint>& ramp, double s) {
    if (s <= ramp.front().s) return ramp.front().a;
    for (std::size_t k = 1; k < ramp.size(); ++k) {
        if (s > ramp[k].s) continue;
        const double t = (s - ramp[k - 1].s) / (ramp[k].s - ramp[k - 1].s);
        return ramp[k - 1].a + t * (ramp[k].a - ramp[k - 1].a);
    }
    return ramp.back().a;
}

} // namespace

FieldChoice chooseField(const RawGrid& grid) {
    auto has = [](const std::vector<DataArray>& arrays, const std::string& name) {
        return std::any_of(arrays.begin(), arrays.end(), [&](const DataArray& a) { return a.name == name; });
    };
    if (!grid.activePointScalars.empty() && has(grid.pointData, grid.activePointScalars))
        return {grid.activePointScalars, "the file's active point scalars"};
    if (!grid.activeCellScalars.empty() && has(grid.cellData, grid.activeCellScalars))
        return {grid.activeCellScalars, "the file's active cell scalars"};
    if (!grid.pointData.empty()) return {grid.pointData.front().name, "the first point array"};
    if (!grid.cellData.empty()) return {grid.cellData.front().name, "the first cell array"};
    throw InputError(grid.source + ": no point or cell data array to render (the automatic scene needs a field)");
}

Bounds focusBox(const TetMesh& mesh, const SurfaceMesh* walls) {
    if (!walls || walls->triangleCount() == 0) return mesh.bounds;
    Bounds b;
    const std::vector<double>* coord[3] = {&walls->x, &walls->y, &walls->z};
    for (int k = 0; k < 3; ++k) {
        const auto [lo, hi] = std::minmax_element(coord[k]->begin(), coord[k]->end());
        b.lo[k] = *lo;
        b.hi[k] = *hi;
    }
    return b;
}

double autoUnitDistance(const TetMesh& mesh) {
    const Vec3 d{mesh.bounds.hi[0] - mesh.bounds.lo[0], mesh.bounds.hi[1] - mesh.bounds.lo[1], mesh.bounds.hi[2] - mesh.bounds.lo[2]};
    const double cells = std::max<double>(1, static_cast<double>(mesh.tetCount()));
    const double u = roundSignificant(length(d) / std::cbrt(cells), 3);
    return u > 0 ? u : 1;
}

std::vector<OpacityPoint> autoOpacityRamp(const TetMesh& mesh, double lo, double hi, const Bounds& focus, double unitDistance) {
    const Sphere sphere = boundingSphere(focus);
    const double chord = 4.0 / 3.0 * sphere.radius;
    std::vector<double> values, weights;
    valuesInside(mesh, sphere, values, weights);
    if (!(hi > lo)) {
        // A constant field: one opacity that gives the target depth on its own.
        return {{lo, roundSignificant(OpacityRampRule::kTargetOpticalDepth * unitDistance / chord, 3)}};
    }
    const FieldHistogram h = fieldHistogram(values, OpacityRampRule::kBins, lo, hi, weights);
    std::vector<OpacityPoint> ramp;
    if (h.total > 0) {
        const auto [first, last] = plateauBins(h, OpacityRampRule::kPlateauShare);
        const double sLo = lo + first * h.binWidth(), sHi = last + 1 == h.bins() ? hi : lo + (last + 1) * h.binWidth();
        // Each side rises as the square of the distance from the plateau (sampled at its middle: a quarter of the
        // peak halfway), so that values near the dominant one stay faint and the tails stand out.
        if (first > 0) {
            ramp.push_back({lo, 1});
            ramp.push_back({0.5 * (lo + sLo), OpacityRampRule::kHalfwayShare});
        }
        ramp.push_back({sLo, 0});
        ramp.push_back({sHi, 0});
        if (last + 1 < h.bins()) {
            ramp.push_back({0.5 * (sHi + hi), OpacityRampRule::kHalfwayShare});
            ramp.push_back({hi, 1});
        }
    }
    if (ramp.size() < 3) ramp = {{lo, 1}, {hi, 1}};  // no value in range, or the plateau spans it: uniform fog
    double mean = 0, total = 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (!std::isfinite(values[i])) continue;
        mean += weights[i] * rampAt(ramp, values[i]);
        total += weights[i];
    }
    mean = total > 0 ? mean / total : 0;
    if (!(mean > 0)) mean = 1;
    const double peak = roundSignificant(OpacityRampRule::kTargetOpticalDepth * unitDistance / (mean * chord), 3);
    for (OpacityPoint& p : ramp) p.a *= peak;
    return ramp;
}

Scene autoScene(const TetMesh& mesh, const SurfaceMesh* walls, const AutoSceneOptions& options) {
    double lo = options.lo, hi = options.hi;
    if (lo > hi) throw UsageError("range: the minimum is above the maximum");
    if (lo == hi) {
        lo = mesh.scalarMin;
        hi = mesh.scalarMax;
    }
    Scene scene;
    scene.field = mesh.fieldName;
    scene.width = options.width;
    scene.height = options.height;
    scene.background = {0.32, 0.34, 0.43};  // ParaView's default background
    const Bounds focus = focusBox(mesh, walls);
    scene.camera = fitCamera(focus, AxisView::Iso, scene.width, scene.height);
    TransferFunctionSpec& tf = scene.transferFunction;
    tf.unitDistance = autoUnitDistance(mesh);
    tf.color = options.colors;
    if (tf.color.empty()) tf.color = {{lo, {0, 0, 0}}, {hi, {1, 1, 1}}};
    tf.opacity = autoOpacityRamp(mesh, lo, hi, focus, tf.unitDistance);
    if (walls && walls->triangleCount() > 0) {
        scene.surfaces.source = SurfacesSpec::Source::Walls;
        scene.surfaces.colorByField = true;
    }
    return scene;
}

} // namespace ugvr
