// `ugvr render --time all` through the built binary, on a 4-step .pvd written at test time by VTK
// (make_time_series.py: the bundled mesh's Cp shifted by 0.3 per step): one frame per step, each the same PNG as
// that step rendered alone with --time-index K and the same range; the range fixed over the steps by default
// and each step's own with --range per-step; a video of the steps' frame count; a step that cannot be read
// stopping the run with an error naming it and leaving no frames behind; a step on the mesh of the one before
// keeps its mesh (geometry_reused), one on another (all points moved, or one point nudged) is built anew, all
// rendered as they are alone.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "program_run.h"
#include "test_support.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kSteps = 4;
const std::vector<std::string> kSmall{"--width", "96", "--height", "72", "--threads", "2", "--quiet"};

struct Ran {
    int status = -1;
    std::string out, err;
};

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// make_time_series.py's series of `mesh` into `dir` with the other arguments `extra`.
void makeSeries(const fs::path& dir, const std::vector<std::string>& extra) {
    std::vector<std::string> args{(ugvr::test::testsSourceDir() / "cli" / "make_time_series.py").string(),
                                  (ugvr::test::bundledDataDir() / "onera-m6-small.vtu").string(), "Cp", "0.3", dir.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const ugvr::test::ProgramRun run = ugvr::test::runProgram(UGVR_PYTHON, args, dir);
    if (run.status != 0) throw std::runtime_error("make_time_series.py failed: " + run.err);
}

Ran ugvr(std::vector<std::string> args, const ugvr::test::TempDir& dir) {
    args.insert(args.end(), kSmall.begin(), kSmall.end());
    const ugvr::test::ProgramRun run = ugvr::test::runProgram(UGVR_BINARY, args, dir.path());
    return {run.status, run.out, run.err};
}

// The series and its scenes, written once for all tests; nullptr without python3-vtk9.
struct Series {
    ugvr::test::TempDir dir;
    fs::path pvd;
    double unionLo = 0, unionHi = 0;
    fs::path explicitScene;  // the bundled scene: an explicit transfer function over Cp's own span
    fs::path mapScene;       // the same with "colormap": "viridis" (no range: the field's)
    fs::path mapUnionScene;  // the same with the colormap over the union of the steps' ranges
};

void writeJson(const fs::path& p, const json& j) { std::ofstream(p) << j.dump(1); }

const Series* series() {
    static std::unique_ptr<Series> s = []() -> std::unique_ptr<Series> {
        auto out = std::make_unique<Series>();
        if (ugvr::test::runProgram(UGVR_PYTHON, {"-c", "import vtk, numpy"}, out->dir.path()).status != 0) return nullptr;
        makeSeries(out->dir.path(), {});
        out->pvd = out->dir / "series.pvd";
        const json range = json::parse(readFile(out->dir / "range.json"));
        out->unionLo = range["union"][0];
        out->unionHi = range["union"][1];
        out->explicitScene = ugvr::test::bundledDataDir() / "onera-small-default.json";
        json scene = json::parse(readFile(out->explicitScene));
        scene["transfer_function"].erase("color_points");
        scene["colormap"] = "viridis";
        out->mapScene = out->dir / "map.json";
        writeJson(out->mapScene, scene);
        scene["colormap"] = {{"name", "viridis"}, {"range", {out->unionLo, out->unionHi}}};
        out->mapUnionScene = out->dir / "map-union.json";
        writeJson(out->mapUnionScene, scene);
        return out;
    }();
    return s.get();
}

#define REQUIRE_SERIES()                   \
    const Series* s = series();            \
    if (!s) GTEST_SKIP() << "python3-vtk9 not available"

std::string frameName(const std::string& stem, int k) {
    char suffix[16];
    std::snprintf(suffix, sizeof suffix, "-%04d.png", k);
    return stem + suffix;
}

std::set<std::string> listing(const fs::path& dir, const std::string& prefix) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().rfind(prefix, 0) == 0) names.insert(e.path().filename().string());
    return names;
}

