// STL reader, ASCII and binary. STL stores every triangle with its own three coordinates; points with exactly
// the same coordinates are merged into one, so that triangles that share an edge share its vertex ids (the
// renderer's watertight tie rule works on ids).
//
// A file is binary when its size is exactly 84 + 50 n bytes, n being the count in its header: many binary files
// start with "solid" too, so the prefix alone cannot tell them apart.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "io/io_common.h"
#include "io/surface_triangles.h"
#include "ugvr/error.h"
#include "ugvr/surface.h"

namespace ugvr {

namespace {

using namespace io;

constexpr std::uint64_t kBinaryHeaderBytes = 84;  // 80-byte header and the uint32 triangle count
constexpr std::uint64_t kBinaryTriangleBytes = 50;  // normal, 3 vertices (float32 x 12), uint16 attribute

// Point ids by exact coordinates. -0 and +0 are the same coordinate.
class PointMerger {
public:
    explicit PointMerger(SurfaceMesh& mesh) : mesh_(mesh) {}
    void reserve(std::size_t points) { ids_.reserve(points); }

    // The id of (x, y, z), a new point if no earlier one has these coordinates; nullopt past kMaxSurfacePoints.
    std::optional<std::int32_t> id(double x, double y, double z) {
        const Key key{bits(x), bits(y), bits(z)};
        const auto [it, added] = ids_.try_emplace(key, static_cast<std::int32_t>(mesh_.x.size()));
        if (added) {
            if (mesh_.x.size() >= kMaxSurfacePoints) return std::nullopt;
            mesh_.x.push_back(x + 0.0);
            mesh_.y.push_back(y + 0.0);
            mesh_.z.push_back(z + 0.0);
        }
        return it->second;
    }

private:
    struct Key {
        std::uint64_t x, y, z;
        bool operator==(const Key&) const = default;
    };
    struct KeyHash {
        std::size_t operator()(const Key& k) const {
            std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
            h = (h ^ (h >> 29) ^ k.y) * 0xBF58476D1CE4E5B9ull;
            h = (h ^ (h >> 31) ^ k.z) * 0x94D049BB133111EBull;
            return static_cast<std::size_t>(h ^ (h >> 32));
        }
    };
    static std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v + 0.0); }  // -0 + 0 = +0

    SurfaceMesh& mesh_;
    std::unordered_map<Key, std::int32_t, KeyHash> ids_;
};

std::uint32_t loadLittleEndian32(const std::uint8_t* p) {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
    return v;
}

[[noreturn]] void tooManyPoints(const std::string& name, Position where) {
    throw errorAt(name, where, "more than " + withCommas(kMaxSurfacePoints) + " distinct points: more than a surface can hold");
}

const char* const kAxis[] = {"x", "y", "z"};

SurfaceMesh readBinaryStl(std::span<const std::uint8_t> bytes, const std::string& name) {
    const std::uint64_t count = loadLittleEndian32(bytes.data() + 80);
    SurfaceMesh mesh;
    PointMerger points(mesh);
    points.reserve(static_cast<std::size_t>(count / 2 + 3));  // a closed surface has about half as many points
    mesh.triangles.reserve(static_cast<std::size_t>(count));
    for (std::uint64_t t = 0; t < count; ++t) {
        const std::uint64_t at = kBinaryHeaderBytes + t * kBinaryTriangleBytes + 12;  // after the normal
        std::int32_t ids[3];
        for (int v = 0; v < 3; ++v) {
            double c[3];
            for (int k = 0; k < 3; ++k) {
                const std::uint64_t byte = at + 12 * v + 4 * k;
                c[k] = std::bit_cast<float>(loadLittleEndian32(bytes.data() + byte));
                if (!std::isfinite(c[k])) {
                    throw errorAtByte(name, byte,
                                      "triangle " + std::to_string(t) + ": vertex " + std::to_string(v) + " has a non-finite " +
                                          kAxis[k] + " coordinate (" + formatNumber(c[k]) + "): coordinates must be finite numbers");
                }
            }
            const auto id = points.id(c[0], c[1], c[2]);
            if (!id) tooManyPoints(name, Position::byte(at + 12 * v));
            ids[v] = *id;
        }
        addTriangle(mesh, ids[0], ids[1], ids[2]);
    }
    requireTriangles(mesh, name, count == 0 ? "the binary STL header declares 0 triangles"
                                            : "every triangle has two vertices at the same point");
    mesh.origin = name;
    return mesh;
}

