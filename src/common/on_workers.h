#pragma once
// Work split across plain threads, for the stages before the renderer's runtime (the mesh's face matching, the
// partition's splits and blocks).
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

} // namespace ugvr