// --time all with `options`: exactly kSteps frames, returned as bytes.
std::vector<std::string> seriesFrames(const Series& s, const std::vector<std::string>& options, const ugvr::test::TempDir& dir,
                                      const std::string& stem) {
    std::vector<std::string> args{"render", s.pvd.string(), "--time", "all", "-o", (dir / (stem + ".png")).string()};
    args.insert(args.end(), options.begin(), options.end());
    const Ran r = ugvr(args, dir);
    EXPECT_EQ(r.status, 0) << r.err;
    std::set<std::string> expected;
    for (int k = 0; k < kSteps; ++k) expected.insert(frameName(stem, k));
    EXPECT_EQ(listing(dir.path(), stem + "-"), expected);
    std::vector<std::string> frames;
    for (int k = 0; k < kSteps; ++k) frames.push_back(readFile(dir / frameName(stem, k)));
    return frames;
}

// Step k alone (--time-index k) with `options`.
std::string stepAlone(const Series& s, int k, const std::vector<std::string>& options, const ugvr::test::TempDir& dir) {
    const std::string out = (dir / ("step" + std::to_string(k) + ".png")).string();
    std::vector<std::string> args{"render", s.pvd.string(), "--time-index", std::to_string(k), "-o", out};
    args.insert(args.end(), options.begin(), options.end());
    const Ran r = ugvr(args, dir);
    EXPECT_EQ(r.status, 0) << r.err;
    return readFile(out);
}

TEST(TimeSeriesCli, ExplicitTransferFunctionFramesAreTheStepsOneByOne) {
    REQUIRE_SERIES();
    const ugvr::test::TempDir dir;
    const std::vector<std::string> scene{"--scene", s->explicitScene.string(), "--stats", (dir / "stats.json").string()};
    const std::vector<std::string> frames = seriesFrames(*s, scene, dir, "f");
    for (int k = 0; k < kSteps; ++k) {
        EXPECT_FALSE(frames[k].empty());
        EXPECT_TRUE(frames[k] == stepAlone(*s, k, {"--scene", s->explicitScene.string()}, dir)) << "frame " << k;
    }
    EXPECT_FALSE(frames[0] == frames[kSteps - 1]) << "the steps' fields differ, so must their frames";
    // --stats: each frame with its step's time and file.
    const json stats = json::parse(readFile(dir / "stats.json"));
    ASSERT_EQ(stats["frames"].size(), static_cast<std::size_t>(kSteps));
    EXPECT_EQ(stats["steps"], kSteps);
    // The keys every render writes, as a single step's run writes them (one writer for both).
    const Ran one = ugvr({"render", (s->dir / "step_0.vtu").string(), "--scene", s->explicitScene.string(), "-o",
                          (dir / "one.png").string(), "--stats", (dir / "one.json").string()}, dir);
    ASSERT_EQ(one.status, 0) << one.err;
    const json single = json::parse(readFile(dir / "one.json"));
    for (const char* key : {"scene", "field", "width", "height", "renderer", "kernels", "processor_features", "projectors", "mergers", "parallelism"})
        EXPECT_EQ(stats[key], single[key]) << key;
    EXPECT_GT(stats["frame_ms_median"].get<double>(), 0.0);
    for (int k = 0; k < kSteps; ++k) {
        EXPECT_EQ(stats["frames"][k]["step"], k);
        EXPECT_DOUBLE_EQ(stats["frames"][k]["time"].get<double>(), 0.5 * k);
        EXPECT_NE(stats["frames"][k]["files"][0].get<std::string>().find("step_" + std::to_string(k) + ".vtu"), std::string::npos);
        // The steps repeat the first one's points and cells: its mesh and blocks are kept, only the field replaced.
        EXPECT_EQ(stats["frames"][k]["geometry_reused"], k > 0) << "frame " << k;
    }
}

// `ugvr render PVD --time all` with `scene` into dir/f-K.png: its --stats (an empty object when the run failed).
json renderEveryStep(const std::string& pvd, const std::vector<std::string>& scene, const ugvr::test::TempDir& dir) {
    std::vector<std::string> args{"render", pvd, "--time", "all", "-o", (dir / "f.png").string(), "--stats", (dir / "stats.json").string()};
    args.insert(args.end(), scene.begin(), scene.end());
    const Ran r = ugvr(args, dir);
    EXPECT_EQ(r.status, 0) << r.err;
    if (r.status != 0) return json::object();
    return json::parse(readFile(dir / "stats.json"));
}

