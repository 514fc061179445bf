// The shared ONERA M6 datasets (../shared/data/onera-m6, see its README.md): the .vtu and the legacy .vtk hold
// the same grid and arrays; counts, bounds and ranges as the README gives them. Skipped where ../shared is absent.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "test_support.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr::test {
namespace {

std::filesystem::path oneraDir() { return sharedDataDir() / "onera-m6"; }

const DataArray& arrayNamed(const RawGrid& g, const std::string& name) {
    for (const auto& a : g.pointData) {
        if (a.name == name) return a;
    }
    throw std::runtime_error("no point array " + name);
}

std::pair<double, double> rangeOf(const DataArray& a, bool magnitude) {
    double lo = INFINITY, hi = -INFINITY;
    const auto c = static_cast<std::size_t>(a.components);
    for (std::size_t i = 0; i < a.tuples(); ++i) {
        double v = a.values[i * c];
        if (magnitude) {
            double s = 0;
            for (std::size_t k = 0; k < c; ++k) s += a.values[i * c + k] * a.values[i * c + k];
            v = std::sqrt(s);
        }
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    return {lo, hi};
}

double totalVolume(const TetMesh& m) {
    double v = 0;
    for (const auto& t : m.tets) {
        const double ux = m.x[t[1]] - m.x[t[0]], uy = m.y[t[1]] - m.y[t[0]], uz = m.z[t[1]] - m.z[t[0]];
        const double vx = m.x[t[2]] - m.x[t[0]], vy = m.y[t[2]] - m.y[t[0]], vz = m.z[t[2]] - m.z[t[0]];
        const double wx = m.x[t[3]] - m.x[t[0]], wy = m.y[t[3]] - m.y[t[0]], wz = m.z[t[3]] - m.z[t[0]];
        v += (ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx)) / 6;
    }
    return v;
}

void checkOnera(const RawGrid& g) {
    EXPECT_EQ(g.pointCount(), 112067u);
    EXPECT_EQ(g.cellCount(), 604674u);
    for (auto t : g.types) ASSERT_EQ(t, kVtkTetra);
    // README ranges (4 digits).
    const auto near = [](double a, double b) { return std::abs(a - b) < 6e-5; };
    const struct {
        const char* name;
        double lo, hi;
        bool magnitude;
    } ranges[] = {{"p", -0.5386, 0.4859, false},   {"Umag", 0.1682, 1.4412, false}, {"Cp", -1.0772, 0.9717, false},
                  {"Phi", -6.7382, 5.2417, false}, {"U", 0.1682, 1.4412, true}};
    for (const auto& r : ranges) {
        const auto [lo, hi] = rangeOf(arrayNamed(g, r.name), r.magnitude);
        EXPECT_TRUE(near(lo, r.lo) && near(hi, r.hi)) << r.name << ": " << lo << " .. " << hi;
    }
    EXPECT_EQ(arrayNamed(g, "U").components, 3);
    const TetMesh m = buildTetMesh(g, {"p", -1});
    EXPECT_EQ(m.tetCount(), 604674u);
    EXPECT_EQ(m.report.degenerateDropped, 0u);  // cells down to 2.6e-10, volume ratio 5.6e8: none dropped
    EXPECT_EQ(m.report.invertedFixed, 0u);
    EXPECT_EQ(m.report.skippedCells, 0u);
    EXPECT_NEAR(totalVolume(m), 459.936, 5e-4);
    EXPECT_DOUBLE_EQ(m.bounds.lo[0], -5);
    EXPECT_DOUBLE_EQ(m.bounds.hi[0], 6.5);
    EXPECT_NEAR(m.bounds.lo[1], 0, 1e-10);
    EXPECT_DOUBLE_EQ(m.bounds.hi[1], 4);
    EXPECT_DOUBLE_EQ(m.bounds.lo[2], -5);
    EXPECT_DOUBLE_EQ(m.bounds.hi[2], 5);
    EXPECT_NEAR(m.scalarMin, -0.5386, 6e-5);
    EXPECT_NEAR(m.scalarMax, 0.4859, 6e-5);
}

TEST(IoOnera, VtuAndVtkHoldTheSameGrid) {
    const auto vtu = oneraDir() / "onera-m6.vtu";
    const auto vtk = oneraDir() / "onera-m6.vtk";
    if (!std::filesystem::exists(vtu) || !std::filesystem::exists(vtk)) GTEST_SKIP() << "no " << oneraDir();
    const auto t0 = std::chrono::steady_clock::now();
    const RawGrid a = readGrid(vtu.string());
    const auto t1 = std::chrono::steady_clock::now();
    const RawGrid b = readGrid(vtk.string());
    const auto t2 = std::chrono::steady_clock::now();
    std::printf("read onera-m6.vtu in %.3f s, onera-m6.vtk in %.3f s\n", std::chrono::duration<double>(t1 - t0).count(),
                std::chrono::duration<double>(t2 - t1).count());
    checkOnera(a);
    checkOnera(b);
    EXPECT_EQ(a.points, b.points);
    EXPECT_EQ(a.connectivity, b.connectivity);
    EXPECT_EQ(a.offsets, b.offsets);
    EXPECT_EQ(a.types, b.types);
    for (const char* name : {"p", "U", "Umag", "Cp", "Phi"}) {
        EXPECT_EQ(arrayNamed(a, name).values, arrayNamed(b, name).values) << name;
    }
    EXPECT_EQ(a.activePointScalars, "p");
    EXPECT_EQ(b.activePointScalars, "p");
}

TEST(IoOnera, SmallBundledCopy) {
    const auto f = bundledDataDir() / "onera-m6-small.vtu";
    if (!std::filesystem::exists(f)) GTEST_SKIP() << "no " << f;
    const RawGrid g = readGrid(f.string());
    EXPECT_EQ(g.pointCount(), 14671u);
    EXPECT_EQ(g.cellCount(), 68965u);
    const TetMesh m = buildTetMesh(g, {"U", -1});
    EXPECT_EQ(m.tetCount(), 68965u);
    EXPECT_EQ(m.report.degenerateDropped + m.report.invertedFixed, 0u);
    EXPECT_NEAR(m.scalarMin, 0.2597, 6e-5);
    EXPECT_NEAR(m.scalarMax, 1.2530, 6e-5);
    EXPECT_NEAR(totalVolume(m), 459.937, 5e-4);
}

} // namespace
} // namespace ugvr::test
