#pragma once
// Pieces shared by the mesh and surface readers: scalar types and their bulk conversion (memcpy + byte swap,
// no per-value virtual calls), ASCII number scanning with std::from_chars, file positions for messages, and
// the check of a grid's cell structure (offsets, types, vertex counts, index ranges).
#include <algorithm>
#include <cstddef>
#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <new>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <vector>

#include "ugvr/error.h"
#include "ugvr/grid.h"

namespace ugvr::io {

enum class ScalarType : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

[[nodiscard]] constexpr std::size_t scalarSize(ScalarType t) {
    switch (t) {
    case ScalarType::Int8:
    case ScalarType::UInt8: return 1;
    case ScalarType::Int16:
    case ScalarType::UInt16: return 2;
    case ScalarType::Int32:
    case ScalarType::UInt32:
    case ScalarType::Float32: return 4;
    case ScalarType::Int64:
    case ScalarType::UInt64:
    case ScalarType::Float64: return 8;
    }
    return 1;
}
[[nodiscard]] constexpr bool isIntegerType(ScalarType t) { return t != ScalarType::Float32 && t != ScalarType::Float64; }
[[nodiscard]] const char* scalarTypeName(ScalarType t);  // the VTK XML name: "Float32"
// VTK XML type names ("Int32", "Float64"; also the old "Int" aliases are not accepted).
[[nodiscard]] std::optional<ScalarType> scalarTypeFromXml(std::string_view name);

// The readers' threads: the hardware's, at most 8.
[[nodiscard]] unsigned workerCount();

// Runs work(begin, end, worker) over [0, n) on up to `threads` threads (contiguous ranges; worker 0 is the calling
// thread). The exception of the lowest range wins, so messages do not depend on timing.
template <typename Work>
void parallelRanges(std::uint64_t n, unsigned threads, Work&& work) {
    if (threads <= 1 || n < 2) {
        work(0, n, 0u);
        return;
    }
    threads = static_cast<unsigned>(std::min<std::uint64_t>(threads, n));
    std::vector<std::exception_ptr> errors(threads);
    std::vector<std::thread> pool;
    pool.reserve(threads - 1);
    auto range = [&](unsigned t) {
        try {
            work(n * t / threads, n * (t + 1) / threads, t);
        } catch (...) {
            errors[t] = std::current_exception();
        }
    };
    for (unsigned t = 1; t < threads; ++t) {
        try {
            pool.emplace_back(range, t);
        } catch (const std::system_error&) {
            range(t);  // no thread available: do it here
        }
    }
    range(0);
    for (auto& th : pool) th.join();
    for (const auto& e : errors) {
        if (e) std::rethrow_exception(e);
    }
}


// v + add with wrap-around (a hostile value cannot overflow).
[[nodiscard]] inline std::int64_t plusWrapping(std::int64_t v, std::int64_t add) {
    return static_cast<std::int64_t>(static_cast<std::uint64_t>(v) + static_cast<std::uint64_t>(add));
}

// Converts `count` values stored at `src` (swapped byte order when `swap`) to doubles.
void convertToDouble(const std::uint8_t* src, std::size_t count, ScalarType type, bool swap, double* out);
// Converts to int64. Floating-point sources are not accepted (the caller checks); returns the index of the first
// value that does not fit (a UInt64 above INT64_MAX), or `count` when all fit.
std::size_t convertToInt64(const std::uint8_t* src, std::size_t count, ScalarType type, bool swap, std::int64_t* out);

// Asks the kernel to back [p, p + bytes) with transparent huge pages (Linux, THP in "madvise" mode): the first
// touch of a big fresh array then costs one fault per 2 MB instead of one per 4 KB (in a VM, where a fault can
// cost 10 us, that is most of the time spent reading a file). Where huge pages do not pay (hugePagesWanted),
// asks for small pages instead. A no-op elsewhere or for small ranges.
void adviseHugePages(void* p, std::size_t bytes);

// Has the kernel back [p, p + bytes) with zeroed pages now, on several threads (Linux 5.14's
// MADV_POPULATE_WRITE over slices of the range): the faults and the kernel's zeroing of fresh memory, otherwise
// taken one after another by the thread that first touches it (std::vector's resize), run on every core.
// A no-op for small ranges or where the kernel lacks it.
enum class Populate { forWriting, forReading };  // MADV_POPULATE_WRITE (fresh memory), MADV_POPULATE_READ (a file mapping)
void populateInParallel(void* p, std::size_t bytes, Populate how = Populate::forWriting);
// The same for the whole pages in [p, p + bytes), on the calling thread; false where the kernel lacks it.
bool populateNow(void* p, std::size_t bytes);
// Unmaps a populated read-only file mapping, its page-table entries dropped on every core first.
void unmapInParallel(void* p, std::size_t bytes);

// v.resize(n) for a big output array, with huge pages advised and the memory populated on all cores before
// resize first touches it.
template <typename T>
void resizeLarge(std::vector<T>& v, std::size_t n) {
    if (n > v.capacity() && n * sizeof(T) >= (std::size_t{4} << 20)) {
        v.reserve(n);
        adviseHugePages(v.data(), v.capacity() * sizeof(T));
        populateInParallel(v.data() + v.size(), (n - v.size()) * sizeof(T));
    }
    v.resize(n);
}

// a * b without overflow, or nullopt.
[[nodiscard]] inline std::optional<std::uint64_t> checkedMul(std::uint64_t a, std::uint64_t b) {
    std::uint64_t r;
    if (__builtin_mul_overflow(a, b, &r)) return std::nullopt;
    return r;
}
[[nodiscard]] inline std::optional<std::uint64_t> checkedAdd(std::uint64_t a, std::uint64_t b) {
    std::uint64_t r;
    if (__builtin_add_overflow(a, b, &r)) return std::nullopt;
    return r;
}

// Where something is in the file: a byte offset (binary and XML files) or a line (legacy ASCII files).
struct Position {
    bool isLine = false;
    std::uint64_t value = 0;
    static Position byte(std::uint64_t b) { return {false, b}; }
    static Position line(std::uint64_t l) { return {true, l}; }
};
[[nodiscard]] inline InputError errorAt(const std::string& file, Position p, const std::string& what) {
    return p.isLine ? errorAtLine(file, p.value, what) : errorAtByte(file, p.value, what);
}

[[nodiscard]] inline bool isSpace(unsigned char c) {
    return c == ' ' || c == '\n' || c == '\r' || c == '\t' || c == '\f' || c == '\v';
}

// Parses one number token ("-1.5e3", "nan", "+2"); false when the whole token is not a number.
bool parseDouble(std::string_view token, double& out);
bool parseInt64(std::string_view token, std::int64_t& out);
bool parseUInt64(std::string_view token, std::uint64_t& out);

// The bytes of a text file without a leading UTF-8 byte order mark (some Windows programs write one).
[[nodiscard]] inline std::span<const std::uint8_t> withoutByteOrderMark(std::span<const std::uint8_t> d) {
    return d.size() >= 3 && d[0] == 0xEF && d[1] == 0xBB && d[2] == 0xBF ? d.subspan(3) : d;
}

// The type="..." of a VTK XML file's <VTKFile> root, looked for in its first 4 KB ("" when not there): the
// readers are chosen by it (UnstructuredGrid, PUnstructuredGrid, Collection).
[[nodiscard]] inline std::string_view vtkXmlRootType(std::span<const std::uint8_t> d) {
    const std::string_view head(reinterpret_cast<const char*>(d.data()), std::min<std::size_t>(d.size(), 4096));
    const std::size_t root = head.find("<VTKFile");
    if (root == std::string_view::npos) return {};
    const std::size_t end = std::min(head.find('>', root), head.size());
    for (std::size_t t = head.find("type=\"", root); t < end; t = head.find("type=\"", t + 1)) {
        if (!isSpace(static_cast<unsigned char>(head[t - 1]))) continue;  // not header_type="..."
        const std::size_t q = head.find('"', t + 6);
        return q < end ? head.substr(t + 6, q - t - 6) : std::string_view{};
    }
    return {};
}

// ugvr numbers points and tetrahedra in 32 bits (TetMesh, the cell blocks, the walls' face ids 4 x tetrahedron +
// face): the most a mesh may hold. The readers check a file's declared counts against them before allocating.
inline constexpr std::uint64_t kMaxPoints = 2147483646;      // INT32_MAX - 1
inline constexpr std::uint64_t kMaxCells = 2147483647;       // INT32_MAX
inline constexpr std::uint64_t kMaxTetrahedra = 1073741823;  // 2^30 - 1
// "" when `points` points and `cells` cells are within those limits, else what is wrong, for an InputError.
[[nodiscard]] std::string beyondIndexLimits(std::uint64_t points, std::uint64_t cells);

// A token of a text file, for a message: quoted, cut to 40 characters, bytes that are not printable as \xNN.
[[nodiscard]] std::string quotedToken(std::string_view token);

// Formats a count with thousands separators: 604674 -> "604,674".
[[nodiscard]] std::string withCommas(std::uint64_t n);
// Shortest round-trip text of a double.
[[nodiscard]] std::string formatNumber(double v);

// How to find the file position of value i of an array (only called to build an error message).
using Locator = std::function<Position(std::size_t index)>;

// Checks one grid (or one piece) read from a file: `grid.offsets` (cells + 1 entries, starting at 0),
// `grid.types` and `grid.connectivity` for `grid.pointCount()` points. The locators give the position of
// value i of the offsets (index i is the end of cell i - 1, as VTK files store them, so pass the locator of
// the value that ends cell i at index i + 1), types and connectivity arrays.
struct CellLocators {
    Locator offsets;       // position of offsets[i] (i >= 1)
    Locator types;         // position of types[i]
    Locator connectivity;  // position of connectivity[i]
};
// A connectivity array's vertex numbers, checked as a reader converts them to VertexIndex (in cache, not in a
// second pass over memory) against the points they may name, [first, first + count): the piece's points where
// they are known, else any point ugvr can number. A value outside is stored as -1, the first of them (the lowest
// index) kept for the message, which checkCellSlice gives once the cells' structure has been checked.
struct VertexCheck {
    std::int64_t first = 0;
    std::uint64_t count = kMaxPoints;
    bool exact = false;                // [first, first + count) are the points: values inside need no other check
    std::size_t outsideAt = SIZE_MAX;  // index of the first value outside, or SIZE_MAX
    std::int64_t outsideValue = 0;     // its value as converted

