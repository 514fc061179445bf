#pragma once
// The hand-off between a renderer's main thread and its worker threads, which live across frames (paper 3.1):
// the main thread writes what the frame needs, opens the frame (start) and blocks until every worker has
// reported (waitUntilFinished); each worker blocks until a frame newer than the last it did opens (next), works
// and reports (finish). stop() lets the workers return for good. Both the threaded pipeline and the distributed
// renderer's ranks use it, so the ordering argument lives in one place: what the main thread wrote before
// start() is visible to a worker after next() (the mutex), and what a worker wrote before finish() to the main
// thread after waitUntilFinished().
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace ugvr {

class FrameGate {
public:
    // Worker: waits for a frame newer than `seen` (then true, `seen` updated) or for stop() (then false).
    bool next(std::uint64_t& seen) {
        std::unique_lock lock(mutex_);
        started_.wait(lock, [&] { return stopping_ || generation_ != seen; });
        seen = generation_;
        return !stopping_;
    }
    // Worker: this frame's work is done.
    void finish() {
        {
            std::lock_guard lock(mutex_);
            ++finished_;
        }
        allFinished_.notify_all();
    }
    // Main thread: opens the next frame to every worker.
    void start() {
        {
            std::lock_guard lock(mutex_);
            finished_ = 0;
            ++generation_;
        }
        started_.notify_all();
    }
    // Main thread: waits until `workers` workers have finished the frame start() opened.
    void waitUntilFinished(int workers) {
        std::unique_lock lock(mutex_);
        allFinished_.wait(lock, [&] { return finished_ == workers; });
    }
    // Main thread: every worker's next() returns false from now on (then join them).
    void stop() {
        {
            std::lock_guard lock(mutex_);
            stopping_ = true;
        }
        started_.notify_all();
    }

private:
    std::mutex mutex_;
    std::condition_variable started_, allFinished_;
    std::uint64_t generation_ = 0;
    bool stopping_ = false;
    int finished_ = 0;
};

} // namespace ugvr