// A moving mesh: steps 0 and 1 on one geometry, step 2 on another (its points moved). Step 1 keeps step 0's mesh,
// step 2 is built anew; every frame is that step rendered alone.
TEST(TimeSeriesCli, AStepWhoseGeometryChangesIsBuiltAnew) {
    REQUIRE_SERIES();
    const ugvr::test::TempDir dir;
    makeSeries(dir.path(), {"3", "2"});
    const std::string pvd = (dir / "series.pvd").string();
    const std::vector<std::string> scene{"--scene", s->explicitScene.string()};
    const json stats = renderEveryStep(pvd, scene, dir);
    ASSERT_EQ(stats.value("frames", json::array()).size(), 3u);
    const bool reused[3] = {false, true, false};
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(stats["frames"][k]["geometry_reused"], reused[k]) << "frame " << k;
        const std::string alone = (dir / ("alone" + std::to_string(k) + ".png")).string();
        std::vector<std::string> one{"render", pvd, "--time-index", std::to_string(k), "-o", alone};
        one.insert(one.end(), scene.begin(), scene.end());
        ASSERT_EQ(ugvr(one, dir).status, 0);
        const std::string frame = readFile(dir / frameName("f", k));
        EXPECT_FALSE(frame.empty());
        EXPECT_TRUE(frame == readFile(alone)) << "frame " << k;
    }
    EXPECT_FALSE(readFile(dir / frameName("f", 1)) == readFile(dir / frameName("f", 2))) << "the moved mesh must show";
}

// Steps as solvers write them (appended base64 zlib, VTK's writer): steps 0 and 1 on one geometry, step 2 on the same
// but for one point nudged by a millionth of the mesh's size. Step 1 keeps step 0's mesh, read without its points
// and cells; step 2 is not taken for the kept geometry. Every frame is that step's file rendered alone.
TEST(TimeSeriesCli, AKeptStepRendersAsItsFileAloneAndOnePointMovedIsNotKept) {
    REQUIRE_SERIES();
    const ugvr::test::TempDir dir;
    makeSeries(dir.path(), {"3", "2", "appended-zlib,appended-zlib,appended-zlib", "one-point"});
    const std::vector<std::string> scene{"--scene", s->explicitScene.string()};
    const json stats = renderEveryStep((dir / "series.pvd").string(), scene, dir);
    ASSERT_EQ(stats.value("frames", json::array()).size(), 3u);
    const bool reused[3] = {false, true, false};
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(stats["frames"][k]["geometry_reused"], reused[k]) << "frame " << k;
        const std::string alone = (dir / ("alone" + std::to_string(k) + ".png")).string();
        std::vector<std::string> one{"render", (dir / ("step_" + std::to_string(k) + ".vtu")).string(), "-o", alone};
        one.insert(one.end(), scene.begin(), scene.end());
        ASSERT_EQ(ugvr(one, dir).status, 0);
        const std::string frame = readFile(dir / frameName("f", k));
        EXPECT_FALSE(frame.empty());
        EXPECT_TRUE(frame == readFile(alone)) << "frame " << k;
    }
}

// The steps written in other ways by VTK's writer (appended base64 and zlib, appended raw, inline binary with LZ4,
// ascii): the geometry's bytes differ from step to step but decode the same, so every step keeps the mesh; each
// frame is that step rendered alone.
TEST(TimeSeriesCli, StepsEncodedOtherwiseKeepTheMeshAndRenderAsAlone) {
    REQUIRE_SERIES();
    const ugvr::test::TempDir dir;
    makeSeries(dir.path(), {"4", "4", "appended-zlib,appended-raw,binary-lz4,appended-raw"});
    const std::vector<std::string> scene{"--scene", s->explicitScene.string()};
    const json stats = renderEveryStep((dir / "series.pvd").string(), scene, dir);
    ASSERT_EQ(stats.value("frames", json::array()).size(), 4u);
    for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(stats["frames"][k]["geometry_reused"], k > 0) << "frame " << k;
        const std::string frame = readFile(dir / frameName("f", k));
        EXPECT_FALSE(frame.empty());
        EXPECT_TRUE(frame == stepAlone(*s, k, scene, dir)) << "frame " << k;
    }
}

