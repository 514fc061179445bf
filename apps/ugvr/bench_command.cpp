// ugvr bench: the paper's experiments (section 3.6) in one process: the cross product of parameter sweeps,
// each configuration over N views after a warm-up frame, one CSV row per configuration.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "commands.h"
#include "input_checks.h"
#include "progress.h"
#include "render_args.h"
#include "ugvr/colormap.h"
#include "ugvr/camera_path.h"
#include "ugvr/error.h"
#include "ugvr/isa.h"
#include "ugvr/mesh_io.h"
#include "ugvr/partition.h"
#include "ugvr/renderer.h"
#include "ugvr/scene.h"
#include "ugvr/transfer_function.h"
#include "ugvr/view.h"

namespace ugvr::cli {
namespace fs = std::filesystem;

void addBenchCommand(CLI::App& app, BenchArgs& a) {
    CLI::App* cmd = app.add_subcommand("bench", "Time the renderer over parameter sweeps (the paper's experiments) into CSV");
    cmd->add_option("INPUT", a.input, "mesh file (.vtu, .pvtu, .vtk, .msh; a .pvd: its first step)")->required();
    cmd->add_option("--scene", a.scene, "scene file")->required();
    cmd->add_option("--sweep", a.sweeps,
                    "NAME=V1,V2,... (repeatable; cross product). Names: projectors, mergers, threads (as render --threads: "
                    "image-space bands unless parallelism or a pipeline knob is swept too), buffer-size, "
                    "merger-queue-size, kd-levels, pool (on/off), pool-mb, queue-order (view/alternate), parallelism "
                    "(object/image), band-rows, cell-order (auto/visibility/kd), early-termination (on/off), surfaces "
                    "(none/walls/boundary, coloured as the scene's surfaces), width, height, size (WxH)");
    cmd->add_option("--views", a.views, "views per configuration, turning by the scene's orbit azimuth (default: the orbit's frames)")
        ->check(CLI::Range(1, 10000));
    cmd->add_option("--repeat", a.repeat, "frames per view (default 1)")->check(CLI::Range(1, 1000));
    cmd->add_option("--rounds", a.rounds,
                    "run the whole sweep this many times, configurations interleaved, so that a machine that slows down "
                    "for a while slows every configuration alike (default 1)")
        ->check(CLI::Range(1, 1000));
    cmd->add_option("--interleave", a.interleave,
                    "configs (default): each configuration renders all its views in turn; frames: all configurations' "
                    "renderers live at once and each view is rendered by each configuration in turn, so that "
                    "speedup_paired compares frames rendered back to back")
        ->check(CLI::IsMember({"configs", "frames"}));
    cmd->add_option("--csv", a.csv, "output CSV")->required();
    cmd->add_option("--plot", a.plot, "also plot median frame time against the first sweep (PNG, needs gnuplot)");
    cmd->add_option("--field", a.field, "array to render (overrides the scene)");
    cmd->add_option("--label", a.label, "free text copied into every row (e.g. the scene's name)");
    cmd->add_flag("--quiet", a.quiet, "no progress on stderr");
    addIsaOption(*cmd, a.isa);
}

namespace {

struct Config {
    std::map<std::string, std::string> swept;  // name -> value, as given
    int projectors = 1, mergers = 1, threads = 0;
    int bufferSize = 4096, queueSize = 1024, kdLevels = -1;
    bool pool = true;
    bool earlyTermination = true;
    double poolMB = 0;  // 0: the default
    QueueOrder order = QueueOrder::View;
    CellOrder cellOrder = CellOrder::Auto;
    std::string parallelism = "auto";  // swept: object or image
    bool imageSpace = false, pipelineSwept = false;
    int bandRows = 0;
    int width = 0, height = 0;
    std::string surfaces;  // swept: none, walls or boundary; empty: the scene's
};

const std::vector<std::string> kSweepable = {"projectors", "mergers",    "threads",    "buffer-size", "merger-queue-size",
                                             "kd-levels",  "pool",       "queue-order", "width",      "height",
                                             "size",       "pool-mb",    "parallelism", "band-rows",
                                             "cell-order", "early-termination", "surfaces"};

int parseInt(const std::string& name, const std::string& v, int lo, int hi) {
    try {
        std::size_t used = 0;
        const long x = std::stol(v, &used);
        if (used != v.size() || x < lo || x > hi) throw std::invalid_argument(v);
        return static_cast<int>(x);
    } catch (const std::exception&) {
        throw UsageError("--sweep " + name + ": '" + v + "' is not an integer in [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "]");
    }
}

void apply(Config& c, const std::string& name, const std::string& v) {
    c.swept[name] = v;
    for (const char* knob : {"projectors", "mergers", "buffer-size", "merger-queue-size", "pool", "pool-mb"})
        if (name == knob) c.pipelineSwept = true;
    if (name == "projectors") c.projectors = parseInt(name, v, 1, 1024);
    else if (name == "mergers") c.mergers = parseInt(name, v, 0, 1024);
    else if (name == "threads") c.threads = parseInt(name, v, 1, 1024);
    else if (name == "buffer-size") c.bufferSize = parseInt(name, v, 1, 1 << 24);
    else if (name == "merger-queue-size") c.queueSize = parseInt(name, v, 1, 1 << 24);
    else if (name == "kd-levels") c.kdLevels = parseInt(name, v, 0, kMaxKdLevels);
    else if (name == "width") c.width = parseInt(name, v, 1, kMaxImageSide);
    else if (name == "height") c.height = parseInt(name, v, 1, kMaxImageSide);
    else if (name == "size") {
        const auto x = v.find('x');
        if (x == std::string::npos) throw UsageError("--sweep size: '" + v + "' is not WxH");
        c.width = parseInt(name, v.substr(0, x), 1, kMaxImageSide);
        c.height = parseInt(name, v.substr(x + 1), 1, kMaxImageSide);
    } else if (name == "pool-mb") {
        if (!parsePositiveMiB(v, c.poolMB) || !(c.poolMB < 1e6))
            throw UsageError("--sweep pool-mb: '" + v + "' is not a size in MiB > 0");
    } else if (name == "pool") {
        if (v != "on" && v != "off") throw UsageError("--sweep pool: expected on or off, got '" + v + "'");
        c.pool = v == "on";
    } else if (name == "parallelism") {
        if (v != "object" && v != "image") throw UsageError("--sweep parallelism: expected object or image, got '" + v + "'");
        c.parallelism = v;
    } else if (name == "band-rows") {
        c.bandRows = parseInt(name, v, 1, kMaxImageSide);
    } else if (name == "cell-order") {
        if (v != "auto" && v != "visibility" && v != "kd")
            throw UsageError("--sweep cell-order: expected auto, visibility or kd, got '" + v + "'");
        c.cellOrder = parseCellOrder(v);
    } else if (name == "early-termination") {
        if (v != "on" && v != "off") throw UsageError("--sweep early-termination: expected on or off, got '" + v + "'");
        c.earlyTermination = v == "on";
    } else if (name == "surfaces") {
        if (v != "none" && v != "walls" && v != "boundary")
            throw UsageError("--sweep surfaces: expected none, walls or boundary, got '" + v + "'");
        c.surfaces = v;
    } else if (name == "queue-order") {
        if (v != "view" && v != "alternate") throw UsageError("--sweep queue-order: expected view or alternate, got '" + v + "'");
        c.order = v == "alternate" ? QueueOrder::Alternate : QueueOrder::View;
    }
}

std::string machineModel() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            std::string m = colon == std::string::npos ? line : line.substr(colon + 1);
            m.erase(0, m.find_first_not_of(' '));
            return m;
        }
    return "unknown";
}

