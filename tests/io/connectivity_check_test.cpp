// The connectivity's vertex numbers are checked against the points as the binary readers convert them to 32 bits
// (and the cells' check then skips its own pass): a number outside, even one that 32 bits cannot hold, is still
// found and reported with its own value at its exact position, the first one of the file, in a single .vtu, in
// any piece of a .pvtu and in a binary legacy .vtk (its points before or after the cells), and good files read as
// before.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_support.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr::test {
namespace {

namespace fs = std::filesystem;

void writeText(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

template <typename T>
void put(std::string& out, const std::vector<T>& values) {
    const std::uint64_t bytes = values.size() * sizeof(T);
    out.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    out.append(reinterpret_cast<const char*>(values.data()), bytes);
}

// A .vtu with `tets` tetrahedra over `points` points, its arrays appended raw (UInt64 headers), the connectivity
// as Int64 (`connectivity`, 4 per tetrahedron). Sets *connectivityByte to the file position of its value 0.
std::string rawVtu(std::size_t points, const std::vector<std::int64_t>& connectivity, std::uint64_t* connectivityByte = nullptr) {
    std::vector<double> xyz(3 * points);
    for (std::size_t i = 0; i < xyz.size(); ++i) xyz[i] = static_cast<double>((i * 7919) % 101) / 10.0;
    const std::size_t tets = connectivity.size() / 4;
    std::vector<std::int64_t> offsets(tets);
    for (std::size_t c = 0; c < tets; ++c) offsets[c] = static_cast<std::int64_t>(4 * (c + 1));
    const std::vector<std::uint8_t> types(tets, 10);
    std::string data;
    put(data, xyz);
    const std::size_t connAt = data.size();
    put(data, connectivity);
    const std::size_t offsAt = data.size();
    put(data, offsets);
    const std::size_t typesAt = data.size();
    put(data, types);
    std::string head = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
                       "header_type=\"UInt64\">\n<UnstructuredGrid><Piece NumberOfPoints=\"" + std::to_string(points) +
                       "\" NumberOfCells=\"" + std::to_string(tets) +
                       "\"><Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" offset=\"0\"/></Points>"
                       "<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" offset=\"" + std::to_string(connAt) +
                       "\"/><DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" offset=\"" + std::to_string(offsAt) +
                       "\"/><DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"" + std::to_string(typesAt) +
                       "\"/></Cells></Piece></UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_";
    if (connectivityByte) *connectivityByte = head.size() + connAt + 8;
    return head + data + "\n</AppendedData>\n</VTKFile>\n";
}

// Many tetrahedra over few points, so that the conversion runs in several runs and threads.
std::vector<std::int64_t> goodConnectivity(std::size_t tets, std::size_t points) {
    std::vector<std::int64_t> c(4 * tets);
    for (std::size_t i = 0; i < c.size(); ++i) c[i] = static_cast<std::int64_t>((i * 31 + i / 4) % points);
    return c;
}

std::string pvtu(const std::vector<std::string>& pieces) {
    std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
                    "header_type=\"UInt64\">\n<PUnstructuredGrid GhostLevel=\"0\"><PPoints><PDataArray type=\"Float64\" "
                    "NumberOfComponents=\"3\"/></PPoints>\n";
    for (const std::string& p : pieces) s += "<Piece Source=\"" + p + "\"/>\n";
    return s + "</PUnstructuredGrid>\n</VTKFile>\n";
}

template <typename T>
void putBigEndian(std::string& out, const std::vector<T>& values) {
    for (const T v : values) {
        char b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));
        for (std::size_t k = sizeof(T); k-- > 0;) out += b[k];
    }
}

// A binary legacy .vtk (version 5.1: OFFSETS and CONNECTIVITY as vtktypeint64), its POINTS first or, with
// `pointsLast`, after the cells (whose vertex numbers are then converted before the points are known). Sets
// *connectivityByte to the file position of the connectivity's value 0.
std::string legacyVtk(std::size_t points, const std::vector<std::int64_t>& connectivity, std::uint64_t* connectivityByte,
                      bool pointsLast = false) {
    std::vector<double> xyz(3 * points);
    for (std::size_t i = 0; i < xyz.size(); ++i) xyz[i] = static_cast<double>((i * 7919) % 101) / 10.0;
    std::string pointsSection = "POINTS " + std::to_string(points) + " double\n";
    putBigEndian(pointsSection, xyz);
    pointsSection += "\n";
    const std::size_t tets = connectivity.size() / 4;
    std::vector<std::int64_t> offsets(tets + 1);
    for (std::size_t c = 0; c <= tets; ++c) offsets[c] = static_cast<std::int64_t>(4 * c);
    std::string f = "# vtk DataFile Version 5.1\nconnectivity check\nBINARY\nDATASET UNSTRUCTURED_GRID\n";
    if (!pointsLast) f += pointsSection;
    f += "CELLS " + std::to_string(tets + 1) + " " + std::to_string(connectivity.size()) + "\nOFFSETS vtktypeint64\n";
    putBigEndian(f, offsets);
    f += "\nCONNECTIVITY vtktypeint64\n";
    *connectivityByte = f.size();
    putBigEndian(f, connectivity);
    f += "\nCELL_TYPES " + std::to_string(tets) + "\n";
    putBigEndian(f, std::vector<std::int32_t>(tets, 10));
    f += "\n";
    return pointsLast ? f + pointsSection : f;
}

