#pragma once
// `ugvr render --max-memory SIZE`: the most memory the render may take, and the refusal of a mesh that will not fit,
// from the counts its file declares before it is read (.vtu) and from the grid before the mesh is built (every
// format), with the estimate (ugvr/memory_estimate.h) and what would fit.
#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

#include "input_series.h"
#include "ugvr/grid.h"

namespace ugvr::cli {

void addMaxMemoryOption(CLI::App& cmd, std::string& maxMemory);
// The limit in bytes: SIZE ("512M", "2.5G", "1T", "800000000"; K, M, G, T are powers of 1024), or by default 80 % of
// the memory available now (MemAvailable, and the cgroup's limit where lower). A bad SIZE is a UsageError.
struct MemoryLimit {
    std::uint64_t bytes = 0;
    std::string what;  // for messages: "--max-memory 2G", "80 % of the 14.2 GB available; ..."
};
MemoryLimit memoryLimit(const std::string& maxMemory);
// Reads the chosen step of `in` as readInput does, refusing (InputError) a mesh whose estimated peak for a
// `pixels`-pixel image exceeds the limit: before reading where the format declares its counts, else before the
// tetrahedral mesh is built.
RawGrid readInputWithin(const InputArgs& in, const MemoryLimit& limit, std::uint64_t pixels);

} // namespace ugvr::cli
