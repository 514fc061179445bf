#pragma once
// What `ugvr render` writes, shared by the single-process and the mpirun paths: frame file names, checks of
// an output path before any work, and files that appear whole or not at all.
#include <chrono>
#include <string>
#include <vector>

namespace ugvr::cli {

using Clock = std::chrono::steady_clock;
inline double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// `dir/name.png` for one frame, `dir/name-0007.png` for frame 7 of several.
std::string framePath(const std::string& output, int frame, int frames);
// The output's folder must exist and the output itself must be a file ugvr may replace (UsageError otherwise).
void checkOutputFolder(const std::string& output, const std::string& what);
// Writes `text` to a temporary file beside `path` and renames it over `path`: a failure leaves `path` as it was.
void writeTextAtomically(const std::string& path, const std::string& text);
double median(std::vector<double> v);

} // namespace ugvr::cli
