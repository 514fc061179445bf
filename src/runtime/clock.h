#pragma once
// The clock that the renderer's threads time their work and waits with.
#include <chrono>

namespace ugvr {

using Clock = std::chrono::steady_clock;
inline double msSince(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

} // namespace ugvr
