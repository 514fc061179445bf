// Legacy VTK (.vtk) reader: ASCII and BINARY (big-endian), DATASET UNSTRUCTURED_GRID, the classic
// count-prefixed CELLS layout (file versions up to 4.2) and the OFFSETS/CONNECTIVITY layout of 5.x.
//
// Positions in messages are lines for ASCII files and byte offsets for BINARY files. Every count a header
// declares is checked against the bytes left in the file before anything is allocated.
#include <algorithm>
#include <bit>
#include <cctype>
#include <cstring>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "io/io_common.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr {

namespace {

using namespace io;

// A legacy data type: a numeric type, a packed bit array, or strings.
struct LegacyType {
    enum Kind { Numeric, Bit, String } kind = Numeric;
    ScalarType type = ScalarType::Float32;
};

std::string upper(std::string_view s) {
    std::string u(s);
    for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return u;
}

std::optional<LegacyType> legacyType(std::string_view name) {
    const std::string n = upper(name);
    static const std::pair<const char*, ScalarType> kTypes[] = {
        {"UNSIGNED_CHAR", ScalarType::UInt8},    {"CHAR", ScalarType::Int8},
        {"SIGNED_CHAR", ScalarType::Int8},       {"UNSIGNED_SHORT", ScalarType::UInt16},
        {"SHORT", ScalarType::Int16},            {"UNSIGNED_INT", ScalarType::UInt32},
        {"INT", ScalarType::Int32},              {"UNSIGNED_LONG", ScalarType::UInt64},
        {"LONG", ScalarType::Int64},             {"UNSIGNED_LONG_LONG", ScalarType::UInt64},
        {"LONG_LONG", ScalarType::Int64},        {"FLOAT", ScalarType::Float32},
        {"DOUBLE", ScalarType::Float64},         {"VTKIDTYPE", ScalarType::Int32},  // VTK writes ids as int
        {"VTKTYPEINT8", ScalarType::Int8},       {"VTKTYPEUINT8", ScalarType::UInt8},
        {"VTKTYPEINT16", ScalarType::Int16},     {"VTKTYPEUINT16", ScalarType::UInt16},
        {"VTKTYPEINT32", ScalarType::Int32},     {"VTKTYPEUINT32", ScalarType::UInt32},
        {"VTKTYPEINT64", ScalarType::Int64},     {"VTKTYPEUINT64", ScalarType::UInt64},
        {"VTKTYPEFLOAT32", ScalarType::Float32}, {"VTKTYPEFLOAT64", ScalarType::Float64},
    };
    for (const auto& [k, t] : kTypes) {
        if (n == k) return LegacyType{LegacyType::Numeric, t};
    }
    if (n == "BIT") return LegacyType{LegacyType::Bit, ScalarType::UInt8};
    if (n == "STRING" || n == "UTF8_STRING") return LegacyType{LegacyType::String, ScalarType::UInt8};
    return std::nullopt;
}

// VTK percent-encodes names with spaces and other special characters ("my%20field").
std::string decodeName(std::string_view s) {
    std::string out;
    out.reserve(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
            std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
            out.push_back(static_cast<char>(std::stoi(std::string(s.substr(i + 1, 2)), nullptr, 16)));
            i += 2;
        } else {
            out.push_back(s[i]);
        }
    }
    return out;
}

// Where an array's values start: a byte offset (binary) or the position and line of the first token (ASCII).
struct Segment {
    std::size_t pos = 0;
    std::uint64_t line = 1;
    std::size_t valueSize = 0;  // binary
};

class LegacyReader {
public:
    LegacyReader(std::span<const std::uint8_t> bytes, const std::string& name) : file_(bytes), name_(name) {}
    RawGrid read();

private:
    enum class Section { None, Point, Cell };

    // Lexing.
    void skipSpace();
    std::string_view token();
    std::string_view peekToken();
    bool tokenOnLine();  // another token before the end of this line?
    std::string_view restOfLine();
    void beginBinaryData(const std::string& what);  // BINARY: the data start after the end of this line
    std::uint64_t readCount(const std::string& what);
    [[nodiscard]] Position here() const { return binary_ ? Position::byte(pos_) : Position::line(line_); }
    [[nodiscard]] InputError error(const std::string& what) const { return errorAt(name_, here(), what); }
    [[nodiscard]] std::size_t remaining() const { return file_.size() - pos_; }
    // ASCII: a number that runs into the end of the file may have been cut ("104.5" -> "10"); VTK ends every
    // data block with a newline, so this is taken for a truncated file.
    void checkNotCut(Position p, const std::string& what, std::uint64_t k, std::uint64_t count) const {
        if (pos_ >= file_.size()) {
            throw errorAt(name_, p, "the file is truncated: it ends inside value " + std::to_string(k) + " of " +
                                        std::to_string(count) + " of " + what +
                                        " (a complete file ends its data with a newline)");
        }
    }

