#pragma once
// Work split across plain threads, for the stages before the renderer's runtime (the readers' pieces and joined
// arrays, the mesh's face matching, the partition's splits and blocks).
#include <system_error>
#include <thread>
#include <vector>

namespace ugvr {

// Runs work(w) for w in [0, workers): worker 0 on the calling thread, the others on their own threads.
template <class Work>
void onWorkers(unsigned workers, Work&& work) {
    std::vector<std::thread> pool;
    for (unsigned w = 1; w < workers; ++w) pool.emplace_back([&work, w] { work(w); });
    work(0u);
    for (auto& t : pool) t.join();
}

// Runs share() on up to `threads` threads, the calling one included; a thread the system will not start is
// left out, so share() must take its items itself (e.g. from an atomic counter) until none are left.
template <class Share>
void onAvailableThreads(unsigned threads, Share&& share) {
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) {
        try {
            pool.emplace_back([&share] { share(); });
        } catch (const std::system_error&) {
            break;  // no more threads: the others share the work
        }
    }
    share();
    for (auto& th : pool) th.join();
}

} // namespace ugvr