// Whitespace-separated words of an ASCII STL, with their line numbers.
class StlText {
public:
    StlText(std::span<const std::uint8_t> bytes, const std::string& name)
        : p_(reinterpret_cast<const char*>(bytes.data())), end_(p_ + bytes.size()), name_(name) {}

    // The next word, or an empty view at the end of the file; line() is then the word's line.
    std::string_view next() {
        while (p_ < end_ && isSpace(static_cast<unsigned char>(*p_))) {
            if (*p_ == '\n') ++line_;
            ++p_;
        }
        const char* start = p_;
        while (p_ < end_ && !isSpace(static_cast<unsigned char>(*p_))) ++p_;
        return {start, static_cast<std::size_t>(p_ - start)};
    }
    void skipRestOfLine() {
        while (p_ < end_ && *p_ != '\n') ++p_;
    }
    [[nodiscard]] std::uint64_t line() const { return line_; }

    // The next word, which must be `keyword` (any case); `context` says where we are for the message.
    void expect(std::string_view keyword, const std::string& context) {
        const std::string_view w = next();
        if (!sameWord(w, keyword)) throw unexpected(w, "'" + std::string(keyword) + "' " + context);
    }
    double number(const std::string& what) {
        const std::string_view w = next();
        double v = 0;
        if (w.empty() || !parseDouble(w, v)) throw unexpected(w, "a number (" + what + ")");
        return v;
    }
    [[nodiscard]] InputError unexpected(std::string_view found, const std::string& expected) const {
        return errorAtLine(name_, line_,
                           "expected " + expected + ", found " + (found.empty() ? std::string("the end of the file") : quotedToken(found)));
    }
    static bool sameWord(std::string_view w, std::string_view keyword) {
        if (w.size() != keyword.size()) return false;
        for (std::size_t i = 0; i < w.size(); ++i) {
            const char c = w[i] >= 'A' && w[i] <= 'Z' ? static_cast<char>(w[i] - 'A' + 'a') : w[i];
            if (c != keyword[i]) return false;
        }
        return true;
    }

private:
    const char* p_;
    const char* end_;
    const std::string& name_;
    std::uint64_t line_ = 1;
};

class AsciiStlReader {
public:
    AsciiStlReader(std::span<const std::uint8_t> bytes, const std::string& name) : text_(bytes, name), name_(name), points_(mesh_) {}
    SurfaceMesh read();

private:
    void readFacet(std::uint64_t facet);

    StlText text_;
    const std::string& name_;
    SurfaceMesh mesh_;
    PointMerger points_;
    std::vector<std::int64_t> loop_;  // the vertex ids of the facet being read
};

// solid NAME, facets, endsolid NAME; several solids may follow one another.
SurfaceMesh AsciiStlReader::read() {
    text_.expect("solid", "at the start of an ASCII STL file");
    text_.skipRestOfLine();  // the name, which may hold spaces
    std::uint64_t facets = 0;
    for (;;) {
        const std::string_view w = text_.next();
        if (StlText::sameWord(w, "facet")) {
            readFacet(facets++);
        } else if (StlText::sameWord(w, "endsolid")) {
            text_.skipRestOfLine();
            const std::string_view after = text_.next();
            if (after.empty()) break;
            if (!StlText::sameWord(after, "solid")) throw text_.unexpected(after, "'solid' or the end of the file after 'endsolid'");
            text_.skipRestOfLine();
        } else {
            throw text_.unexpected(w, "'facet' or 'endsolid'");
        }
    }
    requireTriangles(mesh_, name_, facets == 0 ? "the file has no facets" : "every facet has two vertices at the same point");
    mesh_.origin = name_;
    return std::move(mesh_);
}

