// `ugvr render` under mpirun against the single-process renderer: both strategies, 1 to 8 ranks, 1 or 2
// threads per rank, several frames, ranks without cells, and ranks that fail. Every run is wrapped in
// `timeout`, so a hang fails the test instead of the test run.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_meshes.h"
#include "test_support.h"
#include "ugvr/image.h"

namespace ugvr {
namespace {

namespace fs = std::filesystem;

// CI runs as root; Open MPI refuses that unless told twice.
const bool kRootAllowed = [] {
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    return true;
}();

std::string quote(const std::string& s) { return "'" + s + "'"; }

struct Result {
    int status = -1;
    std::string output;  // stdout and stderr
};

Result run(const std::string& command, const fs::path& log) {
    Result r;
    const std::string full = command + " > " + quote(log.string()) + " 2>&1";
    const int raw = std::system(full.c_str());
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    r.output = ss.str();
    return r;
}

// Long enough for an oversubscribed 8-rank run on a busy 2-core machine; short against a hang.
constexpr int kTimeoutSeconds = 120;

std::string mpirun(int ranks) {
    return "timeout -k 5 " + std::to_string(kTimeoutSeconds) + " " + UGVR_MPIEXEC + " --oversubscribe --bind-to none -np " +
           std::to_string(ranks) + " ";
}
std::string ugvr() { return quote(UGVR_BINARY); }

void writeCubeVtu(const fs::path& path, const TetMesh& m) {
    std::ofstream out(path);
    char num[96];
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
        << "<UnstructuredGrid><Piece NumberOfPoints=\"" << m.pointCount() << "\" NumberOfCells=\"" << m.tetCount() << "\">\n"
        << "<PointData Scalars=\"f\"><DataArray type=\"Float64\" Name=\"f\" format=\"ascii\">\n";
    for (double s : m.scalars) {
        std::snprintf(num, sizeof num, "%.17g ", s);
        out << num;
    }
    out << "\n</DataArray></PointData>\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < m.pointCount(); ++i) {
        std::snprintf(num, sizeof num, "%.17g %.17g %.17g\n", m.x[i], m.y[i], m.z[i]);
        out << num;
    }
    out << "</DataArray></Points>\n<Cells><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
    for (const auto& t : m.tets) out << t[0] << ' ' << t[1] << ' ' << t[2] << ' ' << t[3] << '\n';
    out << "</DataArray><DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < m.tetCount(); ++i) out << 4 * (i + 1) << ' ';
    out << "\n</DataArray><DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < m.tetCount(); ++i) out << "10 ";
    out << "\n</DataArray></Cells></Piece></UnstructuredGrid></VTKFile>\n";
}

// An oracle-style cube: jittered and shuffled Kuhn tetrahedra, scalar linear in position, opacity nodes that
// are not colour nodes.
fs::path writeCube(const test::TempDir& dir, int n, const std::string& name = "cube.vtu") {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = n;
    spec.jitter = n > 1 ? 0.15 : 0;
    spec.shuffle = true;
    const TetMesh mesh = test::boxGridMesh(spec, [](double x, double y, double z) { return 0.4 * x - 0.3 * y + 0.25 * z + 0.1; });
    const fs::path p = dir / name;
    writeCubeVtu(p, mesh);
    return p;
}

struct Camera {
    std::array<double, 3> eye{2.6, -3.1, 2.2}, focal{0, 0, 0};
    double angle = 40;
};

fs::path writeScene(const test::TempDir& dir, const std::string& name, int w, int h, const Camera& c, int frames = 1,
                    bool dense = false) {
    nlohmann::json j = {
        {"field", "f"},
        {"width", w},
        {"height", h},
        {"background", {0.1, 0.15, 0.2}},
        {"camera", {{"position", c.eye}, {"focal_point", c.focal}, {"view_up", {0, 0, 1}}, {"view_angle_deg", c.angle}}},
        {"transfer_function",
         {{"color_points", {{-1, 0.1, 0.3, 0.9}, {0.2, 0.9, 0.9, 0.8}, {1, 0.9, 0.2, 0.1}}},
          {"opacity_points", {{-1, 0.9}, {-0.4, 0.1}, {0.0, 0.02}, {0.35, 0.5}, {1, 1.0}}},
          {"unit_distance", 0.6}}},
        {"orbit", {{"frames", frames}, {"azimuth_deg", 50}}},
    };
    if (dense) {  // most of every ray lies behind an opaque front: early ray termination drops it
        j["transfer_function"]["opacity_points"] = {{-1, 1.0}, {0.0, 0.6}, {1, 1.0}};
        j["transfer_function"]["unit_distance"] = 0.05;
    }
    const fs::path p = dir / name;
    std::ofstream(p) << j.dump(1);
    return p;
}

std::string framePath(const fs::path& base, int k, int frames) {
    if (frames <= 1) return base.string();
    char suffix[32];
    std::snprintf(suffix, sizeof suffix, "-%04d", k);
    return (base.parent_path() / (base.stem().string() + suffix + base.extension().string())).string();
}

// Largest difference of two 8-bit images, in 1/255 units.
int maxDifference(const std::string& a, const std::string& b) {
    const Image8 x = readPng(a), y = readPng(b);
    if (x.width != y.width || x.height != y.height || x.channels != y.channels) return 256;
    int d = 0;
    for (std::size_t i = 0; i < x.bytes.size(); ++i) d = std::max(d, std::abs(int(x.bytes[i]) - int(y.bytes[i])));
    return d;
}

// Not just the background: the comparison must have something to compare (a tenth of the pixels at least).
bool hasContent(const std::string& path, const fs::path& scene) {
    std::ifstream in(scene);
    const auto background = nlohmann::json::parse(in).value("background", std::array<double, 3>{0, 0, 0});
    const Image8 x = readPng(path);
    std::size_t changed = 0;
    for (std::size_t i = 0; i + 2 < x.bytes.size(); i += 3)
        for (int c = 0; c < 3; ++c)
            if (std::abs(int(x.bytes[i + c]) - int(std::lround(background[c] * 255))) > 8) {
                ++changed;
                break;
            }
    return changed > x.bytes.size() / 3 / 10;
}

struct Render {
    fs::path mesh, scene;
    int frames = 1;
};

// Renders single-process once, then under mpirun, and compares every frame.
void expectSameAsSingleProcess(const test::TempDir& dir, const Render& r, int ranks, int threads, const std::string& extra,
                               const std::string& tag, nlohmann::json* stats = nullptr, const std::string& singleExtra = "") {
    const fs::path reference = dir / ("single-" + tag + ".png");
    const Result single = run(ugvr() + " render " + quote(r.mesh.string()) + " --scene " + quote(r.scene.string()) + " -o " +
                                  quote(reference.string()) + " --threads 2 --quiet " + singleExtra,
                              dir / ("single-" + tag + ".log"));
    ASSERT_EQ(single.status, 0) << single.output;
    const fs::path out = dir / ("mpi-" + tag + ".png");
    const fs::path statsPath = dir / ("mpi-" + tag + ".json");
    const Result mpi = run(mpirun(ranks) + ugvr() + " render " + quote(r.mesh.string()) + " --scene " + quote(r.scene.string()) +
                               " -o " + quote(out.string()) + " --threads " + std::to_string(threads) + " --stats " +
                               quote(statsPath.string()) + " --quiet " + extra,
                           dir / ("mpi-" + tag + ".log"));
    ASSERT_EQ(mpi.status, 0) << mpi.output;
    for (int k = 0; k < r.frames; ++k) {
        const std::string a = framePath(reference, k, r.frames), b = framePath(out, k, r.frames);
        EXPECT_TRUE(hasContent(a, r.scene)) << a;
        EXPECT_LE(maxDifference(a, b), 1) << tag << " frame " << k << ": " << ranks << " ranks x " << threads << " threads " << extra;
    }
    std::ifstream in(statsPath);
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["ranks"], ranks);
    ASSERT_EQ(j["frames"].size(), std::size_t(r.frames));
    EXPECT_EQ(j["frames"][0]["ranks"].size(), std::size_t(ranks));
    if (stats) *stats = j;
}

