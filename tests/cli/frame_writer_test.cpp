// The frame writer of `ugvr render` (apps/ugvr/frame_writer.h): frames reach the sink in order on the writer
// thread, at most `depth` wait, an error of the sink at frame k is thrown to the renderer's side with frames
// 0..k-1 written and nothing after; a PNG series written through it keeps its earlier frames whole when a
// later one fails.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "frame_writer.h"
#include "ugvr/error.h"

namespace {

using namespace ugvr;
using namespace ugvr::cli;
namespace fs = std::filesystem;

Image8 frameOf(int value) {
    Image8 img(4, 3, 3);
    for (unsigned char& b : img.bytes) b = static_cast<unsigned char>(value);
    return img;
}

// Records what it is given; slow, so that frames queue up; fails at frame `failAt`.
struct Recorder final : FrameSink {
    struct Log {
        std::mutex mutex;
        std::vector<int> frames, values;
        std::set<std::thread::id> threads;
        bool finished = false;
    };
    Log& log;
    int failAt;
    Recorder(Log& l, int fail) : log(l), failAt(fail) {}
    void write(int frame, const Image8& image) override {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        if (frame == failAt) throw InputError("frame " + std::to_string(frame) + ": disk full");
        std::lock_guard lock(log.mutex);
        log.frames.push_back(frame);
        log.values.push_back(image.bytes[0]);
        log.threads.insert(std::this_thread::get_id());
    }
    void finish() override { log.finished = true; }
};

TEST(FrameWriter, WritesInOrderOnItsOwnThread) {
    Recorder::Log log;
    FrameWriter w(std::make_unique<Recorder>(log, -1), 2);
    for (int k = 0; k < 20; ++k) w.push(frameOf(k));
    w.finish();
    std::vector<int> want(20);
    for (int k = 0; k < 20; ++k) want[k] = k;
    EXPECT_EQ(log.frames, want);
    EXPECT_EQ(log.values, want);
    EXPECT_TRUE(log.finished);
    ASSERT_EQ(log.threads.size(), 1u);
    EXPECT_NE(*log.threads.begin(), std::this_thread::get_id());
}

TEST(FrameWriter, ASinkErrorReachesTheRendererAndStopsTheOutput) {
    Recorder::Log log;
    FrameWriter w(std::make_unique<Recorder>(log, 5), 2);
    int pushed = 0;
    bool thrown = false;
    try {
        for (; pushed < 50; ++pushed) w.push(frameOf(pushed));
        w.finish();
    } catch (const InputError& e) {
        thrown = true;
        EXPECT_NE(std::string(e.what()).find("frame 5: disk full"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(thrown);
    // The renderer is stopped within the queue's depth of the failing frame.
    EXPECT_LE(pushed, 5 + 3);
    EXPECT_EQ(log.frames, (std::vector<int>{0, 1, 2, 3, 4}));
    EXPECT_FALSE(log.finished);
}

// A PNG series through the writer: frame 3's name is taken by a folder; frames 0..2 are whole PNGs, and no
// temporary file is left.
TEST(FrameWriter, PngSeriesKeepsTheFramesBeforeAFailure) {
    const fs::path dir = fs::temp_directory_path() / ("ugvr-frame-writer-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "f-0003.png");
    OutputSettings out;
    out.path = (dir / "f.png").string();
    out.frames = 6;
    bool thrown = false;
    try {
        FrameWriter w(makeFrameSink(out, 4, 3));
        for (int k = 0; k < 6; ++k) w.push(frameOf(10 * k));
        w.finish();
    } catch (const InputError& e) {
        thrown = true;
        EXPECT_NE(std::string(e.what()).find("f-0003.png"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(thrown);
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    EXPECT_EQ(names, (std::set<std::string>{"f-0000.png", "f-0001.png", "f-0002.png", "f-0003.png"}));
    for (int k = 0; k < 3; ++k) EXPECT_EQ(readPng((dir / ("f-000" + std::to_string(k) + ".png")).string()).bytes, frameOf(10 * k).bytes);
    fs::remove_all(dir);
}

} // namespace
