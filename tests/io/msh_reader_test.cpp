// The Gmsh reader on hand-written files: what the format allows (sparse tags, entity blocks, parametric nodes,
// elements of other dimensions, several time steps, both byte orders) and hostile input.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "io/file_time_steps.h"
#include "mesh_fixtures.h"
#include "test_support.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"
#include "ugvr/time_series.h"

namespace ugvr::test {
namespace {

RawGrid parseMsh(const std::string& text, const ReadOptions& o = {}) { return readMsh(asBytes(text), "t.msh", o); }

std::string errorOf(const std::string& text, const ReadOptions& o = {}) {
    try {
        const RawGrid g = parseMsh(text, o);
        (void)buildTetMesh(g, {});
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

// One Gmsh prism (its first triangle turning towards the second, as gmsh.info draws it), one tetrahedron on top
// of it, a triangle and a line (skipped), node data at two time steps and element data.
const std::string k22 = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
1
3 1 "the volume"
$EndPhysicalNames
$Nodes
7
1 0 0 0
2 1 0 0
3 0 1 0
4 0 0 1
5 1 0 1
6 0 1 1
7 0 0 2
$EndNodes
$Elements
4
1 6 2 1 1 1 2 3 4 5 6
2 4 2 1 1 4 5 6 7
3 2 2 1 1 1 2 3
4 1 2 1 1 1 2
$EndElements
$NodeData
1
"T"
1
0.0
3
0
1
7
1 1
2 2
3 3
4 4
5 5
6 6
7 7
$EndNodeData
$NodeData
1
"T"
1
0.5
3
1
1
7
1 10
2 20
3 30
4 40
5 50
6 60
7 70
$EndNodeData
$ElementData
1
"id"
1
0.5
3
1
1
3
1 100
2 200
3 300
$EndElementData
)";

TEST(GmshReader, Version22AsciiWithPrismSkippedElementsAndSteps) {
    const RawGrid g = parseMsh(k22);
    ASSERT_EQ(g.cellCount(), 2u);
    EXPECT_EQ(g.types, (std::vector<std::uint8_t>{kVtkWedge, kVtkTetra}));
    EXPECT_EQ(g.connectivity, (std::vector<VertexIndex>{0, 2, 1, 3, 5, 4, 3, 4, 5, 6}));
    ASSERT_EQ(g.pointData.size(), 1u);
    EXPECT_EQ(g.pointData[0].name, "T");
    EXPECT_EQ(g.pointData[0].values[6], 70);  // the last step by default
    ASSERT_EQ(g.cellData.size(), 1u);
    EXPECT_EQ(g.cellData[0].values, (std::vector<double>{100, 200}));  // the triangle's value is not a cell's
    bool skippedNoted = false, stepsNoted = false;
    for (const auto& w : g.warnings) {
        skippedNoted |= w.find("skipped 2 elements") != std::string::npos && w.find("3-node triangle: 1") != std::string::npos;
        stepsNoted |= w.find("2 time steps") != std::string::npos;
    }
    EXPECT_TRUE(skippedNoted);
    EXPECT_TRUE(stepsNoted);
    // Gmsh's prism order becomes VTK's wedge order: the split needs no re-orientation.
    const TetMesh mesh = buildTetMesh(g, FieldSelection{"T", -1});
    EXPECT_EQ(mesh.report.invertedFixed, 0u);
    EXPECT_EQ(mesh.tetCount(), 4u);

    ReadOptions first;
    first.timeIndex = 0;
    const RawGrid g0 = parseMsh(k22, first);
    EXPECT_EQ(g0.pointData[0].values[6], 7);
    EXPECT_TRUE(g0.cellData.empty());  // "id" has no value at step 0
    ReadOptions near;
    near.time = 0.2;
    EXPECT_EQ(parseMsh(k22, near).pointData[0].values[0], 1);
    near.time = 0.3;
    EXPECT_EQ(parseMsh(k22, near).pointData[0].values[0], 10);
    ReadOptions beyond;
    beyond.timeIndex = 2;
    EXPECT_NE(errorOf(k22, beyond).find("2 time steps (0 to 1)"), std::string::npos);
}

// A file's own data steps as a series (for --time all): one step per step tag, each read as --time-index K
// reads it (without the note that names the step), the last the default as the reader's.
TEST(GmshReader, DataStepsMakeASeriesOfTheFile) {
    EXPECT_EQ(io::mshTimes(asBytes(k22), "t.msh"), (std::vector<double>{0.0, 0.5}));
    const TempDir dir;
    const std::string path = (dir / "steps.msh").string();
    std::ofstream(path) << k22;
    const TimeSeries plain = openTimeSeries({path});
    ASSERT_EQ(plain.steps.size(), 1u);  // opening lists no steps of a file: that needs a parse
    const TimeSeries s = withFileTimeSteps(plain, {});
    ASSERT_EQ(s.steps.size(), 2u);
    EXPECT_EQ(s.steps[1].time, 0.5);
    EXPECT_EQ(s.steps[1].fileStep, std::optional<std::size_t>(1));
    EXPECT_EQ(selectTimeStep(s, std::nullopt, std::nullopt), 1u);
    for (std::size_t k = 0; k < 2; ++k) {
        const RawGrid step = readTimeStep(s, k, {});
        EXPECT_EQ(step.pointData[0].values[6], k == 0 ? 7 : 70);
        for (const auto& w : step.warnings) EXPECT_EQ(w.find("time steps"), std::string::npos) << w;
    }
    // One step of data: no series.
    const std::string one = (dir / "one.msh").string();
    std::ofstream(one) << k22.substr(0, k22.find("$NodeData\n1\n\"T\"\n1\n0.5"));
    EXPECT_EQ(withFileTimeSteps(openTimeSeries({one}), {}).steps.size(), 1u);
}

// 4.1: entities, blocks with sparse tags, parametric nodes, a block of triangles.
const std::string k41 = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$Entities
0 0 1 1
1 0 0 0 1 1 0 0 0
1 0 0 0 1 1 1 0 1 1
$EndEntities
$Nodes
2 5 10 50
2 1 1 3
10
20
30
0 0 0 0.1 0.2
1 0 0 0.3 0.4
0 1 0 0.5 0.6
3 1 0 2
40
50
0 0 1
1 1 1
$EndNodes
$Elements
2 3 1 9
2 1 2 1
1 10 20 30
3 1 4 2
7 10 20 30 40
9 20 30 40 50
$EndElements
$Comments
anything $EndNodes here
$EndComments
)";

TEST(GmshReader, Version41AsciiBlocksSparseTagsParametric) {
    const RawGrid g = parseMsh(k41);
    EXPECT_EQ(g.pointCount(), 5u);
    EXPECT_EQ(g.points[3 * 2 + 1], 1);
    EXPECT_EQ(g.points[3 * 4 + 0], 1);
    EXPECT_EQ(g.connectivity, (std::vector<VertexIndex>{0, 1, 2, 3, 1, 2, 3, 4}));
    EXPECT_EQ(g.types, (std::vector<std::uint8_t>{kVtkTetra, kVtkTetra}));
}

// The 4.1 file above in binary, in either byte order.
std::string binary41(bool bigEndian) {
    std::string s = "$MeshFormat\n4.1 1 8\n";
    auto raw = [&](const void* p, std::size_t n) {
        std::string b(static_cast<const char*>(p), n);
        if (bigEndian != (std::endian::native == std::endian::big)) std::reverse(b.begin(), b.end());
        s += b;
    };
    auto i32 = [&](std::int32_t v) { raw(&v, 4); };
    auto sz = [&](std::uint64_t v) { raw(&v, 8); };
    auto f64 = [&](double v) { raw(&v, 8); };
    i32(1);
    s += "\n$EndMeshFormat\n$Nodes\n";
    for (std::uint64_t v : {1, 4, 1, 4}) sz(v);
    i32(3), i32(1), i32(0), sz(4);
    for (std::uint64_t t : {1, 2, 3, 4}) sz(t);
    for (double v : {0., 0., 0., 1., 0., 0., 0., 1., 0., 0., 0., 1.}) f64(v);
    s += "\n$EndNodes\n$Elements\n";
    for (std::uint64_t v : {1, 1, 1, 1}) sz(v);
    i32(3), i32(1), i32(4), sz(1);
    for (std::uint64_t v : {1, 1, 2, 3, 4}) sz(v);
    s += "\n$EndElements\n$NodeData\n1\n\"u\"\n1\n0\n3\n0\n1\n4\n";
    for (int k = 1; k <= 4; ++k) i32(k), f64(k * 1.5);
    s += "\n$EndNodeData\n";
    return s;
}

TEST(GmshReader, Version41BinaryBothByteOrders) {
    for (bool big : {false, true}) {
        SCOPED_TRACE(big);
        const std::string text = binary41(big);
        const RawGrid g = parseMsh(text);
        EXPECT_EQ(g.points, (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}));
        EXPECT_EQ(g.connectivity, (std::vector<VertexIndex>{0, 1, 2, 3}));
        ASSERT_EQ(g.pointData.size(), 1u);
        EXPECT_EQ(g.pointData[0].values, (std::vector<double>{1.5, 3, 4.5, 6}));
        // Every truncation is an error naming a byte, never a crash.
        for (std::size_t n = 0; n + 1 < text.size(); ++n) {
            const std::string e = errorOf(text.substr(0, n));
            EXPECT_TRUE(e == "(no error)" || e.rfind("t.msh: ", 0) == 0) << n << ": " << e;
            if (n < text.find("$EndElements")) {
                EXPECT_NE(e, "(no error)") << n;
            }
        }
    }
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    const auto p = s.find(from);
    if (p == std::string::npos) throw std::runtime_error("text not found: " + from);
    return s.replace(p, from.size(), to);
}

TEST(GmshReader, HostileText) {
    struct Case {
        std::string text, expect;
    };
    const Case cases[] = {
        {"", "empty"},
        {"hello", "expected $MeshFormat"},
        {replaced(k22, "2.2 0 8", "3.0 0 8"), "line 2: unsupported MSH version"},
        {replaced(k22, "2.2 0 8", "4.0 0 8"), "MSH 4.0 is not supported"},
        {replaced(k22, "2.2 0 8", "2.2 2 8"), "file type 2"},
        {replaced(k22, "2.2 0 8", "2.2 0 4"), "data size 4"},
        {replaced(k22, "$Nodes\n7\n", "$Nodes\n70000000000\n"), "far more than the rest of the file"},
        {replaced(k22, "$Nodes\n7\n", "$Nodes\n8\n"), "expected a non-negative integer, found '$EndNodes'"},
        {replaced(k22, "7 0 0 2\n", "7 0 0 nan\n"), "line 16: node 7 has a coordinate that is not finite"},
        {replaced(k22, "7 0 0 2\n", "6 0 0 2\n"), "node tag 6 is defined twice"},
        {replaced(k22, "7 0 0 2\n", "0 0 0 2\n"), "tags start at 1"},
        {replaced(k22, "2 4 2 1 1 4 5 6 7", "2 4 2 1 1 4 5 6 99"), "line 21: element 2 (tetrahedron) uses node tag 99"},
        {replaced(k22, "2 4 2 1 1 4 5 6 7", "1 4 2 1 1 4 5 6 7"), "element tag 1 is defined twice"},
        {replaced(k22, "2 4 2 1 1 4 5 6 7", "2 4 -2 1 1 4 5 6 7"), "corrupt element header"},
        {replaced(k22, "2 4 2 1 1 4 5 6 7", "2 4 2 1 1 4 5 6 x"), "expected a non-negative integer"},
        {replaced(k22, "$EndElements", "$EndNodes"), "expected $EndElements"},
        {replaced(k22, "1\n3 1 \"the volume\"", "1\n3 1 \"the volume"), "not closed"},
        {replaced(k22, "1\n3 1 \"the volume\"", "900000\n3 1 \"the volume\""), "physical names"},
        {replaced(k22, "3\n1\n1\n7\n1 10\n", "3\n1\n1\n7\n99 10\n"), "line 51: $NodeData 'T': node tag 99 is not defined in $Nodes"},
        {replaced(k22, "3\n1\n1\n7\n1 10\n", "3\n1\n1\n7\n1 10 5\n"), "more than 1 values"},
        {replaced(k22, "3\n0\n1\n7\n1 1\n", "3\n0\n0\n7\n1 1\n"), "0 components"},
        {replaced(k22, "3\n0\n1\n7\n1 1\n", "3\n0\n1\n700000000\n1 1\n"), "far more than the rest"},
        {replaced(k22, "3\n1\n1\n3\n1 100", "3\n1\n1\n3\n9 100"), "element tag 9 is not defined in $Elements"},
        {replaced(k22, "$Elements\n4\n", "$Elements\n5\n"), "found '$EndElements'"},
        {k22.substr(0, k22.find("$EndNodeData")), "$EndNodeData"},
        {k22.substr(0, k22.find("$Elements")), "no $Elements"},
        {replaced(k22, "$Nodes", "$Foo\n$Nodes"), "section $Foo has no $EndFoo"},
        {replaced(k41, "2 5 10 50", "2 6 10 50"), "declares 6 nodes, its blocks hold 5"},
        {replaced(k41, "3 1 0 2\n40", "3 1 0 3\n40"), "more than the header's total"},
        {replaced(k41, "3 1 0 2\n40", "3 1 7 2\n40"), "parametric 7"},
        {replaced(k41, "2 3 1 9", "2 4 1 9"), "declares 4 elements, its blocks hold 3"},
        {replaced(k41, "3 1 4 2\n7", "3 1 4 5\n7"), "more than remain"},
    };
    for (const Case& c : cases) {
        const std::string e = errorOf(c.text);
        EXPECT_EQ(e.rfind("t.msh", 0), 0u) << c.expect << ": " << e;
        EXPECT_NE(e.find(c.expect), std::string::npos) << c.expect << ": " << e;
    }
}

TEST(GmshReader, HostileBinary) {
    const std::string good = binary41(false);
    // Bytes flipped anywhere: an error naming the file and a byte, or a grid the mesh stage accepts.
    for (std::size_t i = 0; i < good.size(); ++i) {
        for (const unsigned char v : {0x00u, 0xffu, 0x7fu}) {
            std::string bad = good;
            bad[i] = static_cast<char>(v);
            try {
                const RawGrid g = parseMsh(bad);
                (void)buildTetMesh(g, {});
            } catch (const InputError& e) {
                EXPECT_EQ(std::string(e.what()).rfind("t.msh: ", 0), 0u) << e.what();
            }
        }
    }
    EXPECT_NE(errorOf(replaced(good, std::string("\x01\0\0\0", 4), std::string("\x02\0\0\0", 4))).find("byte-order check"),
              std::string::npos);
    // An unknown element type cannot be skipped in a binary file.
    std::string unknown = good;
    const auto block = unknown.find(std::string("\x03\0\0\0\x01\0\0\0\x04\0\0\0", 12), unknown.find("$Elements"));
    ASSERT_NE(block, std::string::npos);
    unknown[block + 8] = 77;
    EXPECT_NE(errorOf(unknown).find("unknown element type 77"), std::string::npos);
}

// The binary 4.1 blocks are read record by record from the file's bytes: each error still names the byte of the
// value at fault (or of its element's record), and tags beyond the header's declared largest tag are still read.
TEST(GmshReader, BinaryBlocksNameTheByteOfTheBadValue) {
    const std::string good = binary41(false);
    auto with = [&](std::size_t at, std::uint64_t v) {
        std::string s = good;
        std::memcpy(s.data() + at, &v, 8);
        return s;
    };
    auto withDouble = [&](std::size_t at, double v) {
        std::string s = good;
        std::memcpy(s.data() + at, &v, 8);
        return s;
    };
    const std::size_t nodeTags = good.find("$Nodes\n") + 7 + 32 + 20;  // after the section and block headers
    const std::size_t coords = nodeTags + 4 * 8;
    const std::size_t element = good.find("$Elements\n") + 10 + 32 + 20;  // its tag, then its 4 node tags
    auto expectError = [](const std::string& e, std::size_t byte, const std::string& what) {
        EXPECT_EQ(e.rfind("t.msh: byte " + std::to_string(byte) + ": " + what, 0), 0u) << e;
    };
    expectError(errorOf(with(nodeTags + 8, 0)), nodeTags + 8, "node tag 0: tags start at 1");
    expectError(errorOf(with(nodeTags + 16, 1)), nodeTags + 16, "node tag 1 is defined twice");
    expectError(errorOf(withDouble(coords + 4 * 8, std::nan(""))), coords + 4 * 8, "node 2 has a coordinate that is not finite");
    expectError(errorOf(with(element, 0)), element, "element tag 0: tags start at 1");
    expectError(errorOf(with(element + 16, 0)), element + 16, "node tag 0: tags start at 1");
    expectError(errorOf(with(element + 16, 9)), element, "element 1 (tetrahedron) uses node tag 9, which $Nodes does not define");
    // The header's largest node tag understated (1), and a sparse tag far beyond it (without the $NodeData, whose
    // record tags are 32-bit): the same grid.
    std::string sparse = with(good.find("$Nodes\n") + 7 + 24, 1);
    const std::uint64_t far = std::uint64_t{1} << 40;
    std::memcpy(sparse.data() + nodeTags + 24, &far, 8);
    std::memcpy(sparse.data() + element + 32, &far, 8);
    const RawGrid g = parseMsh(sparse.substr(0, sparse.find("$NodeData")));
    EXPECT_EQ(g.points, (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}));
    EXPECT_EQ(g.connectivity, (std::vector<VertexIndex>{0, 1, 2, 3}));
}

} // namespace
} // namespace ugvr::test
