// Every file VTK's writers made in tests/fixtures/mesh-io reads back as the grid make_fixtures.py built, value
// for value: all VTK XML data modes, encodings, compressors, header types, id types, byte orders; legacy ASCII
// and BINARY in file versions 4.2 and 5.1.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mesh_fixtures.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr::test {
namespace {

struct FixtureFile {
    std::string file;
    std::vector<std::string> meshes;
    bool exact = true;
};

void PrintTo(const FixtureFile& f, std::ostream* os) { *os << f.file; }

std::vector<FixtureFile> fixtureFiles() {
    std::vector<FixtureFile> out;
    const auto& j = expectedJson();
    if (!j.contains("files")) return out;
    for (const auto& f : j.at("files")) {
        out.push_back({f.at("file"), f.at("meshes").get<std::vector<std::string>>(), f.at("exact")});
    }
    return out;
}

std::string paramName(const testing::TestParamInfo<FixtureFile>& info) {
    std::string s;
    for (char c : info.param.file) s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    return s;
}

void checkFile(const std::filesystem::path& dir, const FixtureFile& f) {
    std::vector<RawGrid> parts;
    for (const auto& m : f.meshes) parts.push_back(gridFromJson(expectedJson(dir).at("meshes").at(m)));
    const RawGrid expected = concatGrids(parts);
    RawGrid g;
    try {
        g = readGrid((dir / f.file).string());
    } catch (const InputError& e) {
        FAIL() << e.what();
    }
    EXPECT_EQ(g.source, (dir / f.file).string());
    EXPECT_EQ(g.pieces, f.meshes.size());
    expectGridEquals(g, expected, f.exact);
    // The bytes-in-memory entry points give the same.
    const auto bytes = readBytes(dir / f.file);
    const bool legacy = f.file.ends_with(".vtk");
    const RawGrid m = legacy ? readVtkLegacy(bytes, "mem") : readVtu(bytes, "mem");
    EXPECT_EQ(m.points, g.points);
    EXPECT_EQ(m.connectivity, g.connectivity);
}

class IoFixtureRead : public testing::TestWithParam<FixtureFile> {};

TEST_P(IoFixtureRead, MatchesWhatVtkWrote) { checkFile(meshFixturesDir(), GetParam()); }

INSTANTIATE_TEST_SUITE_P(IoVtkWriters, IoFixtureRead, testing::ValuesIn(fixtureFiles()), paramName);

TEST(IoFixtureRead, CoversEveryVariant) {
    // The list must hold each variant the spec names; guards against an accidentally shortened fixture set.
    const auto files = fixtureFiles();
    auto has = [&](const std::string& part) {
        for (const auto& f : files) {
            if (f.file.find(part) != std::string::npos) return true;
        }
        return false;
    };
    for (const char* v : {"-ascii.vtu", "binary-none-u32", "binary-none-u64-be", "binary-zlib-u32", "binary-zlib-u64",
                          "binary-zlib-u64-be", "appended-raw-none-u32", "appended-raw-none-u64-be", "appended-raw-zlib-u32",
                          "appended-raw-zlib-u64", "appended-raw-zlib-u32-be", "appended-b64-none-u32",
                          "appended-b64-none-u64-be", "appended-b64-zlib-u64", "appended-b64-zlib-u32-be", "blocks",
                          "f32points", "legacy-ascii-42", "legacy-ascii-51", "legacy-binary-42", "legacy-binary-51",
                          "legacy-ascii-edited", "pieces-ascii", "pieces-binary", "mixed-lz4", "mixed-lzma"}) {
        EXPECT_TRUE(has(v)) << v;
    }
    EXPECT_GE(files.size(), 28u);
}

// The same checks on fixtures written now by this machine's VTK (if python3-vtk9 is installed): catches a VTK
// version that writes differently from the one that made the committed files.
TEST(IoFixtureRead, FreshlyWrittenByInstalledVtk) {
    TempDir dir;
    if (!regenerateFixtures(dir.path())) GTEST_SKIP() << "python3-vtk9 not available";
    const auto& j = expectedJson(dir.path());
    ASSERT_TRUE(j.contains("files"));
    for (const auto& f : j.at("files")) {
        SCOPED_TRACE(f.at("file").get<std::string>());
        checkFile(dir.path(), {f.at("file"), f.at("meshes").get<std::vector<std::string>>(), f.at("exact")});
    }
}

} // namespace
} // namespace ugvr::test
