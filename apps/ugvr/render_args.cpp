#include "render_args.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <unistd.h>

#include "frame_writer.h"
#include "input_checks.h"
#include "output_files.h"
#include "ugvr/error.h"
#include "ugvr/paraview_camera.h"
#include "ugvr/scene_surfaces.h"
#include "ugvr/video.h"

namespace ugvr::cli {

void checkRenderOutputs(const RenderArgs& a) {
    if (a.output.empty()) throw UsageError("missing output file (-o)");
    if (a.output != "-") checkOutputFolder(a.output, "output");
    if (!a.stats.empty()) checkOutputFolder(a.stats, "--stats");
    for (const std::string* out : {&a.output, &a.stats}) {
        if (out->empty() || *out == "-") continue;
        for (const std::string& input : a.in.inputs) checkNotAnInput(*out, input, out == &a.output ? "output" : "--stats");
        if (!a.scene.empty() && a.scene != "-") checkNotAnInput(*out, a.scene, out == &a.output ? "output" : "--stats");
    }
    // After the path checks (a folder or an input named as the output is the more telling message).
    const OutputKind kind = outputKind(a.output);
    if (a.alpha && kind != OutputKind::Png && kind != OutputKind::PngStdout)
        throw UsageError("--alpha needs a .png output (or -): " + a.output + " holds no alpha channel");
    if (kind == OutputKind::PngStdout && ::isatty(1) == 1)
        throw UsageError("-o -: the standard output is a terminal; redirect it to a file or a pipe");
    // The encoder module is loaded now: one that is missing is reported before the mesh is read.
    if (kind == OutputKind::Mp4 || kind == OutputKind::Webm) requireVideoEncoder(a.output);
}

void applySceneOverrides(const RenderArgs& a, Scene& scene) {
    if (!a.field.empty()) scene.field = a.field;
    if (a.width) scene.width = a.width;
    if (a.height) scene.height = a.height;
    applyCameraPathOverrides(a, scene);
    if (a.frames) scene.orbit.frames = a.frames;
    applyAnnotationOptions(a.annotation, scene);
    if (!a.camera.empty()) scene.camera = loadParaViewCamera(a.camera);
    validateScene(scene, sceneName(a.scene));
    checkOneFrameForStdout(a, scene);
    if (scene.field.empty()) throw UsageError("no field to render: give --field NAME or the scene's \"field\"");
}

void checkOneFrameForStdout(const RenderArgs& a, const Scene& scene) {
    if (a.output == "-" && scene.orbit.frames > 1)
        throw UsageError("-o - writes one PNG, but " + std::to_string(scene.orbit.frames) +
                         " frames were asked for: write them to name.png (name-0000.png, ...) or a video (.mp4, .webm)");
}

std::string sceneName(const std::string& scene) { return scene == "-" ? "standard input" : scene; }

void checkSceneInput(const std::string& scene) {
    if (!scene.empty() && scene != "-") checkInputFile(scene, "a scene file (JSON)");
}

Scene loadSceneArgument(const std::string& scene) {
    if (scene != "-") return loadScene(scene);
    return loadScene(std::cin, sceneName(scene));
}

void applyCameraPathOverrides(const RenderArgs& a, Scene& scene) {
    if (a.orbit == 0) return;
    if (!scene.cameraPath.empty()) throw UsageError("--orbit: the scene has a camera_path; give one or the other");
    scene.orbit.fullTurn = true;
    scene.orbit.frames = a.orbit;
}

OutputSettings outputSettings(const RenderArgs& a, const Scene& scene) {
    OutputSettings out;
    out.path = a.output;
    out.kind = outputKind(a.output);
    out.frames = scene.orbit.frames;
    out.quality = a.quality;
    out.fps = a.fps;
    out.crf = a.crf;
    return out;
}

void applySurfaceOverrides(const std::string& surfaces, const std::string& surfaceColor, bool edges, SurfacesSpec& spec) {
    if (!surfaces.empty()) {
        // A file on the command line is taken from the working folder, as every other path there.
        spec.source = parseSurfaceSource(surfaces, "", spec.file);
        if (spec.source == SurfacesSpec::Source::File && !std::filesystem::exists(spec.file))
            throw UsageError("--surfaces " + surfaces + ": no such file (expected walls, boundary, none or a surface file)");
    }
    if (edges) {
        if (spec.source == SurfacesSpec::Source::None && surfaces.empty()) spec.source = SurfacesSpec::Source::Walls;
        spec.edges = true;
    }
    if (surfaceColor.empty()) return;
    if (spec.source == SurfacesSpec::Source::None && surfaces.empty()) spec.source = SurfacesSpec::Source::Walls;
    if (surfaceColor == "field") {
        spec.colorByField = true;
        return;
    }
    std::array<double, 3> rgb{};
    char extra = 0;
    if (std::sscanf(surfaceColor.c_str(), "%lf,%lf,%lf%c", &rgb[0], &rgb[1], &rgb[2], &extra) != 3 ||
        !std::all_of(rgb.begin(), rgb.end(), [](double c) { return c >= 0 && c <= 1; }))
        throw UsageError("--surface-color " + surfaceColor + ": expected R,G,B with each in [0, 1], or field");
    spec.color = rgb;
    spec.colorByField = false;
}

std::unique_ptr<SurfaceMesh> loadSurfaces(const SurfacesSpec& spec, const TetMesh& mesh, bool quiet, const SurfaceMesh* boundary) {
    using Source = SurfacesSpec::Source;
    if (spec.source == Source::None) return nullptr;
    const auto t0 = Clock::now();
    auto surface = std::make_unique<SurfaceMesh>(sceneSurfaces(spec, mesh, boundary));
    if (surface->triangleCount() == 0)
        std::fprintf(stderr, "ugvr: warning: surfaces %s: no faces found; nothing is drawn\n", surface->origin.c_str());
    else if (!quiet)
        std::fprintf(stderr, "ugvr: surfaces %s: %zu triangles (%.0f ms)\n", surface->origin.c_str(), surface->triangleCount(),
                     msSince(t0));
    return surface;
}

void applyPipelineFlags(const RenderArgs& a, RenderOptions& opt) {
    opt.pipeline.bufferSize = a.bufferSize;
    opt.pipeline.mergerQueueSize = a.mergerQueueSize;
    opt.pipeline.poolMB = a.poolMB;
    opt.pipeline.usePool = !a.noPool;
    opt.earlyTermination = !a.noEarlyTermination;
    opt.queueOrder = a.queueOrder == "alternate" ? QueueOrder::Alternate : QueueOrder::View;
    opt.cellOrder = parseCellOrder(a.cellOrder);
    opt.pipeline.tileSize = a.tileSize;
}

} // namespace ugvr::cli
