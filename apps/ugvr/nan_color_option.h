#pragma once
// --nan-color R,G,B[,A]|preset over the scene's "nan_color" (docs/scene-format.md).
#include "commands.h"
#include "ugvr/scene.h"

namespace ugvr::cli {

// --nan-color over scene.nanColor. "preset" takes the NanColor of --colormap when given, else of the automatic
// scene's map (`automatic`), else it is left for resolveColormap to take from the scene's colormap.
void applyNanColorOption(const RenderArgs& a, Scene& scene, bool automatic);

} // namespace ugvr::cli