    // Values.
    LegacyType readType(const std::string& what);
    Segment readValues(const LegacyType& t, std::uint64_t count, std::vector<double>& out, const std::string& what);
    Segment readInts(const LegacyType& t, std::uint64_t count, std::vector<std::int64_t>& out, const std::string& what);
    template <class T, class ConvertOnCores>
    Segment readBinaryIntegers(const LegacyType& t, std::uint64_t count, std::vector<T>& out, const std::string& what,
                               const ConvertOnCores& convertOnCores);
    // Vertex numbers, narrowed by `check` as they are converted.
    Segment readVertices(const LegacyType& t, std::uint64_t count, std::vector<VertexIndex>& out, const std::string& what,
                         VertexCheck& check);
    // ASCII: `count` whitespace-separated values, each through `parse` (a `noun` in messages), into `out`.
    template <class T, class Parse>
    void readAscii(std::uint64_t count, std::vector<T>& out, const std::string& what, Segment& seg, Parse parse,
                   const char* noun) {
        checkCount(count, 1, what);
        skipSpace();
        seg.pos = pos_;
        seg.line = line_;
        resizeLarge(out, static_cast<std::size_t>(count));
        for (std::size_t k = 0; k < out.size(); ++k) {
            skipSpace();
            const Position p = here();
            const std::string_view tok = token();
            if (tok.empty()) {
                throw errorAt(name_, p, "the file is truncated: " + what + " ends after " + std::to_string(k) +
                                            " of " + std::to_string(count) + " values");
            }
            if (!parse(tok, out[k])) {
                throw errorAt(name_, p, what + ": invalid " + noun + " \"" + std::string(tok.substr(0, 40)) +
                                            "\" (value " + std::to_string(k) + " of " + std::to_string(count) + ")");
            }
            checkNotCut(p, what, k, count);
        }
    }
    void skipStrings(std::uint64_t count, const std::string& what);
    Locator locator(const Segment& s, std::function<std::size_t(std::size_t)> tokenIndex = {}) const;
    void checkCount(std::uint64_t count, std::size_t valueSize, const std::string& what);

    // Sections.
    void readHeader();
    void readPoints();
    void readCells();
    void readCellTypes();
    void readField(Section section, std::uint64_t tuples);
    void readAttribute(const std::string& keyword, Section section, std::uint64_t tuples);
    void skipMetadata();
    void addArray(Section section, DataArray&& array);

    std::span<const std::uint8_t> file_;
    const std::string& name_;
    std::size_t pos_ = 0;
    std::uint64_t line_ = 1;
    bool binary_ = false;
    RawGrid grid_;
    bool havePoints_ = false, haveCells_ = false, haveTypes_ = false;
    VertexCheck connVertices_;  // how the cells' vertex numbers were checked (against the points, if read before)
    std::size_t cellCount_ = 0;       // from CELLS
    bool classicCells_ = true;
    Segment pointsSeg_, cellsSeg_, offsetsSeg_, connSeg_, typesSeg_;
    std::optional<std::uint64_t> cellDataTuples_;
    std::uint64_t cellDataLine_ = 0;
    std::size_t cellDataPos_ = 0;
};

void LegacyReader::skipSpace() {
    while (pos_ < file_.size() && isSpace(file_[pos_])) {
        if (file_[pos_] == '\n') ++line_;
        ++pos_;
    }
}

std::string_view LegacyReader::token() {
    skipSpace();
    const std::size_t start = pos_;
    while (pos_ < file_.size() && !isSpace(file_[pos_])) ++pos_;
    return {reinterpret_cast<const char*>(file_.data()) + start, pos_ - start};
}

std::string_view LegacyReader::peekToken() {
    const std::size_t p = pos_;
    const std::uint64_t l = line_;
    const std::string_view t = token();
    pos_ = p;
    line_ = l;
    return t;
}

bool LegacyReader::tokenOnLine() {
    std::size_t p = pos_;
    while (p < file_.size() && (file_[p] == ' ' || file_[p] == '\t' || file_[p] == '\r')) ++p;
    return p < file_.size() && file_[p] != '\n';
}

