// `ugvr render` under mpirun: the same command, every rank running it, rank 0 speaking to the user and
// writing the files (docs/distributed.md). Every step that can fail on one rank runs inside
// dist::collectively, so that a bad file or an allocation failure anywhere ends every rank with status 1 and
// one message from rank 0, instead of leaving the others waiting.
#include "mpi_render.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "frame_writer.h"
#include "input_checks.h"
#include "mpi_pieces.h"
#include "nan_color_option.h"
#include "output_files.h"
#include "input_series.h"
#include "series_range.h"
#include "render_args.h"
#include "ugvr/annotate.h"
#include "ugvr/colormap.h"
#include "ugvr/camera_path.h"
#include "ugvr/error.h"
#include "ugvr/isa.h"
#include "ugvr/mesh_io.h"
#include "ugvr/nan_color.h"
#include "ugvr/scene.h"
#include "ugvr/time_series.h"
#include "ugvr/transfer_function.h"
#include "ugvr/view.h"
#ifdef UGVR_HAVE_MPI
#include "ugvr/distributed.h"
#endif

namespace ugvr::cli {

namespace {
std::vector<CLI::Option*> gDistributedOptions;
}

struct MpiSession::Impl {
#ifdef UGVR_HAVE_MPI
    std::unique_ptr<dist::Session> session;
#endif
};

MpiSession::MpiSession(int& argc, char**& argv) : impl_(std::make_unique<Impl>()) {
#ifdef UGVR_HAVE_MPI
    try {
        impl_->session = std::make_unique<dist::Session>(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ugvr: error: %s\n", e.what());
        std::exit(1);
    }
#else
    (void)argc;
    (void)argv;
#endif
}
MpiSession::~MpiSession() = default;

void addDistributedOptions(CLI::App& cmd, RenderArgs& a) {
    const std::string group = "Distributed rendering (under mpirun)";
    gDistributedOptions = {
        cmd.add_option("--mpi-strategy", a.mpi.strategy,
                       "segments: every rank projects its cells and sends the segments to the pixels' owner (Ma & "
                       "Crockett; default); composite: every rank renders one region, region images composited by radix-k")
            ->check(CLI::IsMember({"segments", "composite"}))
            ->group(group),
        cmd.add_option("--mpi-partition", a.mpi.partition,
                       "round-robin: small k-d blocks dealt to the ranks in turn (default for segments); spatial: one "
                       "k-d region per rank (needed by composite)")
            ->check(CLI::IsMember({"round-robin", "spatial"}))
            ->group(group),
        cmd.add_option("--mpi-load", a.mpi.load,
                       "root: rank 0 reads the file and sends every rank its share (default); every: each rank reads "
                       "the file itself (shared file system) and keeps its share; of a .pvtu only its own pieces (with composite "
                       "their cells then move to the ranks of their spatial regions)")
            ->check(CLI::IsMember({"root", "every"}))
            ->group(group),
        cmd.add_option("--mpi-block-cells", a.mpi.blockCells, "most cells per round-robin block (default 64; fewer where the cells are large)")
            ->check(CLI::Range(1, 1 << 30))
            ->group(group),
        cmd.add_option("--mpi-recv-buffers", a.mpi.receiveBuffers,
                       "segments: receive buffers posted for each other rank (default 2, 4 with 2 ranks)")
            ->check(CLI::Range(1, 4096))
            ->group(group),
    };
}

bool distributedRender(const RenderArgs&) {
#ifdef UGVR_HAVE_MPI
    if (dist::launchedByMpi()) return true;
    const char* why = "without mpirun";
#else
    const char* why = "in a ugvr built without MPI";
    if (std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE"))
        std::fprintf(stderr, "ugvr: warning: this ugvr was built without MPI: every process renders the whole image alone\n");
#endif
    for (const CLI::Option* o : gDistributedOptions)
        if (o->count() > 0) std::fprintf(stderr, "ugvr: warning: %s has no effect %s\n", o->get_name().c_str(), why);
    return false;
}

#ifndef UGVR_HAVE_MPI

int runRenderDistributed(const RenderArgs&) { throw UsageError("this ugvr was built without MPI"); }

#else

namespace {

namespace fs = std::filesystem;
// Threads per rank when --threads is not given: this node's cores shared among the ranks on it.
int defaultThreadsPerRank() {
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    int local = 1;
    for (const char* name : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS"})
        if (const char* v = std::getenv(name)) local = std::max(1, std::atoi(v));
    return std::max(1, cores / local);
}

nlohmann::json rankJson(int rank, const dist::RankFrameStats& r) {
    return {{"rank", rank},
            {"frame_ms", r.frameMs},
            {"project_ms", r.projectMs},
            {"merge_ms", r.mergeMs},
            {"comm_ms", r.commMs},
            {"wait_ms", r.waitMs},
            {"composite_ms", r.compositeMs},
            {"tets", r.tets},
            {"segments", r.segments},
            {"segments_sent", r.segmentsSent},
            {"segments_received", r.segmentsReceived},
            {"bytes_sent", r.bytesSent},
            {"messages_sent", r.messagesSent},
            {"segments_merged", r.segmentsMerged},
            {"merged_on_arrival", r.mergedOnArrival},
            {"peak_live_intervals", r.peakLiveIntervals}};
}

// What every rank settles before it reads anything: the scene, how the cells are shared, the renderer's options.
struct RankPlan {
    Scene scene;
    std::unique_ptr<Annotator> annotator;  // rank 0's, which writes the images
    dist::ShareOptions share;
    dist::DistributedOptions options;
    std::vector<std::string> pieces;  // per-piece loading: the .pvtu (one per step of --time all) each rank reads its
                                      // own pieces of; empty: files are read whole
};

dist::ShareOptions shareOptionsFromArgs(const RenderArgs& a) {
    using namespace dist;
    ShareOptions share;
    share.loading = a.mpi.load == "every" ? Loading::Every : Loading::Root;
    share.strategy = a.mpi.strategy == "composite" ? Strategy::Composite : Strategy::Segments;
    if (a.mpi.partition.empty())
        share.partitioning = share.strategy == Strategy::Composite ? Partitioning::Spatial : Partitioning::RoundRobin;
    else
        share.partitioning = a.mpi.partition == "spatial" ? Partitioning::Spatial : Partitioning::RoundRobin;
    if (share.strategy == Strategy::Composite && share.partitioning != Partitioning::Spatial)
        throw UsageError("--mpi-strategy composite needs --mpi-partition spatial: only convex regions composite in order");
    share.blockCells = a.mpi.blockCells;
    return share;
}

// What does not work under mpirun (yet), and the inputs.
void checkDistributedArgs(const RenderArgs& a, bool root, const dist::ShareOptions& share) {
    if (root || share.loading == dist::Loading::Every) checkInputs(a.in);
    // The automatic scene and the options over a scene need the whole mesh, which only rank 0 may hold.
    if (a.scene.empty())
        throw UsageError("--scene is required under mpirun: write the automatic scene first with `ugvr scene " + a.input +
                         " > scene.json`");
    if (!a.look.view.empty() || a.look.zoom != 1 || a.look.azimuth != 0 || a.look.elevation != 0 ||
        !a.look.range.empty() || !a.look.colormap.empty() || !a.look.component.empty())
        throw UsageError("--view, --zoom, --azimuth, --elevation, --range, --colormap and --component do not work under "
                         "mpirun yet: bake them into the scene with `ugvr scene --scene SCENE [options] > new.json`");
    if (a.scene == "-") throw UsageError("--scene -: under mpirun only rank 0 has the standard input; give a scene file");
    checkInputFile(a.scene, "a scene file (JSON)");
    if (root) checkRenderOutputs(a);
}

Scene sceneOnRank(const RenderArgs& a, bool root) {
    Scene scene = loadScene(a.scene);
    if (root)
        for (const std::string& w : scene.warnings) std::fprintf(stderr, "ugvr: warning: %s\n", w.c_str());
    applySceneOverrides(a, scene);
    applyNanColorOption(a, scene, false);
    applySurfaceOverrides(a.surfaces, a.surfaceColor, a.surfaceEdges, scene.surfaces);
    return scene;
}

// Each rank's own renderer: image-space bands suit the composite strategy (a rank renders its region's image);
// the segment exchange needs the projector/merger pipeline (other ranks' segments arrive in buffers).
dist::DistributedOptions rendererOptionsFromArgs(const RenderArgs& a, dist::Strategy strategy) {
    using dist::Strategy;
    dist::DistributedOptions options;
    RenderOptions& opt = options.render;
    if (a.projectors) {
        opt.projectors = a.projectors;
        opt.pipeline.mergers = a.mergers;
    } else {
        chooseThreads(a.threads ? a.threads : defaultThreadsPerRank(), opt.projectors, opt.pipeline.mergers);
        // The segment exchange's mergers also take received buffers: it keeps a merger thread per projector.
        if (strategy == Strategy::Segments && opt.pipeline.mergers == 0) opt.pipeline.mergers = opt.projectors;
    }
    applyPipelineFlags(a, opt);
    if (strategy == Strategy::Segments && a.parallelism == "image")
        throw UsageError("--parallelism image works with --mpi-strategy composite; the segment exchange uses the "
                         "projector/merger pipeline");
    opt.imageSpace = strategy == Strategy::Composite && chooseImageSpace(a.parallelism, a.projectors || a.pipelineOptionGiven);
    if (opt.imageSpace) opt.pipeline.mergers = 0;
    opt.bands.rows = a.bandRows;
    checkRendererMemory(opt);
    options.strategy = strategy;
    options.kdLevels = a.kdLevels;
    options.receiveBuffers = a.mpi.receiveBuffers;
    return options;
}

RankPlan planOnRanks(const dist::Communicator& comm, const RenderArgs& a) {
    const bool root = comm.rank() == 0;
    RankPlan plan;
    dist::collectively(comm, [&] {
        if (a.reference) throw UsageError("--reference is a single-process check: run it without mpirun");
        plan.share = shareOptionsFromArgs(a);
        checkDistributedArgs(a, root, plan.share);
        plan.scene = sceneOnRank(a, root);
        if (root) plan.annotator = std::make_unique<Annotator>(plan.scene.annotations);
        plan.options = rendererOptionsFromArgs(a, plan.share.strategy);
        plan.pieces = perPieceInputs(a);
        if (!plan.pieces.empty()) checkPerPieceLoading(a, plan.scene, plan.share.strategy == dist::Strategy::Composite);
    });
    return plan;
}

const char* partitionName(const RankPlan& plan) {
    if (!plan.pieces.empty()) return plan.share.strategy == dist::Strategy::Composite ? "pieces, spatial" : "pieces";
    return plan.share.partitioning == dist::Partitioning::Spatial ? "spatial" : "round-robin";
}

// The steps a run renders: the one the options choose (every frame of the orbit from it) or, with --time all,
// each step of the series for one frame, the frames' count set to theirs. Rank 0 (every rank with --mpi-load
// every) opens the series; rank 0 reads every step's field once where the frames need their union range, and
// shares the count and the range.
struct StepPlan {
    SelectedStep input;  // where the files are read; empty with one .pvtu read per piece (each rank reads its own)
    std::size_t steps = 1;
    bool series = false;
    std::optional<FieldRange> range;
};

StepPlan planSteps(const dist::Communicator& comm, const RenderArgs& a, RankPlan& plan) {
    StepPlan out;
    out.series = allTimeSteps(a.in);
    const bool reads = comm.rank() == 0 || plan.share.loading == dist::Loading::Every;
    dist::collectively(comm, [&] {
        if (!reads || (!out.series && !plan.pieces.empty())) return;  // one .pvtu's pieces are read by each rank
        if (out.series)
            out.input.series = withFileTimeSteps(openTimeSeries(a.in.inputs), stepReadOptions(a.in));
        else
            out.input = selectInputStep(a.in);
    });
    const std::vector<double> shared = dist::shareNumbers(comm, [&]() -> std::vector<double> {
        if (!out.series) return {1};
        const TimeSeries& series = out.input.series;
        const double n = static_cast<double>(series.steps.size());
        if (!needsSeriesRange(a, plan.scene, series)) return {n};
        const FieldRange r = seriesFieldRange(a, series, plan.scene.field, plan.scene.component);
        return {n, r[0], r[1]};
    });
    out.steps = static_cast<std::size_t>(shared.at(0));
    if (shared.size() == 3) out.range = FieldRange{shared[1], shared[2]};
    dist::collectively(comm, [&] {
        if (out.series) setSeriesFrameCount(a, plan.scene, out.steps);
    });
    return out;
}

// The scene of one step: the colormap over the series' fixed range, else over the whole field's range (every
// rank's share carries it).
void resolveStepColormap(Scene& scene, const TetMesh& mesh, const std::optional<FieldRange>& range) {
    if (range)
        resolveColormap(scene, (*range)[0], (*range)[1]);
    else
        resolveColormap(scene, mesh.scalarMin, mesh.scalarMax);
}

struct LoadedShare {
    dist::LocalShare local;
    std::unique_ptr<SurfaceMesh> surfaces;  // every rank's copy of rank 0's, or null
    double loadMs = 0;
};

// Reads and shares the mesh: the whole file on rank 0 or on every rank, or each rank its own pieces. The
// surfaces come from the whole mesh where it is read (walls, boundary; a file's field from the volume if it
// has none); rank 0's go to every rank.
LoadedShare loadOnRanks(const dist::Communicator& comm, const RenderArgs& a, const RankPlan& plan, const StepPlan& steps,
                        std::size_t step) {
    const bool root = comm.rank() == 0;
    const Scene& scene = plan.scene;
    const auto tLoad = Clock::now();
    LoadedShare out;
    std::unique_ptr<SurfaceMesh> surfaceOnRoot;
    auto readWhole = [&] {
        // The file's arrays (a temporary) are freed once the mesh is built, before the walls are found.
        const SelectedStep chosen{steps.input.series, steps.series ? step : steps.input.step};
        TetMesh mesh = buildTetMesh(readInput(a.in, chosen), FieldSelection{scene.field, scene.component, scene.nanColor.has_value()});
        if (scene.nanColor) {  // NaN cells made homogeneous in the whole mesh, as in one process, before it is shared
            Scene settled = scene;
            resolveStepColormap(settled, mesh, steps.range);
            applyNanColor(mesh, settled);
        }
        if (root) surfaceOnRoot = loadSurfaces(scene.surfaces, mesh, a.quiet);
        return mesh;
    };
    auto readOwn = [&] { return loadOwnPieces(plan.pieces.at(steps.series ? step : 0), comm.rank(), comm.size(), a, scene); };
    if (plan.pieces.empty())
        out.local = distributeMesh(comm, plan.share, readWhole);
    else if (plan.share.strategy == dist::Strategy::Composite)
        out.local = shareOwnPartsInRegions(comm, readOwn);
    else
        out.local = shareOwnParts(comm, readOwn);
    if (scene.surfaces.source != SurfacesSpec::Source::None)
        out.surfaces = std::make_unique<SurfaceMesh>(shareSurface(comm, [&] { return std::move(*surfaceOnRoot); }));
    out.loadMs = msSince(tLoad);
    if (root) {
        for (const std::string& w : out.local.globalReport.warnings) std::fprintf(stderr, "ugvr: warning: %s\n", w.c_str());
        if (out.local.globalTets == 0)
            std::fprintf(stderr, "ugvr: warning: %s: no cells left to render; the image is the background\n", a.input.c_str());
    }
    return out;
}

// A 64-bit FNV-1a-style hash of the frame's float pixels (8 bytes a step), as 16 hex digits: two frames with
// the same digest are, but for a hash collision, the same bit for bit, which the 8-bit PNGs cannot show.
std::string pixelDigest(const Image& image) {
    std::uint64_t h = 14695981039346656037ull;
    const auto* bytes = reinterpret_cast<const unsigned char*>(image.pixels.data());
    const std::size_t n = image.pixels.size() * sizeof(Rgba);
    static_assert(sizeof(Rgba) % sizeof(std::uint64_t) == 0);
    for (std::size_t i = 0; i < n; i += sizeof(std::uint64_t)) {
        std::uint64_t word;
        std::memcpy(&word, bytes + i, sizeof word);
        h = (h ^ word) * 1099511628211ull;
    }
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    return hex;
}

nlohmann::json frameJson(const dist::DistributedFrameStats& st, const Image& image) {
    nlohmann::json perRank = nlohmann::json::array();
    for (std::size_t r = 0; r < st.ranks.size(); ++r) perRank.push_back(rankJson(static_cast<int>(r), st.ranks[r]));
    return {{"ms", st.ms},
            {"image_digest", pixelDigest(image)},
            {"bytes_sent", st.bytesSent},
            {"project_imbalance", st.projectImbalance},
            {"segment_imbalance", st.segmentImbalance},
            {"ranks", perRank}};
}

// Renders frames [first, end) of the scene; rank 0 annotates them and hands them to its writer. Appends rank 0's
// per-frame statistics.
void renderFramesOnRanks(const dist::Communicator& comm, const RenderArgs& a, const RankPlan& plan, const Scene& scene,
                         dist::DistributedRenderer& renderer, const Bounds& meshBounds, FrameWriter* writer, int first,
                         int end, std::vector<double>& frameMs, nlohmann::json& framesJson) {
    const bool root = comm.rank() == 0;
    Image image;
    for (int k = first; k < end; ++k) {
        const View view = makeView(frameCamera(scene, k), scene.width, scene.height);
        dist::DistributedFrameStats st;
        renderer.renderFrame(view, image, &st);
        dist::collectively(comm, [&] {
            if (!root) return;
            Image8 frame = toImage8(image, scene.background, a.alpha);
            plan.annotator->annotate(frame, scene, view, meshBounds);
            writer->push(std::move(frame));
        });
        if (!root) continue;
        frameMs.push_back(st.ms);
        framesJson.push_back(frameJson(st, image));
    }
}

struct RunTimes {
    double loadMs = 0, preprocessMs = 0, medianFrameMs = 0, tetsPerSecond = 0;
};

nlohmann::json statsJson(const dist::Communicator& comm, const RenderArgs& a, const RankPlan& plan, const LoadedShare& loaded,
                         const dist::DistributedRenderer& renderer, const RunTimes& t, nlohmann::json frames) {
    const dist::LocalShare& local = loaded.local;
    const MeshReport& rep = local.globalReport;
    const RenderOptions& render = plan.options.render;
    return {
        {"input", a.input},
        {"scene", a.scene},
        {"field", plan.scene.field},
        {"width", plan.scene.width},
        {"height", plan.scene.height},
        {"renderer", "distributed"},
        {"kernels", isaName(activeIsa())},
        {"processor_features", cpuFeatures()},
        {"ranks", comm.size()},
        {"strategy", a.mpi.strategy},
        {"partition", partitionName(plan)},
        {"load", a.mpi.load},
        {"block_cells", plan.share.blockCells},
        {"tets", local.globalTets},
        {"points", local.globalPoints},
        {"cells_in", rep.cellsIn},
        {"dropped_cells", rep.skippedCells + rep.degenerateDropped},
        {"tets_per_rank", local.tetsPerRank},
        {"rank0_blocks", renderer.localBlocks()},
        {"rank0_kd_levels", renderer.localKdLevels()},
        {"projectors", renderer.projectors()},
        {"mergers", renderer.mergers()},
        {"parallelism", render.imageSpace ? "image" : "object"},
        {"buffer_size", render.pipeline.bufferSize},
        {"segment_bytes", raySegmentBytes()},
        {"load_ms", t.loadMs},
        {"preprocess_ms", t.preprocessMs},
        {"frames", std::move(frames)},
        {"frame_ms_median", t.medianFrameMs},
        {"tets_per_second", t.tetsPerSecond},
    };
}

void printSummary(const dist::Communicator& comm, const RenderArgs& a, const RankPlan& plan, const LoadedShare& loaded,
                  const dist::DistributedRenderer& renderer, const RunTimes& t, const OutputSettings& output) {
    const Scene& scene = plan.scene;
    const int frames = scene.orbit.frames;
    const std::string threads =
        plan.options.render.imageSpace
            ? std::to_string(renderer.projectors()) + " threads on image bands"
            : std::to_string(renderer.projectors()) + " projectors + " + std::to_string(renderer.mergers()) + " mergers";
    std::fprintf(output.kind == OutputKind::PngStdout ? stderr : stdout,
                 "ugvr: %s: %zu tets on %d ranks (%s, %s), %dx%d, %d frame%s, %.1f ms/frame median, %.2f M tets/s, "
                 "%s per rank -> %s\n",
                 a.input.c_str(), loaded.local.globalTets, comm.size(), a.mpi.strategy.c_str(), partitionName(plan),
                 scene.width, scene.height, frames, frames == 1 ? "" : "s", t.medianFrameMs, t.tetsPerSecond / 1e6,
                 threads.c_str(), outputDescription(output).c_str());
}

// One step's share made ready and rendered: frame k of a series, or every frame of the orbit.
// On the heap: the renderer keeps references to the share, its surfaces and the transfer function.
struct StepRun {
    std::unique_ptr<LoadedShare> loaded;
    std::unique_ptr<TransferFunction> tf;
    std::unique_ptr<dist::DistributedRenderer> renderer;  // destroyed first
    double preprocessMs = 0;
};

StepRun renderStepOnRanks(const dist::Communicator& comm, const RenderArgs& a, const RankPlan& plan, const StepPlan& steps,
                          std::size_t k, FrameWriter* writer, std::vector<double>& frameMs, nlohmann::json& framesJson) {
    StepRun run;
    run.loaded = std::make_unique<LoadedShare>(loadOnRanks(comm, a, plan, steps, k));
    LoadedShare& loaded = *run.loaded;
    const auto tPre = Clock::now();
    Scene scene = plan.scene;
    // The NaN substitute, as the colormap, the same on every rank (the shares hold no NaN any more).
    dist::collectively(comm, [&] {
        resolveStepColormap(scene, loaded.local.mesh, steps.range);
        applyNanColor(loaded.local.mesh, scene);
    });
    run.tf = std::make_unique<TransferFunction>(renderedTransferFunction(scene));
    run.renderer = std::make_unique<dist::DistributedRenderer>(comm, loaded.local, *run.tf, plan.options);
    dist::collectively(comm, [&] { run.renderer->setSurfaces(loaded.surfaces.get(), scene.surfaces); });
    run.preprocessMs = msSince(tPre);
    const int first = steps.series ? static_cast<int>(k) : 0;
    const int end = steps.series ? first + 1 : scene.orbit.frames;
    renderFramesOnRanks(comm, a, plan, scene, *run.renderer, loaded.local.globalBounds, writer, first, end, frameMs, framesJson);
    return run;
}

int renderOnRanks(const dist::Communicator& comm, const RenderArgs& a) {
    const bool root = comm.rank() == 0;
    RankPlan plan = planOnRanks(comm, a);
    const StepPlan steps = planSteps(comm, a, plan);
    const OutputSettings output = outputSettings(a, plan.scene);
    std::unique_ptr<FrameWriter> writer;  // rank 0's
    dist::collectively(comm, [&] {
        if (root) writer = std::make_unique<FrameWriter>(makeFrameSink(output, plan.scene.width, plan.scene.height));
    });
    std::vector<double> frameMs;
    nlohmann::json framesJson = nlohmann::json::array();
    RunTimes t;
    StepRun last;
    for (std::size_t k = 0; k < steps.steps; ++k) {
        last = {};  // the step before's share and renderer freed before the next is read
        last = renderStepOnRanks(comm, a, plan, steps, k, writer.get(), frameMs, framesJson);
        t.loadMs += last.loaded->loadMs;
        t.preprocessMs += last.preprocessMs;
    }
    dist::collectively(comm, [&] {
        if (root) writer->finish();
    });

    t.medianFrameMs = median(frameMs);
    t.tetsPerSecond = t.medianFrameMs > 0 ? double(last.loaded->local.globalTets) / (t.medianFrameMs / 1000.0) : 0;
    dist::collectively(comm, [&] {
        if (!root || a.stats.empty()) return;
        writeTextAtomically(a.stats, statsJson(comm, a, plan, *last.loaded, *last.renderer, t, std::move(framesJson)).dump(2) + "\n");
    });
    if (root && !a.quiet) printSummary(comm, a, plan, *last.loaded, *last.renderer, t, output);
    return 0;
}

} // namespace

int runRenderDistributed(const RenderArgs& a) {
    const dist::Communicator comm = dist::Communicator::world();
    try {
        return renderOnRanks(comm, a);
    } catch (const dist::RankFailure& e) {
        if (comm.rank() == 0) std::fprintf(stderr, "ugvr: error: %s\n", e.what());
        return 1;
    }
}

#endif

} // namespace ugvr::cli
