#pragma once
// Checks of the paths and numbers given on the command line, made before anything is read, allocated or
// written. Each failure is a UsageError (exit status 1) that names the option or the path.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include "ugvr/error.h"
#include "ugvr/renderer.h"

namespace ugvr::cli {

// An input file: it must exist and be a regular file or a pipe (a directory or a device such as /dev/zero
// is refused: it has no end to read to).
inline void checkInputFile(const std::string& path, const std::string& expected) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (st.type() == fs::file_type::not_found || st.type() == fs::file_type::none)
        throw UsageError(path + ": no such file" + (ec && ec != std::errc::no_such_file_or_directory ? " (" + ec.message() + ")" : ""));
    if (fs::is_directory(st)) throw UsageError(path + ": is a directory, expected " + expected);
    if (!fs::is_regular_file(st) && !fs::is_fifo(st))
        throw UsageError(path + ": is not a regular file (a device or a socket), expected " + expected);
}

// An output must not be one of the inputs: a typo such as `-o mesh.vtu` must not replace the mesh.
inline void checkNotAnInput(const std::string& output, const std::string& input, const std::string& what) {
    std::error_code ec;
    if (std::filesystem::equivalent(output, input, ec) && !ec)
        throw UsageError(what + " " + output + ": is the input file " + input + "; it would be overwritten");
}

// An output is written to a temporary file and renamed over the target: the target must be a regular file or
// not exist yet (renaming over /dev/null or /dev/stdout would replace the device node itself).
inline void checkReplaceable(const std::string& output, const std::string& what) {
    std::error_code ec;
    const std::filesystem::file_status st = std::filesystem::status(output, ec);
    if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st) && !std::filesystem::is_directory(st))
        throw UsageError(what + " " + output + ": is not a regular file (a device, a pipe or a socket): ugvr writes a new file " +
                         "and renames it into place");
}

// A finite number of MiB > 0, the whole string; false otherwise.
inline bool parsePositiveMiB(const std::string& s, double& mib) {
    std::size_t used = 0;
    try {
        mib = std::stod(s, &used);
    } catch (const std::exception&) {
        return false;
    }
    return used == s.size() && std::isfinite(mib) && mib > 0;
}

// --pool-mb: a finite number of MiB > 0 (CLI11's PositiveNumber lets "nan" through and prints 300 digits for "inf").
inline CLI::Validator positiveMiB() {
    return CLI::Validator(
        [](std::string& s) -> std::string {
            double v = 0;
            if (!parsePositiveMiB(s, v)) return "expected a number of MiB > 0, got \"" + s + "\"";
            return {};
        },
        "MiB > 0", "MiB");
}

// --parallelism: image-space bands for "image", and for "auto" unless the projector/merger pipeline was asked for
// (its thread counts or one of its own options).
inline bool chooseImageSpace(const std::string& parallelism, bool pipelineRequested) {
    return parallelism == "image" || (parallelism == "auto" && !pipelineRequested);
}

// --cell-order auto|visibility|kd (the value already checked by CLI11 or the bench sweep).
inline CellOrder parseCellOrder(const std::string& v) {
    return v == "kd" ? CellOrder::KdTree : v == "visibility" ? CellOrder::Visibility : CellOrder::Auto;
}
inline const char* cellOrderName(CellOrder o) {
    return o == CellOrder::KdTree ? "kd" : o == CellOrder::Visibility ? "visibility" : "auto";
}

// What the projector/merger pipeline allocates up front (the segment pool and the merger queues) must fit in memory: a
// request for more than half of this machine's memory is refused before anything is allocated.
inline void checkRendererMemory(const RenderOptions& o) {
    if (o.imageSpace) return;  // no pool, no queues: each thread holds one small buffer
    const double mib = 1024.0 * 1024.0;
    const double pool = o.pipeline.poolMB > 0 ? o.pipeline.poolMB * mib : static_cast<double>(defaultPoolBytes(o));
    const double queues = static_cast<double>(mergerAreas(o)) * o.pipeline.mergerQueueSize * sizeof(void*);
    const double physical = static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGE_SIZE));
    if (!(physical > 0) || pool + queues <= physical / 2) return;
    char text[512];
    std::snprintf(text, sizeof text,
                  "the renderer would need %.0f MiB up front (segment pool %.0f MiB for %d projectors x %d merger areas with "
                  "--buffer-size %d, merger queues %.0f MiB), more than half of this machine's memory (%.0f MiB): give a smaller "
                  "--pool-mb, --buffer-size, --merger-queue-size or fewer threads",
                  (pool + queues) / mib, pool / mib, o.projectors, mergerAreas(o), o.pipeline.bufferSize, queues / mib, physical / mib);
    throw UsageError(text);
}

} // namespace ugvr::cli
