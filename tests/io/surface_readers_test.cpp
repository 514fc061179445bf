// The surface readers (.stl, .obj, .vtp) and readSurface: hand-written files of every form each format has, a
// table of malformed inputs with the error each must give, truncations and byte flips of small files, and the
// files VTK's own writers make (when python3-vtk9 is installed).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "mesh_fixtures.h"
#include "surface_test_files.h"
#include "test_support.h"
#include "ugvr/error.h"
#include "ugvr/surface.h"

namespace ugvr::test {
namespace {

using Triangles = std::vector<std::array<std::int32_t, 3>>;

SurfaceMesh stlText(const std::string& s) { return readStl(asBytes(s), "t.stl"); }
SurfaceMesh objText(const std::string& s) { return readObj(asBytes(s), "t.obj"); }
SurfaceMesh vtpText(const std::string& s, const FieldSelection& f = {}) { return readVtp(asBytes(s), "t.vtp", f); }

std::array<double, 3> pointOf(const SurfaceMesh& m, std::int32_t id) {
    const auto i = static_cast<std::size_t>(id);
    return {m.x.at(i), m.y.at(i), m.z.at(i)};
}

// A triangle's corners by coordinates, turned so that the smallest comes first (the winding is kept).
using CornerTriangle = std::array<std::array<double, 3>, 3>;
CornerTriangle canonical(CornerTriangle t) {
    const auto first = std::min_element(t.begin(), t.end()) - t.begin();
    std::rotate(t.begin(), t.begin() + first, t.end());
    return t;
}
std::vector<CornerTriangle> cornerTriangles(const SurfaceMesh& m) {
    std::vector<CornerTriangle> out;
    for (const auto& t : m.triangles) out.push_back(canonical({pointOf(m, t[0]), pointOf(m, t[1]), pointOf(m, t[2])}));
    std::sort(out.begin(), out.end());
    return out;
}

void expectConsistent(const SurfaceMesh& m) {
    ASSERT_EQ(m.y.size(), m.x.size());
    ASSERT_EQ(m.z.size(), m.x.size());
    for (const auto& t : m.triangles) {
        for (const std::int32_t v : t) ASSERT_TRUE(v >= 0 && static_cast<std::size_t>(v) < m.pointCount()) << v;
        EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    }
    if (!m.pointScalars.empty()) {
        EXPECT_EQ(m.pointScalars.size(), m.pointCount());
    }
}

// ------------------------------------------------------------------ STL

const std::string kAsciiSquare =
    "solid square\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1 0 0\n"
    "      vertex 1 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1 1 0\n"
    "      vertex 0 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "endsolid square\n";

TEST(SurfaceStl, AsciiMergesSharedPoints) {
    const SurfaceMesh m = stlText(kAsciiSquare);
    expectConsistent(m);
    ASSERT_EQ(m.pointCount(), 4u);
    ASSERT_EQ(m.triangleCount(), 2u);
    const auto& a = m.triangles[0];
    const auto& b = m.triangles[1];
    // The diagonal (0,0,0)-(1,1,0) is one edge of both triangles, with the same ids.
    EXPECT_EQ(a[0], b[0]);
    EXPECT_EQ(a[2], b[1]);
    EXPECT_EQ(pointOf(m, a[1]), (std::array<double, 3>{1, 0, 0}));
    EXPECT_EQ(pointOf(m, b[2]), (std::array<double, 3>{0, 1, 0}));
    EXPECT_EQ(m.origin, "t.stl");
    EXPECT_FALSE(m.hasField());
}

TEST(SurfaceStl, AsciiVariants) {
    // Upper-case keywords, CRLF, a name with spaces, two solids, -0 merged with 0, exponents, a four-vertex loop
    // (fanned) and a degenerate facet (dropped).
    const std::string s =
        "SOLID part one\r\n FACET NORMAL 0 0 1\r\n OUTER LOOP\r\n VERTEX 0 0 0\r\n VERTEX 1e0 0 0\r\n VERTEX 1 1 0\r\n"
        " ENDLOOP\r\n ENDFACET\r\nENDSOLID part one\r\n"
        "solid two\nfacet normal 0 0 0\nouter loop\nvertex -0 0 0\nvertex 1 1 0\nvertex 0 1 0\nvertex -0.5 0.5 0\nendloop\nendfacet\n"
        "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n";
    const SurfaceMesh m = stlText(s);
    expectConsistent(m);
    EXPECT_EQ(m.pointCount(), 5u);
    ASSERT_EQ(m.triangleCount(), 3u);
    EXPECT_EQ(m.triangles[1][0], m.triangles[0][0]);  // -0 is 0
    EXPECT_EQ(m.triangles[1][0], m.triangles[2][0]);  // the fan of the four-vertex loop
    EXPECT_EQ(pointOf(m, m.triangles[2][2]), (std::array<double, 3>{-0.5, 0.5, 0}));
}

TEST(SurfaceStl, BinaryMergesSharedPoints) {
    // A tetrahedron; the header starts with "solid", which must not make it ASCII.
    const Vertex a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0}, d{0, 0, 1.5f};
    const SurfaceMesh m = stlText(binaryStl({{a, c, b}, {a, b, d}, {b, c, d}, {c, a, d}}));
    expectConsistent(m);
    ASSERT_EQ(m.pointCount(), 4u);
    ASSERT_EQ(m.triangleCount(), 4u);
    // Every edge is in two triangles, as the same pair of ids.
    std::map<std::pair<int, int>, int> edges;
    for (const auto& t : m.triangles) {
        for (int k = 0; k < 3; ++k) ++edges[std::minmax(t[k], t[(k + 1) % 3])];
    }
    EXPECT_EQ(edges.size(), 6u);
    for (const auto& [e, n] : edges) EXPECT_EQ(n, 2) << e.first << "-" << e.second;
    EXPECT_EQ(pointOf(m, m.triangles[1][2]), (std::array<double, 3>{0, 0, 1.5}));
}

TEST(SurfaceStl, BinaryDropsDegenerateTriangles) {
    const Vertex a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
    const SurfaceMesh m = stlText(binaryStl({{a, b, c}, {a, a, c}, {b, b, b}}, "a binary header"));
    EXPECT_EQ(m.triangleCount(), 1u);
    EXPECT_EQ(m.pointCount(), 3u);
}

// ------------------------------------------------------------------ OBJ

TEST(SurfaceObj, IndexFormsAndPolygons) {
    const std::string s =
        "# a comment\n"
        "mtllib house.mtl\n"
        "o house\ng walls\ns off\nusemtl brick\n"
        "v 0 0 0\n"
        "v 1 0 0 1.0\n"           // with w
        "v 1 1 0 0.5 0.5 0.5\n"   // with a colour
        "v 0 1 0\n"
        "v 0.5 \\\n 1.5 0\n"      // continued on the next line
        "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
        "f 1 2 3\n"               // v
        "f 1/1 3/3 4/3\n"         // v/vt
        "f 1/1/1 2/2/1 5/3/1\n"   // v/vt/vn
        "f 1//1 3//1 5//1  # a trailing comment\r\n"  // v//vn, CRLF
        "f -5 -4 -3 -2\n"         // a quad by relative indices: 1 2 3 4
        "f 1 2 3 5 4\n"           // a pentagon
        "l 1 2\np 3\n";
    const SurfaceMesh m = objText(s);
    expectConsistent(m);
    ASSERT_EQ(m.pointCount(), 5u);
    EXPECT_EQ(pointOf(m, 1), (std::array<double, 3>{1, 0, 0}));
    EXPECT_EQ(pointOf(m, 2), (std::array<double, 3>{1, 1, 0}));
    EXPECT_EQ(pointOf(m, 4), (std::array<double, 3>{0.5, 1.5, 0}));
    const Triangles expected = {{0, 1, 2}, {0, 2, 3}, {0, 1, 4}, {0, 2, 4},
                                {0, 1, 2}, {0, 2, 3},              // the quad fanned
                                {0, 1, 2}, {0, 2, 4}, {0, 4, 3}};  // the pentagon fanned
    EXPECT_EQ(m.triangles, expected);
    EXPECT_EQ(m.origin, "t.obj");
}

TEST(SurfaceObj, ForwardReferencesAndDegenerateFaces) {
    // A face may name a vertex defined after it; a face with a repeated vertex draws nothing and is dropped.
    const SurfaceMesh m = objText("f 1 2 3\nf 1 1 2\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
    EXPECT_EQ(m.triangles, (Triangles{{0, 1, 2}}));
}

// ------------------------------------------------------------------ VTP

TEST(SurfaceVtp, PolygonsAndStripsInEveryStorage) {
    for (const VtpStorage storage : {VtpStorage::Ascii, VtpStorage::Binary, VtpStorage::BinaryZlib, VtpStorage::AppendedRaw,
                                     VtpStorage::AppendedRawZlib, VtpStorage::AppendedBase64Zlib}) {
        for (const bool header64 : {false, true}) {
            SCOPED_TRACE(std::to_string(static_cast<int>(storage)) + (header64 ? " UInt64" : " UInt32"));
            const SurfaceMesh m = vtpText(polyVtp(storage, header64));
            expectConsistent(m);
            ASSERT_EQ(m.pointCount(), 7u);
            for (std::size_t i = 0; i < 7; ++i) {
                EXPECT_EQ(pointOf(m, static_cast<std::int32_t>(i)),
                          (std::array<double, 3>{polyPoints()[3 * i], polyPoints()[3 * i + 1], polyPoints()[3 * i + 2]}));
            }
            EXPECT_EQ(m.triangles, kPolyTriangles);
            EXPECT_FALSE(m.hasField());  // no field asked for
        }
    }
}

TEST(SurfaceVtp, PointField) {
    for (const VtpStorage storage : {VtpStorage::Ascii, VtpStorage::BinaryZlib, VtpStorage::AppendedRaw}) {
        const std::string file = polyVtp(storage);
        const SurfaceMesh s = vtpText(file, {"s", -1});
        EXPECT_EQ(s.fieldName, "s");
        EXPECT_EQ(s.pointScalars, (std::vector<double>{10, 11, 12, 13, 14, 15, 16}));
        EXPECT_TRUE(s.triangleScalars.empty());
        const SurfaceMesh magnitude = vtpText(file, {"U", -1});
        EXPECT_EQ(magnitude.pointScalars, (std::vector<double>{5, 2, 3, 0, 10, 7, 9}));
        const SurfaceMesh component = vtpText(file, {"U", 1});
        EXPECT_EQ(component.pointScalars, (std::vector<double>{4, 0, 2, 0, 8, 3, 4}));
        const SurfaceMesh absent = vtpText(file, {"nothing", -1});
        EXPECT_FALSE(absent.hasField());
        EXPECT_TRUE(absent.fieldName.empty());
        EXPECT_NE(inputErrorOf([&] { vtpText(file, {"U", 3}); }).find("component 3 is out of range"), std::string::npos);
        EXPECT_NE(inputErrorOf([&] { vtpText(file, {"s", 1}); }).find("has 1 component (0..0)"), std::string::npos);
    }
}

TEST(SurfaceVtp, CellFieldGoesToEachCellsTriangles) {
    for (const VtpStorage storage : {VtpStorage::Ascii, VtpStorage::BinaryZlib, VtpStorage::AppendedRaw}) {
        const std::string file = polyVtp(storage);
        const SurfaceMesh c = vtpText(file, {"c", -1});
        EXPECT_EQ(c.fieldName, "c");
        EXPECT_TRUE(c.pointScalars.empty());
        EXPECT_EQ(c.triangleScalars, kTriangleC);
        EXPECT_TRUE(c.hasField());
        // Point data of the name comes first, as the smoother of the two.
        EXPECT_EQ(vtpText(file, {"s", -1}).pointScalars.size(), 7u);
        EXPECT_TRUE(vtpText(file, {"s", -1}).triangleScalars.empty());
        EXPECT_NE(inputErrorOf([&] { vtpText(file, {"c", 1}); }).find("cell data array 'c' has 1 component"), std::string::npos);
    }
    // A NaN on a cell that draws triangles is an error naming the cell; on the vertex, which draws none, it is not.
    const std::string ascii = polyVtp(VtpStorage::Ascii);
    const auto withValue = [&](const std::string& value, const std::string& by) {
        std::string f = ascii;
        f.replace(f.find(value), value.size(), by);
        return f;
    };
    const std::string message = inputErrorOf([&] { vtpText(withValue("104.000000", "nan"), {"c", -1}); });
    EXPECT_NE(message.find("cell 4 of piece 0 is nan"), std::string::npos) << message;
    EXPECT_EQ(vtpText(withValue("100.000000", "nan"), {"c", -1}).triangleScalars, kTriangleC);
}

TEST(SurfaceVtp, PiecesAreJoined) {
    std::string file = polyVtp(VtpStorage::Ascii);
    const auto begin = file.find("<Piece"), end = file.find("</Piece>") + 9;
    file.insert(end, file.substr(begin, end - begin));
    const SurfaceMesh m = vtpText(file, {"U", 0});
    expectConsistent(m);
    ASSERT_EQ(m.pointCount(), 14u);
    ASSERT_EQ(m.triangleCount(), 2 * kPolyTriangles.size());
    for (std::size_t t = 0; t < kPolyTriangles.size(); ++t) {
        const auto& a = kPolyTriangles[t];
        EXPECT_EQ(m.triangles[kPolyTriangles.size() + t], (std::array<std::int32_t, 3>{a[0] + 7, a[1] + 7, a[2] + 7}));
    }
    EXPECT_EQ(m.pointScalars.size(), 14u);
    EXPECT_EQ(m.pointScalars[7], 3);
}

TEST(SurfaceFiles, ByteOrderMarkIsSkipped) {
    const std::string bom = "\xEF\xBB\xBF";
    EXPECT_EQ(stlText(bom + kAsciiSquare).triangleCount(), 2u);
    EXPECT_EQ(objText(bom + "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").triangleCount(), 1u);
}

// ------------------------------------------------------------------ readSurface

TEST(SurfaceFiles, ByExtension) {
    TempDir dir;
    const auto write = [&](const std::string& name, const std::string& text) {
        std::ofstream(dir / name, std::ios::binary) << text;
        return (dir / name).string();
    };
    const std::string stl = write("square.STL", kAsciiSquare);
    EXPECT_EQ(readSurface(stl).triangleCount(), 2u);
    EXPECT_EQ(readSurface(stl).origin, stl);
    EXPECT_EQ(readSurface(write("t.Obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")).triangleCount(), 1u);
    const SurfaceMesh vtp = readSurface(write("t.vtp", polyVtp(VtpStorage::AppendedRawZlib)), {"s", -1});
    EXPECT_EQ(vtp.triangleCount(), kPolyTriangles.size());
    EXPECT_EQ(vtp.fieldName, "s");

    const std::string ply = write("t.ply", "ply\n");
    const std::string e = inputErrorOf([&] { readSurface(ply); });
    EXPECT_EQ(e.rfind(ply + ": ", 0), 0u) << e;
    for (const char* k : {"\".ply\"", ".vtp", ".stl", ".obj"}) EXPECT_NE(e.find(k), std::string::npos) << e;
    const std::string missing = (dir / "missing.stl").string();
    EXPECT_NE(inputErrorOf([&] { readSurface(missing); }).find(missing + ": cannot open the file"), std::string::npos);
    std::filesystem::create_directory(dir / "folder.obj");
    EXPECT_NE(inputErrorOf([&] { readSurface((dir / "folder.obj").string()); }).find("is a directory, not a surface file"), std::string::npos);
    EXPECT_NE(inputErrorOf([&] { readSurface(write("empty.stl", "")); }).find("empty.stl: the file is empty"), std::string::npos);
}

// ------------------------------------------------------------------ hostile input

enum class Format { Stl, Obj, Vtp };

struct HostileCase {
    const char* label;
    Format format;
    std::function<std::string()> make;
    std::vector<std::string> keywords;  // all must appear in the message
};

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    const auto p = s.find(from);
    if (p == std::string::npos) throw std::runtime_error("test text not found: " + from);
    s.replace(p, from.size(), to);
    return s;
}

const std::string kObjSquare = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";

std::string binaryWithCount(std::uint32_t count) {
    const Vertex a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
    std::string s = binaryStl({{a, b, c}, {a, c, b}}, "binary");
    std::memcpy(s.data() + 80, &count, 4);
    return s;
}

std::vector<HostileCase> hostileCases() {
    const auto ascii = [] { return polyVtp(VtpStorage::Ascii); };
    const Vertex a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
    return {
        // ---- STL
        {"empty stl", Format::Stl, [] { return std::string(); }, {"the file is empty"}},
        {"ascii truncated in a facet", Format::Stl, [] { return kAsciiSquare.substr(0, kAsciiSquare.find("vertex 1 1 0")); }, {"line 6", "expected 'vertex' or 'endloop' in facet 0", "the end of the file"}},
        {"ascii without endsolid", Format::Stl, [] { return kAsciiSquare.substr(0, kAsciiSquare.find("endsolid")); }, {"line 16", "expected 'facet' or 'endsolid'"}},
        {"ascii NaN vertex", Format::Stl, [] { return replaced(kAsciiSquare, "vertex 1 0 0", "vertex 1 nan 0"); }, {"line 5", "vertex 1 in facet 0", "non-finite y coordinate (nan)"}},
        {"ascii inf vertex", Format::Stl, [] { return replaced(kAsciiSquare, "vertex 0 1 0", "vertex 0 1 -inf"); }, {"line 13", "non-finite z coordinate (-inf)"}},
        {"ascii bad number", Format::Stl, [] { return replaced(kAsciiSquare, "vertex 1 0 0", "vertex 1 0x 0"); }, {"line 5", "expected a number", "'0x'"}},
        {"ascii two-vertex facet", Format::Stl, [] { return replaced(kAsciiSquare, "      vertex 1 0 0\n", ""); }, {"facet 0 has 2 vertices, expected 3"}},
        {"ascii facet without normal", Format::Stl, [] { return replaced(kAsciiSquare, "facet normal", "facet"); }, {"line 2", "expected 'normal' after 'facet'"}},
        {"ascii not keyword", Format::Stl, [] { return replaced(kAsciiSquare, "outer loop", "outer lop"); }, {"expected 'loop' after 'outer', found 'lop'"}},
        {"ascii no facets", Format::Stl, [] { return std::string("solid nothing\nendsolid nothing\n"); }, {"no triangles", "no facets"}},
        {"ascii all degenerate", Format::Stl, [] { return replaced(kAsciiSquare.substr(0, kAsciiSquare.find("  facet normal", 20)) + "endsolid\n", "vertex 1 0 0", "vertex 0 0 0"); }, {"no triangles"}},
        {"ascii junk after endsolid", Format::Stl, [] { return kAsciiSquare + "garbage\n"; }, {"line 17", "'solid' or the end of the file"}},
        {"binary count too large", Format::Stl, [] { return binaryWithCount(3); }, {"byte 80", "declares 3 triangles", "84 + 50 x 3 = 234 bytes", "184 bytes", "truncated"}},
        {"binary count too small", Format::Stl, [] { return binaryWithCount(1); }, {"declares 1 triangle,", "extra bytes"}},
        {"binary count huge", Format::Stl, [] { return binaryWithCount(0xffffffffu); }, {"declares 4,294,967,295 triangles"}},
        {"binary truncated, solid header", Format::Stl, [=] { return binaryStl({{a, b, c}, {a, c, b}}).substr(0, 150); }, {"byte 80", "declares 2 triangles"}},
        {"binary shorter than its header", Format::Stl, [] { return std::string(50, '\x01'); }, {"84-byte header"}},
        {"binary NaN", Format::Stl, [=] {
             std::string s = binaryStl({{a, b, c}, {a, c, b}}, "binary");
             const float nan = std::nanf("");
             std::memcpy(s.data() + 84 + 50 + 12 + 12 + 4, &nan, 4);
             return s;
         }, {"byte 162", "triangle 1: vertex 1 has a non-finite y coordinate"}},
        {"binary no triangles", Format::Stl, [] { return binaryStl({}, "binary"); }, {"no triangles", "declares 0 triangles"}},
        {"binary all degenerate", Format::Stl, [=] { return binaryStl({{a, a, c}}, "binary"); }, {"no triangles"}},
        // ---- OBJ
        {"empty obj", Format::Obj, [] { return std::string(); }, {"the file is empty"}},
        {"index 0", Format::Obj, [] { return replaced(kObjSquare, "f 1 2 3 4", "f 0 1 2"); }, {"line 5", "vertex index 0", "start at 1"}},
        {"index past the end", Format::Obj, [] { return replaced(kObjSquare, "f 1 2 3 4", "f 1 2 9"); }, {"line 5", "vertex index 9 is out of range: the file has 4 vertices"}},
        {"huge index", Format::Obj, [] { return replaced(kObjSquare, "f 1 2 3 4", "f 1 2 99999999999"); }, {"line 5", "vertex index 99999999999 is out of range"}},
        {"index beyond int64", Format::Obj, [] { return replaced(kObjSquare, "f 1 2 3 4", "f 1 2 99999999999999999999999"); }, {"invalid face vertex"}},
        {"relative index too far back", Format::Obj, [] { return replaced(kObjSquare, "f 1 2 3 4", "f -1 -2 -5"); }, {"line 5", "relative vertex index -5 is out of range", "only 4 vertices"}},
        {"two-vertex face", Format::Obj, [] { return replaced(kObjSquare, "f 1 2 3 4", "f 1 2"); }, {"line 5", "a face has 2 vertices, expected at least 3"}},
        {"NaN vertex", Format::Obj, [] { return replaced(kObjSquare, "v 1 1 0", "v 1 nan 0"); }, {"line 3", "vertex 3 has a non-finite y coordinate"}},
        {"inf vertex", Format::Obj, [] { return replaced(kObjSquare, "v 1 1 0", "v 1 1 1e999"); }, {"line 3", "non-finite z coordinate (inf)"}},
        {"short vertex", Format::Obj, [] { return replaced(kObjSquare, "v 1 1 0", "v 1 1"); }, {"line 3", "a vertex has 2 numbers, expected x y z"}},
        {"bad vertex number", Format::Obj, [] { return replaced(kObjSquare, "v 1 1 0", "v 1 1 zero"); }, {"line 3", "expected a number", "'zero'"}},
        {"four-part face vertex", Format::Obj, [] { return replaced(kObjSquare, "f 1 2 3 4", "f 1/1/1/1 2 3"); }, {"line 5", "invalid face vertex '1/1/1/1'"}},
        {"bad texture index", Format::Obj, [] { return replaced(kObjSquare, "f 1 2 3 4", "f 1/x 2 3"); }, {"invalid face vertex '1/x'"}},
        {"empty vertex index", Format::Obj, [] { return replaced(kObjSquare, "f 1 2 3 4", "f /1 2 3"); }, {"invalid face vertex '/1'"}},
        {"unknown statement", Format::Obj, [] { return replaced(kObjSquare, "v 1 0 0", "vertex 1 0 0"); }, {"line 2", "unknown statement 'vertex'"}},
        {"binary junk", Format::Obj, [] { return std::string("\x7f" "ELF\x02\x01\x01\x00\x00", 9); }, {"line 1", "unknown statement '\\x7fELF\\x02\\x01\\x01\\x00\\x00'"}},
        {"no faces", Format::Obj, [] { return std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\n"); }, {"no triangles", "no faces"}},
        {"only degenerate faces", Format::Obj, [] { return std::string("v 0 0 0\nv 1 0 0\nf 1 2 1\n"); }, {"no triangles"}},
        // ---- VTP
        {"valid vtp (sanity)", Format::Vtp, ascii, {}},
        {"not PolyData", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), "type=\"PolyData\"", "type=\"UnstructuredGrid\""); }, {"byte ", "\"UnstructuredGrid\" dataset", "PolyData (.vtp)"}},
        {"no PolyData element", Format::Vtp, [] { return std::string("<VTKFile type=\"PolyData\"><Other/></VTKFile>"); }, {"no <PolyData> element"}},
        {"no pieces", Format::Vtp, [] { return std::string("<VTKFile type=\"PolyData\"><PolyData/></VTKFile>"); }, {"holds no <Piece>"}},
        {"malformed XML", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), "</Points>", "</Pointz>"); }, {"malformed XML"}},
        {"huge NumberOfPoints", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), "NumberOfPoints=\"7\"", "NumberOfPoints=\"900000000000\""); }, {"900000000000 points", "far more than a file of"}},
        {"huge NumberOfPolys", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), "NumberOfPolys=\"3\"", "NumberOfPolys=\"4000000000000\""); }, {"4000000000000 polygons"}},
        {"large NumberOfStrips", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::AppendedRaw), "NumberOfStrips=\"2\"", "NumberOfStrips=\"200000\""); }, {"triangle strip offsets array", "declares 16 bytes, expected 1600000"}},
        {"bad NumberOfPolys", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), "NumberOfPolys=\"3\"", "NumberOfPolys=\"three\""); }, {"NumberOfPolys", "\"three\""}},
        {"missing NumberOfPoints", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), "NumberOfPoints=\"7\"", ""); }, {"needs a NumberOfPoints attribute"}},
        {"two-vertex polygon", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), ">3 7 12 <", ">2 7 12 <"); }, {"cell 0 (polygon) has 2 vertices, expected at least 3"}},
        {"more strip offsets than strips", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), ">4 9 <", ">4 6 9 <"); }, {"triangle strip offsets array", "more values than the 2 expected"}},
        {"two-vertex strip", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), ">4 9 <", ">2 9 <"); }, {"cell 0 (triangle strip) has 2 vertices, expected at least 3"}},
        {"index out of range", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), ">3 2 4 0 ", ">3 2 7 0 "); }, {"connectivity index 7 is out of range (7 points) in cell 0 (polygon)"}},
        {"negative index", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), ">1 5 2 6 ", ">1 -5 2 6 "); }, {"connectivity index -5 is out of range", "(triangle strip)"}},
        {"decreasing offsets", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), ">3 7 12 <", ">3 2 12 <"); }, {"offsets decrease at cell 1"}},
        {"offsets past the connectivity", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), ">3 7 12 <", ">3 7 13 <"); }, {"polygon connectivity array", "13 values expected"}},
        {"missing offsets", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), "Name=\"offsets\" NumberOfComponents=\"1\" format=\"ascii\">3 7", "Name=\"offset\" NumberOfComponents=\"1\" format=\"ascii\">3 7"); }, {"<Polys> needs the DataArrays connectivity and offsets (missing: offsets)"}},
        {"float connectivity", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), "type=\"Int32\" Name=\"connectivity\"", "type=\"Float32\" Name=\"connectivity\""); }, {"integer type"}},
        {"NaN point", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), "0.500000 1.500000", "0.500000 nan"); }, {"point 4 has a non-finite y coordinate"}},
        {"two-component points", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::Ascii), "Name=\"Points\" NumberOfComponents=\"3\"", "Name=\"Points\" NumberOfComponents=\"2\""); }, {"2 components, expected 3"}},
        {"no triangles", Format::Vtp, [] {
             std::string s = replaced(polyVtp(VtpStorage::Ascii), "NumberOfStrips=\"2\" NumberOfPolys=\"3\"", "NumberOfStrips=\"0\" NumberOfPolys=\"0\"");
             s = s.substr(0, s.find("<Strips>")) + s.substr(s.find("</Polys>") + 9);
             return s;
         }, {"no triangles"}},
        {"truncated appended data", Format::Vtp, [] { const std::string s = polyVtp(VtpStorage::AppendedRawZlib); return s.substr(0, s.size() - 60); }, {"truncated"}},
        {"corrupt zlib", Format::Vtp, [] {
             std::string s = polyVtp(VtpStorage::AppendedRawZlib);
             // In the points' deflate data, after their 16-byte header.
             const auto offset = std::stoul(s.substr(s.find("offset=\"", s.find("Name=\"Points\"")) + 8));
             s[s.find("\n_") + 2 + offset + 16 + 5] ^= 0x55;
             return s;
         }, {"zlib"}},
        {"LZ4", Format::Vtp, [] { return replaced(polyVtp(VtpStorage::BinaryZlib), "vtkZLibDataCompressor", "vtkLZ4DataCompressor"); }, {"LZ4"}},
    };
}