std::string gitRevision() {
    std::string rev;
    if (FILE* p = ::popen("git -C \"" UGVR_SOURCE_DIR "\" rev-parse --short HEAD 2>/dev/null", "r")) {
        char buf[64];
        if (std::fgets(buf, sizeof buf, p)) rev = buf;
        ::pclose(p);
    }
    while (!rev.empty() && (rev.back() == '\n' || rev.back() == ' ')) rev.pop_back();
    return rev.empty() ? UGVR_GIT_REVISION : rev;
}

std::string csvQuote(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n == 0 ? 0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}


using Sweep = std::pair<std::string, std::vector<std::string>>;  // name, values

void checkBenchPaths(const BenchArgs& a) {
    std::error_code ec;
    if (fs::is_directory(a.input, ec)) throw UsageError(a.input + ": is a directory, expected a mesh file");
    for (const std::string* out : {&a.csv, &a.plot}) {
        if (out->empty()) continue;
        fs::path folder = fs::path(*out).parent_path();
        if (folder.empty()) folder = ".";
        if (!fs::is_directory(folder, ec)) throw UsageError(*out + ": the folder " + folder.string() + " does not exist");
    }
}

// "NAME=V1,V2,..." for each --sweep.
std::vector<Sweep> parseSweeps(const std::vector<std::string>& given) {
    std::vector<Sweep> sweeps;
    for (const std::string& s : given) {
        const auto eq = s.find('=');
        if (eq == std::string::npos) throw UsageError("--sweep '" + s + "': expected NAME=V1,V2,...");
        const std::string name = s.substr(0, eq);
        if (std::find(kSweepable.begin(), kSweepable.end(), name) == kSweepable.end())
            throw UsageError("--sweep: unknown parameter '" + name + "'");
        std::vector<std::string> values;
        std::stringstream list(s.substr(eq + 1));
        for (std::string v; std::getline(list, v, ',');)
            if (!v.empty()) values.push_back(v);
        if (values.empty()) throw UsageError("--sweep " + name + ": no values");
        sweeps.push_back({name, values});
    }
    return sweeps;
}

