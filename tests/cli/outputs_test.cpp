// Outputs by extension, run through the built ugvr binary: videos checked with FFmpeg's own tools (ffprobe for
// frame count, size and rate; ffmpeg to decode the first frame against the PNG of frame 0), JPEG decoded close
// to the PNG, `-o -` and `--scene -` giving the PNG's pixels, an unknown extension refused before the mesh is
// read, and a video whose write fails or is killed leaving nothing under its final name.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "program_run.h"
#include "ugvr/image.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path kData = UGVR_TEST_DATA_DIR;
const std::string kMesh = (kData / "onera-m6-small.vtu").string();
const std::string kScene = (kData / "onera-small-default.json").string();
// Small frames of the bundled mesh: quick, and with enough structure for a codec's error to show.
const std::vector<std::string> kSmall{"--width", "128", "--height", "96", "--threads", "2"};

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

class Folder {
public:
    Folder() {
        std::string t = (fs::temp_directory_path() / "ugvr-outputs-XXXXXX").string();
        if (!::mkdtemp(t.data())) throw std::runtime_error("mkdtemp failed");
        dir_ = t;
    }
    ~Folder() {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    [[nodiscard]] fs::path operator/(const std::string& name) const { return dir_ / name; }
    [[nodiscard]] const fs::path& dir() const { return dir_; }

private:
    fs::path dir_;
};

std::set<std::string> listing(const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
}

// Starts `program args` with stdin, stdout and stderr from/to the given files ("" for /dev/null).
pid_t spawn(const std::string& program, const std::vector<std::string>& args, const std::string& in, const std::string& out,
            const std::string& err) {
    std::vector<std::string> all{program};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int i = ::open(in.empty() ? "/dev/null" : in.c_str(), O_RDONLY);
        const int o = ::open(out.empty() ? "/dev/null" : out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int e = ::open(err.empty() ? "/dev/null" : err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (i < 0 || o < 0 || e < 0) ::_exit(127);
        ::dup2(i, 0);
        ::dup2(o, 1);
        ::dup2(e, 2);
        ::execvp(argv[0], argv.data());
        ::_exit(127);
    }
    return pid;
}

using Outcome = ugvr::test::ProgramRun;

// Waits for `pid` (killed after `seconds`).
int waitFor(pid_t pid, double seconds, bool& timedOut) {
    const auto t0 = std::chrono::steady_clock::now();
    int ws = 0;
    while (::waitpid(pid, &ws, WNOHANG) != pid) {
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &ws, 0);
            timedOut = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
}

// Runs `program args` (stdin from the file `in`, if given), stdout and stderr captured in `capture`.
Outcome run(const std::string& program, const std::vector<std::string>& args, const fs::path& capture, const std::string& in = "") {
    ugvr::test::RunOptions options;
    options.stdinFile = in;
    options.timeoutSeconds = 120;
    return ugvr::test::runProgram(program, args, capture, options);
}

std::vector<std::string> render(const std::string& out, std::vector<std::string> extra = {}, const std::string& scene = kScene) {
    std::vector<std::string> a{"render", kMesh, "--scene", scene, "-o", out};
    if (std::find(extra.begin(), extra.end(), "--width") == extra.end()) a.insert(a.end(), kSmall.begin(), kSmall.end());
    else a.insert(a.end(), {"--threads", "2"});
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

double psnr(const ugvr::Image8& a, const ugvr::Image8& b) {
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    if (a.width != b.width || a.height != b.height) return 0;
    double sum = 0;
    std::size_t n = 0;
    for (int j = 0; j < a.height; ++j)
        for (int i = 0; i < a.width; ++i)
            for (int c = 0; c < 3; ++c) {
                const double d = double(a.pixel(i, j)[c]) - double(b.pixel(i, j)[c]);
                sum += d * d;
                ++n;
            }
    return sum == 0 ? std::numeric_limits<double>::infinity() : 10 * std::log10(255.0 * 255.0 / (sum / n));
}

// ffmpeg decodes the first frame of `file` to a PNG, read back with ugvr's reader.
ugvr::Image8 firstFrame(const fs::path& file, const Folder& f) {
    const fs::path png = f / ("decoded-" + file.filename().string() + ".png");
    const Outcome r = run("ffmpeg", {"-v", "error", "-y", "-i", file.string(), "-vframes", "1", png.string()}, f.dir());
    EXPECT_EQ(r.status, 0) << "ffmpeg (Debian ffmpeg, scripts/install-deps.sh): " << r.err;
    ugvr::Image8 img = ugvr::readPng(png.string());
    fs::remove(png);
    return img;
}

class Video : public ::testing::TestWithParam<const char*> {};

// ffprobe counts the frames asked for, at the size and rate asked for; the first frame decodes within the
// codec's error of the PNG of frame 0 (PSNR >= 35 dB).
TEST_P(Video, HoldsTheFramesAskedForAndFrameZero) {
    Folder f;
    const fs::path video = f / (std::string("orbit.") + GetParam());
    const Outcome r = run(UGVR_BINARY, render(video.string(), {"--orbit", "7", "--fps", "12", "--quiet"}), f.dir());
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out, "");
    const Outcome probe = run("ffprobe", {"-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                                      "stream=nb_read_frames,width,height,r_frame_rate,pix_fmt", "-of", "json", video.string()},
                          f.dir());
    ASSERT_EQ(probe.status, 0) << "ffprobe (Debian ffmpeg, scripts/install-deps.sh): " << probe.err;
    const json j = json::parse(probe.out);
    ASSERT_EQ(j["streams"].size(), 1u) << probe.out;
    const json& s = j["streams"][0];
    EXPECT_EQ(s["nb_read_frames"], "7");
    EXPECT_EQ(s["width"], 128);
    EXPECT_EQ(s["height"], 96);
    EXPECT_EQ(s["r_frame_rate"], "12/1");
    EXPECT_EQ(s["pix_fmt"], "yuv420p");

    const Outcome pngs = run(UGVR_BINARY, render((f / "frame.png").string(), {"--orbit", "7", "--quiet"}), f.dir());
    ASSERT_EQ(pngs.status, 0) << pngs.err;
    const ugvr::Image8 frame0 = ugvr::readPng((f / "frame-0000.png").string());
    EXPECT_GE(psnr(firstFrame(video, f), frame0), 35.0);
    // And not merely any frame: frame 3 of the orbit looks different.
    EXPECT_LT(psnr(firstFrame(video, f), ugvr::readPng((f / "frame-0003.png").string())), 30.0);
    // Nothing else is left in the folder: no temporary file.
    std::set<std::string> want{video.filename().string()};
    for (int k = 0; k < 7; ++k) want.insert("frame-000" + std::to_string(k) + ".png");
    EXPECT_EQ(listing(f.dir()), want);
}

// An odd size is padded to the even size yuv420p needs, with a warning.
TEST_P(Video, OddSizesArePaddedToEven) {
    Folder f;
    const fs::path video = f / (std::string("odd.") + GetParam());
    const Outcome r = run(UGVR_BINARY, render(video.string(), {"--frames", "2", "--width", "33", "--height", "21", "--quiet"}), f.dir());
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("padded to 34x22"), std::string::npos) << r.err;
    const Outcome probe = run("ffprobe", {"-v", "error", "-select_streams", "v:0", "-show_entries", "stream=width,height", "-of",
                                      "csv=p=0", video.string()},
                          f.dir());
    EXPECT_EQ(probe.out, "34,22\n");
}

INSTANTIATE_TEST_SUITE_P(Outputs, Video, ::testing::Values("mp4", "webm"));

// A video whose final rename fails (its name taken by a folder while it renders), or whose run is interrupted
// (SIGINT, SIGTERM) or killed, leaves no video under the final name; the failed and the interrupted runs leave
// no temporary file either.
TEST(VideoFailure, NothingUnderTheFinalName) {
    for (const int how : {0, SIGINT, SIGTERM, SIGKILL}) {
        SCOPED_TRACE(how == 0 ? "rename fails" : "signal " + std::to_string(how));
        Folder f;
        const fs::path video = f / "v.mp4";
        const std::string err = (f / ".stderr").string();
        const pid_t pid = spawn(UGVR_BINARY, render(video.string(), {"--orbit", "120", "--width", "64", "--height", "48", "--quiet"}),
                                "", "", err);
        // The temporary file appears when the video is opened, before the first frame.
        bool tmpSeen = false;
        for (int i = 0; i < 20000 && !tmpSeen; ++i) {
            for (const auto& name : listing(f.dir())) tmpSeen = tmpSeen || name.rfind(".v.mp4.tmp-", 0) == 0;
            if (!tmpSeen) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        EXPECT_TRUE(tmpSeen);
        if (how) ::kill(pid, how);
        else fs::create_directory(video);
        bool timedOut = false;
        const int status = waitFor(pid, 120, timedOut);
        EXPECT_FALSE(timedOut);
        const std::string msg = readFile(err);
        fs::remove(err);
        if (how == SIGKILL) {
            EXPECT_FALSE(fs::exists(video));
            continue;  // a killed process cannot tidy up: its hidden temporary file may stay
        }
        if (how) {
            EXPECT_EQ(status, -1) << "ended by the signal, as without the handler: " << msg;
            EXPECT_EQ(listing(f.dir()), std::set<std::string>{});
            continue;
        }
        EXPECT_EQ(status, 1);
        EXPECT_NE(msg.find("v.mp4"), std::string::npos) << msg;
        EXPECT_TRUE(fs::is_directory(video)) << "the final name holds only what was there";
        EXPECT_EQ(listing(f.dir()), std::set<std::string>{"v.mp4"});
    }
}

// JPEG: decodes (by ffmpeg) close to the PNG; a lower quality gives a smaller file further from it.
TEST(Jpeg, DecodesCloseToThePng) {
    Folder f;
    ASSERT_EQ(run(UGVR_BINARY, render((f / "a.png").string(), {"--quiet"}), f.dir()).status, 0);
    ASSERT_EQ(run(UGVR_BINARY, render((f / "a.jpg").string(), {"--quiet"}), f.dir()).status, 0);
    ASSERT_EQ(run(UGVR_BINARY, render((f / "low.JPEG").string(), {"--quiet", "--quality", "15"}), f.dir()).status, 0);
    const std::string bytes = readFile(f / "a.jpg");
    ASSERT_GE(bytes.size(), 3u);
    EXPECT_EQ(bytes.substr(0, 3), "\xFF\xD8\xFF") << "a JPEG's start of image";
    const ugvr::Image8 png = ugvr::readPng((f / "a.png").string());
    const double good = psnr(firstFrame(f / "a.jpg", f), png), low = psnr(firstFrame(f / "low.JPEG", f), png);
    EXPECT_GE(good, 35.0);
    EXPECT_LT(low, good);
    EXPECT_LT(fs::file_size(f / "low.JPEG"), fs::file_size(f / "a.jpg"));
    const Outcome alpha = run(UGVR_BINARY, render((f / "b.jpg").string(), {"--alpha"}), f.dir());
    EXPECT_EQ(alpha.status, 1);
    EXPECT_NE(alpha.err.find("--alpha needs a .png output"), std::string::npos) << alpha.err;
}

// `-o -` writes the PNG's bytes to the standard output (the summary goes to stderr); `--scene -` reads the scene
// from the standard input. Both give the pixels of `-o file.png`.
TEST(Stdio, PngToStdoutAndSceneFromStdin) {
    Folder f;
    ASSERT_EQ(run(UGVR_BINARY, render((f / "file.png").string()), f.dir()).status, 0);
    const ugvr::Image8 file = ugvr::readPng((f / "file.png").string());

    const Outcome out = run(UGVR_BINARY, render("-"), f.dir());
    ASSERT_EQ(out.status, 0) << out.err;
    EXPECT_NE(out.err.find("-> standard output"), std::string::npos) << "the summary line on stderr: " << out.err;
    std::ofstream(f / "stdout.png", std::ios::binary) << out.out;
    const ugvr::Image8 piped = ugvr::readPng((f / "stdout.png").string());
    EXPECT_EQ(piped.width, file.width);
    EXPECT_EQ(piped.bytes, file.bytes);

    const Outcome in = run(UGVR_BINARY, render((f / "stdin.png").string(), {"--quiet"}, "-"), f.dir(), kScene);
    ASSERT_EQ(in.status, 0) << in.err;
    EXPECT_EQ(ugvr::readPng((f / "stdin.png").string()).bytes, file.bytes);

    const Outcome several = run(UGVR_BINARY, render("-", {"--frames", "2"}), f.dir());
    EXPECT_EQ(several.status, 1);
    EXPECT_EQ(several.out, "");
    EXPECT_NE(several.err.find("-o - writes one PNG, but 2 frames"), std::string::npos) << several.err;
}

// An unknown extension is refused before the mesh is read: the mesh here is a pipe nobody writes to, which
// would block a reader forever.
TEST(UnknownExtension, RefusedBeforeTheMeshIsRead) {
    Folder f;
    const fs::path fifo = f / "mesh.vtu";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    for (const char* out : {"out.tiff", "out", "out.png.bak"}) {
        const Outcome r = run(UGVR_BINARY, {"render", fifo.string(), "--scene", kScene, "-o", (f / out).string()}, f.dir());
        EXPECT_FALSE(r.timedOut);
        EXPECT_EQ(r.status, 1);
        EXPECT_NE(r.err.find(std::string("output ") + (f / out).string()), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("expected .png, .jpg (or .jpeg), .mp4, .webm"), std::string::npos) << r.err;
        EXPECT_EQ(listing(f.dir()), std::set<std::string>{"mesh.vtu"});
    }
}

} // namespace
