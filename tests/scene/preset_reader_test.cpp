// ParaView preset files that are wrong: each gives an InputError naming the file, the preset and the key, and
// never a crash. And files ParaView writes in every variant: one object instead of a list, comments, presets
// ParaView skips (categorical), FILE.json:NAME lookups.
#include <gtest/gtest.h>

#include <fstream>

#include "test_support.h"
#include "ugvr/colormap.h"
#include "ugvr/error.h"

namespace ugvr {
namespace {

// The message of the InputError that reading `text` gives ("" when it reads).
std::string errorOf(const std::string& text) {
    try {
        readParaViewPresets(text, "maps.json");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

struct BadPreset {
    const char* text;
    const char* expected;  // part of the message
};

TEST(PresetReader, BadFilesNameFilePresetAndKey) {
    const BadPreset cases[] = {
        {"", "maps.json: byte"},
        {"[{\"Name\": \"a\", \"RGBPoints\": [0, 1, 1, 1]", "maps.json: byte"},
        {"[{\"Name\": \"a\", \"RGBPoints\": [0, 1, 1, 1],}]", "maps.json: byte"},
        {"42", "maps.json: expected a ParaView preset file"},
        {"[]", "maps.json: holds no colour map"},
        {"[3]", "maps.json: preset #0: expected an object"},
        {"[{\"Name\": \"a\"}]", "preset #0: key RGBPoints: missing"},
        {"[{\"Name\": \"a\", \"IndexedColors\": [1, 0, 0]}]", "holds no colour map with RGBPoints"},
        {"[{\"Name\": \"a\", \"RGBPoints\": 5}]", "preset \"a\": key RGBPoints: expected a flat array"},
        {"[{\"Name\": \"a\", \"RGBPoints\": []}]", "preset \"a\": key RGBPoints: must hold at least one node"},
        {"[{\"Name\": \"a\", \"RGBPoints\": [0, 1, 1]}]", "key RGBPoints: holds 3 numbers, not a multiple of 4"},
        {"[{\"Name\": \"a\", \"RGBPoints\": [0, 1, \"x\", 1]}]", "key RGBPoints[2]: expected a number"},
        {"[{\"Name\": \"a\", \"RGBPoints\": [0, 1, 1, 1, 1, 1.5, 0, 0]}]", "key RGBPoints[5]: colour components must lie in [0, 1]"},
        {"[{\"Name\": \"a\", \"RGBPoints\": [0, -0.1, 0, 0]}]", "key RGBPoints[1]: colour components"},
        {"[{\"Name\": \"a\", \"RGBPoints\": [1e999, 0, 0, 0]}]", "maps.json"},
        {"[{\"Name\": \"a\", \"RGBPoints\": [null, 0, 0, 0]}]", "key RGBPoints[0]: expected a number"},
        {"[{\"Name\": 7, \"RGBPoints\": [0, 0, 0, 0]}]", "preset #0: key Name: expected a string"},
        {"[{\"Name\": \"a\", \"ColorSpace\": \"Lab/CIEDE2000\", \"RGBPoints\": [0, 0, 0, 0]}]",
         "key ColorSpace: \"Lab/CIEDE2000\" is not supported: expected RGB, HSV, Lab, Diverging or Step"},
        {"[{\"Name\": \"a\", \"ColorSpace\": 2, \"RGBPoints\": [0, 0, 0, 0]}]", "key ColorSpace: expected a string"},
        {"[{\"Name\": \"a\", \"HSVWrap\": \"yes\", \"RGBPoints\": [0, 0, 0, 0]}]", "key HSVWrap: expected a boolean"},
        {"[{\"Name\": \"a\", \"NanColor\": [1, 0], \"RGBPoints\": [0, 0, 0, 0]}]", "key NanColor: expected [r, g, b]"},
        {"[{\"Name\": \"a\", \"NanColor\": [1, 0, 2], \"RGBPoints\": [0, 0, 0, 0]}]", "key NanColor[2]: colour components"},
        {"[{\"Name\": \"a\", \"RGBPoints\": [0, 0, 0, 0], \"Points\": [0, 0.5, 0.5]}]", "key Points: holds 3 numbers"},
        {"[{\"Name\": \"a\", \"RGBPoints\": [0, 0, 0, 0], \"Points\": [0, 1.5, 0.5, 0]}]", "key Points[1]: opacity must lie in [0, 1]"},
        {"[{\"Name\": \"a\", \"RGBPoints\": [0, 0, 0, 0], \"Points\": [0, 1, 2, 0]}]", "key Points[2]: midpoint must lie in [0, 1]"},
        {"[{\"Name\": \"a\", \"RGBPoints\": [0, 0, 0, 0], \"Points\": [0, 1, 0.5, -1]}]", "key Points[3]: sharpness must lie in [0, 1]"},
        {"[{\"Name\": \"ok\", \"RGBPoints\": [0, 0, 0, 0]}, {\"Name\": \"b\", \"RGBPoints\": {}}]", "preset \"b\": key RGBPoints"},
    };
    for (const auto& c : cases) {
        const std::string what = errorOf(c.text);
        EXPECT_NE(what.find(c.expected), std::string::npos) << "input: " << c.text << "\nmessage: " << what;
    }
}

TEST(PresetReader, DeepNestingAndHugeArraysAreErrorsNotCrashes) {
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    EXPECT_NE(errorOf(deep).find("nested more than 64 deep"), std::string::npos) << errorOf(deep);
    // Brackets inside strings and comments do not count.
    const std::string quoted = "// [[[[\n[{\"Name\": \"" + std::string(200, '[') + "\", \"RGBPoints\": [0, 0, 0, 0, 1, 1, 1, 1]}]";
    EXPECT_EQ(readParaViewPresets(quoted, "q.json").size(), 1u);
    std::string big = "[{\"Name\": \"a\", \"RGBPoints\": [";
    for (int i = 0; i < 70000; ++i) big += "0,0,0,0,";
    big += "0,0,0,0]}]";
    EXPECT_NE(errorOf(big).find("more than"), std::string::npos);
}

TEST(PresetReader, AcceptsWhatParaViewWrites) {
    // One object, comments, keys ugvr does not use, a categorical preset beside, one node (a constant map).
    const auto maps = readParaViewPresets(
        "// exported\n[{\"Name\": \"cat\", \"IndexedColors\": [1, 0, 0]},\n"
        " {\"Name\": \"one\", \"Creator\": \"me\", \"DefaultMap\": true, \"RGBPoints\": [3, 0.2, 0.4, 0.6], \"NanColor\": [1, 1, 0]}]",
        "maps.json");
    ASSERT_EQ(maps.size(), 1u);
    EXPECT_EQ(maps[0].name, "one");
    ASSERT_TRUE(maps[0].nanColor.has_value());
    EXPECT_EQ(*maps[0].nanColor, (std::array<double, 3>{1, 1, 0}));
    const auto pts = rescaleColors(maps[0], 10, 20);  // one node: spread over the range, as ParaView does
    ASSERT_EQ(pts.size(), 2u);
    EXPECT_EQ(pts[0].s, 10);
    EXPECT_EQ(pts[1].s, 20);
    EXPECT_EQ(pts[1].rgb, (std::array<double, 3>{0.2, 0.4, 0.6}));

    const auto single = readParaViewPresets("{\"Name\": \"x\", \"ColorSpace\": \"RGB\", \"RGBPoints\": [0, 0, 0, 0, 1, 1, 1, 1]}", "m.json");
    ASSERT_EQ(single.size(), 1u);
    EXPECT_EQ(single[0].color.size(), 2u);  // RGB: the nodes are the map
}

TEST(PresetReader, LinearOpacityIsExactAndMidpointsAddOneNode) {
    const auto maps = readParaViewPresets(
        "[{\"Name\": \"a\", \"ColorSpace\": \"RGB\", \"RGBPoints\": [0, 0, 0, 0, 1, 1, 1, 1],"
        "  \"Points\": [0, 0, 0.5, 0, 0.5, 1, 0.25, 0, 1, 0.2, 0.5, 0]}]",
        "m.json");
    const auto& op = maps.at(0).opacity;
    // [0, 0.5]: linear, its two nodes; [0.5, 1] with midpoint 0.25: half way (0.6) at 0.5 + 0.25 * 0.5.
    ASSERT_EQ(op.size(), 4u);
    EXPECT_EQ(op[1].s, 0.5);
    EXPECT_EQ(op[1].a, 1);
    EXPECT_DOUBLE_EQ(op[2].s, 0.625);
    EXPECT_DOUBLE_EQ(op[2].a, 0.6);
    EXPECT_EQ(op[3].s, 1);
    EXPECT_DOUBLE_EQ(op[3].a, 0.2);
}

TEST(PresetReader, FilesByPathAndName) {
    test::TempDir dir;
    {
        std::ofstream(dir / "mine.json") << "[{\"Name\": \"First\", \"ColorSpace\": \"RGB\", \"RGBPoints\": [0, 0, 0, 0, 1, 1, 0, 0]},"
                                            " {\"Name\": \"Second One\", \"ColorSpace\": \"RGB\", \"RGBPoints\": [0, 0, 0, 1, 1, 0, 1, 0]}]";
    }
    EXPECT_EQ(findColormap("mine.json", dir.path().string()).name, "First");
    EXPECT_EQ(findColormap("mine.json:second one", dir.path().string()).name, "Second One");
    EXPECT_EQ(findColormap((dir / "mine.json").string() + ":Second One").name, "Second One");
    const Colormap r = findColormap("mine.json:First_r", dir.path().string());
    EXPECT_EQ(r.color.front().rgb, (std::array<double, 3>{1, 0, 0}));
    try {
        findColormap("mine.json:Third", dir.path().string());
        FAIL();
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("mine.json: no preset named \"Third\""), std::string::npos) << what;
        EXPECT_NE(what.find("\"Second One\""), std::string::npos) << what;
    }
    try {
        findColormap("missing.json", dir.path().string());
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("missing.json: cannot open the preset file"), std::string::npos) << e.what();
    }
    EXPECT_THROW(loadParaViewPresets(dir.path().string()), InputError);  // a folder
    try {
        loadParaViewPresets("/dev/zero");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("/dev/zero: is not a regular file"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace ugvr