void expectOutcome(const std::function<SurfaceMesh()>& read, const std::string& name, const std::vector<std::string>& keywords) {
    std::string message, other;
    try {
        const SurfaceMesh m = read();
        expectConsistent(m);
    } catch (const InputError& e) {
        message = e.what();
    } catch (const std::exception& e) {
        other = e.what();
    }
    ASSERT_TRUE(other.empty()) << "not an InputError: " << other;
    if (keywords.empty()) {
        EXPECT_TRUE(message.empty()) << message;
        return;
    }
    ASSERT_FALSE(message.empty()) << "accepted";
    EXPECT_EQ(message.rfind(name + ": ", 0), 0u) << message;
    for (const auto& k : keywords) EXPECT_NE(message.find(k), std::string::npos) << "'" << k << "' not in: " << message;
}

SurfaceMesh readAs(Format format, const std::string& bytes, const std::string& name, const FieldSelection& field = {}) {
    switch (format) {
    case Format::Stl: return readStl(asBytes(bytes), name);
    case Format::Obj: return readObj(asBytes(bytes), name);
    case Format::Vtp: return readVtp(asBytes(bytes), name, field);
    }
    return {};
}

TEST(SurfaceHostile, MalformedInputsGiveClearErrors) {
    for (const HostileCase& c : hostileCases()) {
        SCOPED_TRACE(c.label);
        const std::string name = c.format == Format::Stl ? "hostile.stl" : c.format == Format::Obj ? "hostile.obj" : "hostile.vtp";
        std::string bytes;
        ASSERT_NO_THROW(bytes = c.make());
        expectOutcome([&] { return readAs(c.format, bytes, name); }, name, c.keywords);
    }
}

