#pragma once
// `ugvr serve`'s render queue: one render at a time, the latest request of each client first. A request that
// names a client (its id) supersedes that client's requests still waiting: they are answered at once (409) instead
// of rendering frames nobody will see, so that a dragging client never waits behind its own stale frames.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace ugvr::cli {

class RenderGate {
public:
    enum class Outcome { Granted, Superseded, Busy };

    // While held, the holder is the one request rendering.
    class Turn {
    public:
        explicit Turn(RenderGate* gate = nullptr) : gate_(gate) {}
        Turn(Turn&& other) noexcept : gate_(other.gate_) { other.gate_ = nullptr; }
        Turn& operator=(Turn&&) = delete;
        ~Turn();
        [[nodiscard]] bool granted() const { return gate_ != nullptr; }

    private:
        RenderGate* gate_;
    };

    // `maxWaiting`: requests queued at most (more are Busy); `maxWait`: how long one waits at most (then Busy).
    RenderGate(int maxWaiting, std::chrono::milliseconds maxWait) : maxWaiting_(maxWaiting), maxWait_(maxWait) {}

    // Waits for the renderer. `client` empty: a request of its own that nothing supersedes.
    Turn enter(const std::string& client, Outcome& outcome);

private:
    void leave();
    void forget(const std::string& client, std::uint64_t ticket);

    const int maxWaiting_;
    const std::chrono::milliseconds maxWait_;
    std::mutex mutex_;
    std::condition_variable changed_;
    bool busy_ = false;
    int waiting_ = 0;
    std::map<std::string, std::uint64_t> latest_;  // per client: its newest request's ticket (only while one is pending)
    std::uint64_t nextTicket_ = 0;
};

} // namespace ugvr::cli
