#include "io/io_common.h"

#include <sys/mman.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include "common/huge_page_allocator.h"
#include "common/on_workers.h"
#include "io/cell_types.h"

namespace ugvr::io {

void adviseHugePages(void* p, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
    constexpr std::uintptr_t kPage = 4096;
    const auto begin = (reinterpret_cast<std::uintptr_t>(p) + kPage - 1) & ~(kPage - 1);
    const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kPage - 1);
    if (end > begin + (std::uintptr_t{2} << 20)) {
        // Advice only: errors ignored.
        (void)::madvise(reinterpret_cast<void*>(begin), end - begin, hugePagesWanted(true) ? MADV_HUGEPAGE : MADV_NOHUGEPAGE);
    }
#else
    (void)p;
    (void)bytes;
#endif
}

bool populateNow(void* p, std::size_t bytes) {
#ifdef MADV_POPULATE_WRITE
    const auto begin = (reinterpret_cast<std::uintptr_t>(p) + 4095) & ~std::uintptr_t{4095};
    const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~std::uintptr_t{4095};
    return end <= begin || ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE) == 0;
#else
    (void)p;
    (void)bytes;
    return false;
#endif
}

namespace {

// madvise(advice) over the whole pages of [p, p + bytes) in 2 MiB slices on every core (the calls take the
// address space's lock shared, so they run side by side). A no-op for ranges under two slices or one core.
void adviseInSlices(void* p, std::size_t bytes, int advice) {
    constexpr std::uintptr_t kSlice = std::uintptr_t{2} << 20;  // whole huge pages
    const auto begin = (reinterpret_cast<std::uintptr_t>(p) + 4095) & ~std::uintptr_t{4095};
    const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~std::uintptr_t{4095};
    const unsigned threads = workerCount();
    if (threads < 2 || end < begin + 2 * kSlice) return;
    const std::uintptr_t slices = (end - begin + kSlice - 1) / kSlice;
    std::atomic<std::uintptr_t> next{0};
    std::atomic<bool> supported{true};
    onAvailableThreads(threads, [&] {
        for (std::uintptr_t s = next++; s < slices && supported; s = next++) {
            const std::uintptr_t a = begin + s * kSlice, b = std::min(end, a + kSlice);
            if (::madvise(reinterpret_cast<void*>(a), b - a, advice) != 0) supported = false;  // left to the kernel
        }
    });
}

} // namespace

void populateInParallel(void* p, std::size_t bytes, Populate how) {
#if defined(MADV_POPULATE_WRITE) && defined(MADV_POPULATE_READ)
    adviseInSlices(p, bytes, how == Populate::forWriting ? MADV_POPULATE_WRITE : MADV_POPULATE_READ);
#else
    (void)p;
    (void)bytes;
    (void)how;
#endif
}

void unmapInParallel(void* p, std::size_t bytes) {
    // munmap takes the lock exclusively and drops every page-table entry on one thread; MADV_DONTNEED drops them
    // on every core first (a private read-only file mapping: the page cache keeps the pages).
    if (bytes >= (std::size_t{16} << 20)) adviseInSlices(p, bytes, MADV_DONTNEED);
    ::munmap(p, bytes);
}

unsigned workerCount() {
    static const unsigned n = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
    return n;
}

const char* scalarTypeName(ScalarType t) {
    switch (t) {
    case ScalarType::Int8: return "Int8";
    case ScalarType::UInt8: return "UInt8";
    case ScalarType::Int16: return "Int16";
    case ScalarType::UInt16: return "UInt16";
    case ScalarType::Int32: return "Int32";
    case ScalarType::UInt32: return "UInt32";
    case ScalarType::Int64: return "Int64";
    case ScalarType::UInt64: return "UInt64";
    case ScalarType::Float32: return "Float32";
    case ScalarType::Float64: return "Float64";
    }
    return "?";
}

std::optional<ScalarType> scalarTypeFromXml(std::string_view name) {
    static constexpr std::pair<std::string_view, ScalarType> kNames[] = {
        {"Int8", ScalarType::Int8},       {"UInt8", ScalarType::UInt8},     {"Int16", ScalarType::Int16},
        {"UInt16", ScalarType::UInt16},   {"Int32", ScalarType::Int32},     {"UInt32", ScalarType::UInt32},
        {"Int64", ScalarType::Int64},     {"UInt64", ScalarType::UInt64},   {"Float32", ScalarType::Float32},
        {"Float64", ScalarType::Float64},
    };
    for (const auto& [n, t] : kNames) {
        if (n == name) return t;
    }
    return std::nullopt;
}

