// Wavefront OBJ reader: vertices (v) and faces (f); every other statement of the format (texture coordinates,
// normals, groups, materials, lines, free-form geometry) is recognised and ignored, and anything else is an
// error (so that a file that is not OBJ at all is reported at its first line, not as "no triangles").
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/io_common.h"
#include "io/surface_triangles.h"
#include "ugvr/error.h"
#include "ugvr/surface.h"

namespace ugvr {

namespace {

using namespace io;

// Statements of the OBJ format that carry nothing a surface of triangles needs.
constexpr std::string_view kIgnored[] = {
    "vt", "vn", "vp", "g", "o", "s", "mg", "usemtl", "mtllib", "usemap", "maplib", "l", "p",
    "cstype", "deg", "bmat", "step", "curv", "curv2", "surf", "parm", "trim", "hole", "scrv", "sp", "end",
    "con", "lod", "bevel", "c_interp", "d_interp", "shadow_obj", "trace_obj", "ctech", "stech", "call", "csh",
};

bool isIgnoredStatement(std::string_view keyword) {
    for (const std::string_view k : kIgnored) {
        if (k == keyword) return true;
    }
    return false;
}

// One logical line of the file: a physical line, or several joined by a backslash at the end of each but the last.
struct ObjLine {
    std::string_view text;
    std::uint64_t number = 0;  // of its first physical line
};

class ObjLines {
public:
    explicit ObjLines(std::span<const std::uint8_t> bytes)
        : p_(reinterpret_cast<const char*>(bytes.data())), end_(p_ + bytes.size()) {}

    bool next(ObjLine& line) {
        if (p_ >= end_) return false;
        line.number = number_;
        std::string_view piece = physicalLine();
        if (!continues(piece)) {
            line.text = piece;
            return true;
        }
        joined_.clear();
        for (;;) {
            if (!continues(piece)) {
                joined_.append(piece.data(), piece.size());
                break;
            }
            joined_.append(piece.data(), piece.size() - 1).push_back(' ');
            if (p_ >= end_) break;  // a backslash on the last line continues into nothing
            piece = physicalLine();
        }
        line.text = joined_;
        return true;
    }

private:
    std::string_view physicalLine() {
        const char* start = p_;
        const void* nl = std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_));
        const char* stop = nl ? static_cast<const char*>(nl) : end_;
        p_ = nl ? stop + 1 : end_;
        ++number_;
        std::string_view s(start, static_cast<std::size_t>(stop - start));
        while (!s.empty() && isSpace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);  // also the \r of CRLF
        return s;
    }
    static bool continues(std::string_view s) { return !s.empty() && s.back() == '\\'; }

    const char* p_;
    const char* end_;
    std::uint64_t number_ = 1;
    std::string joined_;
};

// The whitespace-separated words of a line, up to a comment ('#').
std::vector<std::string_view>& splitWords(std::string_view text, std::vector<std::string_view>& words) {
    words.clear();
    std::size_t p = 0;
    while (p < text.size()) {
        while (p < text.size() && isSpace(static_cast<unsigned char>(text[p]))) ++p;
        if (p >= text.size() || text[p] == '#') break;
        const std::size_t start = p;
        while (p < text.size() && !isSpace(static_cast<unsigned char>(text[p]))) ++p;
        words.push_back(text.substr(start, p - start));
    }
    return words;
}

class ObjReader {
public:
    ObjReader(std::span<const std::uint8_t> bytes, const std::string& name) : bytes_(bytes), name_(name) {}
    SurfaceMesh read();

private:
    void readVertex(const std::vector<std::string_view>& words, std::uint64_t line);
    void readFace(const std::vector<std::string_view>& words, std::uint64_t line);
    std::int64_t vertexIndex(std::string_view word, std::uint64_t line);

    std::span<const std::uint8_t> bytes_;
    const std::string& name_;
    SurfaceMesh mesh_;
    std::vector<std::int64_t> face_;  // the vertex ids of the face being read
    std::uint64_t faces_ = 0;
    // Positive indices may refer to vertices defined later in the file: the largest is checked at the end.
    std::int64_t largestIndex_ = -1;
    std::uint64_t largestIndexLine_ = 0;
};

SurfaceMesh ObjReader::read() {
    ObjLines lines(bytes_);
    ObjLine line;
    std::vector<std::string_view> words;
    while (lines.next(line)) {
        splitWords(line.text, words);
        if (words.empty()) continue;
        const std::string_view keyword = words[0];
        if (keyword == "v") {
            readVertex(words, line.number);
        } else if (keyword == "f" || keyword == "fo") {  // "fo": the old name of "f"
            readFace(words, line.number);
        } else if (!isIgnoredStatement(keyword)) {
            throw errorAtLine(name_, line.number,
                              "unknown statement " + quotedToken(keyword) +
                                  ": expected v or f, or a statement ugvr ignores (vt, vn, g, o, s, usemtl, mtllib, l, "
                                  "p, ...)");
        }
    }
    if (largestIndex_ >= static_cast<std::int64_t>(mesh_.pointCount())) {
        throw errorAtLine(name_, largestIndexLine_,
                          "vertex index " + std::to_string(largestIndex_ + 1) + " is out of range: the file has " +
                              withCommas(mesh_.pointCount()) + " vertices");
    }
    requireTriangles(mesh_, name_, faces_ == 0 ? "the file has no faces (f)" : "every face has a repeated vertex");
    mesh_.origin = name_;
    return std::move(mesh_);
}

