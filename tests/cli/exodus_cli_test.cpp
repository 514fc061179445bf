// One Exodus II file of three time steps (written at test time by VTK's Exodus writer, tests/io/make_exodus_files.py)
// through the built binary: `ugvr info` lists its steps, `--time all` renders one frame per step, each the same PNG
// as that step rendered alone with --time-index K (the later steps keeping the first one's mesh), and --time T picks the nearest step.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_support.h"

namespace fs = std::filesystem;

namespace {

constexpr int kSteps = 3;
const std::vector<std::string> kSmall{"--width", "96", "--height", "72", "--threads", "2", "--quiet"};

using Ran = ugvr::test::ProgramRun;

std::string readFile(const fs::path& p) { return ugvr::test::fileContents(p); }
std::string quoted(const std::string& s) { return ugvr::test::shellQuoted(s); }

Ran ugvr(const std::vector<std::string>& args, const ugvr::test::TempDir& dir) {
    return ugvr::test::runProgram(UGVR_BINARY, args, dir.path());
}

// The files, written once; nullptr without python3-vtk9.
const ugvr::test::TempDir* files() {
    static std::unique_ptr<ugvr::test::TempDir> dir = []() -> std::unique_ptr<ugvr::test::TempDir> {
        if (std::system((std::string(UGVR_PYTHON) + " -c 'import vtk, numpy' >/dev/null 2>&1").c_str()) != 0) return nullptr;
        auto d = std::make_unique<ugvr::test::TempDir>();
        const std::string cmd = std::string(UGVR_PYTHON) + " " + quoted((ugvr::test::testsSourceDir() / "io" / "make_exodus_files.py").string()) +
                                " " + quoted((ugvr::test::bundledDataDir() / "onera-m6-small.vtu").string()) + " " + quoted(d->path().string()) +
                                " 2>/dev/null";
        if (std::system(cmd.c_str()) != 0) throw std::runtime_error("make_exodus_files.py failed");
        return d;
    }();
    return dir.get();
}

#define REQUIRE_FILES()                            \
    const ugvr::test::TempDir* f = files();        \
    if (!f) GTEST_SKIP() << "python3-vtk9 not available"

std::vector<std::string> renderArgs(const fs::path& exo, std::vector<std::string> options, const std::string& out) {
    std::vector<std::string> args{"render", exo.string(), "--scene", (ugvr::test::bundledDataDir() / "onera-small-default.json").string(), "-o", out};
    args.insert(args.end(), options.begin(), options.end());
    args.insert(args.end(), kSmall.begin(), kSmall.end());
    return args;
}

TEST(ExodusCli, TimeAllRendersEachStepAsItRendersAlone) {
    REQUIRE_FILES();
    const ugvr::test::TempDir dir;
    const fs::path exo = *f / "series.exo";
    const Ran all = ugvr(renderArgs(exo, {"--time", "all", "--stats", (dir / "stats.json").string()}, (dir / "f.png").string()), dir);
    ASSERT_EQ(all.status, 0) << all.err;
    // One geometry for all steps: the first step's mesh and blocks are kept, the later steps replace the field.
    const nlohmann::json stats = nlohmann::json::parse(readFile(dir / "stats.json"));
    ASSERT_EQ(stats["frames"].size(), static_cast<std::size_t>(kSteps));
    for (int k = 0; k < kSteps; ++k) EXPECT_EQ(stats["frames"][k]["geometry_reused"], k > 0) << "frame " << k;
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir.path()))
        if (e.path().filename().string().rfind("f-", 0) == 0) names.insert(e.path().filename().string());
    EXPECT_EQ(names, (std::set<std::string>{"f-0000.png", "f-0001.png", "f-0002.png"}));
    std::vector<std::string> frames;
    for (int k = 0; k < kSteps; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "f-%04d.png", k);
        frames.push_back(readFile(dir / name));
        const std::string alone = (dir / ("step" + std::to_string(k) + ".png")).string();
        const Ran r = ugvr(renderArgs(exo, {"--time-index", std::to_string(k)}, alone), dir);
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_FALSE(frames[k].empty());
        EXPECT_TRUE(frames[k] == readFile(alone)) << "frame " << k;
    }
    EXPECT_FALSE(frames[0] == frames[kSteps - 1]) << "the steps' fields differ, so must their frames";
    // --time 0.6: the nearest step is 1 (time 0.5).
    const std::string near = (dir / "near.png").string();
    ASSERT_EQ(ugvr(renderArgs(exo, {"--time", "0.6"}, near), dir).status, 0);
    EXPECT_TRUE(readFile(near) == frames[1]);
}

TEST(ExodusCli, InfoListsTheStepsAndAnIndexBeyondThemIsAnError) {
    REQUIRE_FILES();
    const ugvr::test::TempDir dir;
    const fs::path exo = *f / "series.exo";
    const Ran info = ugvr({"info", exo.string()}, dir);
    ASSERT_EQ(info.status, 0) << info.err;
    EXPECT_NE(info.out.find("time steps   3"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("t = 0.5"), std::string::npos) << info.out;
    const Ran beyond = ugvr({"info", exo.string(), "--time-index", "3"}, dir);
    EXPECT_EQ(beyond.status, 1);
    EXPECT_NE(beyond.err.find("--time-index 3: there are 3 time steps (0 to 2)"), std::string::npos) << beyond.err;
    // A truncated copy: an error naming it, exit status 1, no output written.
    const std::string bytes = readFile(exo);
    const fs::path cut = dir / "cut.exo";
    std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
    const Ran r = ugvr(renderArgs(cut, {}, (dir / "cut.png").string()), dir);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find(cut.string() + ": the file is truncated"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "cut.png"));
}

} // namespace