namespace {

template <typename U>
inline U loadSwapped(const std::uint8_t* p, bool swap) {
    U u;
    std::memcpy(&u, p, sizeof(U));
    if (swap) {
        if constexpr (sizeof(U) == 2) u = __builtin_bswap16(u);
        if constexpr (sizeof(U) == 4) u = __builtin_bswap32(u);
        if constexpr (sizeof(U) == 8) u = __builtin_bswap64(u);
    }
    return u;
}

template <typename T>
inline T load(const std::uint8_t* p, bool swap) {
    if constexpr (sizeof(T) == 1) {
        T v;
        std::memcpy(&v, p, 1);
        return v;
    } else {
        using U = std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                     std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
        const U u = loadSwapped<U>(p, swap);
        T v;
        std::memcpy(&v, &u, sizeof(T));
        return v;
    }
}

template <typename T, typename Out>
void convertLoop(const std::uint8_t* src, std::size_t count, bool swap, Out* out) {
    if (swap) {
        for (std::size_t i = 0; i < count; ++i) out[i] = static_cast<Out>(load<T>(src + i * sizeof(T), true));
    } else {
        for (std::size_t i = 0; i < count; ++i) out[i] = static_cast<Out>(load<T>(src + i * sizeof(T), false));
    }
}

} // namespace

void convertToDouble(const std::uint8_t* src, std::size_t count, ScalarType type, bool swap, double* out) {
    switch (type) {
    case ScalarType::Int8: convertLoop<std::int8_t>(src, count, swap, out); break;
    case ScalarType::UInt8: convertLoop<std::uint8_t>(src, count, swap, out); break;
    case ScalarType::Int16: convertLoop<std::int16_t>(src, count, swap, out); break;
    case ScalarType::UInt16: convertLoop<std::uint16_t>(src, count, swap, out); break;
    case ScalarType::Int32: convertLoop<std::int32_t>(src, count, swap, out); break;
    case ScalarType::UInt32: convertLoop<std::uint32_t>(src, count, swap, out); break;
    case ScalarType::Int64: convertLoop<std::int64_t>(src, count, swap, out); break;
    case ScalarType::UInt64: convertLoop<std::uint64_t>(src, count, swap, out); break;
    case ScalarType::Float32: convertLoop<float>(src, count, swap, out); break;
    case ScalarType::Float64:
        if (!swap) {
            if (count) std::memcpy(out, src, count * sizeof(double));
        } else {
            convertLoop<double>(src, count, true, out);
        }
        break;
    }
}

std::size_t convertToInt64(const std::uint8_t* src, std::size_t count, ScalarType type, bool swap, std::int64_t* out) {
    switch (type) {
    case ScalarType::Int8: convertLoop<std::int8_t>(src, count, swap, out); break;
    case ScalarType::UInt8: convertLoop<std::uint8_t>(src, count, swap, out); break;
    case ScalarType::Int16: convertLoop<std::int16_t>(src, count, swap, out); break;
    case ScalarType::UInt16: convertLoop<std::uint16_t>(src, count, swap, out); break;
    case ScalarType::Int32: convertLoop<std::int32_t>(src, count, swap, out); break;
    case ScalarType::UInt32: convertLoop<std::uint32_t>(src, count, swap, out); break;
    case ScalarType::Int64:
        if (!swap) {
            if (count) std::memcpy(out, src, count * sizeof(std::int64_t));
        } else {
            convertLoop<std::int64_t>(src, count, true, out);
        }
        break;
    case ScalarType::UInt64:
        for (std::size_t i = 0; i < count; ++i) {
            const auto v = load<std::uint64_t>(src + i * 8, swap);
            if (v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) return i;
            out[i] = static_cast<std::int64_t>(v);
        }
        break;
    case ScalarType::Float32:
    case ScalarType::Float64: return 0;
    }
    return count;
}

namespace {

constexpr std::size_t kRun = 4096;  // values converted at a time: the run stays in the first-level cache

} // namespace

std::size_t convertIndices(const std::uint8_t* src, std::size_t n, ScalarType type, bool swap, std::int64_t* out,
                           std::int64_t add) {
    const std::size_t size = scalarSize(type);
    for (std::size_t r0 = 0; r0 < n; r0 += kRun) {
        const std::size_t m = std::min(kRun, n - r0);
        std::int64_t* o = out + r0;
        const std::size_t r = convertToInt64(src + r0 * size, m, type, swap, o);
        if (r != m) return r0 + r;
        if (add != 0) {
            for (std::size_t i = 0; i < m; ++i) o[i] = plusWrapping(o[i], add);
        }
    }
    return n;
}

