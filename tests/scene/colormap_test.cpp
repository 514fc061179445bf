// Colour maps by name: the built-ins, their spellings, reversal and rescaling.
#include <gtest/gtest.h>

#include <algorithm>

#include "ugvr/colormap.h"
#include "ugvr/error.h"

namespace ugvr {
namespace {

TEST(BuiltinColormaps, HoldTheMapsTheCommandLineOffers) {
    const auto names = builtinColormapNames();
    for (const char* wanted : {"Viridis", "Inferno", "Plasma", "Turbo", "Jet", "Cool to Warm", "Rainbow Uniform", "Grayscale",
                               "Blue Orange (divergent)"})
        EXPECT_NE(std::find(names.begin(), names.end(), wanted), names.end()) << wanted;
    for (const auto& name : names) {
        const Colormap map = findColormap(name);
        EXPECT_EQ(map.name, name);
        ASSERT_GE(map.color.size(), 2u) << name;
        for (std::size_t i = 1; i < map.color.size(); ++i) EXPECT_LE(map.color[i - 1].s, map.color[i].s) << name;
        for (const auto& p : map.color)
            for (double c : p.rgb) EXPECT_TRUE(c >= 0 && c <= 1) << name;
        EXPECT_TRUE(map.opacity.empty()) << name;
    }
}

TEST(BuiltinColormaps, NamesIgnoreCaseSpacingAndTheMatplotlibSuffix) {
    const Colormap viridis = findColormap("Viridis");
    for (const char* spelling : {"viridis", "VIRIDIS", "Viridis (matplotlib)", "viridis (matplotlib)"}) {
        const Colormap m = findColormap(spelling);
        EXPECT_EQ(m.name, "Viridis") << spelling;
        ASSERT_EQ(m.color.size(), viridis.color.size());
    }
    EXPECT_EQ(findColormap("cool to warm").name, "Cool to Warm");
    EXPECT_EQ(findColormap("cool_to_warm").name, "Cool to Warm");
    EXPECT_EQ(findColormap("rainbow-uniform").name, "Rainbow Uniform");
    EXPECT_EQ(findColormap("gray").name, "Grayscale");
    EXPECT_EQ(findColormap("blue orange (divergent)").name, "Blue Orange (divergent)");
}

TEST(BuiltinColormaps, UnknownNameListsTheBuiltins) {
    try {
        findColormap("virdis");
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("virdis"), std::string::npos) << what;
        EXPECT_NE(what.find("\"Viridis\""), std::string::npos) << what;
        EXPECT_NE(what.find("\"Cool to Warm\""), std::string::npos) << what;
    }
    EXPECT_THROW(findColormap(""), InputError);
}

TEST(BuiltinColormaps, ReversedSuffixMirrorsTheMap) {
    const Colormap m = findColormap("inferno");
    const Colormap r = findColormap("inferno_r");
    ASSERT_EQ(m.color.size(), r.color.size());
    const double s0 = m.color.front().s, s1 = m.color.back().s;
    for (std::size_t i = 0; i < m.color.size(); ++i) {
        const auto& a = m.color[i];
        const auto& b = r.color[m.color.size() - 1 - i];
        EXPECT_DOUBLE_EQ(b.s, s0 + s1 - a.s);
        EXPECT_EQ(a.rgb, b.rgb);
    }
}

TEST(BuiltinColormaps, RescaleMovesTheEndsOntoTheRangeAndKeepsProportions) {
    const Colormap m = findColormap("Jet");
    const double s0 = m.color.front().s, s1 = m.color.back().s;
    const auto pts = rescaleColors(m, -3, 5);
    ASSERT_EQ(pts.size(), m.color.size());
    EXPECT_EQ(pts.front().s, -3);
    EXPECT_EQ(pts.back().s, 5);
    for (std::size_t i = 0; i < pts.size(); ++i) {
        EXPECT_NEAR(pts[i].s, -3 + 8 * (m.color[i].s - s0) / (s1 - s0), 1e-12);
        EXPECT_EQ(pts[i].rgb, m.color[i].rgb);
    }
}

} // namespace
} // namespace ugvr
