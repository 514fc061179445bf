#pragma once
// `ugvr render --stats FILE`: one writer for a single step (render_command.cpp) and a time series
// (series_render.cpp), so that the keys they share are written the same way.
#include <nlohmann/json.hpp>

#include "commands.h"
#include "ugvr/renderer.h"
#include "ugvr/scene.h"

namespace ugvr::cli {

// Writes a.stats atomically: the keys of every render (input, scene, field, image size, renderer, kernels,
// processor features, threads), `details` (the run's own keys: a mesh's counts and times, or a series' steps),
// `frames` (renderOneFrame's entries) and their median time.
void writeRenderStats(const RenderArgs& a, const Scene& scene, const RenderOptions& opt, nlohmann::json details,
                      nlohmann::json frames, double frameMsMedian);

} // namespace ugvr::cli