TEST(SurfaceHostile, FieldProblems) {
    const std::string file = polyVtp(VtpStorage::Ascii);
    expectOutcome([&] { return vtpText(replaced(file, ">10.000000 11.000000", ">10.000000 nan"), {"s", -1}); }, "t.vtp",
                  {"point data array 's': point 1 of piece 0 is nan", "finite"});
    // A NaN at a point no triangle uses is no problem.
    std::string unused = replaced(file, "NumberOfPoints=\"7\"", "NumberOfPoints=\"8\"");
    unused = replaced(unused, "2.000000 1.000000 0.250000", "2.000000 1.000000 0.250000 9 9 9");
    unused = replaced(unused, "16.000000 ", "16.000000 nan ");
    unused = replaced(unused, "4.000000 4.000000 7.000000 ", "4.000000 4.000000 7.000000 1 1 1 ");
    expectOutcome([&] { return vtpText(unused, {"s", -1}); }, "t.vtp", {});
    expectOutcome([&] { return vtpText(replaced(file, "type=\"Float32\" Name=\"s\"", "type=\"String\" Name=\"s\""), {"s", -1}); }, "t.vtp",
                  {"point data array 's'", "unsupported data type \"String\""});
    expectOutcome([&] { return vtpText(replaced(file, ">10.000000 11.000000", ">10.000000"), {"s", -1}); }, "t.vtp",
                  {"point data array 's'", "ends after 6 values, expected 7"});
    // Pieces must agree on the field.
    std::string two = file;
    const auto begin = two.find("<Piece"), end = two.find("</Piece>") + 9;
    two.insert(end, replaced(two.substr(begin, end - begin), "Name=\"s\"", "Name=\"t\""));
    expectOutcome([&] { return vtpText(two, {"s", -1}); }, "t.vtp", {"piece 1 has cell data array 's' with 1 component but piece 0 has point data array 's' with 1 component"});
    std::string noCellC = file;
    noCellC.insert(end, replaced(noCellC.substr(begin, end - begin), "Name=\"c\"", "Name=\"d\""));
    expectOutcome([&] { return vtpText(noCellC, {"c", -1}); }, "t.vtp",
                  {"piece 1 has no point or cell data array 'c' but piece 0 has cell data array 'c' with 1 component"});
    expectOutcome([&] { return vtpText(two, {"U", -1}); }, "t.vtp", {});
    // The other way round (found by fuzz_vtp: the second piece's values were stored as if the first had some).
    std::string secondOnly = file;
    secondOnly.insert(end, secondOnly.substr(begin, end - begin));
    secondOnly = replaced(secondOnly, "Name=\"s\"", "Name=\"t\"");
    expectOutcome([&] { return vtpText(secondOnly, {"s", -1}); }, "t.vtp",
                  {"piece 1 has point data array 's' with 1 component but piece 0 has cell data array 's' with 1 component"});
}