std::size_t convertVertices(const std::uint8_t* src, std::size_t n, ScalarType type, bool swap, VertexIndex* out,
                            std::int64_t add, VertexCheck& check, std::size_t at) {
    const std::size_t size = scalarSize(type);
    const auto first = static_cast<std::uint64_t>(check.first);
    const std::uint64_t count = check.count;
    std::int64_t run[kRun];
    for (std::size_t r0 = 0; r0 < n; r0 += kRun) {
        const std::size_t m = std::min(kRun, n - r0);
        const std::size_t r = convertToInt64(src + r0 * size, m, type, swap, run);
        if (r != m) return r0 + r;
        // Without branches (the loop vectorizes): values outside become -1; the first of them is looked for only
        // when there is one.
        bool outside = false;
        VertexIndex* o = out + r0;
        for (std::size_t i = 0; i < m; ++i) {
            const std::int64_t v = plusWrapping(run[i], add);
            const bool in = static_cast<std::uint64_t>(v) - first < count;
            outside |= !in;
            o[i] = in ? static_cast<VertexIndex>(v) : -1;
        }
        if (outside) {
            for (std::size_t i = 0; i < m; ++i) {
                const std::int64_t v = plusWrapping(run[i], add);
                if (!check.inside(v)) {
                    check.noteOutside(at + r0 + i, v);
                    break;
                }
            }
        }
    }
    return n;
}

namespace {

// Large arrays are converted on all cores.
unsigned threadsFor(std::size_t count) { return count >= (std::size_t{1} << 18) ? workerCount() : 1u; }

} // namespace

void convertToDoubleOnCores(const std::uint8_t* src, std::size_t count, ScalarType type, bool swap, double* out) {
    const std::size_t size = scalarSize(type);
    parallelRanges(count, threadsFor(count), [&](std::uint64_t a, std::uint64_t b, unsigned) {
        convertToDouble(src + a * size, static_cast<std::size_t>(b - a), type, swap, out + a);
    });
}

namespace {

// The index of the first value that did not fit, the lowest of all ranges'.
class FirstMisfit {
public:
    explicit FirstMisfit(std::size_t none) : first_(none) {}
    void offer(std::size_t at) {
        std::size_t seen = first_.load();
        while (at < seen && !first_.compare_exchange_weak(seen, at)) {}
    }
    [[nodiscard]] std::size_t get() const { return first_.load(); }

private:
    std::atomic<std::size_t> first_;
};

} // namespace

std::size_t convertToInt64OnCores(const std::uint8_t* src, std::size_t count, ScalarType type, bool swap, std::int64_t* out) {
    const std::size_t size = scalarSize(type);
    FirstMisfit misfit(count);
    parallelRanges(count, threadsFor(count), [&](std::uint64_t a, std::uint64_t b, unsigned) {
        const auto n = static_cast<std::size_t>(b - a);
        const std::size_t r = convertIndices(src + a * size, n, type, swap, out + a, 0);
        if (r != n) misfit.offer(a + r);
    });
    return misfit.get();
}

std::size_t convertVerticesOnCores(const std::uint8_t* src, std::size_t count, ScalarType type, bool swap, VertexIndex* out,
                                   VertexCheck& check) {
    const std::size_t size = scalarSize(type);
    FirstMisfit misfit(count);
    std::mutex checkMutex;
    parallelRanges(count, threadsFor(count), [&](std::uint64_t a, std::uint64_t b, unsigned) {
        const auto n = static_cast<std::size_t>(b - a);
        VertexCheck mine = check;
        const std::size_t r = convertVertices(src + a * size, n, type, swap, out + a, 0, mine, a);
        if (r != n) misfit.offer(a + r);
        const std::lock_guard<std::mutex> lock(checkMutex);
        check.merge(mine);
    });
    return misfit.get();
}

bool parseDouble(std::string_view token, double& out) {
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    if (token.empty()) return false;
    const char* end = token.data() + token.size();
    auto [p, ec] = std::from_chars(token.data(), end, out);
    if (p != end) return false;
    if (ec == std::errc::result_out_of_range) {
        // from_chars leaves `out` unchanged; give the value its limit, as strtod does: tiny values underflow to
        // zero (a negative exponent), huge ones become infinite (and are then rejected where finite is required).
        const auto e = token.find_first_of("eE");
        const bool negExp = e != std::string_view::npos && e + 1 < token.size() && token[e + 1] == '-';
        const bool neg = token.front() == '-';
        const double inf = std::numeric_limits<double>::infinity();
        out = negExp ? (neg ? -0.0 : 0.0) : (neg ? -inf : inf);
        return true;
    }
    return ec == std::errc();
}