// The cross product of the sweeps, the first varying slowest.
std::vector<Config> crossProduct(const std::vector<Sweep>& sweeps) {
    std::vector<Config> configs{Config{}};
    for (const auto& [name, values] : sweeps) {
        std::vector<Config> next;
        for (const Config& c : configs)
            for (const std::string& v : values) {
                Config d = c;
                apply(d, name, v);
                next.push_back(d);
            }
        configs = next;
    }
    return configs;
}

// What a configuration measured, summed over its rounds.
struct Row {
    Config config;
    int levels = 0;
    std::vector<double> ms;
    double segments = 0, merged = 0, terminated = 0, peakLive = 0, peakPool = 0;
    std::vector<double> busyPct;
};

// The configurations' renderers over the rounds: each configuration is prepared (its partition, surfaces and
// renderer, a warm-up frame), measured view by view, and finished (its busy share added, the renderer freed).
class BenchSession {
public:
    BenchSession(const BenchArgs& a, const Scene& scene, const TetMesh& mesh, const TransferFunction& tf,
                 const std::vector<Config>& configs)
        : a_(a), scene_(scene), mesh_(mesh), tf_(tf), configs_(configs), rows_(configs.size()), live_(configs.size()),
          rounds_(std::max(1, a.rounds)) {}

    // Every round, configuration after configuration or (--interleave frames) view after view.
    void run(int views, Progress& progress) {
        int done = 0;
        for (int round = 0; round < rounds_; ++round) {
            if (a_.interleave == "frames") {
                // Every configuration's renderer at once, each view rendered by each in turn: a machine that slows
                // down for a while slows the frames of one view alike, and the paired ratios cancel it.
                for (std::size_t ci = 0; ci < configs_.size(); ++ci) prepare(ci);
                for (int v = 0; v < views; ++v) {
                    for (std::size_t ci = 0; ci < configs_.size(); ++ci) measure(ci, v);
                    progress.bar("benchmarking", ++done, views * rounds_);
                }
                for (std::size_t ci = 0; ci < configs_.size(); ++ci) finish(ci);
            } else {
                for (std::size_t ci = 0; ci < configs_.size(); ++ci) {
                    prepare(ci);
                    for (int v = 0; v < views; ++v) measure(ci, v);
                    finish(ci);
                    progress.bar("benchmarking", ++done, static_cast<int>(configs_.size()) * rounds_);
                }
            }
        }
        for (Row& row : rows_) {  // per-frame means over every view of every round
            const double n = double(row.ms.size());
            row.segments /= n;
            row.merged /= n;
            row.terminated /= n;
        }
    }
    [[nodiscard]] const std::vector<Row>& rows() const { return rows_; }

private:
    // One configuration's renderer for a round, with its busy and wall time so far.
    struct Live {
        std::unique_ptr<Renderer> renderer;
        int width = 0, height = 0;
        Image image;  // reused across frames, as render does
        std::vector<double> busy, wall;
    };

