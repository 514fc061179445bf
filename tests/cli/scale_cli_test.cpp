// Large meshes through the built binary: the peak memory per tetrahedron on a mesh of about a million tetrahedra
// (the process's maximum resident set size, from wait4), the memory model's estimate against it, --max-memory's
// refusal before the mesh is read, and counts beyond 32-bit indices refused before anything is allocated. The
// meshes are written at test time (a box of cubes, six tetrahedra each, as raw appended .vtu).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"
#include "ugvr/memory_estimate.h"

namespace fs = std::filesystem;

namespace {

// Under a sanitizer the resident set holds its shadow memory and quarantine as well (three times the plain
// build's on these meshes): the byte bounds are the plain build's, so there only the refusals are checked.
constexpr bool kResidentSetIsTheProgramsOwn = !ugvr::test::kBuiltWithSanitizer;

using Ran = ugvr::test::ProgramRun;

// Runs ugvr with `args`; Ran::maxRssBytes is its own peak resident set.
Ran ugvr(const std::vector<std::string>& args, const ugvr::test::TempDir& dir) {
    ugvr::test::RunOptions options;
    options.timeoutSeconds = 1800;  // the large meshes under a sanitizer take minutes; a hang is still caught
    return ugvr::test::runProgram(UGVR_BINARY, args, dir.path(), options);
}

template <class T>
void appendArray(std::string& data, const std::vector<T>& values) {
    const std::uint64_t bytes = values.size() * sizeof(T);
    data.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    data.append(reinterpret_cast<const char*>(values.data()), bytes);
}

// A box of n^3 unit cubes, six tetrahedra each around the main diagonal (conforming), point field "f" = x + 2y - z.
// Returns the tetrahedra.
std::uint64_t writeBoxVtu(const fs::path& path, int n) {
    const int m = n + 1;
    auto id = [m](int i, int j, int k) { return static_cast<std::int32_t>((k * m + j) * m + i); };
    std::vector<double> points;
    std::vector<float> field;
    for (int k = 0; k < m; ++k)
        for (int j = 0; j < m; ++j)
            for (int i = 0; i < m; ++i) {
                points.insert(points.end(), {double(i), double(j), double(k)});
                field.push_back(float(i + 2 * j - k));
            }
    // Kuhn's six: the paths from corner 0 to corner 7 through the cube's edges, one per permutation of the axes.
    static constexpr int kPaths[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    std::vector<std::int32_t> connectivity, offsets;
    std::vector<std::uint8_t> types;
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                for (const auto& path : kPaths) {
                    int c[3] = {i, j, k};
                    connectivity.push_back(id(c[0], c[1], c[2]));
                    for (const int axis : path) {
                        ++c[axis];
                        connectivity.push_back(id(c[0], c[1], c[2]));
                    }
                    offsets.push_back(static_cast<std::int32_t>(connectivity.size()));
                    types.push_back(10);
                }
    std::string data;
    std::vector<std::uint64_t> at;
    at.push_back(data.size());
    appendArray(data, points);
    at.push_back(data.size());
    appendArray(data, connectivity);
    at.push_back(data.size());
    appendArray(data, offsets);
    at.push_back(data.size());
    appendArray(data, types);
    at.push_back(data.size());
    appendArray(data, field);
    std::ofstream out(path, std::ios::binary);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt64\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\""
        << field.size() << "\" NumberOfCells=\"" << types.size() << "\">\n"
        << "<PointData Scalars=\"f\"><DataArray type=\"Float32\" Name=\"f\" format=\"appended\" offset=\"" << at[4] << "\"/></PointData>\n"
        << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" offset=\"" << at[0] << "\"/></Points>\n"
        << "<Cells><DataArray type=\"Int32\" Name=\"connectivity\" format=\"appended\" offset=\"" << at[1] << "\"/>"
        << "<DataArray type=\"Int32\" Name=\"offsets\" format=\"appended\" offset=\"" << at[2] << "\"/>"
        << "<DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"" << at[3] << "\"/></Cells>\n"
        << "</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_" << data << "\n</AppendedData>\n</VTKFile>\n";
    return types.size();
}

// The full view of the automatic scene, one small frame: what is measured is the mesh's memory, not the image's.
const std::vector<std::string> kFrame{"--width", "128", "--height", "128", "--threads", "2", "--quiet"};

std::vector<std::string> renderArgs(const fs::path& in, const fs::path& out, std::vector<std::string> more = {}) {
    std::vector<std::string> a{"render", in.string(), "-o", out.string()};
    a.insert(a.end(), kFrame.begin(), kFrame.end());
    a.insert(a.end(), more.begin(), more.end());
    return a;
}

// The million-tetrahedron box (written once for all tests) and a tiny one for the process's own memory.
struct Boxes {
    ugvr::test::TempDir dir;
    fs::path large, tiny;
    std::uint64_t largeTets = 0;
};
const Boxes& boxes() {
    static const Boxes* b = [] {
        auto* out = new Boxes;
        out->large = out->dir / "box-56.vtu";
        out->tiny = out->dir / "box-2.vtu";
        out->largeTets = writeBoxVtu(out->large, 56);  // 1,053,696 tetrahedra
        writeBoxVtu(out->tiny, 2);
        return out;
    }();
    return *b;
}

// The bound of docs/architecture.md ("Memory"): at most 100 bytes a tetrahedron at the peak, from reading the
// file to the end of a frame, on top of what the process needs for an empty mesh.
constexpr double kBytesPerTetrahedron = 100;

TEST(ScaleMemory, PeakPerTetrahedronOfAMillionTetMeshStaysWithinTheBound) {
    if (!kResidentSetIsTheProgramsOwn) GTEST_SKIP() << "a sanitizer build: its resident set is not the program's";
    const Boxes& b = boxes();
    ASSERT_GT(b.largeTets, 1000000u);
    const Ran tiny = ugvr(renderArgs(b.tiny, b.dir / "tiny.png"), b.dir);
    ASSERT_EQ(tiny.status, 0) << tiny.err;
    const Ran large = ugvr(renderArgs(b.large, b.dir / "large.png"), b.dir);
    ASSERT_EQ(large.status, 0) << large.err;
    ASSERT_TRUE(fs::exists(b.dir / "large.png"));
    ASSERT_GT(large.maxRssBytes, tiny.maxRssBytes);
    const double perTet = double(large.maxRssBytes - tiny.maxRssBytes) / double(b.largeTets);
    std::printf("peak %.1f MB, empty-mesh process %.1f MB: %.1f bytes a tetrahedron\n", large.maxRssBytes / 1048576.0,
                tiny.maxRssBytes / 1048576.0, perTet);
    EXPECT_LE(perTet, kBytesPerTetrahedron);
}

TEST(ScaleMemory, TheModelEstimatesTheMeasuredPeak) {
    if (!kResidentSetIsTheProgramsOwn) GTEST_SKIP() << "a sanitizer build: its resident set is not the program's";
    const Boxes& b = boxes();
    const std::optional<ugvr::MeshCounts> counts = ugvr::declaredMeshCounts(b.large.string());
    ASSERT_TRUE(counts);
    EXPECT_EQ(counts->cells, b.largeTets);
    EXPECT_EQ(counts->points, 57u * 57u * 57u);
    EXPECT_EQ(counts->pointValues, 1u);
    const ugvr::MemoryEstimate e = ugvr::estimateMemory(*counts, 128 * 128);
    const Ran large = ugvr(renderArgs(b.large, b.dir / "model.png"), b.dir);
    ASSERT_EQ(large.status, 0) << large.err;
    std::printf("estimated %.1f MB, measured %.1f MB\n", e.peak / 1048576.0, large.maxRssBytes / 1048576.0);
    // Within a quarter either way: the refusal must neither let through what cannot fit nor refuse what can.
    EXPECT_GT(double(e.peak), 0.75 * double(large.maxRssBytes));
    EXPECT_LT(double(e.peak), 1.25 * double(large.maxRssBytes));
}

TEST(ScaleMemory, MaxMemoryRefusesTheMeshBeforeReadingIt) {
    const Boxes& b = boxes();
    const Ran r = ugvr(renderArgs(b.large, b.dir / "refused.png", {"--max-memory", "60M"}), b.dir);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("the render would need about"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("1,053,696 tetrahedra"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("before reading"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("tetrahedra fits"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--max-memory 60M"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(b.dir / "refused.png"));
    // Refused from the header: the arrays were never read (the mesh takes over 100 MB).
    if (kResidentSetIsTheProgramsOwn) {
        EXPECT_LT(r.maxRssBytes, std::uint64_t{60} << 20);
    }
    // What the message says fits does fit.
    const Ran fits = ugvr(renderArgs(b.tiny, b.dir / "fits.png", {"--max-memory", "60M"}), b.dir);
    EXPECT_EQ(fits.status, 0) << fits.err;
}

TEST(ScaleMemory, MaxMemoryNeedsASize) {
    const Boxes& b = boxes();
    for (const char* bad : {"lots", "-5G", "2X", "3 parsecs", "0"}) {
        const Ran r = ugvr(renderArgs(b.tiny, b.dir / "bad.png", {"--max-memory", bad}), b.dir);
        EXPECT_EQ(r.status, 1) << bad;
        EXPECT_NE(r.err.find("--max-memory: expected a size"), std::string::npos) << bad << ": " << r.err;
    }
}

// A .vtu whose header declares `points` points and `cells` cells, padded with zeros to `bytes` (so that the
// declared counts are not already refused as more than the file could hold).
void writeClaimingVtu(const fs::path& path, const std::string& points, const std::string& cells, std::size_t bytes) {
    std::ofstream out(path, std::ios::binary);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n<UnstructuredGrid><Piece NumberOfPoints=\""
        << points << "\" NumberOfCells=\"" << cells << "\"><Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" "
        << "format=\"appended\" offset=\"0\"/></Points><Cells><DataArray type=\"Int64\" Name=\"connectivity\" "
        << "format=\"appended\" offset=\"0\"/><DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" offset=\"0\"/>"
        << "<DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"0\"/></Cells></Piece></UnstructuredGrid>\n"
        << "<AppendedData encoding=\"raw\">_";
    out << std::string(bytes, '\0') << "</AppendedData></VTKFile>\n";
}

TEST(ScaleLimits, CountsBeyond32BitIndicesAreRefusedBeforeAllocating) {
    ugvr::test::TempDir dir;
    // 12 MiB: zlib-compressed arrays could hold some 12 billion values (4 billion points), so only the index limits
    // stop these.
    const std::size_t kBytes = 12u << 20;
    struct Case {
        const char* points;
        const char* cells;
        const char* expected;
    };
    for (const Case& c : {Case{"4", "3000000000", "3,000,000,000 cells declared: ugvr numbers cells in 32 bits"},
                          Case{"3000000000", "1", "3,000,000,000 points declared: ugvr numbers points in 32 bits"}}) {
        const fs::path file = dir / "claims.vtu";
        writeClaimingVtu(file, c.points, c.cells, kBytes);
        for (const std::vector<std::string>& args :
             {std::vector<std::string>{"info", file.string()},
              renderArgs(file, dir / "never.png", {"--max-memory", "1000T"})}) {
            const Ran r = ugvr(args, dir);
            EXPECT_EQ(r.status, 1) << args[0] << ": " << r.err;
            EXPECT_NE(r.err.find(c.expected), std::string::npos) << args[0] << ": " << r.err;
            EXPECT_NE(r.err.find("claims.vtu: byte "), std::string::npos) << r.err;
            EXPECT_LT(r.maxRssBytes, std::uint64_t{200} << 20) << args[0];  // nothing of that size was allocated
        }
        EXPECT_FALSE(fs::exists(dir / "never.png"));
    }
    // Within 32 bits but more than the default limit (80 % of the memory available): refused by the estimate, also
    // before reading.
    writeClaimingVtu(dir / "claims.vtu", "4", "2000000000", kBytes);
    const Ran r = ugvr(renderArgs(dir / "claims.vtu", dir / "never.png"), dir);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("the render would need about"), std::string::npos) << r.err;
    // Legacy VTK's CELLS (its POINTS need the file to hold them first: a short file is reported as truncated).
    {
        std::ofstream(dir / "cells.vtk") << "# vtk DataFile Version 3.0\nclaims\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                                            "POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 3000000000 15000000000\n4 0 1 2 3\n";
        const Ran w = ugvr({"info", (dir / "cells.vtk").string()}, dir);
        EXPECT_EQ(w.status, 1) << w.err;
        EXPECT_NE(w.err.find("CELLS: 3,000,000,000 cells declared"), std::string::npos) << w.err;
    }
}

} // namespace