constexpr std::size_t kPoints = 50, kTets = 40000;

TEST(ConnectivityCheck, GoodFilesReadWithTheirConnectivity) {
    const TempDir dir;
    const std::vector<std::int64_t> conn = goodConnectivity(kTets, kPoints);
    writeText(dir / "a.vtu", rawVtu(kPoints, conn));
    writeText(dir / "b.vtu", rawVtu(kPoints, conn));
    writeText(dir / "ab.pvtu", pvtu({"a.vtu", "b.vtu"}));
    const RawGrid one = readGrid((dir / "a.vtu").string());
    EXPECT_EQ(std::vector<std::int64_t>(one.connectivity.begin(), one.connectivity.end()), conn);
    std::uint64_t unused = 0;
    for (const bool pointsLast : {false, true}) {
        writeText(dir / "a.vtk", legacyVtk(kPoints, conn, &unused, pointsLast));
        const RawGrid legacy = readGrid((dir / "a.vtk").string());
        EXPECT_EQ(std::vector<std::int64_t>(legacy.connectivity.begin(), legacy.connectivity.end()), conn) << pointsLast;
    }
    const RawGrid both = readGrid((dir / "ab.pvtu").string());
    ASSERT_EQ(both.connectivity.size(), 2 * conn.size());
    for (std::size_t i = 0; i < conn.size(); ++i) {
        ASSERT_EQ(both.connectivity[i], conn[i]);
        ASSERT_EQ(both.connectivity[conn.size() + i], conn[i] + static_cast<std::int64_t>(kPoints)) << i;
    }
}

TEST(ConnectivityCheck, AVertexOutsideIsReportedWhereTheFileHoldsIt) {
    const TempDir dir;
    for (const std::int64_t bad : {std::int64_t{50}, std::int64_t{-1}, std::int64_t{1} << 40}) {
        std::vector<std::int64_t> conn = goodConnectivity(kTets, kPoints);
        const std::size_t at = 4 * 30001 + 2;  // cell 30001, in a later run than the first
        conn[at] = bad;
        conn[4 * 35000] = 77;                  // a later one: not the one reported
        std::uint64_t connByte = 0;
        writeText(dir / "bad.vtu", rawVtu(kPoints, conn, &connByte));
        const std::string e = inputErrorOf([&] { (void)readGrid((dir / "bad.vtu").string()); });
        EXPECT_NE(e.find("byte " + std::to_string(connByte + 8 * at) + ":"), std::string::npos) << e;
        EXPECT_NE(e.find("connectivity index " + std::to_string(bad) + " is out of range (50 points) in cell 30001 (tetra)"),
                  std::string::npos) << e;

        for (const bool pointsLast : {false, true}) {
            writeText(dir / "bad.vtk", legacyVtk(kPoints, conn, &connByte, pointsLast));
            const std::string l = inputErrorOf([&] { (void)readGrid((dir / "bad.vtk").string()); });
            EXPECT_NE(l.find("byte " + std::to_string(connByte + 8 * at) + ":"), std::string::npos) << l;
            EXPECT_NE(l.find("connectivity index " + std::to_string(bad) + " is out of range (50 points) in cell 30001 (tetra)"),
                      std::string::npos) << pointsLast << " " << l;
        }

        writeText(dir / "good.vtu", rawVtu(kPoints, goodConnectivity(kTets, kPoints)));
        writeText(dir / "two.pvtu", pvtu({"good.vtu", "bad.vtu"}));
        const std::string p = inputErrorOf([&] { (void)readGrid((dir / "two.pvtu").string()); });
        EXPECT_NE(p.find("bad.vtu"), std::string::npos) << p;
        EXPECT_NE(p.find("connectivity index " + std::to_string(bad) + " is out of range (50 points) in cell 30001"),
                  std::string::npos) << p;
    }
}

} // namespace
} // namespace ugvr::test
