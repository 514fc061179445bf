// FrameGate: the main thread's frame hand-off to long-lived workers (src/runtime/frame_gate.h).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "runtime/frame_gate.h"

namespace ugvr {
namespace {

// Every worker does every frame exactly once, and what it wrote before finish() is what the main thread reads
// after waitUntilFinished() (plain, unsynchronised slots: ThreadSanitizer checks the ordering too).
TEST(FrameGate, EveryWorkerDoesEveryFrameOnceAndItsWritesAreSeen) {
    constexpr int kWorkers = 3, kFrames = 200;
    FrameGate gate;
    std::vector<int> lastFrame(kWorkers, -1), framesDone(kWorkers, 0);
    int frame = -1;  // written by the main thread before start(), read by the workers after next()
    std::vector<std::thread> workers;
    for (int w = 0; w < kWorkers; ++w)
        workers.emplace_back([&, w] {
            std::uint64_t seen = 0;
            while (gate.next(seen)) {
                lastFrame[w] = frame;
                ++framesDone[w];
                gate.finish();
            }
        });
    for (int f = 0; f < kFrames; ++f) {
        frame = f;
        gate.start();
        gate.waitUntilFinished(kWorkers);
        for (int w = 0; w < kWorkers; ++w) {
            ASSERT_EQ(lastFrame[w], f) << "worker " << w;
            ASSERT_EQ(framesDone[w], f + 1) << "worker " << w;
        }
    }
    gate.stop();
    for (auto& t : workers) t.join();
    for (int w = 0; w < kWorkers; ++w) EXPECT_EQ(framesDone[w], kFrames);
}

// A worker that reaches next() only after the frame opened still does it (no lost wake-up), and the main thread
// waits for it.
TEST(FrameGate, LateWorkerStillGetsTheOpenFrame) {
    FrameGate gate;
    std::atomic<bool> didWork{false};
    gate.start();
    std::thread late([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        std::uint64_t seen = 0;
        if (gate.next(seen)) {
            didWork = true;
            gate.finish();
        }
    });
    gate.waitUntilFinished(1);
    EXPECT_TRUE(didWork.load());
    gate.stop();
    late.join();
}

// stop() releases workers waiting for a frame that never comes, and a worker that asks after stop() returns at once.
TEST(FrameGate, StopReleasesWaitingWorkers) {
    FrameGate gate;
    std::atomic<int> released{0};
    std::vector<std::thread> workers;
    for (int w = 0; w < 4; ++w)
        workers.emplace_back([&] {
            std::uint64_t seen = 0;
            if (!gate.next(seen)) ++released;
        });
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    gate.stop();
    for (auto& t : workers) t.join();
    EXPECT_EQ(released.load(), 4);
    std::uint64_t seen = 0;
    EXPECT_FALSE(gate.next(seen));
}

} // namespace
} // namespace ugvr