// facet normal NX NY NZ / outer loop / vertex X Y Z (3 times) / endloop / endfacet. A loop of more than three
// vertices (which some writers produce) is a polygon and is fanned.
void AsciiStlReader::readFacet(std::uint64_t facet) {
    const std::string where = "in facet " + std::to_string(facet);
    text_.expect("normal", "after 'facet'");
    for (int k = 0; k < 3; ++k) (void)text_.number(std::string("the normal's ") + kAxis[k] + " " + where);  // not used
    text_.expect("outer", "after the facet normal");
    text_.expect("loop", "after 'outer'");
    loop_.clear();
    std::string_view w = text_.next();
    for (; StlText::sameWord(w, "vertex"); w = text_.next()) {
        const std::uint64_t line = text_.line();
        double c[3];
        for (int k = 0; k < 3; ++k) {
            c[k] = text_.number(std::string("the vertex's ") + kAxis[k] + " coordinate " + where);
            if (!std::isfinite(c[k])) {
                throw errorAtLine(name_, text_.line(),
                                  "vertex " + std::to_string(loop_.size()) + " " + where + " has a non-finite " + kAxis[k] +
                                      " coordinate (" + formatNumber(c[k]) + "): coordinates must be finite numbers");
            }
        }
        const auto id = points_.id(c[0], c[1], c[2]);
        if (!id) tooManyPoints(name_, Position::line(line));
        loop_.push_back(*id);
    }
    if (!StlText::sameWord(w, "endloop")) throw text_.unexpected(w, "'vertex' or 'endloop' " + where);
    if (loop_.size() < 3) {
        throw errorAtLine(name_, text_.line(),
                          "facet " + std::to_string(facet) + " has " + std::to_string(loop_.size()) +
                              " vertices, expected 3");
    }
    text_.expect("endfacet", "after 'endloop' " + where);
    addPolygonFan(mesh_, loop_.data(), loop_.size(), 0);
}

// ASCII files start with "solid" and hold only text; a binary header may start with "solid" too, but its count
// and coordinates soon hold bytes no text has.
bool looksLikeAsciiStl(std::span<const std::uint8_t> bytes) {
    std::size_t p = 0;
    while (p < bytes.size() && isSpace(bytes[p])) ++p;
    const std::string_view rest(reinterpret_cast<const char*>(bytes.data()) + p, bytes.size() - p);
    if (!StlText::sameWord(rest.substr(0, 5), "solid")) return false;
    for (std::size_t i = 0; i < bytes.size() && i < 512; ++i) {
        if (bytes[i] < 0x20 && !isSpace(bytes[i])) return false;
    }
    return true;
}

} // namespace

SurfaceMesh readStl(std::span<const std::uint8_t> bytes, const std::string& name) {
    return io::readReportingMemory(name, [&] {
        if (bytes.empty()) throw errorInFile(name, "the file is empty");
        if (bytes.size() >= kBinaryHeaderBytes) {
            const std::uint64_t count = loadLittleEndian32(bytes.data() + 80);
            if (kBinaryHeaderBytes + kBinaryTriangleBytes * count == bytes.size()) return readBinaryStl(bytes, name);
        }
        if (looksLikeAsciiStl(withoutByteOrderMark(bytes))) {
            AsciiStlReader reader(withoutByteOrderMark(bytes), name);
            return reader.read();
        }
        if (bytes.size() < kBinaryHeaderBytes) {
            throw errorAtByte(name, bytes.size(),
                              "not an STL file: it does not start with 'solid' (ASCII STL) and is shorter than the 84-byte "
                              "header of a binary STL (" + std::to_string(bytes.size()) + " bytes)");
        }
        const std::uint64_t count = loadLittleEndian32(bytes.data() + 80);
        const std::uint64_t expected = kBinaryHeaderBytes + kBinaryTriangleBytes * count;
        throw errorAtByte(name, 80,
                          "binary STL: the header declares " + withCommas(count) + (count == 1 ? " triangle" : " triangles") +
                              ", which take 84 + 50 x " +
                              std::to_string(count) + " = " + withCommas(expected) + " bytes, but the file has " +
                              withCommas(bytes.size()) + " bytes" +
                              (expected > bytes.size() ? " (is it truncated?)" : " (extra bytes, or a wrong count)"));
    });
}

} // namespace ugvr
