// ugvr serve's render queue (apps/ugvr/serve_gate.cpp) on its own: one holder at a time, a client's waiting
// request superseded by its newer one (answered at once, not after the render), the queue's bounds.
#include <chrono>
#include <future>
#include <thread>

#include <gtest/gtest.h>

#include "serve_gate.h"

namespace {

using ugvr::cli::RenderGate;
using namespace std::chrono_literals;

// Enters on a thread of its own; the turn is held until `release` is set.
std::future<RenderGate::Outcome> enterAsync(RenderGate& gate, const std::string& client, std::shared_future<void> release) {
    return std::async(std::launch::async, [&gate, client, release] {
        RenderGate::Outcome outcome{};
        const RenderGate::Turn turn = gate.enter(client, outcome);
        if (turn.granted()) release.wait();
        return outcome;
    });
}

TEST(RenderGate, ANewerRequestOfTheClientSupersedesItsWaitingOneAtOnce) {
    RenderGate gate(8, 60s);
    std::promise<void> releaseHolder, releaseOthers;
    const std::shared_future<void> holderDone = releaseHolder.get_future().share(), othersDone = releaseOthers.get_future().share();
    releaseOthers.set_value();
    auto holder = enterAsync(gate, "other", holderDone);
    std::this_thread::sleep_for(100ms);  // the holder renders
    auto older = enterAsync(gate, "dragger", othersDone);
    std::this_thread::sleep_for(100ms);
    EXPECT_EQ(older.wait_for(0ms), std::future_status::timeout) << "waits while the renderer is busy";
    auto newer = enterAsync(gate, "dragger", othersDone);
    ASSERT_EQ(older.wait_for(5s), std::future_status::ready) << "answered while the holder still renders";
    EXPECT_EQ(older.get(), RenderGate::Outcome::Superseded);
    EXPECT_EQ(newer.wait_for(100ms), std::future_status::timeout);
    releaseHolder.set_value();
    EXPECT_EQ(holder.get(), RenderGate::Outcome::Granted);
    EXPECT_EQ(newer.get(), RenderGate::Outcome::Granted);
}

TEST(RenderGate, RequestsWithoutAClientAreNeverSuperseded) {
    RenderGate gate(8, 60s);
    std::promise<void> release;
    const std::shared_future<void> done = release.get_future().share();
    auto holder = enterAsync(gate, "", done);
    std::this_thread::sleep_for(50ms);
    auto a = enterAsync(gate, "", done);
    auto b = enterAsync(gate, "", done);
    std::this_thread::sleep_for(100ms);
    EXPECT_EQ(a.wait_for(0ms), std::future_status::timeout);
    release.set_value();
    EXPECT_EQ(holder.get(), RenderGate::Outcome::Granted);
    EXPECT_EQ(a.get(), RenderGate::Outcome::Granted);
    EXPECT_EQ(b.get(), RenderGate::Outcome::Granted);
}

TEST(RenderGate, TooManyWaitingOrWaitingTooLongIsBusy) {
    RenderGate gate(1, 300ms);
    std::promise<void> release;
    const std::shared_future<void> done = release.get_future().share();
    auto holder = enterAsync(gate, "", done);
    std::this_thread::sleep_for(50ms);
    auto waiting = enterAsync(gate, "a", done);
    std::this_thread::sleep_for(50ms);
    RenderGate::Outcome outcome{};
    EXPECT_FALSE(gate.enter("b", outcome).granted());
    EXPECT_EQ(outcome, RenderGate::Outcome::Busy) << "one waiting already";
    EXPECT_EQ(waiting.get(), RenderGate::Outcome::Busy) << "waited longer than 300 ms";
    release.set_value();
    EXPECT_EQ(holder.get(), RenderGate::Outcome::Granted);
    EXPECT_TRUE(gate.enter("a", outcome).granted()) << "free again once the holder is done";
}

} // namespace
