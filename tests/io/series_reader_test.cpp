// SeriesReader: a step whose points and cells are stored in the bytes of the step before is read without them
// and with only the arrays asked for (the values equal to reading it whole); a step whose geometry bytes differ is
// read whole, whether it decodes to the same geometry (another encoding) or not (the connectivity's bytes
// changed, not its size). The steps are written by VTK's own writer (make_series_steps.py).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "program_run.h"
#include "test_support.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"
#include "ugvr/series_reader.h"
#include "ugvr/time_series.h"

namespace ugvr::test {
namespace {

namespace fs = std::filesystem;

// The steps, written once; nullptr without python3-vtk9.
const TempDir* steps() {
    static const std::unique_ptr<TempDir> dir = []() -> std::unique_ptr<TempDir> {
        auto d = std::make_unique<TempDir>();
        if (runProgram(UGVR_PYTHON, {"-c", "import vtk, numpy"}, d->path()).status != 0) return nullptr;
        const ProgramRun run = runProgram(UGVR_PYTHON, {(testsSourceDir() / "io" / "make_series_steps.py").string(), d->path().string()}, d->path());
        if (run.status != 0) throw std::runtime_error("make_series_steps.py failed: " + run.err);
        return d;
    }();
    return dir.get();
}

#define REQUIRE_STEPS()                    \
    const TempDir* dir = steps();          \
    if (!dir) GTEST_SKIP() << "python3-vtk9 not available"

TimeSeries seriesOf(const TempDir& dir, const std::vector<std::string>& names) {
    std::vector<std::string> files;
    for (const std::string& n : names) files.push_back((dir / n).string());
    TimeSeries s;
    s.origin = files[0];
    for (std::size_t k = 0; k < files.size(); ++k) s.steps.push_back({static_cast<double>(k), {files[k]}, std::nullopt});
    return s;
}

const DataArray* arrayNamed(const std::vector<DataArray>& arrays, const std::string& name) {
    for (const DataArray& a : arrays)
        if (a.name == name) return &a;
    return nullptr;
}

// Step k of `s` read by `reader` (its geometry `geometry`, the step before's, when as before) equals the step read whole
// in its points, cells and the arrays asked for.
void expectAsWhole(const TimeSeries& s, std::size_t k, SeriesReader::Step step, const RawGrid& geometry,
                   const std::vector<std::string>& arrays) {
    const RawGrid whole = readTimeStep(s, k);
    if (step.geometryAsBefore) {
        EXPECT_TRUE(step.grid.points.empty() && step.grid.types.empty()) << "step " << k << ": no geometry decoded";
        EXPECT_TRUE(sameGeometry(geometry, whole)) << "step " << k << ": the step before's geometry is this one's";
    } else {
        EXPECT_TRUE(sameGeometry(step.grid, whole)) << "step " << k;
    }
    for (const std::string& name : arrays) {
        const DataArray* expected = arrayNamed(whole.pointData, name);
        const DataArray* got = arrayNamed(step.grid.pointData, name);
        if (!expected) expected = arrayNamed(whole.cellData, name), got = arrayNamed(step.grid.cellData, name);
        ASSERT_TRUE(expected && got) << "step " << k << ": array " << name;
        EXPECT_EQ(got->values, expected->values) << "step " << k << ": array " << name;
    }
    EXPECT_EQ(step.grid.activePointScalars, whole.activePointScalars);
}

TEST(SeriesReader, AFieldOnlyChangeReadsOnlyTheArraysAskedFor) {
    REQUIRE_STEPS();
    for (const auto& [first, second] : {std::pair{"a0.vtu", "a1.vtu"}, std::pair{"i4.vtu", "i5.vtu"}, std::pair{"x6.vtu", "x7.vtu"}}) {
        const TimeSeries s = seriesOf(*dir, {first, second});
        SeriesReader reader(s, {});
        SeriesReader::Step s0 = reader.read(0, {"p", "c"});
        EXPECT_FALSE(s0.geometryAsBefore) << first << ": the first step has no step before";
        const RawGrid geometry = s0.grid;
        SeriesReader::Step s1 = reader.read(1, {"p", "c"});
        EXPECT_TRUE(s1.geometryAsBefore) << second;
        EXPECT_EQ(s1.grid.pointData.size(), 1u) << second << ": p alone of the point arrays (q not asked for)";
        EXPECT_EQ(s1.grid.cellData.size(), 1u) << second;
        EXPECT_NE(s1.grid.pointData.at(0).values, s0.grid.pointData.at(0).values) << "the field changed";
        expectAsWhole(s, 1, std::move(s1), geometry, {"p", "c"});
    }
}

TEST(SeriesReader, GeometryInOtherBytesButTheSameValuesIsReadWhole) {
    REQUIRE_STEPS();
    // zlib, then raw; raw, then inline LZ4.
    for (const auto& [first, second] : {std::pair{"a1.vtu", "r2.vtu"}, std::pair{"r2.vtu", "i4.vtu"}}) {
        const TimeSeries s = seriesOf(*dir, {first, second});
        SeriesReader reader(s, {});
        const RawGrid geometry = reader.read(0, {"p"}).grid;
        SeriesReader::Step s1 = reader.read(1, {"p"});
        EXPECT_FALSE(s1.geometryAsBefore) << second;
        EXPECT_TRUE(sameGeometry(s1.grid, geometry)) << second << ": decoded, the geometry is the same (the caller keeps its mesh)";
        EXPECT_EQ(s1.grid.pointData.size(), 2u) << "read whole";
        expectAsWhole(s, 1, std::move(s1), geometry, {"p", "q", "c"});
    }
}

TEST(SeriesReader, OtherConnectivityBytesOfTheSameSizeAreReadWhole) {
    REQUIRE_STEPS();
    const TimeSeries s = seriesOf(*dir, {"r2.vtu", "r3.vtu", "r2.vtu"});
    SeriesReader reader(s, {});
    const RawGrid geometry = reader.read(0, {"p"}).grid;
    SeriesReader::Step s1 = reader.read(1, {"p"});
    EXPECT_FALSE(s1.geometryAsBefore);
    ASSERT_EQ(s1.grid.connectivity.size(), geometry.connectivity.size());
    EXPECT_FALSE(sameGeometry(s1.grid, geometry));
    expectAsWhole(s, 1, std::move(s1), geometry, {"p"});
    // Back to r2: compared with r3, the step read last.
    EXPECT_FALSE(reader.read(2, {"p"}).geometryAsBefore);
}

// Appended base64 (VTK's default): a1, then r3's grid in the same encoding, then a1 with one character of its
// connectivity's text changed (the last array before the offsets): each is read whole, as it decodes.
TEST(SeriesReader, OtherGeometryTextInAppendedBase64IsReadWhole) {
    REQUIRE_STEPS();
    const TempDir out;
    std::string bytes = fileContents(*dir / "a1.vtu");
    const std::size_t data = bytes.find("<AppendedData encoding=\"base64\"");
    ASSERT_NE(data, std::string::npos);
    const std::size_t offsetsAt = bytes.find("Name=\"offsets\"");
    ASSERT_NE(offsetsAt, std::string::npos);
    const std::size_t offset = std::stoul(bytes.substr(bytes.find("offset=\"", offsetsAt) + 8));
    const std::size_t at = bytes.find('_', data) + 1 + offset - 6;  // inside the connectivity's compressed data
    bytes[at] = bytes[at] == 'A' ? 'B' : 'A';
    std::ofstream(out / "a1x.vtu", std::ios::binary) << bytes;
    for (const char* name : {"a1.vtu", "a8.vtu"}) fs::copy_file(*dir / name, out / name);
    const TimeSeries s = seriesOf(out, {"a1.vtu", "a8.vtu", "a1.vtu", "a1x.vtu"});
    SeriesReader reader(s, {});
    const RawGrid geometry = reader.read(0, {"p"}).grid;
    SeriesReader::Step s1 = reader.read(1, {"p"});
    EXPECT_FALSE(s1.geometryAsBefore);
    EXPECT_FALSE(sameGeometry(s1.grid, geometry));
    expectAsWhole(s, 1, std::move(s1), geometry, {"p"});
    EXPECT_FALSE(reader.read(2, {"p"}).geometryAsBefore) << "compared with a8, the step read last";
    bool asBefore = false;
    const std::string error = inputErrorOf([&] { asBefore = reader.read(3, {"p"}).geometryAsBefore; });
    const std::string whole = inputErrorOf([&] { (void)readTimeStep(s, 3); });
    EXPECT_FALSE(asBefore) << "one character of the connectivity differs";
    EXPECT_EQ(error, whole);
}

TEST(SeriesReader, ArraysTheStepLacksReadItWhole) {
    REQUIRE_STEPS();
    const TimeSeries s = seriesOf(*dir, {"a0.vtu", "a1.vtu", "a1.vtu"});
    SeriesReader reader(s, {});
    (void)reader.read(0, {});
    SeriesReader::Step s1 = reader.read(1, {"nothing"});
    EXPECT_FALSE(s1.geometryAsBefore);
    EXPECT_EQ(s1.grid.pointData.size(), 2u);
    // Nothing asked for: read whole too.
    EXPECT_FALSE(reader.read(2, {}).geometryAsBefore);
}

// A corrupt step after a good one: its error is the one reading it whole gives, prefixed with the step.
TEST(SeriesReader, ACorruptStepIsTheErrorOfReadingItWhole) {
    REQUIRE_STEPS();
    const TempDir out;
    std::string bytes = fileContents(*dir / "r2.vtu");
    // The points' header (after the point and cell arrays: offset 1068 in VTK's layout) declares more bytes.
    const std::size_t data = bytes.find("<AppendedData encoding=\"raw\"");
    ASSERT_NE(data, std::string::npos);
    const std::size_t at = bytes.find('_', data) + 1 + 1068;
    bytes[at + 1] = static_cast<char>(bytes[at + 1] + 1);
    std::ofstream(out / "bad.vtu", std::ios::binary) << bytes;
    fs::copy_file(*dir / "r2.vtu", out / "r2.vtu");
    const TimeSeries s = seriesOf(out, {"r2.vtu", "bad.vtu"});
    SeriesReader reader(s, {});
    (void)reader.read(0, {"p"});
    const std::string error = inputErrorOf([&] { (void)reader.read(1, {"p"}); });
    const std::string whole = inputErrorOf([&] { (void)readTimeStep(s, 1); });
    EXPECT_NE(whole, "(no error)");
    EXPECT_EQ(error, whole);
    EXPECT_NE(error.find("bad.vtu"), std::string::npos) << error;
}

} // namespace
} // namespace ugvr::test