    const SurfaceMesh* surfacesOf(const Config& c) {
        SurfacesSpec spec = scene_.surfaces;
        if (!c.surfaces.empty()) spec.source = parseSurfaceSource(c.surfaces, "", spec.file);
        const std::string key = spec.source == SurfacesSpec::Source::File ? spec.file : c.surfaces.empty() ? "scene" : c.surfaces;
        auto& m = surfaceMeshes_[key];
        if (!m) m = loadSurfaces(spec, mesh_, true);
        return m.get();
    }

    static RenderOptions renderOptions(const Config& c) {
        RenderOptions o;
        o.projectors = c.projectors;
        o.pipeline.mergers = c.mergers;
        o.pipeline.bufferSize = c.bufferSize;
        o.pipeline.mergerQueueSize = c.queueSize;
        o.pipeline.usePool = c.pool;
        o.pipeline.poolMB = c.poolMB;
        o.queueOrder = c.order;
        o.cellOrder = c.cellOrder;
        o.earlyTermination = c.earlyTermination;
        o.imageSpace = c.imageSpace;
        o.bands.rows = c.bandRows;
        return o;
    }

    void prepare(std::size_t ci) {
        Config c = configs_[ci];
        if (c.threads > 0) chooseThreads(c.threads, c.projectors, c.mergers);
        // As ugvr render: threads and none of the projector/merger pipeline's own knobs give image-space bands.
        c.imageSpace = chooseImageSpace(c.parallelism, c.pipelineSwept || c.threads == 0);
        if (c.imageSpace) c.mergers = 0;  // the threads project and merge
        const int levels = c.kdLevels >= 0 ? c.kdLevels : defaultKdLevels(mesh_.tetCount());
        auto& part = partitions_[levels];
        if (!part) part = std::make_unique<Partition>(buildPartition(mesh_, levels));
        Live& l = live_[ci];
        l.renderer = std::make_unique<Renderer>(*part, tf_, renderOptions(c));
        l.renderer->setSurfaces(surfacesOf(c), scene_.surfaces);
        l.width = c.width ? c.width : scene_.width;
        l.height = c.height ? c.height : scene_.height;
        rows_[ci].config = c;
        rows_[ci].levels = levels;
        FrameStats st;
        l.renderer->renderFrame(makeView(scene_.camera, l.width, l.height), l.image, &st);  // warm-up
        l.busy.assign(st.threads.size(), 0.0);
        l.wall.assign(st.threads.size(), 0.0);
    }

    void measure(std::size_t ci, int v) {
        Live& l = live_[ci];
        Row& row = rows_[ci];
        const View view = makeView(frameCamera(scene_, v), l.width, l.height);
        FrameStats st;
        for (int r = 0; r < std::max(1, a_.repeat); ++r) {
            l.renderer->renderFrame(view, l.image, &st);
            row.ms.push_back(st.ms);
            row.segments += double(st.segments);
            row.merged += double(st.segmentsMergedOnArrival);
            row.terminated += double(st.segmentsTerminated);
            row.peakLive = std::max(row.peakLive, double(st.peakLiveIntervals));
            row.peakPool = std::max(row.peakPool, double(st.peakPoolBytes));
            for (std::size_t t = 0; t < st.threads.size() && t < l.busy.size(); ++t) {
                l.busy[t] += st.threads[t].busyMs;
                l.wall[t] += st.ms;
            }
        }
    }

    void finish(std::size_t ci) {
        Live& l = live_[ci];
        Row& row = rows_[ci];
        if (row.busyPct.empty()) row.busyPct.assign(l.busy.size(), 0.0);
        for (std::size_t t = 0; t < l.busy.size(); ++t)
            row.busyPct[t] += (l.wall[t] > 0 ? 100.0 * l.busy[t] / l.wall[t] : 0) / rounds_;
        l.renderer.reset();
        l.image = Image{};
    }