bool parseInt64(std::string_view token, std::int64_t& out) {
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    if (token.empty()) return false;
    const char* end = token.data() + token.size();
    auto [p, ec] = std::from_chars(token.data(), end, out);
    return ec == std::errc() && p == end;
}

bool parseUInt64(std::string_view token, std::uint64_t& out) {
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    if (token.empty()) return false;
    const char* end = token.data() + token.size();
    auto [p, ec] = std::from_chars(token.data(), end, out);
    return ec == std::errc() && p == end;
}

std::string quotedToken(std::string_view token) {
    constexpr std::size_t kShown = 40;
    std::string out = "'";
    for (std::size_t i = 0; i < token.size() && i < kShown; ++i) {
        const auto c = static_cast<unsigned char>(token[i]);
        if (c >= 0x20 && c < 0x7f) {
            out.push_back(static_cast<char>(c));
        } else {
            static const char* kHex = "0123456789abcdef";
            out += "\\x";
            out.push_back(kHex[c >> 4]);
            out.push_back(kHex[c & 15]);
        }
    }
    if (token.size() > kShown) out += "...";
    return out + "'";
}

std::string beyondIndexLimits(std::uint64_t points, std::uint64_t cells) {
    if (points > kMaxPoints) {
        return withCommas(points) + " points declared: ugvr numbers points in 32 bits (at most " + withCommas(kMaxPoints) +
               "); split the mesh into pieces and render them on several MPI ranks, or coarsen it";
    }
    if (cells > kMaxCells) {
        return withCommas(cells) + " cells declared: ugvr numbers cells in 32 bits (at most " + withCommas(kMaxCells) +
               ", and at most " + withCommas(kMaxTetrahedra) +
               " tetrahedra after splitting); split the mesh into pieces and render them on several MPI ranks, or coarsen it";
    }
    return {};
}

std::string withCommas(std::uint64_t n) {
    std::string digits = std::to_string(n);
    std::string out;
    const std::size_t lead = digits.size() % 3;
    for (std::size_t i = 0; i < digits.size(); ++i) {
        if (i != 0 && i >= lead && (i - lead) % 3 == 0) out.push_back(',');
        out.push_back(digits[i]);
    }
    return out;
}

std::string formatNumber(double v) {
    char buf[64];
    auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
    if (ec != std::errc()) return "?";
    return std::string(buf, p);
}

void checkCellStructure(const RawGrid& grid, std::size_t pointCount, const CellLocators& where, const VertexCheck& vertices) {
    const std::size_t cells = grid.types.size();
    const auto& off = grid.offsets;
    if (off.size() != cells + 1) {
        throw errorAt(grid.source, where.offsets(off.empty() ? 0 : off.size() - 1),
                      "the offsets array has " + withCommas(off.empty() ? 0 : off.size() - 1) + " entries, expected " +
                          withCommas(cells) + " (one per cell)");
    }
    checkCellSlice(grid.source, {grid.types, off[0], std::span(off).subspan(1), grid.connectivity, 0, vertices},
                   pointCount, where);
}

namespace {

// v - base as the file held it (the slices add their bases with wrap-around, so that no hostile value overflows).
inline std::int64_t lessBase(std::int64_t v, std::int64_t base) {
    return static_cast<std::int64_t>(static_cast<std::uint64_t>(v) - static_cast<std::uint64_t>(base));
}

} // namespace

