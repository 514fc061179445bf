// The output pipeline of `ugvr render`, through the built binary: a write that fails at frame k (frame k's
// name taken by a folder; a full disk, simulated by a file size limit that frame k is the first to pass)
// keeps frames 0..k-1 byte for byte, leaves nothing under a later name and no temporary file, ends with status
// 1 and a message naming the file, and stops the renderer at once (a 100,000-frame run ends in seconds); a
// video that cannot be written whole leaves no file; the video encoder is a module loaded on demand: the
// binary does not link FFmpeg's libraries, and a missing module is reported before the mesh is read.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "program_run.h"
#include "ugvr/image.h"

namespace fs = std::filesystem;

namespace {

const fs::path kData = UGVR_TEST_DATA_DIR;
const std::string kMesh = (kData / "onera-m6-small.vtu").string();
const std::string kScene = (kData / "onera-small-default.json").string();

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

class Folder {
public:
    Folder() {
        std::string t = (fs::temp_directory_path() / "ugvr-pipeline-XXXXXX").string();
        if (!::mkdtemp(t.data())) throw std::runtime_error("mkdtemp failed");
        dir_ = t;
        fs::create_directory(dir_ / "out");
    }
    ~Folder() {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    // Where the outputs go (and only they): the captured stdout and stderr lie beside it.
    [[nodiscard]] fs::path out() const { return dir_ / "out"; }
    [[nodiscard]] fs::path operator/(const std::string& name) const { return out() / name; }
    [[nodiscard]] const fs::path& dir() const { return dir_; }

private:
    fs::path dir_;
};

std::set<std::string> listing(const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
}

std::string frameName(const std::string& stem, int k) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s-%04d.png", stem.c_str(), k);
    return buf;
}

using Limits = ugvr::test::RunOptions;
using Outcome = ugvr::test::ProgramRun;

// Runs ugvr `args` under `limits`, stdout and stderr captured beside the output folder.
Outcome runUgvr(const std::vector<std::string>& args, const Folder& f, const Limits& limits = {}) {
    return ugvr::test::runProgram(UGVR_BINARY, args, f.dir(), limits);
}

std::vector<std::string> render(const fs::path& out, const std::vector<std::string>& extra) {
    std::vector<std::string> a{"render", kMesh, "--scene", kScene, "-o", out.string(), "--threads", "2", "--quiet"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

// A PNG ugvr wrote is whole: libpng decodes all of it, at the size asked for, and it is not one flat colour.
void expectWholePng(const fs::path& p, int width, int height) {
    SCOPED_TRACE(p.string());
    ugvr::Image8 img;
    ASSERT_NO_THROW(img = ugvr::readPng(p.string()));
    EXPECT_EQ(img.width, width);
    EXPECT_EQ(img.height, height);
    const std::size_t differ = std::count_if(img.bytes.begin(), img.bytes.end(), [&](unsigned char b) { return b != img.bytes[0]; });
    EXPECT_GT(differ, img.bytes.size() / 100);
}

// Frame 3's name is a folder in a run of 100,000 frames of 512 x 512 (at a few ms each, many minutes): the run
// ends within seconds of frame 3 with status 1 and a message naming f-0003.png; frames 0..2 are whole, frame 0
// is byte for byte the single-frame render of the same camera, and nothing else is left.
TEST(OutputPipeline, FailureAtFrameKKeepsEarlierFramesAndStopsTheRenderer) {
    Folder f;
    const std::vector<std::string> size{"--width", "512", "--height", "512"};
    std::vector<std::string> single = size;
    ASSERT_EQ(runUgvr(render(f.dir() / "single.png", single), f).status, 0);
    fs::create_directory(f / "f-0003.png");
    std::vector<std::string> many = size;
    many.insert(many.end(), {"--frames", "100000"});
    Limits limits;
    limits.timeoutSeconds = 120;
    const Outcome r = runUgvr(render(f / "f.png", many), f, limits);
    ASSERT_FALSE(r.timedOut) << "the renderer went on after the failing frame";
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("ugvr: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find((f / "f-0003.png").string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
    EXPECT_EQ(listing(f.out()), (std::set<std::string>{"f-0000.png", "f-0001.png", "f-0002.png", "f-0003.png"}));
    for (int k = 0; k < 3; ++k) expectWholePng(f / frameName("f", k), 512, 512);
    EXPECT_EQ(readFile(f / "f-0000.png"), readFile(f.dir() / "single.png"));
}

// A full disk at frame k: the orbit's PNG sizes are known from a first run; under a file size limit equal to
// the largest of frames 0..k-1, frame k is the first whose write fails (EFBIG, as ENOSPC would).
TEST(OutputPipeline, DiskFullAtFrameKKeepsEarlierFramesWhole) {
    Folder f;
    const std::vector<std::string> orbit{"--orbit", "12", "--width", "160", "--height", "120"};
    ASSERT_EQ(runUgvr(render(f / "full.png", orbit), f).status, 0);
    std::vector<std::string> full;
    std::vector<long long> sizes;
    for (int k = 0; k < 12; ++k) {
        full.push_back(readFile(f / frameName("full", k)));
        sizes.push_back(static_cast<long long>(full.back().size()));
    }
    for (int k = 0; k < 12; ++k) fs::remove(f / frameName("full", k));
    int failAt = -1;
    long long largest = sizes[0];
    for (int k = 1; k < 12 && failAt < 0; ++k) {
        if (sizes[k] > largest) failAt = k;
        else largest = std::max(largest, sizes[k]);
    }
    ASSERT_GT(failAt, 0) << "no frame of the orbit is larger than all before it: pick another orbit";

    Limits limits;
    limits.fileSizeLimit = largest;
    const Outcome r = runUgvr(render(f / "f.png", orbit), f, limits);
    EXPECT_FALSE(r.timedOut);
    EXPECT_EQ(r.status, 1) << r.err;
    const std::string failing = (f / frameName("f", failAt)).string();
    EXPECT_NE(r.err.find("ugvr: error: " + failing + ": "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
    std::set<std::string> kept;
    for (int k = 0; k < failAt; ++k) kept.insert(frameName("f", k));
    EXPECT_EQ(listing(f.out()), kept) << "frame " << failAt << " (" << sizes[failAt] << " bytes, limit " << largest << ")";
    for (int k = 0; k < failAt; ++k) EXPECT_EQ(readFile(f / frameName("f", k)), full[k]) << "frame " << k;
}

// A video that the disk cannot hold (a 2 kB file size limit) fails with status 1 naming it, and leaves neither
// a video under its name nor a temporary file.
TEST(OutputPipeline, VideoThatCannotBeWrittenLeavesNoFile) {
    for (const char* ext : {"mp4", "webm"}) {
        SCOPED_TRACE(ext);
        Folder f;
        const fs::path video = f / (std::string("v.") + ext);
        Limits limits;
        limits.fileSizeLimit = 2048;
        const Outcome r = runUgvr(render(video, {"--orbit", "48", "--width", "128", "--height", "96"}), f, limits);
        EXPECT_FALSE(r.timedOut);
        EXPECT_EQ(r.status, 1) << r.err;
        EXPECT_NE(r.err.find("ugvr: error: " + video.string() + ": "), std::string::npos) << r.err;
        EXPECT_EQ(listing(f.out()), std::set<std::string>{});
    }
}

// ugvr does not load FFmpeg's libraries at start: they are the video module's.
TEST(VideoModule, TheBinaryDoesNotLinkFfmpeg) {
    Folder f;
    const std::string cmd = "readelf -d '" + std::string(UGVR_BINARY) + "' > '" + (f.dir() / "dynamic").string() + "'";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const std::string dynamic = readFile(f.dir() / "dynamic");
    EXPECT_NE(dynamic.find("(NEEDED)"), std::string::npos) << dynamic;
    for (const char* lib : {"libavcodec", "libavformat", "libavutil", "libswscale"})
        EXPECT_EQ(dynamic.find(lib), std::string::npos) << lib << " in\n" << dynamic;
    const fs::path module = fs::path(UGVR_BINARY).parent_path() / "libugvr_video.so";
    ASSERT_TRUE(fs::exists(module)) << "the build tree's module lies beside ugvr";
    const std::string moduleCmd = "readelf -d '" + module.string() + "' > '" + (f.dir() / "module").string() + "'";
    ASSERT_EQ(std::system(moduleCmd.c_str()), 0);
    EXPECT_NE(readFile(f.dir() / "module").find("libavcodec"), std::string::npos);
}

// A missing module: status 1, a message that names the output and where the module was looked for, before the
// mesh is read (the input here is not a mesh at all, and its error would come first otherwise); nothing written.
TEST(VideoModule, AMissingModuleIsReportedBeforeTheMeshIsRead) {
    Folder f;
    const fs::path notMesh = f.dir() / "garbage.vtu";
    std::ofstream(notMesh) << "not a VTK file\n";
    const std::string missing = (f.dir() / "nowhere" / "libugvr_video.so").string();
    Limits limits;
    limits.env = {{"UGVR_VIDEO_MODULE", missing}};
    const fs::path video = f / "v.mp4";
    const Outcome r = runUgvr({"render", notMesh.string(), "-o", video.string(), "--quiet"}, f, limits);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("ugvr: error: " + video.string() + ": video output needs the video encoder module"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("UGVR_VIDEO_MODULE"), std::string::npos) << r.err;
    EXPECT_EQ(listing(f.out()), std::set<std::string>{});
    // A PNG needs no module.
    const Outcome png = runUgvr(render(f / "a.png", {"--width", "64", "--height", "48"}), f, limits);
    EXPECT_EQ(png.status, 0) << png.err;
    expectWholePng(f / "a.png", 64, 48);
}

// A file that is not the module (here: a text file) is refused with dlopen's reason.
TEST(VideoModule, AFileThatIsNotTheModuleIsRefused) {
    Folder f;
    const fs::path fake = f.dir() / "libugvr_video.so";
    std::ofstream(fake) << "not a shared object\n";
    Limits limits;
    limits.env = {{"UGVR_VIDEO_MODULE", fake.string()}};
    const Outcome r = runUgvr(render(f / "v.webm", {"--width", "64", "--height", "48"}), f, limits);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("the video encoder module " + fake.string() + " cannot be loaded"), std::string::npos) << r.err;
    EXPECT_EQ(listing(f.out()), std::set<std::string>{});
}

} // namespace
