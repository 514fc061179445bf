// --max-memory: the limit, and the checks against the memory model before reading and before building.
#include "memory_budget.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "ugvr/error.h"
#include "ugvr/memory_estimate.h"

namespace ugvr::cli {

namespace {

std::string gigabytes(std::uint64_t bytes) {
    char text[32];
    std::snprintf(text, sizeof text, bytes >= (1ull << 30) ? "%.1f GB" : "%.0f MB",
                  bytes >= (1ull << 30) ? double(bytes) / double(1ull << 30) : double(bytes) / double(1ull << 20));
    return text;
}

std::string withCommas(std::uint64_t n) {
    std::string digits = std::to_string(n), out;
    for (std::size_t i = 0; i < digits.size(); ++i) {
        if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
        out += digits[i];
    }
    return out;
}

// /proc/meminfo's MemAvailable, 0 where unknown.
std::uint64_t memAvailable() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    std::uint64_t kb = 0;
    std::string unit;
    while (in >> key >> kb) {
        std::getline(in, unit);
        if (key == "MemAvailable:") return kb * 1024;
    }
    return 0;
}

// The cgroup (v2, else v1) memory limit of this process, 0 where none.
std::uint64_t cgroupLimit() {
    for (const char* path : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
        std::ifstream in(path);
        std::uint64_t v = 0;
        if (in >> v && v > 0 && v < (1ull << 60)) return v;
    }
    return 0;
}

std::uint64_t parseSize(const std::string& text) {
    std::istringstream in(text);
    double v = 0;
    std::string unit;
    if (!(in >> v) || !std::isfinite(v) || v <= 0) throw UsageError("--max-memory: expected a size such as 512M or 2.5G, got '" + text + "'");
    in >> unit;
    double scale = 1;
    if (!unit.empty()) {
        const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(unit[0])));
        const std::string rest = unit.substr(1);
        if (u == 'K') scale = 1024.0;
        else if (u == 'M') scale = 1024.0 * 1024;
        else if (u == 'G') scale = 1024.0 * 1024 * 1024;
        else if (u == 'T') scale = 1024.0 * 1024 * 1024 * 1024;
        else if (u != 'B' || !rest.empty()) scale = 0;
        if (!(rest.empty() || rest == "B" || rest == "iB" || rest == "b")) scale = 0;
    }
    std::string trailing;
    if (scale == 0 || (in >> trailing)) throw UsageError("--max-memory: expected a size such as 512M or 2.5G, got '" + text + "'");
    return static_cast<std::uint64_t>(std::min(v * scale, 1.8e19));
}

void refuse(const std::string& file, const MeshCounts& counts, const MemoryEstimate& e, const MemoryLimit& limit,
            std::uint64_t pixels, const char* when) {
    const std::uint64_t fit = tetrahedraWithin(counts, limit.bytes, pixels);
    const std::string need = "the render would need about " + gigabytes(e.peak) + " (" + withCommas(counts.tetrahedra) +
                             " tetrahedra, " + withCommas(counts.points) + " points; " + when + "), more than the limit of " +
                             gigabytes(limit.bytes) + " (" + limit.what + ")";
    if (fit == 0) {
        throw errorInFile(file, need + ": the image and the process alone need about " +
                                    gigabytes(estimateMemory(MeshCounts{}, pixels).peak) + "; raise --max-memory");
    }
    throw errorInFile(file, need + ": a coarser mesh of at most about " + withCommas(fit) +
                                " tetrahedra fits, or render on more MPI ranks on other nodes (--mpi: ranks other than 0 "
                                "hold only their share), or raise --max-memory");
}

} // namespace

void addMaxMemoryOption(CLI::App& cmd, std::string& maxMemory) {
    cmd.add_option("--max-memory", maxMemory,
                   "SIZE (512M, 2.5G; K, M, G, T powers of 1024): refuse a mesh whose estimated peak memory exceeds it, "
                   "before it is read (default: 80 % of the memory available)");
}

MemoryLimit memoryLimit(const std::string& maxMemory) {
    MemoryLimit m;
    if (!maxMemory.empty()) {
        m.bytes = parseSize(maxMemory);
        m.what = "--max-memory " + maxMemory;
        return m;
    }
    std::uint64_t available = memAvailable();
    if (const std::uint64_t cg = cgroupLimit(); cg > 0 && (available == 0 || cg < available)) available = cg;
    if (available == 0) {
        m.bytes = ~std::uint64_t{0};  // unknown: no limit
        m.what = "no limit";
        return m;
    }
    m.bytes = available / 10 * 8;
    m.what = "80 % of the " + gigabytes(available) + " available; --max-memory SIZE sets another";
    return m;
}

RawGrid readInputWithin(const InputArgs& in, const MemoryLimit& limit, std::uint64_t pixels) {
    const SelectedStep selected = selectInputStep(in);
    const std::vector<std::string>& parts = selected.series.steps.at(selected.step).parts;
    if (parts.size() == 1) {
        if (const std::optional<MeshCounts> declared = declaredMeshCounts(parts[0])) {
            const MemoryEstimate e = estimateMemory(*declared, pixels);
            if (e.peak > limit.bytes) refuse(parts[0], *declared, e, limit, pixels, "as its header declares, before reading");
        }
    }
    RawGrid grid = readInput(in, selected);
    const MeshCounts counts = countsOf(grid);
    const MemoryEstimate e = estimateMemory(counts, pixels);
    if (e.peak > limit.bytes) refuse(grid.source.empty() ? selected.series.origin : grid.source, counts, e, limit, pixels, "read, before building the mesh");
    return grid;
}

} // namespace ugvr::cli