class DistributedRender : public ::testing::Test {
protected:
    void SetUp() override {
        cube_.mesh = writeCube(dir_, 10);
        cube_.scene = writeScene(dir_, "cube.json", 72, 60, Camera{});
    }
    test::TempDir dir_;
    Render cube_;
};

TEST_F(DistributedRender, SegmentsRoundRobinMatchesSingleProcess) {
    expectSameAsSingleProcess(dir_, cube_, 1, 1, "", "np1");
    expectSameAsSingleProcess(dir_, cube_, 2, 1, "--mpi-block-cells 300", "np2");
    expectSameAsSingleProcess(dir_, cube_, 3, 2, "--mpi-block-cells 300 --tile-size 8", "np3t2");
    // Tiny buffers and pools: many messages, receivers and pools running dry all the time.
    expectSameAsSingleProcess(dir_, cube_, 4, 1, "--mpi-block-cells 200 --buffer-size 16 --pool-mb 0.01 --mpi-recv-buffers 1", "np4");
}

TEST_F(DistributedRender, SegmentsSpatialMatchesSingleProcess) {
    nlohmann::json stats;
    expectSameAsSingleProcess(dir_, cube_, 3, 1, "--mpi-partition spatial --mpi-load every", "np3", &stats);
    EXPECT_GT(stats["frames"][0]["ranks"][1]["segments_sent"].get<double>(), 0);
}