std::string_view LegacyReader::restOfLine() {
    const std::size_t start = pos_;
    while (pos_ < file_.size() && file_[pos_] != '\n') ++pos_;
    std::string_view s(reinterpret_cast<const char*>(file_.data()) + start, pos_ - start);
    if (pos_ < file_.size()) {
        ++pos_;
        ++line_;
    }
    while (!s.empty() && isSpace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
}

void LegacyReader::beginBinaryData(const std::string& what) {
    if (!binary_) return;
    while (pos_ < file_.size() && (file_[pos_] == ' ' || file_[pos_] == '\t' || file_[pos_] == '\r')) ++pos_;
    if (pos_ >= file_.size()) throw error("the file is truncated: the binary data of " + what + " is missing");
    if (file_[pos_] != '\n') {
        throw error("unexpected text after the header line of " + what + ": expected the end of the line");
    }
    ++pos_;
    ++line_;
}

std::uint64_t LegacyReader::readCount(const std::string& what) {
    const Position p = (skipSpace(), here());
    const std::string_view t = token();
    std::uint64_t n = 0;
    if (t.empty()) throw errorAt(name_, p, "the file is truncated: expected " + what);
    if (!parseUInt64(t, n)) {
        throw errorAt(name_, p, "expected " + what + " (a non-negative integer), got \"" + std::string(t.substr(0, 40)) + "\"");
    }
    return n;
}

LegacyType LegacyReader::readType(const std::string& what) {
    skipSpace();
    const Position p = here();
    const std::string_view t = token();
    if (t.empty()) throw errorAt(name_, p, "the file is truncated: expected the data type of " + what);
    const auto lt = legacyType(t);
    if (!lt) {
        throw errorAt(name_, p,
                      "unknown data type \"" + std::string(t.substr(0, 40)) + "\" for " + what +
                          ": expected float, double, int, unsigned_char, vtktypeint64...");
    }
    return *lt;
}

void LegacyReader::checkCount(std::uint64_t count, std::size_t valueSize, const std::string& what) {
    if (binary_) {
        const auto bytes = checkedMul(count, valueSize);
        if (!bytes || *bytes > remaining()) {
            throw error("the file is truncated or corrupt: " + what + " declares " + std::to_string(count) +
                        " values (" + (bytes ? std::to_string(*bytes) : std::string("too many")) + " bytes), only " +
                        std::to_string(remaining()) + " bytes remain");
        }
    } else if (count > (remaining() + 1) / 2) {
        throw error("the file is truncated or corrupt: " + what + " declares " + std::to_string(count) +
                    " values, but the " + std::to_string(remaining()) + " bytes left can hold at most " +
                    std::to_string((remaining() + 1) / 2));
    }
}

Segment LegacyReader::readValues(const LegacyType& t, std::uint64_t count, std::vector<double>& out, const std::string& what) {
    Segment seg;
    if (t.kind == LegacyType::String) throw error(what + ": string arrays cannot hold numbers");
    if (binary_) {
        if (t.kind == LegacyType::Bit) {
            const std::uint64_t bytes = count / 8 + (count % 8 != 0);
            checkCount(bytes, 1, what);
            seg.pos = pos_;
            seg.valueSize = 0;
            resizeLarge(out, static_cast<std::size_t>(count));
            for (std::size_t i = 0; i < out.size(); ++i) out[i] = (file_[pos_ + i / 8] >> (7 - i % 8)) & 1;
            pos_ += static_cast<std::size_t>(bytes);
            return seg;
        }
        const std::size_t size = scalarSize(t.type);
        checkCount(count, size, what);
        seg.pos = pos_;
        seg.valueSize = size;
        resizeLarge(out, static_cast<std::size_t>(count));
        convertToDoubleOnCores(file_.data() + pos_, out.size(), t.type, std::endian::native == std::endian::little, out.data());
        pos_ += out.size() * size;
        return seg;
    }
    readAscii(count, out, what, seg, parseDouble, "number");
    return seg;
}

// A binary integer array of `count` values into `out`, converted on every core by
// convertOnCores(bytes, count, out) (the index of the first value that does not fit, or count).
template <class T, class ConvertOnCores>
Segment LegacyReader::readBinaryIntegers(const LegacyType& t, std::uint64_t count, std::vector<T>& out, const std::string& what,
                                         const ConvertOnCores& convertOnCores) {
    const std::size_t size = scalarSize(t.type);
    checkCount(count, size, what);
    Segment seg;
    seg.pos = pos_;
    seg.valueSize = size;
    resizeLarge(out, static_cast<std::size_t>(count));
    const std::size_t bad = convertOnCores(file_.data() + pos_, out.size(), out.data());
    if (bad != out.size()) {
        throw errorAt(name_, Position::byte(pos_ + bad * size), what + ": value " + std::to_string(bad) + " is too large");
    }
    pos_ += out.size() * size;
    return seg;
}

Segment LegacyReader::readInts(const LegacyType& t, std::uint64_t count, std::vector<std::int64_t>& out, const std::string& what) {
    if (t.kind != LegacyType::Numeric || !isIntegerType(t.type)) {
        throw error(what + " must have an integer type (int, vtktypeint64...)");
    }
    if (binary_) {
        return readBinaryIntegers(t, count, out, what, [&](const std::uint8_t* src, std::size_t n, std::int64_t* dst) {
            return convertToInt64OnCores(src, n, t.type, std::endian::native == std::endian::little, dst);
        });
    }
    Segment seg;
    readAscii(count, out, what, seg, parseInt64, "integer");
    return seg;
}

Segment LegacyReader::readVertices(const LegacyType& t, std::uint64_t count, std::vector<VertexIndex>& out,
                                   const std::string& what, VertexCheck& check) {
    if (!binary_) {
        std::vector<std::int64_t> values;
        const Segment seg = readInts(t, count, values, what);
        resizeLarge(out, values.size());
        for (std::size_t i = 0; i < values.size(); ++i) out[i] = check.narrow(values[i], i);
        return seg;
    }
    if (t.kind != LegacyType::Numeric || !isIntegerType(t.type)) {
        throw error(what + " must have an integer type (int, vtktypeint64...)");
    }
    return readBinaryIntegers(t, count, out, what, [&](const std::uint8_t* src, std::size_t n, VertexIndex* dst) {
        return convertVerticesOnCores(src, n, t.type, std::endian::native == std::endian::little, dst, check);
    });
}

void LegacyReader::skipStrings(std::uint64_t count, const std::string& what) {
    if (binary_) throw error(what + ": binary string arrays are not supported (save the file as ASCII or drop the array)");
    // ASCII: one (percent-encoded) string per line.
    checkCount(count, 1, what);
    restOfLine();
    for (std::uint64_t k = 0; k < count; ++k) {
        if (pos_ >= file_.size()) throw error("the file is truncated: " + what + " ends after " + std::to_string(k) + " strings");
        restOfLine();
    }
}

Locator LegacyReader::locator(const Segment& s, std::function<std::size_t(std::size_t)> tokenIndex) const {
    if (binary_) {
        return [s, tokenIndex](std::size_t i) {
            const std::size_t k = tokenIndex ? tokenIndex(i) : i;
            return Position::byte(s.pos + k * s.valueSize);
        };
    }
    const std::span<const std::uint8_t> file = file_;
    return [s, tokenIndex, file](std::size_t i) {
        const std::size_t target = tokenIndex ? tokenIndex(i) : i;
        std::size_t p = s.pos, k = 0;
        std::uint64_t line = s.line;
        while (true) {
            while (p < file.size() && isSpace(file[p])) {
                if (file[p] == '\n') ++line;
                ++p;
            }
            if (p >= file.size() || k == target) break;
            while (p < file.size() && !isSpace(file[p])) ++p;
            ++k;
        }
        return Position::line(line);
    };
}

void LegacyReader::readHeader() {
    const std::string_view first = restOfLine();
    const std::string f = upper(first);
    if (f.rfind("# VTK DATAFILE", 0) != 0) {
        throw errorAtLine(name_, 1, "not a legacy VTK file: the first line should be \"# vtk DataFile Version x.y\"");
    }
    restOfLine();  // title
    const std::string format = upper(restOfLine());
    if (format == "ASCII") {
        binary_ = false;
    } else if (format == "BINARY") {
        binary_ = true;
    } else {
        throw errorAtLine(name_, 3, "expected ASCII or BINARY on line 3, got \"" + format.substr(0, 40) + "\"");
    }
    skipSpace();
    const Position p = here();
    const std::string kw = upper(token());
    if (kw != "DATASET") {
        throw errorAt(name_, p,
                      kw.empty() ? "the file is truncated: expected DATASET UNSTRUCTURED_GRID"
                                 : "expected DATASET UNSTRUCTURED_GRID, got \"" + kw.substr(0, 40) + "\"");
    }
    const std::string type = upper(token());
    if (type != "UNSTRUCTURED_GRID") {
        throw errorAt(name_, p,
                      "dataset type " + (type.empty() ? std::string("(missing)") : type.substr(0, 40)) +
                          " is not supported: ugvr reads DATASET UNSTRUCTURED_GRID only (convert the data with VTK or "
                          "ParaView, e.g. vtkAppendFilter, and save it as an unstructured grid)");
    }
}

void LegacyReader::readPoints() {
    if (havePoints_) throw error("a second POINTS section");
    const std::uint64_t n = readCount("the number of points");
    const LegacyType t = readType("POINTS");
    if (t.kind != LegacyType::Numeric) throw error("POINTS must have a numeric type");
    const auto count = checkedMul(n, 3);
    if (!count) throw error("POINTS declares too many points");
    beginBinaryData("POINTS");
    const std::string what = "POINTS (" + std::to_string(n) + " points)";
    checkCount(*count, t.kind == LegacyType::Numeric ? scalarSize(t.type) : 1, what);
    if (const std::string beyond = beyondIndexLimits(n, 0); !beyond.empty()) throw error("POINTS: " + beyond);
    pointsSeg_ = readValues(t, *count, grid_.points, what);
    havePoints_ = true;
}

void LegacyReader::readCells() {
    if (haveCells_) throw error("a second CELLS section");
    const std::uint64_t a = readCount("the number of cells");
    const std::uint64_t b = readCount("the size of the cell list");
    if (const std::string beyond = beyondIndexLimits(0, a); !beyond.empty()) throw error("CELLS: " + beyond);
    if (upper(peekToken()) == "OFFSETS") {
        // 5.x: CELLS <offsets count> <connectivity count>, then OFFSETS <type> and CONNECTIVITY <type>.
        classicCells_ = false;
        token();
        const LegacyType ot = readType("OFFSETS");
        beginBinaryData("OFFSETS");
        std::vector<std::int64_t> offsets;
        offsetsSeg_ = readInts(ot, a, offsets, "OFFSETS");
        skipSpace();
        const Position p = here();
        const std::string kw = upper(token());
        if (kw != "CONNECTIVITY") {
            throw errorAt(name_, p, kw.empty() ? "the file is truncated: expected CONNECTIVITY after OFFSETS"
                                               : "expected CONNECTIVITY after OFFSETS, got \"" + kw.substr(0, 40) + "\"");
        }
        const LegacyType ct = readType("CONNECTIVITY");
        beginBinaryData("CONNECTIVITY");
        if (havePoints_) connVertices_ = VertexCheck::of(0, grid_.pointCount());
        connSeg_ = readVertices(ct, b, grid_.connectivity, "CONNECTIVITY", connVertices_);
        if (offsets.empty()) offsets.push_back(0);
        if (offsets[0] != 0) {
            throw errorAt(name_, locator(offsetsSeg_)(0),
                          "OFFSETS must start at 0, got " + std::to_string(offsets[0]));
        }
        grid_.offsets = std::move(offsets);
        cellCount_ = grid_.offsets.size() - 1;
        haveCells_ = true;
        return;
    }
    // Classic: CELLS <cells> <size>, then <size> integers: for each cell its vertex count and its vertices.
    // Read straight into offsets and connectivity.
    classicCells_ = true;
    if (b < a) throw error("CELLS declares " + std::to_string(a) + " cells in a list of only " + std::to_string(b) + " integers");
    beginBinaryData("CELLS");
    checkCount(b, 4, "CELLS");
    if (!binary_) skipSpace();
    cellsSeg_ = Segment{pos_, line_, 4};
    resizeLarge(grid_.offsets, static_cast<std::size_t>(a) + 1);
    grid_.offsets[0] = 0;
    resizeLarge(grid_.connectivity, static_cast<std::size_t>(b - a));
    Position last = here();
    auto next = [&](std::uint64_t flat) -> std::int64_t {
        if (binary_) {
            std::uint32_t u;
            std::memcpy(&u, file_.data() + cellsSeg_.pos + 4 * flat, 4);
            if constexpr (std::endian::native == std::endian::little) u = __builtin_bswap32(u);
            last = Position::byte(cellsSeg_.pos + 4 * flat);
            return static_cast<std::int32_t>(u);
        }
        skipSpace();
        last = here();
        const std::string_view tok = token();
        std::int64_t v = 0;
        if (tok.empty()) {
            throw errorAt(name_, last, "the file is truncated: CELLS ends after " + std::to_string(flat) + " of " +
                                           std::to_string(b) + " integers");
        }
        if (!parseInt64(tok, v)) {
            throw errorAt(name_, last, "CELLS: invalid integer \"" + std::string(tok.substr(0, 40)) + "\" (value " +
                                           std::to_string(flat) + " of " + std::to_string(b) + ")");
        }
        checkNotCut(last, "CELLS", flat, b);
        return v;
    };
    std::uint64_t flat = 0;
    std::size_t out = 0;
    VertexIndex* conn = grid_.connectivity.data();
    if (havePoints_) connVertices_ = VertexCheck::of(0, grid_.pointCount());
    for (std::size_t c = 0; c < a; ++c) {
        if (flat >= b) {
            throw errorAt(name_, last,
                          "CELLS: the list of " + std::to_string(b) + " integers ends in cell " + std::to_string(c) +
                              " of " + std::to_string(a));
        }
        const std::int64_t k = next(flat++);
        if (k < 0 || static_cast<std::uint64_t>(k) > b - flat || out + static_cast<std::size_t>(k) > grid_.connectivity.size()) {
            throw errorAt(name_, last,
                          "CELLS: cell " + std::to_string(c) + " declares " + std::to_string(k) +
                              " vertices, more than the list of " + std::to_string(b) + " integers holds");
        }
        for (std::int64_t j = 0; j < k; ++j, ++out) conn[out] = connVertices_.narrow(next(flat++), out);
        grid_.offsets[c + 1] = static_cast<std::int64_t>(out);
    }
    if (flat != b) {
        throw errorAt(name_, last,
                      "CELLS: the " + std::to_string(a) + " cells use " + std::to_string(flat) + " integers, but the size is " +
                          std::to_string(b));
    }
    if (binary_) pos_ = cellsSeg_.pos + 4 * static_cast<std::size_t>(b);
    cellCount_ = static_cast<std::size_t>(a);
    haveCells_ = true;
}

void LegacyReader::readCellTypes() {
    if (haveTypes_) throw error("a second CELL_TYPES section");
    const std::uint64_t n = readCount("the number of cell types");
    beginBinaryData("CELL_TYPES");
    std::vector<std::int64_t> t;
    typesSeg_ = readInts(LegacyType{LegacyType::Numeric, ScalarType::Int32}, n, t, "CELL_TYPES");
    const Locator where = locator(typesSeg_);
    grid_.types.resize(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] < 0 || t[i] > 255) {
            throw errorAt(name_, where(i),
                          "cell " + std::to_string(i) + " has cell type " + std::to_string(t[i]) +
                              ", which is not a VTK cell type (see vtkCellType.h)");
        }
        grid_.types[i] = static_cast<std::uint8_t>(t[i]);
    }
    haveTypes_ = true;
}

