// CGNS input through the built ugvr binary, on files the CGNS library writes at test time (tests/io/cgns_writer.h):
// `ugvr render` of a .cgns gives the PNG of its .vtu within 2/255; --solution and --base reach the reader; files
// ugvr refuses, and broken ones, end with status 1, the file's name and no output.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cgns_writer.h"
#include "test_support.h"
#include "ugvr/image.h"
#include "ugvr/mesh_io.h"

namespace fs = std::filesystem;

namespace {

using Ran = ugvr::test::ProgramRun;

std::string readFile(const fs::path& p) { return ugvr::test::fileContents(p); }

Ran ugvr(const std::vector<std::string>& args, const ugvr::test::TempDir& dir) {
    return ugvr::test::runProgram(UGVR_BINARY, args, dir.path());
}

const std::vector<std::string> kSmall{"--width", "128", "--height", "96", "--threads", "2", "--quiet"};

std::vector<std::string> render(const std::string& in, const std::string& out, std::vector<std::string> more = {}) {
    std::vector<std::string> a{"render", in, "-o", out};
    a.insert(a.end(), kSmall.begin(), kSmall.end());
    a.insert(a.end(), more.begin(), more.end());
    return a;
}

using ugvr::test::maxDifference;

TEST(CgnsCli, RenderGivesTheImageOfTheVtu) {
    const ugvr::test::TempDir dir;
    const std::string vtu = (ugvr::test::bundledDataDir() / "onera-m6-small.vtu").string();
    // The scene names the field (a CGNS file has no active scalars, the .vtu has) and draws the walls.
    const std::vector<std::string> scene{"--scene", (ugvr::test::bundledDataDir() / "onera-small-default.json").string()};
    const Ran a = ugvr(render(vtu, (dir / "vtu.png").string(), scene), dir);
    ASSERT_EQ(a.status, 0) << a.err;
    const ugvr::Image8 want = ugvr::readPng((dir / "vtu.png").string());
    // One zone; two zones with their common points merged (apart, the zones' common faces would be boundary
    // faces, drawn as walls).
    for (const int zones : {1, 2}) {
        SCOPED_TRACE(zones);
        const std::string cgns = (dir / "onera.cgns").string();
        ugvr::test::CgnsWriteOptions o;
        o.zones = zones;
        ugvr::test::writeCgns(ugvr::readGrid(vtu), cgns, o);
        std::vector<std::string> more = scene;
        if (zones > 1) more.push_back("--merge-points");
        const Ran b = ugvr(render(cgns, (dir / "cgns.png").string(), more), dir);
        ASSERT_EQ(b.status, 0) << b.err;
        EXPECT_LE(maxDifference(want, ugvr::readPng((dir / "cgns.png").string())), 2);
    }
}

TEST(CgnsCli, SolutionAndBaseOptions) {
    const ugvr::test::TempDir dir;
    const std::string cgns = (dir / "two.cgns").string();
    ugvr::test::CgnsWriteOptions o;
    o.secondSolution = true;
    ugvr::test::writeCgns(ugvr::readGrid((ugvr::test::testsSourceDir() / "fixtures" / "mesh-io" / "mixed-ascii.vtu").string()), cgns, o);
    const Ran first = ugvr({"info", cgns}, dir);
    ASSERT_EQ(first.status, 0) << first.err;
    EXPECT_NE((first.out + first.err).find("'Doubled' (2)"), std::string::npos) << first.out << first.err;
    EXPECT_NE(first.out.find("pressure"), std::string::npos) << first.out;  // the CellCenter solution
    const Ran doubled = ugvr({"info", cgns, "--solution", "Doubled"}, dir);
    ASSERT_EQ(doubled.status, 0) << doubled.err;
    EXPECT_EQ(doubled.out.find("pressure"), std::string::npos) << doubled.out;
    const Ran none = ugvr({"info", cgns, "--solution", "Nope"}, dir);
    EXPECT_EQ(none.status, 1);
    EXPECT_NE(none.err.find(cgns + ": /Base/Zone1: --solution Nope: no such FlowSolution_t"), std::string::npos) << none.err;
    const Ran base = ugvr({"info", cgns, "--base", "Other"}, dir);
    EXPECT_EQ(base.status, 1);
    EXPECT_NE(base.err.find("--base Other: no such base; the file has 'Base' (0)"), std::string::npos) << base.err;
}

// BaseIterativeData with FlowSolutionPointers: `--time all` renders one frame per step, each the PNG of that step
// rendered alone (`ugvr info` lists the steps); --solution fixes the solution, and the file is one step again.
TEST(CgnsCli, TimeAllRendersEachStepOfTheFile) {
    const ugvr::test::TempDir dir;
    const std::string vtu = (ugvr::test::bundledDataDir() / "onera-m6-small.vtu").string();
    const std::string cgns = (dir / "steps.cgns").string();
    ugvr::test::CgnsWriteOptions o;
    o.times = {0.0, 0.5, 2.0};
    ugvr::test::writeCgns(ugvr::readGrid(vtu), cgns, o);
    const Ran info = ugvr({"info", cgns, "--time", "0.6"}, dir);
    ASSERT_EQ(info.status, 0) << info.err;
    EXPECT_NE(info.out.find("time steps   3"), std::string::npos) << info.out;
    EXPECT_NE(info.out.find("step         1 (t = 0.5)"), std::string::npos) << info.out;
    const std::vector<std::string> scene{"--scene", (ugvr::test::bundledDataDir() / "onera-small-default.json").string()};
    std::vector<std::string> all = scene;
    all.insert(all.end(), {"--time", "all", "--stats", (dir / "stats.json").string()});
    const Ran r = ugvr(render(cgns, (dir / "f.png").string(), all), dir);
    ASSERT_EQ(r.status, 0) << r.err;
    std::vector<std::string> frames;
    for (int k = 0; k < 3; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "f-%04d.png", k);
        frames.push_back(readFile(dir / name));
        std::vector<std::string> one = scene;
        one.insert(one.end(), {"--time-index", std::to_string(k)});
        const std::string alone = (dir / ("step" + std::to_string(k) + ".png")).string();
        const Ran a = ugvr(render(cgns, alone, one), dir);
        ASSERT_EQ(a.status, 0) << a.err;
        EXPECT_FALSE(frames[k].empty());
        EXPECT_TRUE(frames[k] == readFile(alone)) << "frame " << k;
    }
    EXPECT_FALSE(fs::exists(dir / "f-0003.png"));
    EXPECT_FALSE(frames[0] == frames[2]) << "the steps' fields differ, so must their frames";
    std::vector<std::string> fixed = scene;
    fixed.insert(fixed.end(), {"--time", "all", "--solution", "FlowSolution2"});
    const Ran one = ugvr(render(cgns, (dir / "s.png").string(), fixed), dir);
    ASSERT_EQ(one.status, 0) << one.err;
    EXPECT_TRUE(fs::exists(dir / "s.png"));
    EXPECT_FALSE(fs::exists(dir / "s-0000.png"));
}

