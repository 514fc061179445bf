// Reader features beyond what VTK's writers produce: hand-made files for the rarer variants (zlib blocks that
// split values, legacy COLOR_SCALARS / LOOKUP_TABLE / bit and string arrays, percent-encoded names, skipped
// arrays), polyhedra, and readGrid's file handling.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "test_support.h"
#include "mesh_fixtures.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr::test {
namespace {

RawGrid vtuText(const std::string& text, const std::string& name = "t.vtu") { return readVtu(asBytes(text), name); }
RawGrid vtkText(const std::string& text, const std::string& name = "t.vtk") { return readVtkLegacy(asBytes(text), name); }

const DataArray& arrayNamed(const std::vector<DataArray>& arrays, const std::string& name) {
    for (const auto& a : arrays) {
        if (a.name == name) return a;
    }
    throw std::runtime_error("no array " + name);
}

TEST(IoVtu, ZlibBlocksThatSplitValues) {
    // Hand-made: 20-byte zlib blocks under Float64 data (VTK keeps blocks a multiple of the value size).
    const RawGrid g = readGrid((meshFixturesDir() / "second-unaligned-blocks.vtu").string());
    const RawGrid e = gridFromJson(expectedJson().at("meshes").at("second"));
    EXPECT_EQ(g.points, e.points);
    EXPECT_EQ(g.connectivity, e.connectivity);
    EXPECT_EQ(g.offsets, e.offsets);
    EXPECT_EQ(g.types, e.types);
    ASSERT_EQ(g.pointData.size(), 1u);
    EXPECT_EQ(g.pointData[0].name, "temperature");
    EXPECT_EQ(g.pointData[0].values, e.pointData[0].values);
    EXPECT_EQ(g.activePointScalars, "temperature");
}

TEST(IoVtu, PolyhedraAreReadAndSkippedLater) {
    for (const char* f : {"polyhedron-appended.vtu", "polyhedron-ascii.vtu"}) {
        SCOPED_TRACE(f);
        const RawGrid g = readGrid((meshFixturesDir() / f).string());
        ASSERT_EQ(g.cellCount(), 2u);
        EXPECT_EQ(g.types[0], kVtkPolyhedron);
        EXPECT_EQ(g.types[1], kVtkTetra);
        EXPECT_EQ(g.offsets[1], 8);  // the polyhedron's connectivity lists its 8 points; faces are not read
        const TetMesh m = buildTetMesh(g, {});
        EXPECT_EQ(m.tetCount(), 1u);
        EXPECT_EQ(m.report.skippedCells, 1u);
        EXPECT_EQ(m.report.skippedByType.at(kVtkPolyhedron), 1u);
        ASSERT_FALSE(m.report.warnings.empty());
        EXPECT_NE(m.report.warnings.back().find("1 polyhedron"), std::string::npos) << m.report.warnings.back();
    }
}

const char* kSmallVtu = R"(<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian">
  <UnstructuredGrid>
    <Piece NumberOfPoints="4" NumberOfCells="1">
      <PointData Scalars="s">
        <DataArray type="Float32" Name="s" format="ascii">1 2 3 4.5</DataArray>
        <DataArray type="String" Name="labels" format="ascii">97 0 98 0 99 0 100 0</DataArray>
        <DataArray type="Int16" Name="two" NumberOfComponents="2" format="ascii">-1 1 -2 2 -3 3 -4 4</DataArray>
      </PointData>
      <Points>
        <DataArray type="Float32" NumberOfComponents="3" format="ascii">
          0 0 0   1 0 0
          0 1 0   0 0 1
        </DataArray>
      </Points>
      <Cells>
        <DataArray type="Int32" Name="connectivity" format="ascii">0 1 2 3</DataArray>
        <DataArray type="Int32" Name="offsets" format="ascii">4</DataArray>
        <DataArray type="UInt8" Name="types" format="ascii">10</DataArray>
      </Cells>
    </Piece>
  </UnstructuredGrid>
</VTKFile>
)";

TEST(IoVtu, HandWrittenAsciiWithDefaultsAndSkippedStringArray) {
    const RawGrid g = vtuText(kSmallVtu);
    EXPECT_EQ(g.pointCount(), 4u);
    EXPECT_EQ(g.cellCount(), 1u);
    ASSERT_EQ(g.pointData.size(), 2u);  // the String array is skipped
    EXPECT_EQ(g.pointData[0].values, (std::vector<double>{1, 2, 3, 4.5}));
    EXPECT_EQ(arrayNamed(g.pointData, "two").components, 2);
    EXPECT_EQ(arrayNamed(g.pointData, "two").values[6], -4);
    ASSERT_EQ(g.warnings.size(), 1u);
    EXPECT_NE(g.warnings[0].find("'labels'"), std::string::npos) << g.warnings[0];
    const TetMesh m = buildTetMesh(g, {"s", -1});
    EXPECT_EQ(m.tetCount(), 1u);
    EXPECT_EQ(m.scalarMax, 4.5);
}

