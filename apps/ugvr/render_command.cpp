// ugvr render: load, preprocess, render one or more frames, write PNGs and statistics.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "frame_writer.h"
#include "input_checks.h"
#include "memory_budget.h"
#include "output_files.h"
#include "mpi_render.h"
#include "progress.h"
#include "render_args.h"
#include "render_frame.h"
#include "render_stats.h"
#include "series_render.h"
#include "ugvr/annotate.h"
#include "scene_setup.h"
#include "ugvr/camera_path.h"
#include "ugvr/error.h"
#include "ugvr/nan_color.h"
#include "ugvr/mesh_io.h"
#include "ugvr/isa.h"
#include "ugvr/partition.h"
#include "ugvr/reference.h"
#include "ugvr/renderer.h"
#include "ugvr/scene.h"
#include "ugvr/transfer_function.h"
#include "ugvr/view.h"

namespace ugvr::cli {
namespace fs = std::filesystem;

void addRenderCommand(CLI::App& app, RenderArgs& a) {
    CLI::App* cmd = app.add_subcommand("render", "Render a mesh to PNG, JPEG, MP4 or WebM, with a scene file or the automatic scene");
    addInputOptions(cmd, a.in, a.input);
    cmd->add_option("--scene", a.scene,
                    "scene file (JSON: camera, transfer function, image; see docs/scene-format.md); - reads it from the "
                    "standard input; without it the automatic scene (`ugvr scene` prints it)");
    cmd->add_option("-o,--output", a.output,
                    "output, by its extension: .png (with several frames name-0000.png, name-0001.png, ...), .jpg/.jpeg "
                    "(likewise), .mp4 (H.264) or .webm (VP9) for a video of all frames; - writes one PNG to the standard output")
        ->required();
    cmd->add_option("--quality", a.quality, "JPEG quality, 1..100 (default 90)")->check(CLI::Range(1, 100));
    cmd->add_option("--fps", a.fps, "video frames per second (default 30)")->check(CLI::Range(1, 240));
    cmd->add_option("--crf", a.crf, "video constant quality, lower is better: 0..51 for .mp4 (default 23), 0..63 for .webm (default 31)")
        ->check(CLI::Range(0, 63));
    cmd->add_option("--orbit", a.orbit, "a full turn of the camera about view_up in N frames (over the scene's orbit)")
        ->check(CLI::Range(1, 100000));
    cmd->add_option("--field", a.field, "point or cell array to render (overrides the scene's field)");
    cmd->add_option("--width", a.width, "image width in pixels (overrides the scene)")->check(CLI::Range(1, kMaxImageSide));
    cmd->add_option("--height", a.height, "image height in pixels (overrides the scene)")->check(CLI::Range(1, kMaxImageSide));
    cmd->add_option("--camera", a.camera, "ParaView camera file (.pvcc, from ParaView's Save Camera) over the scene's camera");
    auto* threads = cmd->add_option("--threads", a.threads, "hardware threads to use (default: all); picks projectors and mergers")
                        ->check(CLI::Range(1, 1024));
    auto* projectors = cmd->add_option("--projectors", a.projectors, "projector threads")->check(CLI::Range(1, 1024));
    auto* mergers = cmd->add_option("--mergers", a.mergers, "merger threads; 0: the projectors merge (what --threads 1 picks)")
                        ->check(CLI::Range(0, 1024));
    projectors->needs(mergers);
    mergers->needs(projectors);
    threads->excludes(projectors);
    threads->excludes(mergers);
    cmd->add_option("--buffer-size", a.bufferSize, "segments per segment buffer (default 4096)")->check(CLI::Range(1, 1 << 24));
    cmd->add_option("--merger-queue-size", a.mergerQueueSize, "buffers per merger job queue (default 1024)")
        ->check(CLI::Range(1, 1 << 24));
    cmd->add_option("--kd-levels", a.kdLevels, "k-d tree depth (default: about 4,000 cells per block)")
        ->check(CLI::Range(0, kMaxKdLevels));
    addMaxMemoryOption(*cmd, a.maxMemory);
    cmd->add_option("--pool-mb", a.poolMB, "segment buffer pool size in MiB (default: 16, or enough for every buffer held)")
        ->check(positiveMiB());
    cmd->add_flag("--no-pool", a.noPool, "allocate every segment buffer with the system allocator (ablation)");
    cmd->add_flag("--no-early-termination", a.noEarlyTermination,
                  "integrate what lies behind opaque intervals too (default: drop it; it changes a pixel by less than "
                  "1/1024)");
    cmd->add_option("--queue-order", a.queueOrder, "projector job queue: view (front to back per frame) or alternate")
        ->check(CLI::IsMember({"view", "alternate"}));
    cmd->add_option("--cell-order", a.cellOrder,
                    "order of the tetrahedra inside a block: visibility (sorted per view, so that segments arrive in "
                    "depth order), kd (the block's k-d tree, front to back) or auto (default: visibility where a "
                    "block's tetrahedra cover many pixels; with image bands, one order across the blocks where many pay)")
        ->check(CLI::IsMember({"auto", "visibility", "kd"}));
    cmd->add_option("--frames", a.frames, "frames to render (overrides the scene's orbit.frames)")->check(CLI::Range(1, 100000));
    cmd->add_option("--tile-size", a.tileSize, "merger tile size in pixels (power of two, default 16)")
        ->check(CLI::IsMember({1, 2, 4, 8, 16, 32, 64, 128}));
    cmd->add_option("--parallelism", a.parallelism,
                    "object: projector and merger threads with segment buffers (the paper); image: the threads take "
                    "bands of rows and project and merge their own; auto (default): object when --projectors/--mergers "
                    "or an option of the pipeline (buffers, queues, pool, tiles) is given, image otherwise")
        ->check(CLI::IsMember({"auto", "object", "image"}));
    cmd->add_option("--band-rows", a.bandRows, "--parallelism image: rows per band (default: three bands on one thread, about four per thread on more; two per thread in a close-up's order across blocks, bands of at most 128 Ki pixels)")
        ->check(CLI::Range(1, kMaxImageSide));
    // Options of the projector/merger pipeline only: giving one picks it under --parallelism auto.
    for (const char* name : {"--buffer-size", "--merger-queue-size", "--pool-mb", "--no-pool", "--tile-size"})
        cmd->get_option(name)->each([&a](const std::string&) { a.pipelineOptionGiven = true; });
    cmd->add_option("--stats", a.stats, "write per-frame statistics as JSON");
    cmd->add_flag("--quiet", a.quiet, "no summary line, no progress bar and no notes on stderr (the field chosen, the surfaces); warnings stay");
    addIsaOption(*cmd, a.isa);
    cmd->add_flag("--reference", a.reference, "render with the simple double-precision reference ray caster instead");
    cmd->add_option("--surfaces", a.surfaces,
                    "opaque surfaces drawn with the volume (over the scene's \"surfaces\"): walls (the mesh's boundary "
                    "without the faces in its bounding box's planes), boundary, none, sideset:NAME (an Exodus side set's faces; "
                    "names or ids, comma-separated), or a surface file (.vtp, .stl, .obj)");
    cmd->add_option("--surface-color", a.surfaceColor,
                    "the surfaces' colour: R,G,B in 0..1, or field (the transfer function's colour of the field there); "
                    "implies --surfaces walls when neither the scene nor --surfaces gives any");
    cmd->add_flag("--surface-edges", a.surfaceEdges,
                  "draw the surfaces' triangle edges over them (a mesh view; the scene's surfaces.edges for colour and "
                  "width); implies --surfaces walls as --surface-color does");
    cmd->add_flag("--alpha", a.alpha, "write RGBA (A = 1 - transmittance, colour un-premultiplied)");
    addAnnotationOptions(*cmd, a.annotation);
    addSceneOptions(*cmd, a);
    addDistributedOptions(*cmd, a);
}

// What one `ugvr render` run built and measured, for its statistics file and its summary line.
struct RenderedRun {
    const TetMesh& mesh;
    const Partition& partition;
    const RenderOptions& opt;
    const Renderer* renderer;  // null with --reference
    const SurfaceMesh* surfaces;
    double loadMs, readMs, preprocessMs, surfacesMs, medianFrameMs;
    [[nodiscard]] double tetsPerSecond() const { return medianFrameMs > 0 ? mesh.tetCount() / (medianFrameMs / 1000.0) : 0; }
};

void writeStepStats(const RenderArgs& a, const Scene& scene, const RenderedRun& run, nlohmann::json framesJson) {
    const TetMesh& mesh = run.mesh;
    const Partition& partition = run.partition;
    const RenderOptions& opt = run.opt;
    const Renderer* renderer = run.renderer;
    const SurfaceMesh* surfaces = run.surfaces;
    const PartitionStats& ps = partition.stats();
    const nlohmann::json j = {
        {"tets", mesh.tetCount()},
        {"points", mesh.pointCount()},
        {"cells_in", mesh.report.cellsIn},
        {"dropped_cells", mesh.report.skippedCells + mesh.report.degenerateDropped},
        {"skipped_cells", mesh.report.skippedCells},
        {"degenerate_dropped", mesh.report.degenerateDropped},
        {"inverted_fixed", mesh.report.invertedFixed},
        {"blocks", ps.blocks},
        {"kd_levels", partition.levels()},
        {"storage_overhead_pct", ps.storageOverheadPct},
        {"vertex_duplication_pct", ps.vertexDuplicationPct},
        {"buffer_size", opt.pipeline.bufferSize},
        {"merger_queue_size", opt.pipeline.mergerQueueSize},
        {"pool", opt.pipeline.usePool},
        {"pool_bytes", renderer ? renderer->poolBytes() : std::size_t{0}},
        {"queue_order", a.queueOrder},
        {"cell_order", a.cellOrder},
        {"early_termination", opt.earlyTermination},
        {"segment_bytes", raySegmentBytes()},
        {"load_ms", run.loadMs},
        {"read_ms", run.readMs},
        {"preprocess_ms", run.preprocessMs},
        {"surfaces", surfaces ? surfaces->origin : std::string("none")},
        {"surface_triangles", surfaces ? surfaces->triangleCount() : std::size_t{0}},
        {"surfaces_ms", run.surfacesMs},
        {"tets_per_second", run.tetsPerSecond()},
    };
    writeRenderStats(a, scene, opt, j, std::move(framesJson), run.medianFrameMs);
}

void printRenderSummary(const RenderArgs& a, const Scene& scene, const RenderedRun& run, const OutputSettings& output) {
    const RenderOptions& opt = run.opt;
    std::string how = "reference renderer";
    if (!a.reference) {
        how = opt.imageSpace ? std::to_string(opt.projectors) + " threads on image bands"
                             : std::to_string(opt.projectors) + " projectors + " +
                                   (opt.pipeline.mergers > 0 ? std::to_string(opt.pipeline.mergers) + " mergers" : std::string("merging"));
        how += std::string(", ") + isaName(activeIsa()) + " kernels";
    }
    const int frames = scene.orbit.frames;
    std::fprintf(output.kind == OutputKind::PngStdout ? stderr : stdout,
                 "ugvr: %s: %zu tets, %zu blocks (k-d %d), %dx%d, %d frame%s, %.1f ms/frame median, %.2f M tets/s, %s -> %s\n",
                 a.input.c_str(), run.mesh.tetCount(), run.partition.stats().blocks, run.partition.levels(), scene.width,
                 scene.height, frames, frames == 1 ? "" : "s", run.medianFrameMs, run.tetsPerSecond() / 1e6, how.c_str(),
                 outputDescription(output).c_str());
}

int runRender(const RenderArgs& a) {
    applyIsaOption(a.isa);
    if (distributedRender(a)) return runRenderDistributed(a);
    checkInputs(a.in);
    checkSceneInput(a.scene);
    checkRenderOutputs(a);
    Scene scene = sceneBeforeMesh(a);
    Annotator annotator(scene.annotations);  // the font, if annotations are asked for, before the mesh is read

    // Before the mesh is read: a configuration that cannot run should fail in a second, not after the load.
    const RenderOptions opt = renderOptionsFromArgs(a);
    const MemoryLimit memory = memoryLimit(a.maxMemory);
    if (allTimeSteps(a.in)) return renderTimeSeries(a, scene, annotator, opt);

    Progress progress(!a.quiet && stderrIsTerminal());
    const auto tLoad = Clock::now();
    progress.phase("loading " + a.input);
    double readMs = 0;
    std::optional<SurfaceMesh> boundary;  // matched for the scene's checks, kept when the surfaces come from it
    TetMesh mesh = [&] {  // the file's arrays are freed as soon as the tetrahedral mesh is built
        const RawGrid grid = readInputWithin(a.in, memory, std::uint64_t(scene.width) * scene.height);
        readMs = msSince(tLoad);
        return buildTetMesh(grid, meshFieldSelection(a, grid, scene));
    }();
    sceneOverMesh(a, mesh, scene, {}, &boundary);  // its face matching's scratch where the file's arrays were
    const double loadMs = msSince(tLoad);
    progress.done();
    for (const std::string& w : mesh.report.warnings) std::fprintf(stderr, "ugvr: warning: %s\n", w.c_str());
    if (mesh.tetCount() == 0) std::fprintf(stderr, "ugvr: warning: %s: no cells left to render; the image is the background\n", a.input.c_str());

    const int levels = a.kdLevels >= 0 ? a.kdLevels : defaultKdLevels(mesh.tetCount());

    const auto tPre = Clock::now();
    progress.phase("building the k-d tree and cell blocks");
    const Partition partition = buildPartition(mesh, levels);
    const TransferFunction tf(renderedTransferFunction(scene));  // with the NaN cells' piece, if any
    const double preprocessMs = msSince(tPre);
    progress.done();
    const auto tSurfaces = Clock::now();
    const std::unique_ptr<SurfaceMesh> surfaces = loadSurfaces(scene.surfaces, mesh, a.quiet, boundary ? &*boundary : nullptr);
    boundary.reset();
    const double surfacesMs = msSince(tSurfaces);

    std::unique_ptr<Renderer> renderer;
    if (!a.reference) {
        renderer = std::make_unique<Renderer>(partition, tf, opt);
        renderer->setSurfaces(surfaces.get(), scene.surfaces);
    }

    nlohmann::json framesJson = nlohmann::json::array();
    std::vector<double> frameMs;
    const int frames = scene.orbit.frames;
    const OutputSettings output = outputSettings(a, scene);
    FrameWriter writer(makeFrameSink(output, scene.width, scene.height));
    Image image;  // reused frame after frame
    for (int k = 0; k < frames; ++k) {
        progress.bar("rendering", k, frames);
        const View view = makeView(frameCamera(scene, k), scene.width, scene.height);
        double ms = 0;
        nlohmann::json fj = renderOneFrame(a, renderer.get(), mesh, tf, surfaces.get(), scene.surfaces, view, image, ms);
        frameMs.push_back(ms);
        if (k == 0) warnAboutFrame(image);
        writer.push(finishedFrame(image, scene, view, mesh.bounds, annotator, a.alpha));
        framesJson.push_back(fj);
    }
    progress.bar("rendering", frames, frames);
    writer.finish();
    progress.finishBar();

    const RenderedRun run{mesh, partition, opt, renderer.get(), surfaces.get(), loadMs, readMs, preprocessMs, surfacesMs, median(frameMs)};
    if (!a.stats.empty()) writeStepStats(a, scene, run, std::move(framesJson));
    if (!a.quiet) printRenderSummary(a, scene, run, output);
    return 0;
}

} // namespace ugvr::cli