// The wing drawn with the flow: the walls come from the whole mesh on rank 0 and go to every rank; the segment
// exchange's owners and the composite strategy's regions both stop at them.
TEST_F(DistributedRender, WallsMatchSingleProcessInBothStrategies) {
    const Render wing{test::bundledDataDir() / "onera-m6-small.vtu", test::bundledDataDir() / "onera-small-default.json"};
    const std::string opts = " --width 160 --height 120 --surfaces walls --surface-color field";
    expectSameAsSingleProcess(dir_, wing, 3, 1, "--mpi-block-cells 2000" + opts, "walls-segments", nullptr, opts);
    expectSameAsSingleProcess(dir_, wing, 2, 2, "--mpi-strategy composite --mpi-partition spatial" + opts, "walls-composite", nullptr, opts);
    expectSameAsSingleProcess(dir_, wing, 3, 1, "--mpi-strategy composite --mpi-partition spatial --mpi-load every" + opts,
                              "walls-composite-every", nullptr, opts);
}

TEST_F(DistributedRender, CompositeMatchesSingleProcess) {
    expectSameAsSingleProcess(dir_, cube_, 1, 2, "--mpi-strategy composite", "np1");
    expectSameAsSingleProcess(dir_, cube_, 2, 2, "--mpi-strategy composite", "np2t2");
    expectSameAsSingleProcess(dir_, cube_, 3, 1, "--mpi-strategy composite --mpi-load every", "np3");
    expectSameAsSingleProcess(dir_, cube_, 4, 1, "--mpi-strategy composite", "np4");
}

// (3 ranks above: a prime, one direct-send round.)
TEST_F(DistributedRender, CompositeWithMixedRadixRounds) {
    expectSameAsSingleProcess(dir_, cube_, 6, 1, "--mpi-strategy composite", "np6");  // 2 x 3
}

TEST_F(DistributedRender, CompositeBinarySwapOnEightRanks) {
    expectSameAsSingleProcess(dir_, cube_, 8, 1, "--mpi-strategy composite", "np8");  // 2 x 2 x 2
}

TEST_F(DistributedRender, SeveralFramesWithTheEyeInsideTheMesh) {
    // Frames alternate the exchange's tag sets; an eye inside the cube sees regions on both sides of it.
    Camera inside;
    inside.eye = {0.3, -0.45, 0.2};
    inside.focal = {-0.2, 0.4, -0.1};
    inside.angle = 70;
    const Render r{cube_.mesh, writeScene(dir_, "inside.json", 48, 40, inside, 3), 3};
    expectSameAsSingleProcess(dir_, r, 3, 1, "--mpi-block-cells 300", "seg");
    expectSameAsSingleProcess(dir_, r, 4, 1, "--mpi-strategy composite", "comp");
}

TEST_F(DistributedRender, EarlyTerminationKeepsTheExactImage) {
    // A dense medium: each rank drops what lies behind opaque intervals (the segment exchange's owners whatever
    // rank the segments come from, the composite's ranks inside their regions); the image stays within 1/255 of
    // the single-process image rendered without early termination.
    const Render dense{cube_.mesh, writeScene(dir_, "dense.json", 72, 60, Camera{}, 1, true), 1};
    expectSameAsSingleProcess(dir_, dense, 3, 1, "--mpi-block-cells 300", "dense-seg", nullptr, "--no-early-termination");
    expectSameAsSingleProcess(dir_, dense, 4, 1, "--mpi-strategy composite", "dense-comp", nullptr, "--no-early-termination");
}

TEST_F(DistributedRender, RanksWithoutCellsTerminate) {
    // One cube of six cells: a single round-robin block, so every rank but rank 0 has nothing at all.
    const Render tiny{writeCube(dir_, 1, "tiny.vtu"), writeScene(dir_, "tiny.json", 40, 32, Camera{})};
    nlohmann::json stats;
    expectSameAsSingleProcess(dir_, tiny, 4, 1, "", "seg", &stats);
    EXPECT_EQ(stats["tets_per_rank"][3], 0);
    EXPECT_EQ(stats["frames"][0]["ranks"][3]["segments"], 0);
}

TEST_F(DistributedRender, RanksWithNoCellsInViewTerminate) {
    // A narrow look along x near one edge of the cube: with one region per rank (quarters of the cube, cut
    // across x first), the regions on the far side of the other cut are wholly outside the view.
    Camera corner;
    corner.eye = {4, 0.7, 0.7};
    corner.focal = {0, 0.7, 0.7};
    corner.angle = 8;
    const Render r{cube_.mesh, writeScene(dir_, "corner.json", 40, 40, corner)};
    nlohmann::json stats;
    expectSameAsSingleProcess(dir_, r, 4, 1, "--mpi-partition spatial", "seg", &stats);
    int idle = 0;
    for (const auto& rank : stats["frames"][0]["ranks"]) idle += rank["segments"] == 0;
    EXPECT_EQ(idle, 2) << stats["frames"][0].dump();
    expectSameAsSingleProcess(dir_, r, 4, 1, "--mpi-strategy composite", "comp");
}