// Every few bytes cut off, and bytes flipped: only an InputError naming the file, or a consistent surface.
void truncateAndFlip(Format format, const std::string& good, const std::string& name, std::size_t step) {
    const FieldSelection field{"U", -1};
    for (std::size_t n = 0; n < good.size(); n += step) {
        SCOPED_TRACE(name + " truncated to " + std::to_string(n));
        std::string message;
        try {
            expectConsistent(readAs(format, good.substr(0, n), name, field));
        } catch (const InputError& e) {
            message = e.what();
            ASSERT_EQ(message.rfind(name + ": ", 0), 0u) << message;
        }
    }
    for (std::size_t i = 0; i < good.size(); i += step) {
        for (const unsigned char v : {static_cast<unsigned char>(good[i] ^ 0x01), static_cast<unsigned char>(good[i] ^ 0x80),
                                      static_cast<unsigned char>(0), static_cast<unsigned char>(0xff),
                                      static_cast<unsigned char>('9')}) {
            SCOPED_TRACE(name + " byte " + std::to_string(i) + " = " + std::to_string(v));
            std::string bad = good;
            bad[i] = static_cast<char>(v);
            try {
                expectConsistent(readAs(format, bad, name, field));
            } catch (const InputError& e) {
                ASSERT_EQ(std::string(e.what()).rfind(name + ": ", 0), 0u) << e.what();
            }
        }
    }
}