void checkCellSlice(const std::string& file, const CellSlice& s, std::size_t pointCount, const CellLocators& where) {
    const std::size_t cells = s.types.size();
    const std::int64_t* ends = s.ends.data();
    const auto& conn = s.connectivity;
    // off(i): the file's offset value i (i = 0: the cells' start), as the checks of a single file see it.
    auto off = [&](std::size_t i) { return i == 0 ? 0 : lessBase(ends[i - 1], s.start); };
    // Vertex counts a type allows, [least, most]; an undefined type allows none.
    std::int64_t least[256], most[256];
    for (int t = 0; t < 256; ++t) {
        const auto info = detail::cellTypeInfo(t);
        least[t] = !info.defined ? 1 : info.fixedVertices >= 0 ? info.fixedVertices : info.minVertices;
        most[t] = !info.defined ? 0 : info.fixedVertices >= 0 ? info.fixedVertices : INT64_MAX;
    }
    // One pass over every cell first, on every core, without branches (a table of the 256 type ids, no early
    // exit): whether the offsets decrease somewhere, whether a cell's vertex count does not suit its type. The
    // first bad cell is looked for, and reported, only when there is one.
    std::atomic<bool> anyDecreasing{false}, anyBadCell{false};
    parallelRanges(cells, cells >= (std::size_t{1} << 20) ? workerCount() : 1u, [&](std::uint64_t a, std::uint64_t b, unsigned) {
        bool decreasing = false, badCell = false;
        std::int64_t previous = off(a);
        for (auto c = static_cast<std::size_t>(a); c < b; ++c) {
            const std::int64_t end = lessBase(ends[c], s.start);
            const auto n = static_cast<std::int64_t>(static_cast<std::uint64_t>(end) - static_cast<std::uint64_t>(previous));
            const std::uint8_t type = s.types[c];
            decreasing |= end < previous;
            badCell |= (n < least[type]) | (n > most[type]);  // exact where the offsets do not decrease
            previous = end;
        }
        if (decreasing) anyDecreasing = true;
        if (badCell) anyBadCell = true;
    });
    if (anyDecreasing) {
        for (std::size_t i = 1; i <= cells; ++i) {
            if (off(i) < off(i - 1)) {
                throw errorAt(file, where.offsets(i),
                              "offsets decrease at cell " + std::to_string(i - 1) + " (" + std::to_string(off(i - 1)) +
                                  " then " + std::to_string(off(i)) + "): expected non-decreasing offsets");
            }
        }
    }
    if (static_cast<std::uint64_t>(off(cells)) != conn.size()) {
        throw errorAt(file, where.offsets(cells),
                      "the offsets end at " + std::to_string(off(cells)) + " but the connectivity has " +
                          std::to_string(conn.size()) + " entries");
    }
    const bool badCell = anyBadCell;
    for (std::size_t c = 0; badCell && c < cells; ++c) {
        const int type = s.types[c];
        const auto info = detail::cellTypeInfo(type);
        if (!info.defined) {
            throw errorAt(file, where.types(c),
                          "cell " + std::to_string(c) + " has cell type " + std::to_string(type) +
                              ", which is not a VTK cell type (see vtkCellType.h)");
        }
        const std::int64_t n = off(c + 1) - off(c);
        if (info.fixedVertices >= 0 ? n != info.fixedVertices : n < info.minVertices) {
            throw errorAt(file, where.offsets(c + 1),
                          "cell " + std::to_string(c) + " (" + cellTypeName(type) + ") has " + std::to_string(n) +
                              " vertices, expected " + (info.fixedVertices >= 0 ? "" : "at least ") +
                              std::to_string(info.fixedVertices >= 0 ? info.fixedVertices : info.minVertices));
        }
    }
    // Vertex numbers relative to the piece's first point, unsigned: one comparison finds those below and above.
    const auto np = static_cast<std::uint64_t>(pointCount);
    const auto base = static_cast<std::uint64_t>(s.pointBase);
    bool outside = false;
    if (!s.vertices.allInside()) {
        for (const VertexIndex v : conn) outside |= static_cast<std::uint64_t>(std::int64_t{v}) - base >= np;
    }
    if (!outside) return;
    for (std::size_t i = 0; i < conn.size(); ++i) {
        if (static_cast<std::uint64_t>(std::int64_t{conn[i]}) - base < np) continue;
        // A value outside the range it was converted with is held as -1; its own value was kept.
        const std::int64_t value = i == s.vertices.outsideAt ? s.vertices.outsideValue : std::int64_t{conn[i]};
        // The cell holding connectivity entry i.
        std::size_t c = 0;
        {
            std::size_t a = 0, b = cells;  // first cell whose end is > i
            while (a < b) {
                const std::size_t m = (a + b) / 2;
                if (static_cast<std::uint64_t>(off(m + 1)) > i) b = m; else a = m + 1;
            }
            c = a;
        }
        throw errorAt(file, where.connectivity(i),
                      "connectivity index " + std::to_string(lessBase(value, s.pointBase)) + " is out of range (" +
                          withCommas(pointCount) + " points) in cell " + std::to_string(c) + " (" +
                          cellTypeName(c < cells ? s.types[c] : -1) + ")");
    }
}

void checkFinitePoints(const RawGrid& grid, const Locator& where) { checkFinitePoints(grid.source, grid.points, where); }

void checkFinitePoints(const std::string& file, std::span<const double> p, const Locator& where) {
    bool ok = true;
    for (const double v : p) ok &= std::isfinite(v);
    if (ok) return;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!std::isfinite(p[i])) {
            static const char* kAxis[] = {"x", "y", "z"};
            throw errorAt(file, where(i),
                          "point " + std::to_string(i / 3) + " has a non-finite " + kAxis[i % 3] + " coordinate (" +
                              formatNumber(p[i]) + "): coordinates must be finite numbers");
        }
    }
}

} // namespace ugvr::io
