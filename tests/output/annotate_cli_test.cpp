// `ugvr render --legend --title --axes --font` end to end on the bundled mesh: the legend changes the image only
// at the side, a missing font fails before anything is written.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "test_support.h"
#include "ugvr/image.h"

namespace ugvr {
namespace {
namespace fs = std::filesystem;

struct CliRun {
    int status = -1;
    std::string err;
};

CliRun ugvr(std::vector<std::string> args, const fs::path& dir, const char* fontEnv = nullptr) {
    args.insert(args.begin(), UGVR_BINARY);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const fs::path errFile = dir / "stderr.txt";
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int e = ::open(errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int o = ::open("/dev/null", O_WRONLY);
        if (e < 0 || o < 0) ::_exit(127);
        ::dup2(o, 1);
        ::dup2(e, 2);
        if (fontEnv) ::setenv("UGVR_FONT", fontEnv, 1);
        else ::unsetenv("UGVR_FONT");
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    int st = 0;
    ::waitpid(pid, &st, 0);
    CliRun r;
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    std::ifstream in(errFile);
    std::stringstream ss;
    ss << in.rdbuf();
    r.err = ss.str();
    return r;
}

std::vector<std::string> renderArgs(const fs::path& out, std::vector<std::string> extra) {
    std::vector<std::string> a = {"render", (test::bundledDataDir() / "onera-m6-small.vtu").string(), "--scene",
                                  (test::bundledDataDir() / "onera-small-default.json").string(), "-o", out.string(),
                                  "--width", "320", "--height", "240", "--quiet"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

TEST(AnnotateCli, LegendTitleAndAxesChangeTheImageAtTheEdgesOnly) {
    test::TempDir dir;
    ASSERT_EQ(ugvr(renderArgs(dir / "plain.png", {}), dir.path()).status, 0);
    const CliRun r = ugvr(renderArgs(dir / "legend.png", {"--legend-position", "right", "--title", "ONERA M6", "--axes"}), dir.path());
    ASSERT_EQ(r.status, 0) << r.err;
    const Image8 plain = readPng((dir / "plain.png").string()), legend = readPng((dir / "legend.png").string());
    ASSERT_EQ(plain.width, legend.width);
    ASSERT_EQ(plain.height, legend.height);
    // Changed pixels: some on the right (the legend), at the top (the title) and lower left (the triad), but
    // the middle of the picture is the rendering's.
    int right = 0, top = 0, lowerLeft = 0, middle = 0;
    for (int y = 0; y < plain.height; ++y)
        for (int x = 0; x < plain.width; ++x) {
            bool diff = false;
            for (int c = 0; c < 3; ++c) diff |= plain.pixel(x, y)[c] != legend.pixel(x, y)[c];
            if (!diff) continue;
            if (x > plain.width * 3 / 4) ++right;
            if (y < plain.height / 8) ++top;
            if (x < plain.width / 4 && y > plain.height * 3 / 4) ++lowerLeft;
            if (x > plain.width * 3 / 8 && x < plain.width * 5 / 8 && y > plain.height * 3 / 8 && y < plain.height * 5 / 8) ++middle;
        }
    EXPECT_GT(right, 500);
    EXPECT_GT(top, 50);
    EXPECT_GT(lowerLeft, 50);
    EXPECT_EQ(middle, 0);
}

TEST(AnnotateCli, AMissingFontFailsBeforeAnythingIsWritten) {
    test::TempDir dir;
    const CliRun r = ugvr(renderArgs(dir / "out.png", {"--legend", "--font", (dir / "none.ttf").string()}), dir.path());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("--font " + (dir / "none.ttf").string() + ": no such font file"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.png"));
    const CliRun env = ugvr(renderArgs(dir / "out.png", {"--title", "x"}), dir.path(), "/no/such/dir/font.ttf");
    EXPECT_EQ(env.status, 1);
    EXPECT_NE(env.err.find("UGVR_FONT=/no/such/dir/font.ttf: no such font file"), std::string::npos) << env.err;
    EXPECT_FALSE(fs::exists(dir / "out.png"));
    // Without annotations the font is never looked at.
    EXPECT_EQ(ugvr(renderArgs(dir / "out.png", {}), dir.path(), "/no/such/dir/font.ttf").status, 0);
}

TEST(AnnotateCli, ABadLegendPositionIsAUsageError) {
    test::TempDir dir;
    const CliRun r = ugvr(renderArgs(dir / "out.png", {"--legend-position", "middle"}), dir.path());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("--legend-position"), std::string::npos) << r.err;
}

} // namespace
} // namespace ugvr
