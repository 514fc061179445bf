// The scene's "colormap" key and resolveColormap: the map moved onto the given range or the field's, the
// map's opacity when the scene gives none, and the combinations that are errors.
#include <gtest/gtest.h>

#include <fstream>

#include "test_support.h"
#include "ugvr/colormap.h"
#include "ugvr/error.h"
#include "ugvr/transfer_function.h"

namespace ugvr {
namespace {

const std::string kCamera = R"("camera": {"position": [0, 0, 5], "focal_point": [0, 0, 0]})";

Scene sceneWith(const std::string& keys, const std::string& name = "scene.json") {
    return parseScene("{" + kCamera + ", " + keys + "}", name);
}

std::string errorOf(const std::string& keys) {
    try {
        sceneWith(keys);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

std::array<double, 3> colorAt(const TransferFunctionSpec& spec, double s) {
    const TransferFunction tf(spec);
    std::array<double, 3> rgb;
    double tau;
    tf.evaluate(tf.pieceOf(s), s, rgb, tau);
    return rgb;
}

TEST(SceneColormap, NameOverTheFieldRange) {
    Scene scene = sceneWith(R"("colormap": "viridis", "transfer_function": {"opacity_points": [[0, 0.5]]})");
    ASSERT_TRUE(scene.colormap.has_value());
    EXPECT_TRUE(scene.transferFunction.color.empty());
    resolveColormap(scene, -4, 12);
    const Colormap viridis = findColormap("viridis");
    EXPECT_EQ(scene.transferFunction.color.front().s, -4);
    EXPECT_EQ(scene.transferFunction.color.back().s, 12);
    EXPECT_EQ(colorAt(scene.transferFunction, -4), viridis.color.front().rgb);
    EXPECT_EQ(colorAt(scene.transferFunction, 12), viridis.color.back().rgb);
    EXPECT_EQ(scene.transferFunction.opacity.size(), 1u);  // the scene's own
    // Applied again over a new range (a new field): the colours move with it.
    resolveColormap(scene, 0, 1);
    EXPECT_EQ(scene.transferFunction.color.back().s, 1);
}

TEST(SceneColormap, ObjectWithPresetFileNameAndRange) {
    test::TempDir dir;
    std::ofstream(dir / "maps.json") << R"([{"Name": "A", "ColorSpace": "RGB", "RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1]},
        {"Name": "B", "ColorSpace": "RGB", "RGBPoints": [10, 1, 0, 0, 20, 0, 0, 1], "Points": [10, 0, 0.5, 0, 20, 0.8, 0.5, 0]}])";
    const std::string scenePath = (dir / "scene.json").string();
    std::ofstream(scenePath) << "{" << kCamera << R"(, "colormap": {"preset": "maps.json", "name": "B", "range": [2, 4]}})";
    Scene scene = loadScene(scenePath);
    resolveColormap(scene, -100, 100);  // the scene's range wins over the field's
    const auto& tf = scene.transferFunction;
    ASSERT_EQ(tf.color.size(), 2u);
    EXPECT_EQ(tf.color[0].s, 2);
    EXPECT_EQ(tf.color[1].s, 4);
    EXPECT_EQ(tf.color[0].rgb, (std::array<double, 3>{1, 0, 0}));
    ASSERT_EQ(tf.opacity.size(), 2u);  // no opacity in the scene: the preset's, rescaled the same way
    EXPECT_EQ(tf.opacity[0].s, 2);
    EXPECT_EQ(tf.opacity[1].s, 4);
    EXPECT_DOUBLE_EQ(tf.opacity[1].a, 0.8);
    EXPECT_DOUBLE_EQ(colorAt(tf, 3)[0], 0.5);
    // The same as a string, and the first preset when no name is given.
    std::ofstream(scenePath) << "{" << kCamera << R"(, "colormap": "maps.json", "transfer_function": {"opacity_points": [[0, 1]]}})";
    Scene first = loadScene(scenePath);
    resolveColormap(first, 0, 1);
    EXPECT_EQ(first.transferFunction.color.back().rgb, (std::array<double, 3>{1, 1, 1}));
}

TEST(SceneColormap, UnappliedColormapIsAnErrorNotACrash) {
    const Scene scene = sceneWith(R"("colormap": "jet", "transfer_function": {"opacity_points": [[0, 1]]})");
    EXPECT_THROW(TransferFunction{scene.transferFunction}, InputError);
}

TEST(SceneColormap, ConstantFieldTakesTheLowestColour) {
    Scene scene = sceneWith(R"("colormap": "jet", "transfer_function": {"opacity_points": [[0, 1]]})");
    resolveColormap(scene, 7, 7);
    EXPECT_EQ(colorAt(scene.transferFunction, 7), findColormap("jet").color.front().rgb);
}

TEST(SceneColormap, ErrorsNameTheKeys) {
    EXPECT_NE(errorOf(R"("colormap": "viridis", "transfer_function": {"color_points": [[0, 1, 1, 1]], "opacity_points": [[0, 1]]})")
                  .find("scene.json: key transfer_function.color_points: give either colormap or"),
              std::string::npos);
    EXPECT_NE(errorOf(R"("colormap": "viridis", "transfer_function": {"points": [[0, 1, 1, 1, 1]]})")
                  .find("key transfer_function.points: give either colormap"),
              std::string::npos);
    EXPECT_NE(errorOf(R"("colormap": "viridis")").find("key transfer_function.opacity_points: missing (required: the colour map \"Viridis\" has no opacity"),
              std::string::npos);
    EXPECT_NE(errorOf(R"("colormap": "nope", "transfer_function": {"opacity_points": [[0, 1]]})").find("key colormap: unknown colour map \"nope\""),
              std::string::npos);
    EXPECT_NE(errorOf(R"("colormap": 3)").find("key colormap: expected a name"), std::string::npos);
    EXPECT_NE(errorOf(R"("colormap": "")").find("key colormap: expected a colour map name"), std::string::npos);
    EXPECT_NE(errorOf(R"("colormap": {"range": [0, 1]})").find("key colormap: give its name"), std::string::npos);
    EXPECT_NE(errorOf(R"("colormap": {"name": "jet", "range": [1, 1]})").find("key colormap.range: expected min < max"),
              std::string::npos);
    EXPECT_NE(errorOf(R"("colormap": {"name": "jet", "range": [0, "x"]})").find("key colormap.range[1]"), std::string::npos);
    EXPECT_NE(errorOf(R"("colormap": {"preset": "absent.json"}, "transfer_function": {"opacity_points": [[0, 1]]})")
                  .find("key colormap: absent.json: cannot open the preset file"),
              std::string::npos);
    // Without a colormap the colour points stay required.
    EXPECT_NE(errorOf(R"("transfer_function": {"opacity_points": [[0, 1]]})").find("key transfer_function.color_points: missing"),
              std::string::npos);
}

TEST(SceneColormap, WithoutTheKeyNothingChanges) {
    Scene scene = sceneWith(R"("transfer_function": {"color_points": [[0, 1, 0, 0]], "opacity_points": [[0, 1]]})");
    EXPECT_FALSE(scene.colormap.has_value());
    resolveColormap(scene, 0, 1);
    ASSERT_EQ(scene.transferFunction.color.size(), 1u);
    EXPECT_EQ(scene.transferFunction.color[0].rgb, (std::array<double, 3>{1, 0, 0}));
}

} // namespace
} // namespace ugvr