TEST(CgnsCli, BrokenFilesEndWithStatusOneAndNoOutput) {
    const ugvr::test::TempDir dir;
    const std::string good = (dir / "good.cgns").string();
    ugvr::test::writeCgns(ugvr::readGrid((ugvr::test::testsSourceDir() / "fixtures" / "mesh-io" / "mixed-ascii.vtu").string()), good);
    const std::string bytes = readFile(good);
    const std::string cut = (dir / "cut.cgns").string();
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    const std::string png = (dir / "out.png").string();
    const Ran r = ugvr(render(cut, png), dir);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find(cut + ": "), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(png));
}

// Files whose node tree declares more than they hold (fuzz_cgns's finds): the CGNS library would exit the
// process inside cg_open (status 1, no message) or allocate gigabytes; ugvr names the file and the node.
TEST(CgnsCli, ImpossibleNodeCountsEndWithStatusOneAndTheNode) {
    const ugvr::test::TempDir dir;
    const fs::path corpus = ugvr::test::testsSourceDir().parent_path() / "fuzz" / "corpus" / "cgns";
    for (const auto& [file, node] : {std::pair<std::string, std::string>{"oom-zone-children-2pow29.cgns", ": node /Base/Zone1: 536,870,912 children declared"},
                                     {"oom-zonetype-dimension-2pow31.cgns", ": node /Base/Zone1/ZoneType: data of 2147483647 values"}}) {
        const std::string in = (corpus / file).string(), png = (dir / "out.png").string();
        const Ran r = ugvr(render(in, png), dir);
        EXPECT_EQ(r.status, 1) << r.err;
        EXPECT_NE(r.err.find("ugvr: error: " + in + node), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(png));
    }
}

} // namespace
