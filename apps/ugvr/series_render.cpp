// See series_render.h.
#include "series_render.h"

#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "frame_writer.h"
#include "input_checks.h"
#include "output_files.h"
#include "progress.h"
#include "render_args.h"
#include "render_frame.h"
#include "render_stats.h"
#include "scene_setup.h"
#include "series_range.h"
#include "ugvr/camera_path.h"
#include "ugvr/error.h"
#include "ugvr/nan_color.h"
#include "ugvr/isa.h"
#include "ugvr/mesh_io.h"
#include "ugvr/partition.h"
#include "ugvr/series_reader.h"
#include "ugvr/surface.h"
#include "ugvr/time_series.h"
#include "ugvr/transfer_function.h"
#include "ugvr/view.h"

namespace ugvr::cli {
namespace {

// A step's geometry: its mesh, boundary, blocks and renderer, kept for the following steps that repeat its points
// and cells (a solver's fixed mesh), which only replace the field in the mesh, the boundary and the blocks.
struct Geometry {
    RawGrid grid;  // its points and cells, the arrays left out: what the next step is compared with
    TetMesh mesh;  // with the field of the step rendered now
    SurfaceMesh boundary;  // the mesh's boundary faces (none without tetrahedra), with the field of the step rendered now
    BoundaryFieldSource boundarySource;
    Partition partition;
    std::unique_ptr<Renderer> renderer;  // made for its first frame

    // The boundary's field from the mesh's, after the mesh's field was replaced.
    void refreshBoundary() { refreshBoundaryField(boundary, boundarySource, mesh); }
};

// One step, read (on the look-ahead thread) and made ready to render on the main thread (prepare).
struct LoadedStep {
    std::unique_ptr<Geometry> geometry;  // a new geometry; nullptr: the previous step's kept, with `field`
    std::optional<MeshField> field;
    Scene scene;  // settled on this step: its transfer function and surfaces are used; the camera is the first step's
    std::unique_ptr<TransferFunction> tf;
    std::unique_ptr<SurfaceMesh> surfaces;
    double loadMs = 0;
};

// What every step is loaded with.
struct StepLoader {
    const RenderArgs& given;  // the arguments as given: the first step settles the scene with them (and prints)
    RenderArgs later;         // the same, with the first step's field and quiet (warnings stay)
    const TimeSeries& series;
    Scene before;  // sceneBeforeMesh's scene
    std::optional<FieldRange> range;
    const TransferFunctionSpec* fixedTf = nullptr;  // the first step's, when the range is fixed
    SeriesReader* reader = nullptr;  // the steps in turn: on the look-ahead thread after step 0, one load at a time

    // The arrays a step on the kept geometry is read for: the field, by its name (none settled: all arrays).
    std::vector<std::string> fieldArrays(const Scene& scene) const {
        const std::string& field = given.scene.empty() ? later.field : scene.field;
        return field.empty() ? std::vector<std::string>{} : std::vector<std::string>{field};
    }

    // Step k; `previous`, the geometry the step before it is rendered on (read only here: it renders meanwhile):
    // kept when step k has the same points and cells, so that only the field is read out of the grid.
    std::unique_ptr<LoadedStep> load(std::size_t k, const Geometry* previous) const {
        const auto t0 = Clock::now();
        auto step = std::make_unique<LoadedStep>();
        step->scene = before;
        SeriesReader::Step read = reader->read(k, previous ? fieldArrays(step->scene) : std::vector<std::string>{});
        RawGrid& grid = read.grid;
        if (previous && (read.geometryAsBefore || sameGeometry(grid, previous->grid))) {
            // Read without its points and cells, the step's arrays go with the kept ones (read, never copied).
            const RawGrid& geometry = read.geometryAsBefore ? previous->grid : grid;
            step->field = meshField(previous->mesh, geometry, grid, meshFieldSelection(later, grid, step->scene));
        } else {
            auto g = std::make_unique<Geometry>();
            const RenderArgs& args = k == 0 ? given : later;
            g->mesh = buildTetMesh(grid, meshFieldSelection(args, grid, step->scene));
            // Matched once for the geometry: each later step on it only refreshes the boundary's field.
            if (!g->mesh.tets.empty()) g->boundary = extractBoundary(g->mesh, BoundaryFaces::All, g->boundarySource);
            if (sceneOverBoundary(args, g->mesh, g->boundary, step->scene, range)) g->refreshBoundary();
            const int levels = given.kdLevels >= 0 ? given.kdLevels : defaultKdLevels(g->mesh.tetCount());
            g->partition = buildPartition(g->mesh, levels, {.replaceableField = true});
            grid.pointData.clear();
            grid.cellData.clear();
            g->grid = std::move(grid);
            step->geometry = std::move(g);
            finish(*step, *step->geometry, k);
        }
        step->loadMs = msSince(t0);
        return step;
    }

