#pragma once
// Helpers for the mesh-input tests: the committed fixtures of tests/fixtures/mesh-io (written by VTK's own
// writers, see make_fixtures.py), their expected content, and grid comparison.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "test_support.h"
#include "ugvr/grid.h"

namespace ugvr::test {

inline std::filesystem::path meshFixturesDir() { return testsSourceDir() / "fixtures" / "mesh-io"; }

inline std::vector<std::uint8_t> readBytes(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

inline std::string readText(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

inline std::span<const std::uint8_t> asBytes(const std::string& s) {
    return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

inline const nlohmann::json& expectedJson(const std::filesystem::path& dir = meshFixturesDir()) {
    static std::map<std::string, nlohmann::json> cache;
    auto it = cache.find(dir.string());
    if (it == cache.end()) {
        std::ifstream f(dir / "expected.json");
        nlohmann::json j = f ? nlohmann::json::parse(f) : nlohmann::json::object();
        it = cache.emplace(dir.string(), std::move(j)).first;
    }
    return it->second;
}

inline RawGrid gridFromJson(const nlohmann::json& m) {
    RawGrid g;
    g.points = m.at("points").get<std::vector<double>>();
    g.connectivity = m.at("connectivity").get<std::vector<VertexIndex>>();
    g.offsets = m.at("offsets").get<std::vector<std::int64_t>>();
    for (int t : m.at("types")) g.types.push_back(static_cast<std::uint8_t>(t));
    for (const auto& a : m.at("pointData")) {
        g.pointData.push_back({a.at("name"), a.at("components"), a.at("values").get<std::vector<double>>()});
    }
    for (const auto& a : m.at("cellData")) {
        g.cellData.push_back({a.at("name"), a.at("components"), a.at("values").get<std::vector<double>>()});
    }
    g.activePointScalars = m.value("activePointScalars", "");
    g.activeCellScalars = m.value("activeCellScalars", "");
    return g;
}

// The pieces of a file joined, as the reader joins them.
inline RawGrid concatGrids(const std::vector<RawGrid>& parts) {
    RawGrid g = parts.at(0);
    for (std::size_t p = 1; p < parts.size(); ++p) {
        const RawGrid& q = parts[p];
        const auto base = static_cast<std::int64_t>(g.pointCount());
        const std::int64_t connBase = g.offsets.back();
        g.points.insert(g.points.end(), q.points.begin(), q.points.end());
        for (auto v : q.connectivity) g.connectivity.push_back(v + base);
        for (std::size_t i = 1; i < q.offsets.size(); ++i) g.offsets.push_back(q.offsets[i] + connBase);
        g.types.insert(g.types.end(), q.types.begin(), q.types.end());
        for (std::size_t i = 0; i < g.pointData.size(); ++i) {
            g.pointData[i].values.insert(g.pointData[i].values.end(), q.pointData[i].values.begin(), q.pointData[i].values.end());
        }
        for (std::size_t i = 0; i < g.cellData.size(); ++i) {
            g.cellData[i].values.insert(g.cellData[i].values.end(), q.cellData[i].values.begin(), q.cellData[i].values.end());
        }
    }
    return g;
}

inline bool closeEnough(double a, double b, bool exact) {
    if (exact) return a == b || (std::isnan(a) && std::isnan(b));
    return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(b));
}

inline void expectValues(const std::vector<double>& actual, const std::vector<double>& expected, bool exact,
                         const std::string& what) {
    ASSERT_EQ(actual.size(), expected.size()) << what;
    std::size_t bad = 0;
    for (std::size_t i = 0; i < actual.size(); ++i) {
        if (!closeEnough(actual[i], expected[i], exact)) {
            if (++bad <= 5) ADD_FAILURE() << what << "[" << i << "] = " << actual[i] << ", expected " << expected[i];
        }
    }
    EXPECT_EQ(bad, 0u) << what;
}

inline void expectArrays(const std::vector<DataArray>& actual, const std::vector<DataArray>& expected, bool exact,
                         const std::string& kind) {
    ASSERT_EQ(actual.size(), expected.size()) << kind << " array count";
    for (const auto& e : expected) {
        const DataArray* a = nullptr;
        for (const auto& x : actual) {
            if (x.name == e.name) a = &x;
        }
        ASSERT_NE(a, nullptr) << kind << " array '" << e.name << "' missing";
        EXPECT_EQ(a->components, e.components) << kind << " array '" << e.name << "'";
        expectValues(a->values, e.values, exact, kind + " '" + e.name + "'");
    }
}

// `exact`: binary data must give back every bit; ASCII is compared to 1e-6 relative (legacy writes floats with 6
// significant digits).
inline void expectGridEquals(const RawGrid& actual, const RawGrid& expected, bool exact) {
    expectValues(actual.points, expected.points, exact, "points");
    EXPECT_EQ(actual.connectivity, expected.connectivity);
    EXPECT_EQ(actual.offsets, expected.offsets);
    EXPECT_EQ(actual.types, expected.types);
    expectArrays(actual.pointData, expected.pointData, exact, "point data");
    expectArrays(actual.cellData, expected.cellData, exact, "cell data");
    EXPECT_EQ(actual.activePointScalars, expected.activePointScalars);
    EXPECT_EQ(actual.activeCellScalars, expected.activeCellScalars);
}

// Runs /usr/bin/python3 make_fixtures.py into `dir`; false when python3-vtk9 is not available.
inline bool regenerateFixtures(const std::filesystem::path& dir) {
    const std::string probe = std::string(UGVR_PYTHON) + " -c 'import vtk' >/dev/null 2>&1";
    if (std::system(probe.c_str()) != 0) return false;
    const std::string cmd = std::string(UGVR_PYTHON) + " '" + (meshFixturesDir() / "make_fixtures.py").string() + "' '" +
                            dir.string() + "' >/dev/null 2>&1";
    return std::system(cmd.c_str()) == 0;
}

} // namespace ugvr::test
