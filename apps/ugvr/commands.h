#pragma once
// The ugvr subcommands. Each registers its options on a CLI11 app and runs after parsing; errors are thrown
// as InputError / UsageError and turned into exit status 1 by main.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "annotation_options.h"
#include "input_series.h"

namespace ugvr::cli {

// Options that matter only under mpirun (apps/ugvr/mpi_render.cpp, docs/distributed.md).
struct DistributedArgs {
    std::string strategy = "segments", partition, load = "root";
    int blockCells = 64, receiveBuffers = 0;
};

// The options that choose or adjust the scene, with or without --scene (apps/ugvr/scene_setup.cpp).
struct LookArgs {
    std::string component;  // --component N|magnitude; empty: the scene's
    std::string view;       // --view +x|-x|+y|-y|+z|-z|iso; empty: the scene's camera (or the automatic one)
    double zoom = 1, azimuth = 0, elevation = 0;
    std::string range;      // --range MIN,MAX
    std::string colormap;   // --colormap NAME
    std::string nanColor;   // --nan-color R,G,B[,A]|preset
};

struct RenderArgs {
    std::string input, scene, output, field, stats;
    int width = 0, height = 0;  // 0: from the scene
    int threads = 0, projectors = 0, mergers = 0;
    int bufferSize = 4096, mergerQueueSize = 1024;
    int kdLevels = -1;          // -1: from the cell count
    std::string maxMemory;      // --max-memory SIZE ("": 80 % of the memory available)
    double poolMB = 0;
    bool noPool = false;
    bool noEarlyTermination = false;
    std::string queueOrder = "view";
    std::string cellOrder = "auto";
    int frames = 0;             // 0: from the scene's orbit
    int orbit = 0;              // --orbit N: a full turn in N frames
    int quality = 90;           // --quality: JPEG
    int fps = 30, crf = -1;     // --fps, --crf: video (crf -1: the codec's default)
    int tileSize = 16;
    std::string parallelism = "auto";
    bool pipelineOptionGiven = false;  // --buffer-size, --merger-queue-size, --pool-mb, --no-pool or --tile-size
    int bandRows = 0;
    bool quiet = false, reference = false, alpha = false;
    std::string isa;  // --isa: forces the kernels (else UGVR_ISA, else the best the processor runs)
    std::string surfaces, surfaceColor;  // --surfaces, --surface-color: over the scene's surfaces
    bool surfaceEdges = false;           // --surface-edges
    AnnotationArgs annotation;           // --legend, --title, --axes, --font
    std::string camera;  // --camera FILE.pvcc: ParaView's camera over the scene's
    std::string pvcc;    // ugvr scene --pvcc FILE.pvcc: the camera written for ParaView
    DistributedArgs mpi;
    LookArgs look;
    InputArgs in;  // INPUT..., --time, --time-index, --merge-points (`input` is the first)
};
void addRenderCommand(CLI::App& app, RenderArgs& args);
int runRender(const RenderArgs& args);

// `ugvr scene`: the scene `ugvr render` would use, as JSON on stdout (the render options that shape it).
void addSceneCommand(CLI::App& app, RenderArgs& args);
int runScene(const RenderArgs& args);

struct InfoArgs {
    std::string input;
    InputArgs in;
};
void addInfoCommand(CLI::App& app, InfoArgs& args);
int runInfo(const InfoArgs& args);

struct BenchArgs {
    std::string input, scene, csv, plot, field, label;
    std::string interleave = "configs";
    std::vector<std::string> sweeps;
    int views = 0, repeat = 1, rounds = 1;
    bool quiet = false;
    std::string isa;
};
void addBenchCommand(CLI::App& app, BenchArgs& args);
int runBench(const BenchArgs& args);

// `ugvr serve` (docs/viewer.md): the mesh options, --scene, --field and --threads as `render` takes them.
struct ServeArgs {
    RenderArgs render;
    std::string host = "127.0.0.1";
    int port = 8080;
};
void addServeCommand(CLI::App& app, ServeArgs& args);
int runServe(const ServeArgs& args);

// --isa NAME on a subcommand, and its effect (setActiveIsa; a name the processor cannot run is a UsageError).
void addIsaOption(CLI::App& command, std::string& isa);
void applyIsaOption(const std::string& isa);
// `ugvr --version`: the version, the processor's features and the kernels chosen.
std::string versionText();

} // namespace ugvr::cli
