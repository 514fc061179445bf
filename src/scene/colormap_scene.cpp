// A scene's "colormap" applied once the field's range is known: the map's colours (and, when the scene gives
// none, its opacity) moved onto the range, as ParaView's "apply preset" with rescaling does.
#include <algorithm>
#include <cmath>

#include "ugvr/colormap.h"
#include "ugvr/error.h"

namespace ugvr {

void resolveColormap(Scene& scene, double fieldMin, double fieldMax) {
    if (!scene.colormap) return;
    ColormapSpec& spec = *scene.colormap;
    const Colormap map = findColormap(spec.spec, spec.baseFolder);
    double lo = spec.range ? (*spec.range)[0] : fieldMin;
    double hi = spec.range ? (*spec.range)[1] : fieldMax;
    if (!std::isfinite(lo) || !std::isfinite(hi) || hi < lo)
        throw InputError("colour map \"" + map.name + "\": no usable range to apply it over");
    // A constant field: ParaView widens the range upwards, so the value takes the map's lowest colour.
    if (!(hi > lo)) hi = lo + std::max(std::abs(lo), 1.0) * 1e-9;
    scene.transferFunction.color = rescaleColors(map, lo, hi);
    if (scene.nanColor && scene.nanColor->fromColormap) {
        if (!map.nanColor)
            throw InputError("nan_color \"preset\": colour map \"" + map.name + "\" has no NanColor: give the colour as [r, g, b]");
        scene.nanColor->rgb = *map.nanColor;
        scene.nanColor->fromColormap = false;
    }
    if (!map.opacity.empty() && (scene.transferFunction.opacity.empty() || spec.opacityFromMap)) {
        scene.transferFunction.opacity = rescaleOpacity(map, lo, hi);
        spec.opacityFromMap = true;
    }
    if (scene.transferFunction.opacity.empty())
        throw InputError("colour map \"" + map.name + "\" has no opacity curve (Points): give transfer_function.opacity_points");
}

std::vector<ColorPoint> colormapColors(const std::string& name, double lo, double hi) {
    const Colormap map = findColormap(name.empty() ? "Cool to Warm" : name);
    if (hi > lo) return rescaleColors(map, lo, hi);
    const std::vector<ColorPoint> unit = rescaleColors(map, 0, 1);
    return {{lo, unit[unit.size() / 2].rgb}};
}

} // namespace ugvr
