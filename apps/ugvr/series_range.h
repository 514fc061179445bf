#pragma once
// What a time series settles before its frames: their count (one per step), and the range its transfer
// function is fixed over: the union of its steps' field ranges, read one step
// at a time before any frame is rendered (so at most one step is in memory, and a step that cannot be read
// stops the run before anything is written); a step on the mesh of the one before only replaces its field.
#include <optional>
#include <string>

#include "commands.h"
#include "scene_setup.h"
#include "ugvr/scene.h"
#include "ugvr/time_series.h"

namespace ugvr::cli {

// One frame per step: sets the scene's frame count to the step count; --frames, --orbit or a scene's
// orbit.frames asking for another count is a UsageError (as a second frame for standard output is).
void setSeriesFrameCount(const RenderArgs& a, Scene& scene, std::size_t steps);

// Whether the frames need the union at all: not with --range MIN,MAX or --range per-step, not for a scene whose
// transfer function is explicit (no colormap key, or one with its own range, and no --colormap), not for one step.
bool needsSeriesRange(const RenderArgs& a, const Scene& scene, const TimeSeries& series);

// The union of the ranges of `field` (component `component`; an empty field: the automatic scene's choice on
// the first step) over every step, as buildTetMesh computes each (over the values the cells use).
FieldRange seriesFieldRange(const RenderArgs& a, const TimeSeries& series, std::string field, int component);

} // namespace ugvr::cli