    const BenchArgs& a_;
    const Scene& scene_;
    const TetMesh& mesh_;
    const TransferFunction& tf_;
    const std::vector<Config>& configs_;
    std::vector<Row> rows_;
    std::vector<Live> live_;
    int rounds_;
    std::map<int, std::unique_ptr<Partition>> partitions_;                  // by k-d levels, built once each
    std::map<std::string, std::unique_ptr<SurfaceMesh>> surfaceMeshes_;  // by source, extracted once each
};

int threadsOf(const Config& c) { return c.threads > 0 ? c.threads : c.projectors + c.mergers; }

// The smallest configuration (fewest threads; the paper: 1 projector and 1 merger), threads counted as P + M, or
// N for --threads N: what speedup and efficiency are against.
std::size_t baseRow(const std::vector<Row>& rows) {
    std::size_t base = 0;
    for (std::size_t i = 1; i < rows.size(); ++i)
        if (threadsOf(rows[i].config) < threadsOf(rows[base].config)) base = i;
    return base;
}

// The paired speedup: the median over frames of the base's time for that frame (same round, view and repeat)
// over this configuration's. With --interleave frames the two were rendered back to back.
double pairedSpeedup(const Row& r, const Row& base) {
    std::vector<double> ratio;
    for (std::size_t k = 0; k < r.ms.size() && k < base.ms.size(); ++k)
        if (r.ms[k] > 0) ratio.push_back(base.ms[k] / r.ms[k]);
    return median(ratio);
}

std::string benchCsv(const BenchArgs& a, const std::vector<Sweep>& sweeps, const std::vector<Row>& rows, const Scene& scene,
                     const TetMesh& mesh, int views) {
    const std::size_t base = baseRow(rows);
    const double baseMs = median(rows[base].ms);
    const int baseThreads = threadsOf(rows[base].config);
    const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const std::string model = machineModel(), revision = gitRevision();
    const bool byFrame = a.interleave == "frames";
    std::ostringstream csv;
    for (const auto& [name, values] : sweeps) csv << "sweep_" << name << ",";
    csv << "label,projectors,mergers,threads,buffer_size,merger_queue_size,kd_levels,pool,queue_order,width,height,views,"
           "frames,frame_ms_median,frame_ms_min,frame_ms_max,tets,tets_per_second,segments_per_frame,"
           "segments_merged_on_arrival,peak_live_intervals,peak_pool_bytes,busy_pct,speedup,parallel_efficiency,"
           "base_config,cores,cpu_model,git_revision,parallelism,band_rows,cell_order,early_termination,"
           "segments_terminated,speedup_paired,parallel_efficiency_paired,interleave,kernels\n";
    for (const Row& r : rows) {
        const Config& c = r.config;
        const double med = median(r.ms);
        const double mn = *std::min_element(r.ms.begin(), r.ms.end()), mx = *std::max_element(r.ms.begin(), r.ms.end());
        const double speedup = med > 0 ? baseMs / med : 0;
        const double eff = speedup * baseThreads / threadsOf(c);
        const double paired = pairedSpeedup(r, rows[base]);
        std::ostringstream busy;
        for (std::size_t t = 0; t < r.busyPct.size(); ++t) busy << (t ? " " : "") << std::lround(r.busyPct[t]);
        for (const auto& [name, values] : sweeps) csv << csvQuote(c.swept.at(name)) << ",";
        char line[1024];
        std::snprintf(line, sizeof line,
                      "%s,%d,%d,%d,%d,%d,%d,%s,%s,%d,%d,%d,%zu,%.3f,%.3f,%.3f,%zu,%.0f,%.0f,%.0f,%.0f,%.0f,%s,%.4f,%.4f,%s,%d,%s,%s,%s,%d,%s,%s,%.0f,%.4f,%.4f,%s,%s\n",
                      csvQuote(a.label).c_str(), c.projectors, c.mergers, threadsOf(c), c.bufferSize, c.queueSize, r.levels,
                      c.pool ? "on" : "off", c.order == QueueOrder::View ? "view" : "alternate",
                      c.width ? c.width : scene.width, c.height ? c.height : scene.height, views, r.ms.size(), med, mn, mx,
                      mesh.tetCount(), med > 0 ? mesh.tetCount() / (med / 1000) : 0.0, r.segments, r.merged, r.peakLive,
                      r.peakPool, busy.str().c_str(), speedup, eff,
                      csvQuote("P" + std::to_string(rows[base].config.projectors) + "M" +
                               std::to_string(rows[base].config.mergers))
                          .c_str(),
                      hardware, csvQuote(model).c_str(), csvQuote(revision).c_str(), c.imageSpace ? "image" : "object",
                      c.bandRows, cellOrderName(c.cellOrder), c.earlyTermination ? "on" : "off", r.terminated, paired, paired * baseThreads / threadsOf(c),
                      byFrame ? "frames" : "configs", isaName(activeIsa()));
        csv << line;
    }
    return csv.str();
}

