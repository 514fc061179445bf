#pragma once
// `ugvr render --time all`: one frame per step of a time series (a .pvd, several files, a pattern), frame k
// showing step k through the camera of frame k (the scene's orbit or camera path). The scene (field, camera,
// annotations) is settled on the first step; the transfer function is fixed over the union of the steps' ranges
// unless --range per-step. Step k + 1 is read on a thread while step k renders: on the points and cells of step
// k, only its field is taken (and replaced in the kept mesh, blocks and renderer between the frames); on others,
// it is meshed and partitioned there. At most two steps are in memory.
#include "commands.h"
#include "ugvr/annotate.h"
#include "ugvr/renderer.h"
#include "ugvr/scene.h"

namespace ugvr::cli {

// `scene` is sceneBeforeMesh's; `opt` the renderer's options (the same threads for every step's renderer).
// The frame count is the step count: --frames, --orbit or a scene's orbit.frames asking for another count is a
// UsageError.
int renderTimeSeries(const RenderArgs& a, Scene scene, Annotator& annotator, const RenderOptions& opt);

} // namespace ugvr::cli
