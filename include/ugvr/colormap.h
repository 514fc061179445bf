#pragma once
// Colour maps as ParaView holds them: its presets (JSON files of RGBPoints, Points, ColorSpace, NanColor) and
// the built-in maps ugvr ships (ParaView's values, compiled into the library). A map is kept on its own scale
// and moved onto the data range when it is applied, as ParaView's "apply preset" does.
// docs/scene-format.md, "colormap", describes the names, the colour spaces and the opacity curves.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "ugvr/scene.h"

namespace ugvr {

// A colour map, and optionally an opacity curve, on its own scale, as ParaView presets hold them.
struct Colormap {
    std::string name;
    // Sorted by s on the map's own scale; piecewise-linear in RGB, sampled finely enough that it equals the
    // map's own interpolation (its ColorSpace) within 1/255. Equal s on consecutive points: a jump.
    std::vector<ColorPoint> color;
    std::vector<OpacityPoint> opacity;  // empty when the map has none; likewise piecewise linear
    std::optional<std::array<double, 3>> nanColor;
};

// "viridis", "Cool to Warm", "viridis_r" (reversed), "FILE.json" (its first preset), "FILE.json:NAME"
// (relative FILE from `baseFolder`). Names are case-insensitive and ignore spaces, '-', '_' and a
// " (matplotlib)" suffix, so ParaView's long names ("Viridis (matplotlib)") work too. An unknown name is an
// InputError listing the built-in names (or the file's presets).
Colormap findColormap(const std::string& spec, const std::string& baseFolder = ".");

// The built-in maps' names as ParaView spells them ("Viridis", "Cool to Warm", ...).
std::vector<std::string> builtinColormapNames();

// The maps of a ParaView preset file (JSON text; `name` is used in messages), each sampled into
// piecewise-linear RGB. Presets without RGBPoints (ParaView's categorical "IndexedColors") are skipped.
std::vector<Colormap> readParaViewPresets(const std::string& jsonText, const std::string& name);
std::vector<Colormap> loadParaViewPresets(const std::string& path);

// The map moved from its own range onto [lo, hi] (ParaView's "apply preset" rescaling); lo < hi.
std::vector<ColorPoint> rescaleColors(const Colormap& map, double lo, double hi);
std::vector<OpacityPoint> rescaleOpacity(const Colormap& map, double lo, double hi);

// When scene.colormap is set: transferFunction.color becomes the map moved onto the colormap's range, else
// onto [fieldMin, fieldMax] (a constant field: a range just above its value, as ParaView widens it), and the
// map's opacity is taken too when the map has one and the scene gives none. Throws InputError when the map
// cannot be found or the scene is left without opacity.
void resolveColormap(Scene& scene, double fieldMin, double fieldMax);

// The colours of the built-in map or preset `name` (empty: ParaView's default, "Cool to Warm") over [lo, hi],
// as `ugvr render --colormap` and the automatic scene take them; a constant field (lo == hi) takes the map's middle.
std::vector<ColorPoint> colormapColors(const std::string& name, double lo, double hi);

// The map mirrored on its own range (the "_r" suffix): colour and opacity.
Colormap reversed(const Colormap& map);

} // namespace ugvr