void writeCsvFile(const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp";
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw InputError(path + ": cannot write");
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw InputError(path + ": cannot write: " + ec.message());
}

// --plot: the median frame time over the first sweep's values, through gnuplot.
void plotCsv(const BenchArgs& a, const std::vector<Sweep>& sweeps) {
    if (sweeps.empty()) throw UsageError("--plot needs at least one --sweep");
    const std::string x = sweeps.front().first;
    const int column = 1;  // the first sweep's column
    const int yColumn = static_cast<int>(sweeps.size()) + 14;  // frame_ms_median
    std::ostringstream gp;
    gp << "set terminal pngcairo size 800,500\nset output '" << a.plot << "'\nset datafile separator ','\n"
       << "set key off\nset grid\nset xlabel '" << x << "'\nset ylabel 'median frame time (ms)'\n"
       << "set title '" << (a.label.empty() ? a.input : a.label) << "'\n"
       << "plot '" << a.csv << "' every ::1 using " << column << ":" << yColumn << " with linespoints pt 7\n";
    const std::string script = a.plot + ".gp";
    std::ofstream(script) << gp.str();
    const std::string cmd = "gnuplot '" + script + "'";
    const int rc = std::system(cmd.c_str());
    std::error_code ec;
    fs::remove(script, ec);
    if (rc != 0) throw InputError(a.plot + ": gnuplot failed (is gnuplot installed? scripts/install-deps.sh with UGVR_WITH_BENCH_TOOLS=1)");
}

} // namespace

int runBench(const BenchArgs& a) {
    applyIsaOption(a.isa);
    checkBenchPaths(a);
    const std::vector<Sweep> sweeps = parseSweeps(a.sweeps);
    const std::vector<Config> configs = crossProduct(sweeps);

    Scene scene = loadScene(a.scene);
    if (!a.field.empty()) scene.field = a.field;
    if (scene.field.empty()) throw UsageError("no field to render: give --field NAME or the scene's \"field\"");
    Progress progress(!a.quiet && stderrIsTerminal());
    progress.phase("loading " + a.input);
    const TetMesh mesh = buildTetMesh(readGrid(a.input), FieldSelection{scene.field, scene.component});
    resolveColormap(scene, mesh.scalarMin, mesh.scalarMax);
    progress.done();
    const TransferFunction tf(scene.transferFunction);
    const int views = a.views > 0 ? a.views : scene.orbit.frames;

    BenchSession session(a, scene, mesh, tf, configs);
    session.run(views, progress);
    progress.finishBar();
    const std::vector<Row>& rows = session.rows();

    writeCsvFile(a.csv, benchCsv(a, sweeps, rows, scene, mesh, views));
    if (!a.plot.empty()) plotCsv(a, sweeps);
    if (!a.quiet) {
        const Config& base = rows[baseRow(rows)].config;
        std::printf("ugvr bench: %zu configurations x %d views -> %s (base %s: %.1f ms)\n", rows.size(), views, a.csv.c_str(),
                    ("P" + std::to_string(base.projectors) + "M" + std::to_string(base.mergers)).c_str(),
                    median(rows[baseRow(rows)].ms));
    }
    return 0;
}

} // namespace ugvr::cli
