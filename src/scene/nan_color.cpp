// NaN cells as homogeneous cells of the NaN colour (include/ugvr/nan_color.h has the model).
#include "ugvr/nan_color.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <vector>

#include "ugvr/error.h"

namespace ugvr {

NanColorSpec parseNanColor(const std::string& text, const std::string& what) {
    NanColorSpec spec;
    if (text == "preset") {
        spec.fromColormap = true;
        return spec;
    }
    std::vector<double> v;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        std::size_t used = 0;
        double d = 0;
        try {
            d = std::stod(item, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != item.size() || !std::isfinite(d))
            throw UsageError(what + ": expected R,G,B or R,G,B,A (numbers) or preset, got \"" + text + "\"");
        v.push_back(d);
    }
    if (v.size() != 3 && v.size() != 4)
        throw UsageError(what + ": expected R,G,B or R,G,B,A (3 or 4 numbers) or preset, got \"" + text + "\"");
    for (int k = 0; k < 3; ++k)
        if (v[k] < 0 || v[k] > 1) throw UsageError(what + ": colour components lie in 0..1, got \"" + text + "\"");
    if (v.size() == 4 && v[3] < 0) throw UsageError(what + ": the opacity A must be >= 0, got \"" + text + "\"");
    spec.rgb = {v[0], v[1], v[2]};
    if (v.size() == 4) spec.opacity = v[3];
    return spec;
}

double nanSubstitute(const TransferFunctionSpec& tf, double dataLo, double dataHi) {
    double top = dataHi, bottom = dataLo;
    for (const auto& p : tf.color) top = std::max(top, p.s), bottom = std::min(bottom, p.s);
    for (const auto& p : tf.opacity) top = std::max(top, p.s), bottom = std::min(bottom, p.s);
    // The margin stays far above float rounding (segments carry their scalars in float).
    double w = std::max(top - bottom, 1e-3 * std::abs(top));
    if (!(w > 0)) w = 1;
    const double substitute = top + 2 * w;
    if (!(std::abs(substitute) < static_cast<double>(std::numeric_limits<float>::max())))  // segments hold it in float
        throw InputError("nan_color: the field's values (up to " + std::to_string(top) +
                         ") are too large to set NaN cells apart from them");
    return substitute;
}

namespace {

void replacePointNans(TetMesh& mesh, double substitute, std::vector<std::uint8_t>& nanCell) {
    const std::size_t np = mesh.pointCount();
    std::vector<std::int64_t> copyOf(np, -1);
    for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
        const auto& v = mesh.tets[t];
        for (int k = 0; k < 4; ++k) nanCell[t] |= std::isnan(mesh.scalars[static_cast<std::size_t>(v[k])]);
        if (nanCell[t])
            for (int k = 0; k < 4; ++k) copyOf[static_cast<std::size_t>(v[k])] = 0;
    }
    std::size_t copies = 0;
    for (std::size_t i = 0; i < np; ++i) copies += copyOf[i] == 0;
    if (np + copies > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        throw InputError("nan_color: copying the vertices of the NaN cells would pass 2^31 points");
    std::int64_t next = static_cast<std::int64_t>(np);
    mesh.x.reserve(np + copies);
    mesh.y.reserve(np + copies);
    mesh.z.reserve(np + copies);
    mesh.scalars.reserve(np + copies);
    for (std::size_t i = 0; i < np; ++i) {
        if (copyOf[i] != 0) continue;
        copyOf[i] = next++;
        mesh.x.push_back(mesh.x[i]);
        mesh.y.push_back(mesh.y[i]);
        mesh.z.push_back(mesh.z[i]);
        mesh.scalars.push_back(substitute);
    }
    for (std::size_t t = 0; t < mesh.tetCount(); ++t)
        if (nanCell[t])
            for (auto& v : mesh.tets[t]) v = static_cast<std::int32_t>(copyOf[static_cast<std::size_t>(v)]);
    for (std::size_t i = 0; i < np; ++i)  // no cell uses these any more
        if (std::isnan(mesh.scalars[i])) mesh.scalars[i] = substitute;
}

} // namespace

std::size_t replaceNanValues(TetMesh& mesh, double substitute) {
    std::vector<std::uint8_t> nanCell(mesh.tetCount(), 0);
    if (mesh.association == FieldAssociation::Cell) {
        for (std::size_t t = 0; t < mesh.scalars.size(); ++t)
            if (std::isnan(mesh.scalars[t])) {
                mesh.scalars[t] = substitute;
                nanCell[t] = 1;
            }
    } else {
        replacePointNans(mesh, substitute, nanCell);
    }
    return static_cast<std::size_t>(std::count(nanCell.begin(), nanCell.end(), std::uint8_t{1}));
}

std::size_t applyNanColor(TetMesh& mesh, Scene& scene) {
    if (!scene.nanColor) return 0;
    if (scene.nanColor->fromColormap)
        throw InputError("nan_color \"preset\" takes the colour map's NanColor, but no colour map was given (the scene's "
                         "\"colormap\" or --colormap): give the colour as R,G,B");
    const double substitute = nanSubstitute(scene.transferFunction, mesh.scalarMin, mesh.scalarMax);
    scene.nanSubstitute = substitute;
    return replaceNanValues(mesh, substitute);
}

TransferFunctionSpec renderedTransferFunction(const Scene& scene) {
    TransferFunctionSpec tf = scene.transferFunction;
    if (!scene.nanColor || !scene.nanSubstitute || tf.color.empty() || tf.opacity.empty()) return tf;
    // Constant up to the jump (values above the points keep the last colour, as without NaN cells), then the
    // NaN colour and opacity, constant on to the substitute and beyond.
    double top = tf.color.back().s;
    for (const auto& p : tf.opacity) top = std::max(top, p.s);
    const double jump = 0.5 * (top + *scene.nanSubstitute);
    tf.color.push_back({jump, tf.color.back().rgb});
    tf.color.push_back({jump, scene.nanColor->rgb});
    tf.opacity.push_back({jump, tf.opacity.back().a});
    tf.opacity.push_back({jump, scene.nanColor->opacity});
    return tf;
}

} // namespace ugvr
