#pragma once
// What `ugvr render` does the same for every frame, one step or a time series (render_command.cpp,
// series_render.cpp), and `ugvr serve` for every request: the renderer's options from the thread flags, one frame
// rendered with its --stats entry, and the finished 8-bit frame.
#include <nlohmann/json.hpp>

#include "commands.h"
#include "ugvr/annotate.h"
#include "ugvr/image.h"
#include "ugvr/renderer.h"
#include "ugvr/scene.h"
#include "ugvr/surface.h"
#include "ugvr/tet_mesh.h"
#include "ugvr/transfer_function.h"
#include "ugvr/view.h"

namespace ugvr::cli {

// --threads / --projectors / --mergers, --parallelism, --band-rows and the pipeline's flags; checked against
// the memory a renderer needs (before the mesh is read: a configuration that cannot run fails in a second).
RenderOptions renderOptionsFromArgs(const RenderArgs& a);

// One frame into `image`: with `renderer`, or (nullptr, --reference) the reference ray caster over `mesh`.
// Returns the frame's --stats entry; `ms` is its render time.
nlohmann::json renderOneFrame(const RenderArgs& a, Renderer* renderer, const TetMesh& mesh, const TransferFunction& tf,
                              const SurfaceMesh* surfaces, const SurfacesSpec& spec, const View& view, Image& image, double& ms);

// The frame as written: `image` over the scene's background (RGBA with `alpha`), the scene's annotations drawn.
Image8 finishedFrame(const Image& image, const Scene& scene, const View& view, const Bounds& meshBounds, Annotator& annotator,
                     bool alpha);

} // namespace ugvr::cli
