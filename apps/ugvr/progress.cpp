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
    constexpr int kWidth = 30;
    const int filled = total > 0 ? done * kWidth / total : kWidth;
    std::string bar(filled, '#');
    bar.resize(kWidth, ' ');
    std::fprintf(stderr, "\r\033[K%s [%s] %d/%d", what.c_str(), bar.c_str(), done, total);
    std::fflush(stderr);
    open_ = true;
}

void Progress::finishBar() {
    if (!enabled_ || !open_) return;
    std::fprintf(stderr, "\n");
    open_ = false;
}

} // namespace ugvr::cli