TEST(SurfaceHostile, TruncateAndFlipStl) {
    const Vertex a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0}, d{0, 0, 1};
    truncateAndFlip(Format::Stl, binaryStl({{a, c, b}, {a, b, d}, {b, c, d}}), "t.stl", 1);
    truncateAndFlip(Format::Stl, kAsciiSquare, "t.stl", 1);
}
TEST(SurfaceHostile, TruncateAndFlipObj) {
    truncateAndFlip(Format::Obj, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1 4/1\nf -4//1 -3//1 -1//1\n", "t.obj", 1);
}
TEST(SurfaceHostile, TruncateAndFlipVtp) {
    truncateAndFlip(Format::Vtp, polyVtp(VtpStorage::AppendedRawZlib, true), "t.vtp", 3);
    truncateAndFlip(Format::Vtp, polyVtp(VtpStorage::BinaryZlib), "t.vtp", 5);
    truncateAndFlip(Format::Vtp, polyVtp(VtpStorage::Ascii), "t.vtp", 5);
}

// ------------------------------------------------------------------ files written by VTK

// Runs make_surface_files.py into `dir`; false when python3-vtk9 is not available.
bool writeWithVtk(const std::filesystem::path& dir) {
    const std::string probe = std::string(UGVR_PYTHON) + " -c 'import vtk' >/dev/null 2>&1";
    if (std::system(probe.c_str()) != 0) return false;
    const std::string cmd = std::string(UGVR_PYTHON) + " '" + (testsSourceDir() / "io" / "make_surface_files.py").string() +
                            "' '" + dir.string() + "'";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("make_surface_files.py failed");
    return true;
}

TEST(SurfaceFiles, WrittenByVtk) {
    TempDir dir;
    if (!writeWithVtk(dir.path())) GTEST_SKIP() << "python3-vtk9 not available";
    const nlohmann::json expected = nlohmann::json::parse(readText(dir / "expected.json"));
    const auto points = expected.at("points").get<std::vector<std::array<double, 3>>>();
    const auto triangles = expected.at("triangles").get<Triangles>();
    const auto temperature = expected.at("temperature").get<std::vector<double>>();
    std::vector<double> speed;
    for (const auto& v : expected.at("velocity").get<std::vector<std::array<double, 3>>>()) {
        speed.push_back(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]));
    }
    const auto expectPoints = [&](const SurfaceMesh& m) {
        ASSERT_EQ(m.pointCount(), points.size());
        for (std::size_t i = 0; i < points.size(); ++i) EXPECT_EQ(pointOf(m, static_cast<std::int32_t>(i)), points[i]) << i;
    };
    for (const char* file : {"surface-ascii.vtp", "surface-binary.vtp", "surface-appended.vtp", "surface-compressed.vtp"}) {
        SCOPED_TRACE(file);
        const SurfaceMesh m = readSurface((dir / file).string(), {"temperature", -1});
        expectPoints(m);
        EXPECT_EQ(m.triangles, triangles);
        EXPECT_EQ(m.pointScalars, temperature);
        const SurfaceMesh v = readSurface((dir / file).string(), {"velocity", -1});
        ASSERT_EQ(v.pointScalars.size(), speed.size());
        for (std::size_t i = 0; i < speed.size(); ++i) EXPECT_DOUBLE_EQ(v.pointScalars[i], speed[i]) << i;
        EXPECT_EQ(readSurface((dir / file).string(), {"velocity", 2}).pointScalars[7], 1.0);
    }
    // OBJ keeps VTK's point order; its writer puts the strips' triangles before the polygons.
    for (const char* file : {"surface.obj", "surface-normals.obj"}) {
        SCOPED_TRACE(file);
        const SurfaceMesh m = readSurface((dir / file).string());
        expectPoints(m);
        SurfaceMesh fromVtp = readSurface((dir / "surface-binary.vtp").string());
        EXPECT_EQ(cornerTriangles(m), cornerTriangles(fromVtp));
    }
    // STL: the same triangles by coordinates, and every point once (so the triangles share ids).
    SurfaceMesh stlExpected;
    for (const auto& p : points) {
        stlExpected.x.push_back(p[0]);
        stlExpected.y.push_back(p[1]);
        stlExpected.z.push_back(p[2]);
    }
    stlExpected.triangles = expected.at("stlTriangles").get<Triangles>();
    for (const char* file : {"surface-ascii.stl", "surface-binary.stl"}) {
        SCOPED_TRACE(file);
        const SurfaceMesh m = readSurface((dir / file).string());
        expectConsistent(m);
        EXPECT_EQ(cornerTriangles(m), cornerTriangles(stlExpected));
        EXPECT_EQ(m.pointCount(), points.size());
    }
}

} // namespace
} // namespace ugvr::test