void LegacyReader::skipMetadata() {
    // METADATA, then lines (COMPONENT_NAMES, INFORMATION n, NAME ... LOCATION ..., DATA ...) up to an empty line.
    restOfLine();
    while (pos_ < file_.size()) {
        if (restOfLine().empty()) break;
    }
}

void LegacyReader::addArray(Section section, DataArray&& array) {
    if (section == Section::Point) grid_.pointData.push_back(std::move(array));
    else if (section == Section::Cell) grid_.cellData.push_back(std::move(array));
}

void LegacyReader::readField(Section section, std::uint64_t tuples) {
    token();  // the field's name
    const std::uint64_t n = readCount("the number of FIELD arrays");
    if (n > remaining()) throw error("FIELD declares " + std::to_string(n) + " arrays, more than the file can hold");
    for (std::uint64_t i = 0; i < n; ++i) {
        skipSpace();
        std::string_view nameTok = token();
        while (upper(nameTok) == "METADATA") {
            skipMetadata();
            skipSpace();
            nameTok = token();
        }
        if (nameTok.empty()) throw error("the file is truncated: FIELD array " + std::to_string(i) + " of " + std::to_string(n) + " is missing");
        if (nameTok == "NULL_ARRAY") continue;
        const std::string arrayName = decodeName(nameTok);
        const std::string what = "FIELD array '" + arrayName + "'";
        const std::uint64_t comps = readCount("the number of components of " + what);
        const std::uint64_t count = readCount("the number of tuples of " + what);
        const LegacyType t = readType(what);
        if (comps == 0 || comps > (1u << 20)) throw error(what + ": invalid number of components " + std::to_string(comps));
        const auto values = checkedMul(comps, count);
        if (!values) throw error(what + " declares too many values");
        if (t.kind == LegacyType::String) {
            skipStrings(*values, what);
            grid_.warnings.push_back(name_ + ": skipped string array '" + arrayName + "'");
            continue;
        }
        beginBinaryData(what);
        DataArray array;
        array.name = arrayName;
        array.components = static_cast<int>(comps);
        readValues(t, *values, array.values, what);
        if (section == Section::None) continue;  // field data of the dataset itself (TIME, ...): not per point or cell
        if (count != tuples) {
            grid_.warnings.push_back(name_ + ": skipped " + what + ": " + std::to_string(count) + " tuples, not one per " +
                                     (section == Section::Point ? "point" : "cell"));
            continue;
        }
        addArray(section, std::move(array));
    }
}