// Walls coloured by the field, and in one colour, on the kept mesh: the boundary is matched once for the geometry
// and only its field refreshed per step; each frame is that step rendered alone (matched afresh).
TEST(TimeSeriesCli, SurfacesOnTheKeptMeshRenderAsAlone) {
    REQUIRE_SERIES();
    for (const std::vector<std::string>& surfaces : {std::vector<std::string>{"--surfaces", "walls", "--surface-color", "field"},
                                                     std::vector<std::string>{"--surfaces", "walls", "--surface-color", "0.8,0.8,0.8"}}) {
        const ugvr::test::TempDir dir;
        std::vector<std::string> scene{"--scene", s->explicitScene.string()};
        scene.insert(scene.end(), surfaces.begin(), surfaces.end());
        const json stats = renderEveryStep(s->pvd.string(), scene, dir);
        ASSERT_EQ(stats.value("frames", json::array()).size(), static_cast<std::size_t>(kSteps)) << surfaces[3];
        for (int k = 0; k < kSteps; ++k) {
            EXPECT_EQ(stats["frames"][k]["geometry_reused"], k > 0) << surfaces[3] << ", frame " << k;
            const std::string frame = readFile(dir / frameName("f", k));
            EXPECT_FALSE(frame.empty());
            EXPECT_TRUE(frame == stepAlone(*s, k, scene, dir)) << surfaces[3] << ", frame " << k;
        }
        EXPECT_FALSE(readFile(dir / frameName("f", 0)) == readFile(dir / frameName("f", kSteps - 1))) << surfaces[3];
        EXPECT_FALSE(readFile(dir / frameName("f", 1)) == stepAlone(*s, 1, {"--scene", s->explicitScene.string(), "--surfaces", "none"}, dir))
            << surfaces[3] << ": the walls must show";
    }
}

TEST(TimeSeriesCli, AColormapIsFixedOverTheUnionOfTheStepsRanges) {
    REQUIRE_SERIES();
    const ugvr::test::TempDir dir;
    const std::vector<std::string> frames =
        seriesFrames(*s, {"--scene", s->mapScene.string(), "--stats", (dir / "stats.json").string()}, dir, "f");
    for (int k = 0; k < kSteps; ++k) {
        EXPECT_TRUE(frames[k] == stepAlone(*s, k, {"--scene", s->mapUnionScene.string()}, dir)) << "frame " << k;
        // Over its own range the step looks otherwise (its values are shifted against the union).
        EXPECT_FALSE(frames[k] == stepAlone(*s, k, {"--scene", s->mapScene.string()}, dir)) << "frame " << k;
    }
    const json stats = json::parse(readFile(dir / "stats.json"));
    for (int k = 0; k < kSteps; ++k) {
        EXPECT_DOUBLE_EQ(stats["frames"][k]["range"][0].get<double>(), s->unionLo) << "frame " << k;
        EXPECT_DOUBLE_EQ(stats["frames"][k]["range"][1].get<double>(), s->unionHi) << "frame " << k;
    }
}

TEST(TimeSeriesCli, RangePerStepGivesEachStepsOwnRangeImage) {
    REQUIRE_SERIES();
    const ugvr::test::TempDir dir;
    const std::vector<std::string> map = seriesFrames(*s, {"--scene", s->mapScene.string(), "--range", "per-step"}, dir, "m");
    const std::vector<std::string> automatic = seriesFrames(*s, {"--field", "Cp", "--range", "per-step"}, dir, "a");
    for (int k = 0; k < kSteps; ++k) {
        EXPECT_TRUE(map[k] == stepAlone(*s, k, {"--scene", s->mapScene.string()}, dir)) << "frame " << k;
        EXPECT_TRUE(automatic[k] == stepAlone(*s, k, {"--field", "Cp"}, dir)) << "frame " << k;
    }
}

// The automatic scene is settled on the first step over the union: frame 0 is step 0 alone with --range UNION,
// and the colour range of every frame is the union.
TEST(TimeSeriesCli, TheAutomaticSceneIsFixedOverTheUnion) {
    REQUIRE_SERIES();
    const ugvr::test::TempDir dir;
    const std::vector<std::string> frames = seriesFrames(*s, {"--field", "Cp", "--stats", (dir / "stats.json").string()}, dir, "f");
    std::ostringstream range;
    range.precision(17);
    range << s->unionLo << "," << s->unionHi;
    EXPECT_TRUE(frames[0] == stepAlone(*s, 0, {"--field", "Cp", "--range", range.str()}, dir));
    EXPECT_FALSE(frames[kSteps - 1] == stepAlone(*s, kSteps - 1, {"--field", "Cp"}, dir));
    const json stats = json::parse(readFile(dir / "stats.json"));
    for (int k = 0; k < kSteps; ++k) {
        EXPECT_DOUBLE_EQ(stats["frames"][k]["range"][0].get<double>(), s->unionLo) << "frame " << k;
        EXPECT_DOUBLE_EQ(stats["frames"][k]["range"][1].get<double>(), s->unionHi) << "frame " << k;
    }
}

