// See serve_gate.h.
#include "serve_gate.h"

namespace ugvr::cli {

RenderGate::Turn::~Turn() {
    if (gate_) gate_->leave();
}

void RenderGate::leave() {
    {
        std::lock_guard lock(mutex_);
        busy_ = false;
    }
    changed_.notify_all();
}

void RenderGate::forget(const std::string& client, std::uint64_t ticket) {
    if (client.empty()) return;
    const auto it = latest_.find(client);
    if (it != latest_.end() && it->second == ticket) latest_.erase(it);  // the map holds only clients with a request pending
}

RenderGate::Turn RenderGate::enter(const std::string& client, Outcome& outcome) {
    std::unique_lock lock(mutex_);
    if (waiting_ >= maxWaiting_) {
        outcome = Outcome::Busy;
        return Turn();
    }
    const std::uint64_t ticket = ++nextTicket_;
    if (!client.empty()) latest_[client] = ticket;
    changed_.notify_all();  // the client's older requests waiting now see that they are superseded
    // A newer request of the client has replaced the entry (or, granted already, removed it).
    auto superseded = [&] {
        if (client.empty()) return false;
        const auto it = latest_.find(client);
        return it == latest_.end() || it->second != ticket;
    };
    ++waiting_;
    const bool woke = changed_.wait_for(lock, maxWait_, [&] { return !busy_ || superseded(); });
    --waiting_;
    if (superseded()) {
        outcome = Outcome::Superseded;  // the newer request removes the entry when it is done
        return Turn();
    }
    forget(client, ticket);
    if (!woke) {
        outcome = Outcome::Busy;
        return Turn();
    }
    busy_ = true;
    outcome = Outcome::Granted;
    return Turn(this);
}

} // namespace ugvr::cli
