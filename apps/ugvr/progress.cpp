#include "progress.h"

#include <cstdio>
#include <unistd.h>

namespace ugvr::cli {

bool stderrIsTerminal() { return ::isatty(2) == 1; }

Progress::Progress(bool enabled) : enabled_(enabled) {}

void Progress::phase(const std::string& what) {
    if (!enabled_) return;
    current_ = what;
    start_ = std::chrono::steady_clock::now();
    std::fprintf(stderr, "\r\033[K%s ...", what.c_str());
    std::fflush(stderr);
    open_ = true;
}

void Progress::done() {
    if (!enabled_ || !open_) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "\r\033[K%s: %.2f s\n", current_.c_str(), s);
    open_ = false;
}

void Progress::bar(const std::string& what, int done, int total) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done == 0 || !barStarted_) {
        barStart_ = now;
        barStarted_ = true;
        barFirst_ = done;
    }
    constexpr int kWidth = 30;
    const int filled = total > 0 ? done * kWidth / total : kWidth;
    std::string bar(filled, '#');
    bar.resize(kWidth, ' ');
    std::string rate;
    const double s = std::chrono::duration<double>(now - barStart_).count();
    if (done > barFirst_ && s > 0) {
        // The rate so far, and the time left at that rate.
        const double perSecond = (done - barFirst_) / s;
        char text[96];
        std::snprintf(text, sizeof text, "  %.2f frames/s  %.0f s left", perSecond, (total - done) / perSecond);
        rate = text;
    }
    std::fprintf(stderr, "\r\033[K%s [%s] %d/%d%s", what.c_str(), bar.c_str(), done, total, rate.c_str());
    std::fflush(stderr);
    open_ = true;
}

void Progress::finishBar() {
    if (!enabled_ || !open_) return;
    std::fprintf(stderr, "\n");
    open_ = false;
}

} // namespace ugvr::cli