// v X Y Z, then up to four numbers that do not place the vertex: a weight w, or a colour (r g b [a]).
void ObjReader::readVertex(const std::vector<std::string_view>& words, std::uint64_t line) {
    if (words.size() < 4 || words.size() > 8) {
        throw errorAtLine(name_, line,
                          "a vertex has " + std::to_string(words.size() - 1) +
                              " numbers, expected x y z (and at most a weight or a colour after them)");
    }
    if (mesh_.pointCount() >= kMaxSurfacePoints) {
        throw errorAtLine(name_, line, "more than " + withCommas(kMaxSurfacePoints) + " vertices: more than a surface can hold");
    }
    double c[3];
    static const char* kAxis[] = {"x", "y", "z"};
    for (std::size_t i = 1; i < words.size(); ++i) {
        double v = 0;
        if (!parseDouble(words[i], v)) {
            throw errorAtLine(name_, line, "expected a number (value " + std::to_string(i) + " of a vertex), found " + quotedToken(words[i]));
        }
        if (i <= 3) {
            if (!std::isfinite(v)) {
                throw errorAtLine(name_, line,
                                  "vertex " + std::to_string(mesh_.pointCount() + 1) + " has a non-finite " + kAxis[i - 1] +
                                      " coordinate (" + formatNumber(v) + "): coordinates must be finite numbers");
            }
            c[i - 1] = v;
        }
    }
    mesh_.x.push_back(c[0]);
    mesh_.y.push_back(c[1]);
    mesh_.z.push_back(c[2]);
}

// f V1 V2 V3 ..., each V as v, v/vt, v/vt/vn or v//vn; a polygon of more than three vertices is fanned.
void ObjReader::readFace(const std::vector<std::string_view>& words, std::uint64_t line) {
    if (words.size() < 4) {
        throw errorAtLine(name_, line,
                          "a face has " + std::to_string(words.size() - 1) + " vertices, expected at least 3");
    }
    face_.clear();
    for (std::size_t i = 1; i < words.size(); ++i) face_.push_back(vertexIndex(words[i], line));
    ++faces_;
    addPolygonFan(mesh_, face_.data(), face_.size(), 0);
}

// The 0-based vertex id of one face vertex. Negative indices count back from the last vertex defined so far.
std::int64_t ObjReader::vertexIndex(std::string_view word, std::uint64_t line) {
    const auto bad = [&] {
        return errorAtLine(name_, line,
                           "invalid face vertex " + quotedToken(word) + ": expected v, v/vt, v/vt/vn or v//vn (integer indices)");
    };
    const std::size_t slash1 = word.find('/');
    const std::string_view v = word.substr(0, slash1);
    if (slash1 != std::string_view::npos) {
        const std::string_view rest = word.substr(slash1 + 1);
        const std::size_t slash2 = rest.find('/');
        const std::string_view vt = rest.substr(0, slash2);
        std::int64_t ignored = 0;
        if (slash2 == std::string_view::npos) {
            if (!parseInt64(vt, ignored)) throw bad();
        } else {
            const std::string_view vn = rest.substr(slash2 + 1);
            if ((!vt.empty() && !parseInt64(vt, ignored)) || !parseInt64(vn, ignored)) throw bad();
        }
    }
    std::int64_t index = 0;
    if (!parseInt64(v, index)) throw bad();
    const auto defined = static_cast<std::int64_t>(mesh_.pointCount());
    if (index == 0) throw errorAtLine(name_, line, "vertex index 0 in " + quotedToken(word) + ": OBJ vertex indices start at 1");
    if (index < 0) {
        if (-index > defined) {
            throw errorAtLine(name_, line,
                              "relative vertex index " + std::to_string(index) + " is out of range: only " +
                                  withCommas(static_cast<std::uint64_t>(defined)) + " vertices are defined before this line");
        }
        return defined + index;
    }
    if (index > static_cast<std::int64_t>(kMaxSurfacePoints)) {
        throw errorAtLine(name_, line, "vertex index " + std::to_string(index) + " is out of range (more than a surface can hold)");
    }
    if (index - 1 > largestIndex_) {
        largestIndex_ = index - 1;
        largestIndexLine_ = line;
    }
    return index - 1;
}

} // namespace

SurfaceMesh readObj(std::span<const std::uint8_t> bytes, const std::string& name) {
    return io::readReportingMemory(name, [&] {
        if (bytes.empty()) throw errorInFile(name, "the file is empty");
        ObjReader reader(withoutByteOrderMark(bytes), name);
        return reader.read();
    });
}

} // namespace ugvr