    [[nodiscard]] static VertexCheck of(std::int64_t first, std::uint64_t points) { return {first, points, true}; }
    [[nodiscard]] bool inside(std::int64_t v) const { return static_cast<std::uint64_t>(v) - static_cast<std::uint64_t>(first) < count; }
    void noteOutside(std::size_t at, std::int64_t v) {
        if (at < outsideAt) outsideAt = at, outsideValue = v;
    }
    void merge(const VertexCheck& part) { noteOutside(part.outsideAt, part.outsideValue); }
    // Every value was checked against the points and lay among them.
    [[nodiscard]] bool allInside() const { return exact && outsideAt == SIZE_MAX; }
    // One value into its slot `at`: itself if inside, else -1 (and noted).
    [[nodiscard]] VertexIndex narrow(std::int64_t v, std::size_t at) {
        if (inside(v)) return static_cast<VertexIndex>(v);
        noteOutside(at, v);
        return -1;
    }
};

// `n` vertex numbers converted (convertToInt64) a cache-sized run at a time, `add` plusWrapping'd to each, and
// narrowed by `check` into out[0, n): the value at out[i] is the array's value `at + i` (for `check`'s note).
// Returns the index of the first value that does not fit in 64 bits, or `n`.
std::size_t convertVertices(const std::uint8_t* src, std::size_t n, ScalarType type, bool swap, VertexIndex* out,
                            std::int64_t add, VertexCheck& check, std::size_t at);
// convertToInt64 of `n` values a cache-sized run at a time, `add` plusWrapping'd to each (a piece's offsets).
std::size_t convertIndices(const std::uint8_t* src, std::size_t n, ScalarType type, bool swap, std::int64_t* out,
                           std::int64_t add);

// convertToDouble / convertToInt64 / convertVertices of a large array on every core (contiguous ranges, a
// cache-sized run at a time). The integer forms return the index of the first value that does not fit, or `count`.
void convertToDoubleOnCores(const std::uint8_t* src, std::size_t count, ScalarType type, bool swap, double* out);
std::size_t convertToInt64OnCores(const std::uint8_t* src, std::size_t count, ScalarType type, bool swap, std::int64_t* out);
std::size_t convertVerticesOnCores(const std::uint8_t* src, std::size_t count, ScalarType type, bool swap, VertexIndex* out,
                                   VertexCheck& check);

// `vertices`: how the connectivity was checked as it was read.
void checkCellStructure(const RawGrid& grid, std::size_t pointCount, const CellLocators& where, const VertexCheck& vertices = {});

// The same checks over one piece's slice of a joined grid, whose offsets and connectivity are already rebased:
// cell c runs from (c ? ends[c - 1] : start) to ends[c], and its vertices are numbered from `pointBase`.
// Messages give the values as the piece's file holds them (less `start`, less `pointBase`).
struct CellSlice {
    std::span<const std::uint8_t> types;
    std::int64_t start = 0;
    std::span<const std::int64_t> ends;
    std::span<const VertexIndex> connectivity;
    std::int64_t pointBase = 0;
    VertexCheck vertices;  // how the connectivity was checked as it was read (its indices relative to the slice)
};
void checkCellSlice(const std::string& file, const CellSlice& cells, std::size_t pointCount, const CellLocators& where);

// Checks that every coordinate is finite; `where` gives the position of coordinate value i (3 per point).
void checkFinitePoints(const RawGrid& grid, const Locator& where);
void checkFinitePoints(const std::string& file, std::span<const double> coordinates, const Locator& where);

// Runs a reader, turning running out of memory into an InputError that names the file.
template <class Read>
auto readReportingMemory(const std::string& name, Read read) -> decltype(read()) {
    try {
        return read();
    } catch (const InputError&) {
        throw;
    } catch (const std::bad_alloc&) {
        throw errorInFile(name, "out of memory while reading the file (it needs more memory than is available)");
    } catch (const std::length_error&) {
        throw errorInFile(name, "out of memory while reading the file (an array is too large)");
    }
}

} // namespace ugvr::io
