// --nan-color: the colour of NaN cells, from the command line or a colour map's NanColor.
#include "nan_color_option.h"

#include "ugvr/colormap.h"
#include "ugvr/error.h"
#include "ugvr/nan_color.h"

namespace ugvr::cli {

void applyNanColorOption(const RenderArgs& a, Scene& scene, bool automatic) {
    if (!a.look.nanColor.empty()) scene.nanColor = parseNanColor(a.look.nanColor, "--nan-color");
    if (!scene.nanColor || !scene.nanColor->fromColormap) return;
    if (a.look.colormap.empty() && !automatic) return;  // the scene's colormap gives it (resolveColormap)
    const Colormap map = findColormap(a.look.colormap.empty() ? "Cool to Warm" : a.look.colormap);
    if (!map.nanColor)
        throw UsageError("--nan-color preset: colour map \"" + map.name + "\" has no NanColor: give the colour as R,G,B");
    scene.nanColor->rgb = *map.nanColor;
    scene.nanColor->fromColormap = false;
}

} // namespace ugvr::cli