    // The main thread, once the step before has rendered: a kept geometry takes the step's field (in the mesh, the
    // blocks and the renderer) and the scene is settled over it.
    void prepare(LoadedStep& step, Geometry& geometry, std::size_t k) const {
        if (!step.field) return;
        const auto t0 = Clock::now();
        replaceField(geometry.mesh, std::move(*step.field));
        step.field.reset();
        geometry.refreshBoundary();
        if (sceneOverBoundary(later, geometry.mesh, geometry.boundary, step.scene, range)) geometry.refreshBoundary();
        geometry.partition.setField(geometry.mesh);
        finish(step, geometry, k);
        if (geometry.renderer) geometry.renderer->setTransferFunction(*step.tf);
        step.loadMs += msSince(t0);
    }

private:
    // The walls and the boundary come from the geometry's boundary, with the step's field.
    void finish(LoadedStep& step, const Geometry& geometry, std::size_t k) const {
        if (fixedTf) step.scene.transferFunction = *fixedTf;
        step.tf = std::make_unique<TransferFunction>(renderedTransferFunction(step.scene));
        const SurfaceMesh* boundary = geometry.mesh.tets.empty() ? nullptr : &geometry.boundary;
        step.surfaces = loadSurfaces(step.scene.surfaces, geometry.mesh, k > 0 || given.quiet, boundary);
    }
};

void printWarnings(const TetMesh& mesh) {
    for (const std::string& w : mesh.report.warnings) std::fprintf(stderr, "ugvr: warning: %s\n", w.c_str());
}

// What the frames loop gives back for --stats and the summary.
struct SeriesFrames {
    nlohmann::json json = nlohmann::json::array();
    std::vector<double> ms;
};

// Renders frame k from step k, loading step k + 1 meanwhile, into `writer`.
void renderSteps(const RenderArgs& a, const StepLoader& loader, std::unique_ptr<LoadedStep> current, const Scene& first,
                 Annotator& annotator, const RenderOptions& opt, FrameWriter& writer, Progress& progress, SeriesFrames& out) {
    const TimeSeries& series = loader.series;
    const std::size_t steps = series.steps.size();
    const int frames = first.orbit.frames;
    std::unique_ptr<Geometry> geometry = std::move(current->geometry);
    Image image;
    for (int k = 0; k < frames; ++k) {
        progress.bar("rendering", k, frames);
        const std::size_t s = static_cast<std::size_t>(k);
        const bool reused = !current->geometry && k > 0;
        if (current->geometry) geometry = std::move(current->geometry);  // the previous one is no longer read
        loader.prepare(*current, *geometry, s);
        // Step k + 1 loads while step k renders.
        std::future<std::unique_ptr<LoadedStep>> next;
        const Geometry* shown = geometry.get();
        if (s + 1 < steps) next = std::async(std::launch::async, [&loader, s, shown] { return loader.load(s + 1, shown); });
        if (!a.reference && !geometry->renderer) {
            geometry->renderer = std::make_unique<Renderer>(geometry->partition, *current->tf, opt);
        }
        if (geometry->renderer) geometry->renderer->setSurfaces(current->surfaces.get(), current->scene.surfaces);
        const TetMesh& mesh = geometry->mesh;
        const View view = makeView(frameCamera(first, k), first.width, first.height);
        double ms = 0;
        nlohmann::json fj = renderOneFrame(a, geometry->renderer.get(), mesh, *current->tf, current->surfaces.get(),
                                           current->scene.surfaces, view, image, ms);
        out.ms.push_back(ms);
        fj["step"] = k;
        fj["time"] = series.steps[s].time;
        fj["files"] = series.steps[s].parts;
        fj["tets"] = mesh.tetCount();
        fj["load_ms"] = current->loadMs;
        fj["geometry_reused"] = reused;
        fj["range"] = {current->scene.transferFunction.color.front().s, current->scene.transferFunction.color.back().s};
        if (k == 0) warnAboutFrame(image);
        Image8 frame = toImage8(image, first.background, a.alpha);
        Scene legend = first;  // the legend shows this step's transfer function
        legend.transferFunction = current->scene.transferFunction;
        annotator.annotate(frame, legend, view, mesh.bounds);
        writer.push(std::move(frame));
        out.json.push_back(fj);
        if (!next.valid()) break;
        std::unique_ptr<LoadedStep> following = next.get();
        if (following->geometry) {
            // A new geometry: the old one goes before the step after is read (at most two steps in memory).
            if (geometry->renderer) geometry->renderer->setSurfaces(nullptr, current->scene.surfaces);
            geometry.reset();
            printWarnings(following->geometry->mesh);
        }
        current = std::move(following);
    }
    progress.bar("rendering", frames, frames);
    writer.finish();
    progress.finishBar();
}

// A run that failed part way (a step that cannot be read) leaves no frames of a PNG or JPEG series behind; a
// video's FrameWriter removes its unfinished file itself.
void removeFrameFiles(const OutputSettings& output) {
    if (output.kind != OutputKind::Png && output.kind != OutputKind::Jpeg) return;
    std::error_code ec;
    for (int k = 0; k < output.frames; ++k) std::filesystem::remove(framePath(output.path, k, output.frames), ec);
}

} // namespace

int renderTimeSeries(const RenderArgs& a, Scene scene, Annotator& annotator, const RenderOptions& opt) {
    Progress progress(!a.quiet && stderrIsTerminal());
    const TimeSeries series = withFileTimeSteps(openTimeSeries(a.in.inputs), stepReadOptions(a.in));
    const std::size_t steps = series.steps.size();
    setSeriesFrameCount(a, scene, steps);

    SeriesReader reader(series, stepReadOptions(a.in));
    StepLoader loader{a, a, series, scene, std::nullopt, nullptr, &reader};
    if (needsSeriesRange(a, scene, series)) {
        progress.phase("reading the range of " + std::to_string(steps) + " steps");
        loader.range = seriesFieldRange(a, series, a.scene.empty() ? a.field : scene.field, scene.component);
        progress.done();
    }
    progress.phase("loading step 0 of " + a.input);
    std::unique_ptr<LoadedStep> current = loader.load(0, nullptr);
    progress.done();
    printWarnings(current->geometry->mesh);
    const Scene first = current->scene;  // camera, orbit, annotations and field for every frame
    validateFrameCameras(first, a.scene.empty() ? "the automatic scene" : sceneName(a.scene));
    loader.later.field = first.field;
    loader.later.quiet = true;
    if (a.look.range != "per-step") loader.fixedTf = &first.transferFunction;

    SeriesFrames frames;
    const OutputSettings output = outputSettings(a, first);
    try {
        FrameWriter writer(makeFrameSink(output, first.width, first.height));
        renderSteps(a, loader, std::move(current), first, annotator, opt, writer, progress, frames);
    } catch (...) {
        removeFrameFiles(output);  // the writer's thread has stopped: it was destroyed on the way out
        throw;
    }

    const double med = median(frames.ms);
    const int frameCount = first.orbit.frames;
    if (!a.stats.empty()) {
        const nlohmann::json series = {{"steps", steps}, {"range", a.look.range == "per-step" ? "per-step" : "fixed"}};
        writeRenderStats(a, first, opt, series, std::move(frames.json), med);
    }
    if (!a.quiet)
        std::fprintf(output.kind == OutputKind::PngStdout ? stderr : stdout, "ugvr: %s: %zu time steps, %dx%d, %d frame%s, %.1f ms/frame median -> %s\n", a.input.c_str(), steps,
                     first.width, first.height, frameCount, frameCount == 1 ? "" : "s", med, outputDescription(output).c_str());
    return 0;
}

} // namespace ugvr::cli