TEST_F(DistributedRender, BadFileOnRankZeroEndsTheJob) {
    const fs::path bad = dir_ / "bad.vtu";
    std::ofstream(bad) << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\"><Unstructured";
    const Result r = run(mpirun(3) + ugvr() + " render " + quote(bad.string()) + " --scene " + quote(cube_.scene.string()) +
                             " -o " + quote((dir_ / "x.png").string()) + " --threads 1",
                         dir_ / "bad.log");
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.status, 124) << "timed out: " << r.output;
    EXPECT_NE(r.output.find("ugvr: error: rank 0: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("bad.vtu"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

TEST_F(DistributedRender, AutomaticSceneIsRefusedWithTheWayOut) {
    // The automatic scene needs the whole mesh on every rank; until then, a clear error that says what to run.
    const Result r = run(mpirun(2) + ugvr() + " render " + quote(cube_.mesh.string()) + " -o " + quote((dir_ / "x.png").string()) +
                             " --threads 1",
                         dir_ / "auto.log");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("--scene is required under mpirun"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("ugvr scene"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

// A 3-step .pvd on one mesh, the field shifted at each step: `--time all` under mpirun gives the frames of one
// process (step k through frame k's camera), with the scene's explicit transfer function and with a colormap
// over the union of the steps' ranges (rank 0 reads every step's range first); both strategies, both loadings.
TEST_F(DistributedRender, TimeAllMatchesSingleProcess) {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 8;
    spec.jitter = 0.15;
    spec.shuffle = true;
    std::string pvd = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\"><Collection>\n";
    for (int k = 0; k < 3; ++k) {
        const double shift = 0.3 * k;
        const TetMesh mesh = test::boxGridMesh(spec, [shift](double x, double y, double z) { return 0.4 * x - 0.3 * y + 0.25 * z + shift; });
        writeCubeVtu(dir_ / ("step" + std::to_string(k) + ".vtu"), mesh);
        pvd += "<DataSet timestep=\"" + std::to_string(k) + "\" file=\"step" + std::to_string(k) + ".vtu\"/>\n";
    }
    std::ofstream(dir_ / "series.pvd") << pvd << "</Collection></VTKFile>\n";
    Render series{dir_ / "series.pvd", writeScene(dir_, "series.json", 64, 48, Camera{}, 3), 3};
    {
        std::ifstream in(series.scene);
        nlohmann::json j = nlohmann::json::parse(in);
        j["transfer_function"].erase("color_points");
        j["colormap"] = "viridis";  // no range: the union of the steps'
        std::ofstream(dir_ / "series-map.json") << j.dump(1);
    }
    Render mapped{series.mesh, dir_ / "series-map.json", 3};
    nlohmann::json stats;
    expectSameAsSingleProcess(dir_, series, 2, 1, "--time all", "series-seg", &stats, "--time all");
    expectSameAsSingleProcess(dir_, series, 3, 1, "--time all --mpi-strategy composite --mpi-partition spatial --mpi-load every",
                              "series-comp", nullptr, "--time all");
    expectSameAsSingleProcess(dir_, mapped, 2, 1, "--time all", "series-map", nullptr, "--time all");
    EXPECT_NE(readPng(framePath(dir_ / "mpi-series-seg.png", 0, 3)).bytes, readPng(framePath(dir_ / "mpi-series-seg.png", 2, 3)).bytes)
        << "the steps' fields differ, so must their frames";
    // The frame count is the step count, as in one process.
    const Result r = run(mpirun(2) + ugvr() + " render " + quote(series.mesh.string()) + " --time all --frames 2 --scene " +
                             quote(series.scene.string()) + " -o " + quote((dir_ / "x.png").string()) + " --threads 1",
                         dir_ / "time-all.log");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("one frame per time step (3 steps)"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "x-0000.png"));
}

TEST_F(DistributedRender, RankThatCannotReadItsInputEndsTheJob) {
    // Every rank reads the file itself; ranks 1 and 2 are given one that is not there (MPMD launch).
    const fs::path missing = dir_ / "missing.vtu";
    const std::string common = " --scene " + quote(cube_.scene.string()) + " -o " + quote((dir_ / "x.png").string()) +
                               " --threads 1 --mpi-load every";
    const std::string cmd = mpirun(1) + ugvr() + " render " + quote(cube_.mesh.string()) + common + " : -np 2 " + ugvr() +
                            " render " + quote(missing.string()) + common;
    const Result r = run(cmd, dir_ / "missing.log");
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.status, 124) << "timed out: " << r.output;
    EXPECT_NE(r.output.find("ugvr: error: rank 1: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("missing.vtu: no such file"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("2 of 3 ranks failed"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

TEST_F(DistributedRender, RankOutOfMemoryEndsTheJob) {
    if (test::kBuiltWithSanitizer) GTEST_SKIP() << "sanitizers reserve address space; a ulimit -v of their own breaks them";
    // Rank 1 runs under an address-space limit smaller than the segment pool it is asked for.
    const std::string common = quote(cube_.mesh.string()) + " --scene " + quote(cube_.scene.string()) + " -o " +
                               quote((dir_ / "x.png").string()) + " --threads 1";
    const std::string cmd = mpirun(1) + ugvr() + " render " + common + " : -np 1 sh -c " +
                            quote("ulimit -v 1500000; exec \"$0\" \"$@\"") + " " + ugvr() + " render " + common +
                            " --pool-mb 3000";
    const Result r = run(cmd, dir_ / "oom.log");
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.status, 124) << "timed out: " << r.output;
    // On a machine with less than 6 GB the pool is refused before it is allocated, also by rank 1.
    EXPECT_TRUE(r.output.find("ugvr: error: rank 1: out of memory") != std::string::npos ||
                r.output.find("ugvr: error: rank 1: the renderer would need") != std::string::npos)
        << r.output;
}

TEST_F(DistributedRender, OptionsWithoutMpirunOnlyWarn) {
    const fs::path out = dir_ / "plain.png";
    const Result r = run(ugvr() + " render " + quote(cube_.mesh.string()) + " --scene " + quote(cube_.scene.string()) + " -o " +
                             quote(out.string()) + " --quiet --mpi-strategy composite",
                         dir_ / "plain.log");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("--mpi-strategy has no effect without mpirun"), std::string::npos) << r.output;
    EXPECT_TRUE(fs::exists(out));
}

TEST_F(DistributedRender, CompositeNeedsTheSpatialPartition) {
    const Result r = run(mpirun(1) + ugvr() + " render " + quote(cube_.mesh.string()) + " --scene " + quote(cube_.scene.string()) +
                             " -o " + quote((dir_ / "x.png").string()) + " --mpi-strategy composite --mpi-partition round-robin",
                         dir_ / "usage.log");
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.output.find("needs --mpi-partition spatial"), std::string::npos) << r.output;
}

// The cube as a .pvtu of `pieces` pieces, written by VTK's own parallel writer (make_pvtu.py), and the cells of
// each piece (its NumberOfCells).
fs::path writeCubePvtu(const test::TempDir& dir, const fs::path& vtu, int pieces, std::vector<long>& cells) {
    const fs::path out = dir / ("cube" + std::to_string(pieces) + ".pvtu");
    const std::string cmd = std::string(UGVR_PYTHON) + " " + quote((test::testsSourceDir() / "distributed" / "make_pvtu.py").string()) +
                            " " + quote(vtu.string()) + " " + quote(out.string()) + " " + std::to_string(pieces);
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("make_pvtu.py failed");
    cells.clear();
    for (int k = 0; k < pieces; ++k) {
        std::ifstream in(dir / ("cube" + std::to_string(pieces) + "_" + std::to_string(k) + ".vtu"));
        std::stringstream ss;
        ss << in.rdbuf();
        const std::string text = ss.str();
        const std::size_t at = text.find("NumberOfCells=\"");
        if (at == std::string::npos) throw std::runtime_error("piece " + std::to_string(k) + " has no NumberOfCells");
        cells.push_back(std::stol(text.substr(at + 15)));
    }
    return out;
}

// --mpi-load every on a .pvtu: each rank reads its own pieces (contiguous: rank r of R gets pieces r P / R up to
// (r + 1) P / R) and renders their cells; the image is the single-process one.
TEST_F(DistributedRender, EachRankRendersItsOwnPvtuPieces) {
    std::vector<long> cells;
    const Render pvtu{writeCubePvtu(dir_, cube_.mesh, 4, cells), cube_.scene};
    for (const int ranks : {1, 2, 3, 4, 6}) {  // 6 ranks for 4 pieces: two ranks read none
        nlohmann::json stats;
        expectSameAsSingleProcess(dir_, pvtu, ranks, 1, "--mpi-load every", "pieces" + std::to_string(ranks), &stats);
        EXPECT_EQ(stats["partition"], "pieces");
        for (int r = 0; r < ranks; ++r) {
            long want = 0;
            for (int k = 4 * r / ranks; k < 4 * (r + 1) / ranks; ++k) want += cells[static_cast<std::size_t>(k)];
            EXPECT_EQ(stats["tets_per_rank"][r].get<long>(), want) << ranks << " ranks, rank " << r;
        }
    }
    // Two threads per rank and tiny buffers: many messages between the ranks' pieces.
    expectSameAsSingleProcess(dir_, pvtu, 2, 2, "--mpi-load every --buffer-size 16 --pool-mb 0.01", "pieces2t2");
}

// A .pvd of three .pvtu steps (4 pieces each, the field shifted per step) with --time all and --mpi-load every:
// each step is read per piece in its turn (the partition says so), and the frames are those of one process.
TEST_F(DistributedRender, TimeAllReadsEachPvtuStepPerPiece) {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 8;
    spec.jitter = 0.15;
    std::string pvd = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\"><Collection>\n";
    for (int k = 0; k < 3; ++k) {
        const double shift = 0.3 * k;
        const TetMesh mesh = test::boxGridMesh(spec, [shift](double x, double y, double z) { return 0.4 * x - 0.3 * y + 0.25 * z + shift; });
        const std::string step = "step" + std::to_string(k);
        writeCubeVtu(dir_ / (step + ".vtu"), mesh);
        const std::string cmd = std::string(UGVR_PYTHON) + " " + quote((test::testsSourceDir() / "distributed" / "make_pvtu.py").string()) +
                                " " + quote((dir_ / (step + ".vtu")).string()) + " " + quote((dir_ / (step + ".pvtu")).string()) + " 4";
        ASSERT_EQ(std::system(cmd.c_str()), 0) << "make_pvtu.py failed";
        pvd += "<DataSet timestep=\"" + std::to_string(k) + "\" file=\"" + step + ".pvtu\"/>\n";
    }
    std::ofstream(dir_ / "pieces.pvd") << pvd << "</Collection></VTKFile>\n";
    const Render series{dir_ / "pieces.pvd", writeScene(dir_, "pieces.json", 64, 48, Camera{}, 3), 3};
    nlohmann::json stats;
    expectSameAsSingleProcess(dir_, series, 2, 1, "--time all --mpi-load every", "series-pieces", &stats, "--time all");
    EXPECT_EQ(stats["partition"], "pieces");
    expectSameAsSingleProcess(dir_, series, 3, 1, "--time all --mpi-strategy composite --mpi-load every", "series-pieces-comp", &stats,
                              "--time all");
    EXPECT_EQ(stats["partition"], "pieces, spatial");
    EXPECT_NE(readPng(framePath(dir_ / "mpi-series-pieces.png", 0, 3)).bytes, readPng(framePath(dir_ / "mpi-series-pieces.png", 2, 3)).bytes)
        << "the steps' fields differ, so must their frames";
}

// No rank reads another's pieces: with piece 3 broken, only the rank that owns it fails, and says which piece.
TEST_F(DistributedRender, OnlyTheOwnerOfABrokenPieceFails) {
    std::vector<long> cells;
    const fs::path pvtu = writeCubePvtu(dir_, cube_.mesh, 4, cells);
    std::ofstream(dir_ / "cube4_3.vtu", std::ios::trunc) << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\"><Unstr";
    const Result r = run(mpirun(2) + ugvr() + " render " + quote(pvtu.string()) + " --scene " + quote(cube_.scene.string()) +
                             " -o " + quote((dir_ / "x.png").string()) + " --threads 1 --mpi-load every",
                         dir_ / "broken.log");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("ugvr: error: rank 1: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("piece 3"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("ranks failed"), std::string::npos) << r.output;  // rank 0 read its pieces well
    EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

// --mpi-load every on a .pvtu with the composite strategy: each rank reads its own pieces, then the cells move to
// the ranks of the spatial regions they meet. Pieces counts that are not multiples of the ranks: more pieces than
// ranks (7 on 2 and 3, 4 on 3) and fewer (3 on 4: a rank reads none but renders its region).
TEST_F(DistributedRender, CompositeRegroupsThePvtuPiecesSpatially) {
    const struct {
        int pieces;
        std::vector<int> ranks;
    } cases[] = {{4, {1, 2, 3, 4}}, {3, {4}}, {7, {2, 3}}};
    for (const auto& c : cases) {
        std::vector<long> cells;
        const Render pvtu{writeCubePvtu(dir_, cube_.mesh, c.pieces, cells), cube_.scene};
        long total = 0;
        for (const long n : cells) total += n;
        for (const int ranks : c.ranks) {
            nlohmann::json stats;
            const std::string tag = "comp-pieces" + std::to_string(c.pieces) + "-np" + std::to_string(ranks);
            expectSameAsSingleProcess(dir_, pvtu, ranks, 1, "--mpi-strategy composite --mpi-load every", tag, &stats);
            EXPECT_EQ(stats["partition"], "pieces, spatial") << tag;
            EXPECT_EQ(stats["tets"].get<long>(), total) << tag;
            long held = 0;
            for (int r = 0; r < ranks; ++r) {
                const long mine = stats["tets_per_rank"][r].get<long>();
                EXPECT_GT(mine, 0) << tag << ", rank " << r << " holds no region";  // a rank without pieces too
                EXPECT_LT(mine, total / ranks + total / 2) << tag << ", rank " << r;  // a region, not everything
                held += mine;
            }
            EXPECT_GE(held, total) << tag;  // cells across the planes on both sides
        }
    }
    // Two threads per rank, image bands, the explicit (and only) partition.
    std::vector<long> cells;
    const Render pvtu{writeCubePvtu(dir_, cube_.mesh, 4, cells), cube_.scene};
    expectSameAsSingleProcess(dir_, pvtu, 3, 2, "--mpi-strategy composite --mpi-partition spatial --mpi-load every", "comp-pieces-t2");
}

// A piece missing under the composite strategy: its owner says which, every rank stops before the exchange and
// the job ends with status 1 (no rank left waiting in a collective).
TEST_F(DistributedRender, CompositeWithAMissingPieceFailsOnEveryRank) {
    std::vector<long> cells;
    const fs::path pvtu = writeCubePvtu(dir_, cube_.mesh, 4, cells);
    fs::remove(dir_ / "cube4_2.vtu");
    const Result r = run(mpirun(3) + ugvr() + " render " + quote(pvtu.string()) + " --scene " + quote(cube_.scene.string()) +
                             " -o " + quote((dir_ / "x.png").string()) + " --threads 1 --mpi-load every --mpi-strategy composite",
                         dir_ / "missing.log");
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("ugvr: error: rank 2: "), std::string::npos) << r.output;  // rank 2 of 3 reads pieces 2 and 3
    EXPECT_NE(r.output.find("piece 2"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("cube4_2.vtu"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

TEST_F(DistributedRender, PerPieceLoadingRefusesWhatItCannotDo) {
    std::vector<long> cells;
    const fs::path pvtu = writeCubePvtu(dir_, cube_.mesh, 2, cells);
    const std::string base = mpirun(2) + ugvr() + " render " + quote(pvtu.string()) + " --scene " + quote(cube_.scene.string()) +
                             " -o " + quote((dir_ / "x.png").string()) + " --threads 1 --mpi-load every ";
    const struct {
        const char* extra;
        const char* expect;
    } cases[] = {{"--mpi-partition spatial", "--mpi-partition does not apply"},
                 {"--merge-points", "--merge-points needs --mpi-load root"},
                 {"--surfaces walls", "use --mpi-load root with surfaces"}};
    for (const auto& c : cases) {
        const Result r = run(base + c.extra, dir_ / "refused.log");
        EXPECT_EQ(r.status, 1) << c.extra << ": " << r.output;
        EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.extra << ": " << r.output;
        EXPECT_FALSE(fs::exists(dir_ / "x.png"));
    }
}

// NaN cells (--nan-color) made homogeneous in the whole mesh before it is shared: every strategy and loading
// gives the single-process image.
TEST_F(DistributedRender, NanCellsMatchSingleProcess) {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 8;
    spec.jitter = 0.15;
    spec.shuffle = true;
    const TetMesh mesh = test::boxGridMesh(spec, [](double x, double y, double z) {
        return x + y > 0.6 ? std::nan("") : 0.4 * x - 0.3 * y + 0.25 * z + 0.1;
    });
    const fs::path vtu = dir_ / "nan.vtu";
    writeCubeVtu(vtu, mesh);
    const Render r{vtu, cube_.scene};
    const std::string nan = " --nan-color 1,0.6,0,1.5";
    expectSameAsSingleProcess(dir_, r, 3, 1, "--mpi-block-cells 300" + nan, "nan-seg", nullptr, nan);
    expectSameAsSingleProcess(dir_, r, 2, 1, "--mpi-load every" + nan, "nan-seg-every", nullptr, nan);
    expectSameAsSingleProcess(dir_, r, 3, 1, "--mpi-strategy composite" + nan, "nan-comp", nullptr, nan);
    std::vector<long> cells;  // per-piece loading: each region's NaN cells made homogeneous after the exchange
    const Render pieces{writeCubePvtu(dir_, vtu, 3, cells), cube_.scene};
    expectSameAsSingleProcess(dir_, pieces, 2, 1, "--mpi-strategy composite --mpi-load every" + nan, "nan-comp-pieces", nullptr, nan);
}

class DistributedOnera : public ::testing::Test {
protected:
    void SetUp() override {
        mesh_ = test::sharedDataDir() / "onera-m6" / "onera-m6.vtu";
        if (!fs::exists(mesh_)) GTEST_SKIP() << mesh_ << " is missing";
    }
    // The shared scene at a reduced size, its first frame (loading dominates: one frame keeps the test short).
    Render scene(const std::string& name, int size) {
        std::ifstream in(test::benchScenesDir() / name);
        nlohmann::json j = nlohmann::json::parse(in);
        j["width"] = size;
        j["height"] = size;
        j["orbit"]["frames"] = 1;
        const fs::path p = dir_ / name;
        std::ofstream(p) << j.dump();
        return {mesh_, p, 1};
    }
    test::TempDir dir_;
    fs::path mesh_;
};

TEST_F(DistributedOnera, SegmentsMatchSingleProcess) {
    expectSameAsSingleProcess(dir_, scene("onera-full.json", 96), 3, 1, "", "full");
}

TEST_F(DistributedOnera, CompositeMatchesSingleProcess) {
    expectSameAsSingleProcess(dir_, scene("onera-wing.json", 96), 4, 1, "--mpi-strategy composite", "wing");
}

// A graded real mesh as VTK's parallel writer cuts it (pieces in the file's cell order, nearly every point in
// several pieces): the composite strategy's exchange keeps the points the pieces share apart, as one process does.
TEST_F(DistributedOnera, CompositeOnPvtuPiecesMatchesSingleProcess) {
    std::vector<long> cells;
    Render wing = scene("onera-wing.json", 96);
    wing.mesh = writeCubePvtu(dir_, mesh_, 5, cells);
    expectSameAsSingleProcess(dir_, wing, 3, 1, "--mpi-strategy composite --mpi-load every", "wing-pieces");
}

// The same frame rendered again and again under mpirun must come out bit for bit the same: the owner of a pixel
// merges its segments in a fixed order whatever order they arrive in (segments), and radix-k composites in
// visibility order (composite). Each run renders one view `frames` times; the runs are compared by the float
// image's digest in the statistics (the 8-bit PNGs hide most float differences) and by the PNGs' pixels.
class DistributedDeterminism : public ::testing::Test {
protected:
    // The bundled wing mesh and its scene without the walls, the camera standing still for `frames` frames.
    fs::path stillScene(int frames) {
        std::ifstream in(test::bundledDataDir() / "onera-small-default.json");
        nlohmann::json j = nlohmann::json::parse(in);
        j.erase("surfaces");
        j["width"] = 96;
        j["height"] = 72;
        j["orbit"] = {{"frames", frames}, {"azimuth_deg", 0}};
        const fs::path p = dir_ / "still.json";
        std::ofstream(p) << j.dump();
        return p;
    }
    struct Frames {
        std::vector<std::string> digests;
        std::vector<std::vector<std::uint8_t>> pixels;
    };
    // Every frame of `runs` runs of `ranks` ranks.
    Frames renderRepeatedly(int runs, int ranks, int frames, const std::string& extra) {
        const fs::path scene = stillScene(frames);
        const fs::path mesh = test::bundledDataDir() / "onera-m6-small.vtu";
        Frames all;
        for (int attempt = 0; attempt < runs; ++attempt) {
            const std::string name = "run" + std::to_string(attempt);
            const fs::path out = dir_ / (name + ".png"), stats = dir_ / (name + ".json");
            const Result r = run(mpirun(ranks) + ugvr() + " render " + quote(mesh.string()) + " --scene " + quote(scene.string()) +
                                     " -o " + quote(out.string()) + " --stats " + quote(stats.string()) + " --quiet " + extra,
                                 dir_ / (name + ".log"));
            EXPECT_EQ(r.status, 0) << r.output;
            if (r.status != 0) return {};
            std::ifstream in(stats);
            const nlohmann::json j = nlohmann::json::parse(in);
            for (int k = 0; k < frames; ++k) {
                all.digests.push_back(j["frames"][static_cast<std::size_t>(k)]["image_digest"].get<std::string>());
                all.pixels.push_back(readPng(framePath(out, k, frames)).bytes);
            }
        }
        return all;
    }
    static void expectAllEqual(const Frames& frames) {
        ASSERT_FALSE(frames.digests.empty());
        int digests = 0, pngs = 0;
        for (std::size_t i = 0; i < frames.digests.size(); ++i) {
            digests += frames.digests[i] != frames.digests.front();
            pngs += frames.pixels[i] != frames.pixels.front();
        }
        EXPECT_EQ(digests, 0) << digests << " of " << frames.digests.size() << " renders of the same frame differ from the first in their float pixels";
        EXPECT_EQ(pngs, 0) << pngs << " of " << frames.pixels.size() << " renders of the same frame differ from the first in their PNG";
    }
    test::TempDir dir_;
};

// Small buffers, so that many messages arrive from the other ranks while each rank's own projectors fill its
// mergers' queues: the order of arrival varies from frame to frame.
TEST_F(DistributedDeterminism, SegmentsRepeatBitForBit) {
    expectAllEqual(renderRepeatedly(2, 2, 4, "--threads 2 --buffer-size 64"));
}

TEST_F(DistributedDeterminism, CompositeRepeatsBitForBit) {
    expectAllEqual(renderRepeatedly(1, 3, 3, "--threads 2 --mpi-strategy composite"));
}

} // namespace
} // namespace ugvr