TEST(TimeSeriesCli, AVideoHasOneFramePerStep) {
    REQUIRE_SERIES();
    const ugvr::test::TempDir dir;
    const Ran r = ugvr({"render", s->pvd.string(), "--time", "all", "--scene", s->explicitScene.string(), "-o", (dir / "v.mp4").string()}, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    const ugvr::test::ProgramRun probe = ugvr::test::runProgram(
        "ffprobe", {"-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries", "stream=nb_read_frames", "-of", "csv=p=0", (dir / "v.mp4").string()},
        dir.path());
    ASSERT_EQ(probe.status, 0) << "ffprobe (Debian ffmpeg, scripts/install-deps.sh): " << probe.err;
    EXPECT_EQ(std::stoi(probe.out), kSteps);
}

// A copy of the series with step 2 truncated.
fs::path brokenSeries(const Series& s, const ugvr::test::TempDir& dir) {
    for (int k = 0; k < kSteps; ++k) fs::copy_file(s.dir / ("step_" + std::to_string(k) + ".vtu"), dir / ("step_" + std::to_string(k) + ".vtu"));
    fs::copy_file(s.pvd, dir / "series.pvd");
    fs::resize_file(dir / "step_2.vtu", fs::file_size(dir / "step_2.vtu") / 3);
    return dir / "series.pvd";
}

TEST(TimeSeriesCli, AStepThatCannotBeReadStopsTheRunAndLeavesNoFrames) {
    REQUIRE_SERIES();
    const ugvr::test::TempDir dir, out;
    const fs::path pvd = brokenSeries(*s, dir);
    // The automatic scene (the range read first), an explicit scene (the step fails after frames were written),
    // and a video.
    for (const std::vector<std::string>& options :
         {std::vector<std::string>{"-o", (out / "a.png").string()},
          std::vector<std::string>{"--scene", s->explicitScene.string(), "-o", (out / "e.png").string()},
          std::vector<std::string>{"--scene", s->explicitScene.string(), "-o", (out / "v.mp4").string()}}) {
        std::vector<std::string> args{"render", pvd.string(), "--time", "all", "--field", "Cp"};
        args.insert(args.end(), options.begin(), options.end());
        const Ran r = ugvr(args, dir);
        EXPECT_EQ(r.status, 1) << options.back();
        EXPECT_NE(r.err.find("step 2"), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("step_2.vtu"), std::string::npos) << r.err;
        EXPECT_TRUE(fs::is_empty(out.path())) << options.back() << ": " << *listing(out.path(), "").begin();
    }
}

TEST(TimeSeriesCli, AFrameCountOtherThanTheStepsIsAUsageError) {
    REQUIRE_SERIES();
    const ugvr::test::TempDir dir;
    for (const std::vector<std::string>& extra : {std::vector<std::string>{"--frames", "3"}, std::vector<std::string>{"--orbit", "8"}}) {
        std::vector<std::string> args{"render", s->pvd.string(), "--time", "all", "-o", (dir / "x.png").string()};
        args.insert(args.end(), extra.begin(), extra.end());
        const Ran r = ugvr(args, dir);
        EXPECT_EQ(r.status, 1);
        EXPECT_NE(r.err.find("4 steps"), std::string::npos) << r.err;
    }
    // --orbit with the step count: a full turn over the steps.
    const Ran r = ugvr({"render", s->pvd.string(), "--time", "all", "--orbit", "4", "--field", "Cp", "-o", (dir / "o.png").string()}, dir);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(listing(dir.path(), "o-").size(), static_cast<std::size_t>(kSteps));
    EXPECT_TRUE(listing(dir.path(), "x").empty());
}

} // namespace