void LegacyReader::readAttribute(const std::string& kw, Section section, std::uint64_t tuples) {
    const std::string nameTok(token());
    if (nameTok.empty()) throw error("the file is truncated: expected the name of the " + kw + " array");
    DataArray array;
    array.name = decodeName(nameTok);
    const std::string what = kw + " '" + array.name + "'";
    if (kw == "LOOKUP_TABLE") {
        // A colour table (size RGBA entries): not data, skipped.
        const std::uint64_t size = readCount("the size of LOOKUP_TABLE " + array.name);
        const auto values = checkedMul(size, 4);
        if (!values) throw error(what + " declares too many entries");
        beginBinaryData(what);
        std::vector<double> ignored;
        readValues(binary_ ? LegacyType{LegacyType::Numeric, ScalarType::UInt8} : LegacyType{LegacyType::Numeric, ScalarType::Float32},
                   *values, ignored, what);
        return;
    }
    if (kw == "COLOR_SCALARS") {
        const std::uint64_t comps = readCount("the number of components of " + what);
        if (comps == 0 || comps > 16) throw error(what + ": invalid number of components " + std::to_string(comps));
        const auto values = checkedMul(comps, tuples);
        if (!values) throw error(what + " declares too many values");
        beginBinaryData(what);
        readValues(binary_ ? LegacyType{LegacyType::Numeric, ScalarType::UInt8} : LegacyType{LegacyType::Numeric, ScalarType::Float32},
                   *values, array.values, what);
        if (binary_) {
            for (double& v : array.values) v /= 255.0;  // unsigned char in binary files, [0, 1] floats in ASCII ones
        }
        array.components = static_cast<int>(comps);
        addArray(section, std::move(array));
        return;
    }
    std::uint64_t comps = 1;
    if (kw == "TEXTURE_COORDINATES") {
        comps = readCount("the dimension of " + what);
        if (comps == 0 || comps > 3) throw error(what + ": invalid dimension " + std::to_string(comps) + " (expected 1 to 3)");
    }
    const LegacyType t = readType(what);
    if (t.kind == LegacyType::String) throw error(what + ": string data are not supported here");
    if (kw == "SCALARS") {
        if (tokenOnLine()) {
            comps = readCount("the number of components of " + what);
            if (comps == 0 || comps > 4) throw error(what + ": invalid number of components " + std::to_string(comps) + " (expected 1 to 4)");
        }
        // LOOKUP_TABLE <name> is optional here.
        if (upper(peekToken()) == "LOOKUP_TABLE") {
            token();
            token();
        }
        if (section == Section::Point && grid_.activePointScalars.empty()) grid_.activePointScalars = array.name;
        if (section == Section::Cell && grid_.activeCellScalars.empty()) grid_.activeCellScalars = array.name;
    } else if (kw == "VECTORS" || kw == "NORMALS") {
        comps = 3;
    } else if (kw == "TENSORS") {
        comps = 9;
    } else if (kw == "TENSORS6") {
        comps = 6;
    }
    const auto values = checkedMul(comps, tuples);
    if (!values) throw error(what + " declares too many values");
    beginBinaryData(what);
    readValues(t, *values, array.values, what);
    array.components = static_cast<int>(comps);
    addArray(section, std::move(array));
}

