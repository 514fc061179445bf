// A mapped input file truncated in place by another program while ugvr reads it: the read past its new end is an
// InputError naming the file (not SIGBUS, which killed the process), whatever the parser made of the zeros that
// replace the vanished pages; a SIGBUS outside a guarded mapping still kills; and a time series whose kept first
// file is cut short reads its next step whole (its geometry is no longer there to compare with).
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <span>
#include <string>

#include "io/file_bytes.h"
#include "test_support.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"
#include "ugvr/series_reader.h"
#include "ugvr/time_series.h"

namespace ugvr::test {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kFileBytes = 64 * 4096;

fs::path writeFile(const TempDir& dir, const std::string& name) {
    const fs::path p = dir / name;
    std::ofstream(p, std::ios::binary) << std::string(kFileBytes, 'x');
    return p;
}

std::uint64_t sumOf(std::span<const std::uint8_t> bytes) { return std::accumulate(bytes.begin(), bytes.end(), std::uint64_t{0}); }

TEST(TruncatedFile, AnIntactFileParsesAsBefore) {
    const TempDir dir;
    const fs::path p = writeFile(dir, "intact.vtu");
    const io::FileBytes file(p.string(), "a mesh file");
    EXPECT_EQ(file.parse(sumOf), std::uint64_t{'x'} * kFileBytes);
    EXPECT_FALSE(file.truncated());
}

TEST(TruncatedFile, AReadPastTheNewEndIsAnErrorNamingTheFile) {
    const TempDir dir;
    const fs::path p = writeFile(dir, "cut.vtu");
    const io::FileBytes file(p.string(), "a mesh file");
    std::uint64_t sum = 0;
    const std::string error = inputErrorOf([&] {
        sum = file.parse([&](std::span<const std::uint8_t> bytes) {
            fs::resize_file(p, 4096 + 100);  // another program truncates it in place
            return sumOf(bytes);
        });
    });
    EXPECT_TRUE(file.truncated());
    EXPECT_EQ(sum, 0u) << "no result from the zeros";
    EXPECT_EQ(error.rfind(p.string() + ": ", 0), 0u) << error;
    EXPECT_NE(error.find("cut short while ugvr read it"), std::string::npos) << error;
    // The pages past the end read as zeros since: the bytes before the end are the file's.
    EXPECT_EQ(file.bytes()[4096 + 99], 'x');
    EXPECT_EQ(file.bytes()[kFileBytes - 1], 0);
}

TEST(TruncatedFile, TheParsersOwnErrorGivesWayToTheTruncation) {
    const TempDir dir;
    const fs::path p = writeFile(dir, "cut.vtu");
    const io::FileBytes file(p.string(), "a mesh file");
    const std::string error = inputErrorOf([&] {
        (void)file.parse([&](std::span<const std::uint8_t> bytes) -> int {
            fs::resize_file(p, 100);
            if (bytes.back() == 0) throw errorAtByte(p.string(), kFileBytes - 1, "unexpected NUL");
            return 0;
        });
    });
    EXPECT_NE(error.find("cut short"), std::string::npos) << error;
    EXPECT_EQ(error.find("unexpected NUL"), std::string::npos) << error;
}

// The guard does not swallow a SIGBUS of a mapping it does not guard: that process dies as before.
TEST(TruncatedFileDeathTest, ASigbusOutsideTheGuardedMappingsStillKills) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    const TempDir dir;
    const fs::path guarded = writeFile(dir, "guarded.vtu"), other = writeFile(dir, "other.bin");
    EXPECT_DEATH(
        {
            const io::FileBytes file(guarded.string(), "a mesh file");  // the handler installed
            const int fd = ::open(other.c_str(), O_RDONLY);
            auto* map = static_cast<const volatile std::uint8_t*>(::mmap(nullptr, kFileBytes, PROT_READ, MAP_PRIVATE, fd, 0));
            fs::resize_file(other, 100);
            std::fprintf(stderr, "read %d\n", map[kFileBytes - 1]);
        },
        "");
}

// The bundled mesh twice (the second step keeps the first step's geometry, compared by its bytes in the first
// file, which stays mapped); the first file is cut short before the second step is read.
TEST(TruncatedFile, ACutShortKeptStepIsNotComparedWith) {
    const TempDir dir;
    const fs::path first = dir / "s0.vtu", second = dir / "s1.vtu";
    fs::copy_file(bundledDataDir() / "onera-m6-small.vtu", first);
    fs::copy_file(bundledDataDir() / "onera-m6-small.vtu", second);
    TimeSeries s;
    s.origin = first.string();
    s.steps = {{0.0, {first.string()}, std::nullopt}, {1.0, {second.string()}, std::nullopt}};
    {
        SeriesReader reader(s, {});
        (void)reader.read(0, {"p"});
        ASSERT_TRUE(reader.read(1, {"p"}).geometryAsBefore) << "the set-up: the same bytes keep the geometry";
    }
    const RawGrid whole = readGrid(second.string());
    SeriesReader reader(s, {});
    (void)reader.read(0, {"p"});
    fs::resize_file(first, 4096);
    SeriesReader::Step step = reader.read(1, {"p"});
    EXPECT_FALSE(step.geometryAsBefore);
    EXPECT_TRUE(sameGeometry(step.grid, whole));
}

} // namespace
} // namespace ugvr::test
