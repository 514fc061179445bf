#pragma once
// Progress on stderr for long work, only when stderr is a terminal (so logs and pipes stay clean).
#include <chrono>
#include <string>

namespace ugvr::cli {

class Progress {
public:
    explicit Progress(bool enabled);
    // A phase that has no measurable fraction: "loading onera-m6.vtu ..."; ends with done().
    void phase(const std::string& what);
    void done();
    // A bar for counted work (frames), with the rate so far and the time left at that rate.
    void bar(const std::string& what, int done, int total);
    void finishBar();
    [[nodiscard]] bool enabled() const { return enabled_; }

private:
    bool enabled_;
    bool open_ = false;
    std::string current_;
    std::chrono::steady_clock::time_point start_, barStart_;
    bool barStarted_ = false;
    int barFirst_ = 0;
};

bool stderrIsTerminal();

} // namespace ugvr::cli
