#pragma once
// What `ugvr render` makes of its arguments before it reads the mesh, shared by the single-process command
// (render_command.cpp) and the one under mpirun (mpi_render.cpp), so that both check and mean the same.
#include <memory>

#include "commands.h"
#include "frame_writer.h"
#include "ugvr/surface.h"
#include "ugvr/renderer.h"
#include "ugvr/scene.h"

namespace ugvr::cli {

// -o is given and names a known kind of output (frame_writer.h; -o - only with one frame, checked by
// applySceneOverrides), the folders of -o and --stats exist and are writable, and neither names an input file.
void checkRenderOutputs(const RenderArgs& a);
// --field, --width, --height, --orbit, --frames, --camera and the annotation options (--legend, --title, ...) over
// the scene's own, then the scene checked (it must name a field, and `-o -` takes one frame).
void applySceneOverrides(const RenderArgs& a, Scene& scene);
// --scene FILE or --scene - (the standard input): its name in messages, the check before any work, the scene.
std::string sceneName(const std::string& scene);
void checkSceneInput(const std::string& scene);
Scene loadSceneArgument(const std::string& scene);
// --orbit N: a full turn in N frames (not with a camera_path).
void applyCameraPathOverrides(const RenderArgs& a, Scene& scene);
// `-o -` writes one PNG: a scene of several frames is a UsageError.
void checkOneFrameForStdout(const RenderArgs& a, const Scene& scene);
// Where and how the frames are written (-o, --quality, --fps, --crf), for makeFrameSink.
OutputSettings outputSettings(const RenderArgs& a, const Scene& scene);
// --surfaces SOURCE, --surface-color R,G,B|field and --surface-edges over the scene's "surfaces".
void applySurfaceOverrides(const std::string& surfaces, const std::string& surfaceColor, bool edges, SurfacesSpec& spec);
// The surfaces the scene asks for, from the mesh (walls, boundary) or a file; nullptr for none. Prints the count.
std::unique_ptr<SurfaceMesh> loadSurfaces(const SurfacesSpec& spec, const TetMesh& mesh, bool quiet,
                                          const SurfaceMesh* boundary = nullptr);
// The pipeline's knobs from their flags: buffer and queue sizes, the pool, early termination, queue and cell
// order, tile size (not the thread counts or the parallelism, which each command chooses its own way).
void applyPipelineFlags(const RenderArgs& a, RenderOptions& opt);

} // namespace ugvr::cli
