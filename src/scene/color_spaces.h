#pragma once
// Colour interpolation in the colour spaces of ParaView's presets, as vtkColorTransferFunction computes it
// between two nodes (midpoint 0.5, sharpness 0, which is what presets hold): the same conversions (vtkMath's
// sRGB <-> XYZ <-> CIELAB with its constants and gamut clipping, Moreland's Msh for Diverging) so that a
// sampled map agrees with ParaView's.
#include <array>
#include <optional>
#include <string>

namespace ugvr::colorspace {

using Rgb = std::array<double, 3>;

enum class Space { RGB, HSV, Lab, Diverging, Step };

// The preset's ColorSpace string (case-insensitive: "RGB", "HSV", "Lab" or "CIELAB", "Diverging", "Step");
// nothing for any other.
std::optional<Space> parseSpace(const std::string& name);
const char* spaceName(Space space);

// The colour at fraction t in [0, 1] of the way from a to b. Step gives b (a node's colour holds on the
// interval that ends at it, as in VTK). hsvWrap: HSV hues take the short way round (ParaView's HSVWrap).
Rgb interpolate(Space space, const Rgb& a, const Rgb& b, double t, bool hsvWrap);

// The conversions themselves (exposed for tests).
std::array<double, 3> rgbToLab(const Rgb& rgb);
Rgb labToRgb(const std::array<double, 3>& lab);
std::array<double, 3> rgbToHsv(const Rgb& rgb);
Rgb hsvToRgb(const std::array<double, 3>& hsv);

} // namespace ugvr::colorspace