RawGrid LegacyReader::read() {
    grid_.source = name_;
    readHeader();
    Section section = Section::None;
    std::uint64_t tuples = 0;
    while (true) {
        skipSpace();
        const Position p = here();
        const std::string_view tok = token();
        if (tok.empty()) break;
        const std::string kw = upper(tok);
        if (kw == "POINTS") {
            readPoints();
        } else if (kw == "CELLS") {
            readCells();
        } else if (kw == "CELL_TYPES") {
            readCellTypes();
        } else if (kw == "POINT_DATA") {
            const std::uint64_t n = readCount("the number of POINT_DATA tuples");
            if (!havePoints_) throw errorAt(name_, p, "POINT_DATA before POINTS");
            if (n != grid_.pointCount()) {
                throw errorAt(name_, p, "POINT_DATA " + std::to_string(n) + " does not match the " +
                                            std::to_string(grid_.pointCount()) + " points");
            }
            section = Section::Point;
            tuples = n;
        } else if (kw == "CELL_DATA") {
            const std::uint64_t n = readCount("the number of CELL_DATA tuples");
            const std::size_t cells = haveTypes_ ? grid_.types.size() : cellCount_;
            if (haveCells_ || haveTypes_) {
                if (n != cells) {
                    throw errorAt(name_, p, "CELL_DATA " + std::to_string(n) + " does not match the " +
                                                std::to_string(cells) + " cells");
                }
            } else {
                cellDataTuples_ = n;  // checked once the cells are read
                cellDataPos_ = pos_;
                cellDataLine_ = line_;
            }
            if (n > file_.size()) throw errorAt(name_, p, "CELL_DATA declares more cells than the file can hold");
            section = Section::Cell;
            tuples = n;
        } else if (kw == "FIELD") {
            readField(section, tuples);
        } else if (kw == "METADATA") {
            skipMetadata();
        } else if (section != Section::None &&
                   (kw == "SCALARS" || kw == "VECTORS" || kw == "NORMALS" || kw == "TENSORS" || kw == "TENSORS6" ||
                    kw == "TEXTURE_COORDINATES" || kw == "COLOR_SCALARS" || kw == "LOOKUP_TABLE" || kw == "GLOBAL_IDS" ||
                    kw == "PEDIGREE_IDS")) {
            readAttribute(kw, section, tuples);
        } else {
            throw errorAt(name_, p,
                          "unexpected \"" + std::string(tok.substr(0, 40)) + "\": expected " +
                              (section == Section::None ? "POINTS, CELLS, CELL_TYPES, POINT_DATA, CELL_DATA or FIELD"
                                                        : "SCALARS, VECTORS, NORMALS, TENSORS, TEXTURE_COORDINATES, "
                                                          "FIELD, POINT_DATA or CELL_DATA"));
        }
    }
    if (!havePoints_) throw errorAt(name_, here(), "no POINTS section: the file is truncated or not an unstructured grid");
    if (haveCells_ != haveTypes_) {
        throw errorAt(name_, here(), haveCells_ ? "CELLS without CELL_TYPES (is the file truncated?)" : "CELL_TYPES without CELLS");
    }
    if (!haveCells_) grid_.offsets.assign(1, 0);
    if (haveCells_ && grid_.types.size() != cellCount_) {
        throw errorAt(name_, locator(typesSeg_)(0),
                      "CELL_TYPES has " + std::to_string(grid_.types.size()) + " entries, but CELLS has " +
                          std::to_string(cellCount_) + " cells");
    }
    if (cellDataTuples_ && *cellDataTuples_ != grid_.types.size()) {
        throw errorAt(name_, binary_ ? Position::byte(cellDataPos_) : Position::line(cellDataLine_),
                      "CELL_DATA " + std::to_string(*cellDataTuples_) + " does not match the " +
                          std::to_string(grid_.types.size()) + " cells");
    }
    checkFinitePoints(grid_, locator(pointsSeg_));

    // Positions of the cell arrays, for messages.
    Locator offsetsLoc, connLoc;
    const std::vector<std::int64_t>* offsets = &grid_.offsets;
    if (classicCells_) {
        // Flat index of the count of cell c: offsets[c] + c; of its vertex k: offsets[c] + c + 1 + k.
        offsetsLoc = locator(cellsSeg_, [offsets](std::size_t i) {
            const std::size_t c = i == 0 ? 0 : i - 1;
            return static_cast<std::size_t>((*offsets)[c]) + c;
        });
        connLoc = locator(cellsSeg_, [offsets](std::size_t i) {
            const auto& off = *offsets;
            const std::size_t c = static_cast<std::size_t>(
                std::upper_bound(off.begin(), off.end(), static_cast<std::int64_t>(i)) - off.begin() - 1);
            return i + c + 1;
        });
    } else {
        offsetsLoc = locator(offsetsSeg_);
        connLoc = locator(connSeg_);
    }
    checkCellStructure(grid_, grid_.pointCount(), {offsetsLoc, locator(typesSeg_), connLoc}, connVertices_);
    return std::move(grid_);
}

} // namespace

RawGrid readVtkLegacy(std::span<const std::uint8_t> bytes, const std::string& name) {
    return io::readReportingMemory(name, [&] {
        LegacyReader reader(bytes, name);
        return reader.read();
    });
}

} // namespace ugvr