TEST(IoVtu, Base64WithLineBreaksAndSeparatelyPaddedRuns) {
    // Header and data encoded as two padded base64 runs (as VTK does for compressed data), with line breaks.
    std::string s = kSmallVtu;
    auto replace = [&](const std::string& from, const std::string& to) {
        const auto p = s.find(from);
        ASSERT_NE(p, std::string::npos) << from;
        s.replace(p, from.size(), to);
    };
    // 16 bytes of Float32 {1, 2, 3, 4.5}: header (UInt32 16) "EAAAAA==" then the data, broken across lines.
    replace(R"(<DataArray type="Float32" Name="s" format="ascii">1 2 3 4.5</DataArray>)",
            "<DataArray type=\"Float32\" Name=\"s\" format=\"binary\">\n   EAAAAA==AACA\n  PwAAAEAAAEBAAACQQA==\n  </DataArray>");
    const RawGrid g = vtuText(s);
    EXPECT_EQ(g.pointData[0].values, (std::vector<double>{1, 2, 3, 4.5}));
}

TEST(IoVtu, EmptyGrid) {
    const std::string s = R"(<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">
<UnstructuredGrid><Piece NumberOfPoints="0" NumberOfCells="0"><Points><DataArray type="Float64" NumberOfComponents="3" format="ascii"></DataArray></Points>
<Cells><DataArray type="Int64" Name="connectivity" format="ascii"/><DataArray type="Int64" Name="offsets" format="ascii"/>
<DataArray type="UInt8" Name="types" format="ascii"/></Cells></Piece></UnstructuredGrid></VTKFile>)";
    const RawGrid g = vtuText(s);
    EXPECT_EQ(g.pointCount(), 0u);
    EXPECT_EQ(g.cellCount(), 0u);
    const TetMesh m = buildTetMesh(g, {});
    EXPECT_EQ(m.tetCount(), 0u);
    ASSERT_FALSE(m.report.warnings.empty());
    EXPECT_NE(m.report.warnings.back().find("empty"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------- legacy

TEST(IoLegacy, HandWrittenAsciiAttributes) {
    const std::string s =
        "# vtk DataFile Version 3.0\n"
        "hand written\n"
        "ASCII\n"
        "DATASET UNSTRUCTURED_GRID\n"
        "POINTS 4 int\n"
        "0 0 0  1 0 0  0 1 0  0 0 1\n"
        "CELLS 1 5\n"
        "4 0 1 2 3\n"
        "CELL_TYPES 1\n"
        "10\n"
        "POINT_DATA 4\n"
        "SCALARS two%20words float 2\n"
        "LOOKUP_TABLE my_table\n"
        "1 -1  2 -2  3 -3  4 -4\n"
        "LOOKUP_TABLE my_table 2\n"
        "0 0 0 1  1 1 1 1\n"
        "COLOR_SCALARS rgb 3\n"
        "0 0.5 1  1 0.5 0  0.25 0.25 0.25  1 1 1\n"
        "TENSORS6 t6 double\n"
        "1 2 3 4 5 6  1 2 3 4 5 6  1 2 3 4 5 6  1 2 3 4 5 6\n"
        "FIELD FieldData 4\n"
        "names 1 4 string\n"
        "alpha\n"
        "beta%20gamma\n"
        "delta\n"
        "epsilon\n"
        "NULL_ARRAY\n"
        "flags 1 4 bit\n"
        "1 0 1 1\n"
        "short 1 2 float\n"
        "5 6\n"
        "CELL_DATA 1\n"
        "NORMALS n float\n"
        "0 0 1\n";
    const RawGrid g = vtkText(s);
    EXPECT_EQ(g.points, (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}));
    EXPECT_EQ(g.activePointScalars, "two words");
    const auto& two = arrayNamed(g.pointData, "two words");
    EXPECT_EQ(two.components, 2);
    EXPECT_EQ(two.values, (std::vector<double>{1, -1, 2, -2, 3, -3, 4, -4}));
    EXPECT_EQ(arrayNamed(g.pointData, "rgb").components, 3);
    EXPECT_EQ(arrayNamed(g.pointData, "rgb").values[1], 0.5);
    EXPECT_EQ(arrayNamed(g.pointData, "t6").components, 6);
    EXPECT_EQ(arrayNamed(g.pointData, "flags").values, (std::vector<double>{1, 0, 1, 1}));
    EXPECT_EQ(arrayNamed(g.cellData, "n").values, (std::vector<double>{0, 0, 1}));
    EXPECT_EQ(g.pointData.size(), 4u);  // "names" (strings) and "short" (2 tuples for 4 points) skipped
    ASSERT_EQ(g.warnings.size(), 2u);
    EXPECT_NE(g.warnings[0].find("string array 'names'"), std::string::npos) << g.warnings[0];
    EXPECT_NE(g.warnings[1].find("'short'"), std::string::npos) << g.warnings[1];
}

TEST(IoLegacy, HandWrittenBinaryColorScalarsAndBits) {
    std::string s =
        "# vtk DataFile Version 4.2\n"
        "binary\n"
        "BINARY\n"
        "DATASET UNSTRUCTURED_GRID\n"
        "POINTS 4 short\n";
    auto be16 = [&](int v) {
        s.push_back(static_cast<char>((v >> 8) & 0xff));
        s.push_back(static_cast<char>(v & 0xff));
    };
    auto be32 = [&](int v) {
        for (int k = 3; k >= 0; --k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
    };
    for (int v : {0, 0, 0, 10, 0, 0, 0, 10, 0, 0, 0, 10}) be16(v);
    s += "\nCELLS 1 5\n";
    for (int v : {4, 0, 1, 2, 3}) be32(v);
    s += "\nCELL_TYPES 1\n";
    be32(10);
    s += "\nPOINT_DATA 4\nCOLOR_SCALARS c 2\n";
    for (int v : {0, 255, 51, 102, 255, 0, 10, 20}) s.push_back(static_cast<char>(v));
    s += "\nFIELD f 1\nbits 1 4 bit\n";
    s.push_back(static_cast<char>(0xA0));  // 1 0 1 0
    s += "\n";
    const RawGrid g = vtkText(s);
    EXPECT_EQ(g.points[3], 10);
    EXPECT_EQ(g.connectivity, (std::vector<VertexIndex>{0, 1, 2, 3}));
    const auto& c = arrayNamed(g.pointData, "c");
    EXPECT_EQ(c.components, 2);
    EXPECT_DOUBLE_EQ(c.values[1], 1.0);
    EXPECT_DOUBLE_EQ(c.values[2], 0.2);
    EXPECT_EQ(arrayNamed(g.pointData, "bits").values, (std::vector<double>{1, 0, 1, 0}));
}

TEST(IoLegacy, BinaryDataStartingWithWhitespaceBytes) {
    // The data begin right after the header line's newline even when their first bytes look like blanks.
    std::string s = "# vtk DataFile Version 4.2\nx\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 1 unsigned_char\n";
    s += std::string("\n \t", 3);  // the coordinates 10, 32, 9
    s += "\nCELLS 0 0\n\nCELL_TYPES 0\n\n";
    const RawGrid g = vtkText(s);
    EXPECT_EQ(g.points, (std::vector<double>{10, 32, 9}));
    EXPECT_EQ(g.cellCount(), 0u);
}

TEST(IoLegacy, NoCellsAtAll) {
    const RawGrid g = vtkText("# vtk DataFile Version 2.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 1 float\n1 2 3\n");
    EXPECT_EQ(g.pointCount(), 1u);
    EXPECT_EQ(g.cellCount(), 0u);
    EXPECT_EQ(g.offsets, (std::vector<std::int64_t>{0}));
}

// ---------------------------------------------------------------------------------------------- readGrid

TEST(IoReadGrid, FileErrors) {
    TempDir dir;
    EXPECT_NE(inputErrorOf([&] { readGrid((dir / "missing.vtu").string()); }).find("cannot open"), std::string::npos);
    EXPECT_NE(inputErrorOf([&] { readGrid(dir.path().string()); }).find("directory"), std::string::npos);
    {
        std::ofstream((dir / "empty.vtu").string());
    }
    const std::string empty = inputErrorOf([&] { readGrid((dir / "empty.vtu").string()); });
    EXPECT_NE(empty.find("empty.vtu"), std::string::npos) << empty;
    {
        std::ofstream((dir / "junk.dat").string()) << "hello world";
    }
    EXPECT_NE(inputErrorOf([&] { readGrid((dir / "junk.dat").string()); }).find("unknown file format"), std::string::npos);
}

TEST(IoReadGrid, SniffsTheContentWhateverTheExtension) {
    TempDir dir;
    const auto vtu = readText(meshFixturesDir() / "mixed-appended-raw-zlib-u64.vtu");
    const auto vtk = readText(meshFixturesDir() / "mixed-legacy-binary-42.vtk");
    std::ofstream(dir / "a.dat", std::ios::binary) << vtu;
    std::ofstream(dir / "b.vtu", std::ios::binary) << vtk;  // legacy content behind a .vtu name
    EXPECT_EQ(readGrid((dir / "a.dat").string()).cellCount(), 10u);
    EXPECT_EQ(readGrid((dir / "b.vtu").string()).cellCount(), 10u);
}

} // namespace
} // namespace ugvr::test
