// The scene keys "legend" and "title": what they set, and errors that name the key.
#include <gtest/gtest.h>

#include "ugvr/error.h"
#include "ugvr/scene.h"

namespace ugvr {
namespace {

std::string sceneWith(const std::string& extra) {
    return R"({"field": "s", "camera": {"position": [0, 0, 5], "focal_point": [0, 0, 0]},
               "transfer_function": {"points": [[0, 1, 0, 0, 0.5], [1, 0, 0, 1, 0.5]]})" +
           (extra.empty() ? "" : ", " + extra) + "}";
}

// The message of the InputError parsing `extra` gives, or "" when it parses.
std::string errorOf(const std::string& extra) {
    try {
        parseScene(sceneWith(extra), "s.json");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(AnnotationKeys, DefaultsAreNoLegendAndNoTitle) {
    const Scene s = parseScene(sceneWith(""), "s.json");
    EXPECT_FALSE(s.annotations.legend.enabled);
    EXPECT_TRUE(s.annotations.title.empty());
    EXPECT_FALSE(s.annotations.any());
}

TEST(AnnotationKeys, LegendAsABooleanOrAnObject) {
    EXPECT_TRUE(parseScene(sceneWith(R"("legend": true)"), "s.json").annotations.legend.enabled);
    EXPECT_FALSE(parseScene(sceneWith(R"("legend": false)"), "s.json").annotations.legend.enabled);
    const Scene s = parseScene(
        sceneWith(R"("legend": {"position": "bottom", "title": "Cp [-]", "format": "%.2f", "ticks": 7}, "title": "ONERA M6, Mach 0.84")"),
        "s.json");
    const LegendSpec& l = s.annotations.legend;
    EXPECT_TRUE(l.enabled);
    EXPECT_EQ(l.position, LegendSpec::Position::Bottom);
    EXPECT_EQ(l.title, "Cp [-]");
    EXPECT_EQ(l.format, "%.2f");
    EXPECT_EQ(l.ticks, 7);
    EXPECT_EQ(s.annotations.title, "ONERA M6, Mach 0.84");
    EXPECT_FALSE(s.annotations.axes);
    EXPECT_TRUE(parseScene(sceneWith(R"("axes": true)"), "s.json").annotations.axes);
    EXPECT_FALSE(parseScene(sceneWith(R"("legend": {"enabled": false, "position": "left"})"), "s.json").annotations.legend.enabled);
    const Scene w = parseScene(sceneWith(R"("legend": {"colour": "red"})"), "s.json");
    ASSERT_EQ(w.warnings.size(), 1u);
    EXPECT_NE(w.warnings[0].find("unknown key legend.colour"), std::string::npos);
}

TEST(AnnotationKeys, BadValuesNameTheirKey) {
    EXPECT_NE(errorOf(R"("legend": 1)").find("s.json: key legend: expected true, false or an object"), std::string::npos);
    EXPECT_NE(errorOf(R"("legend": {"position": "middle"})").find("key legend.position:"), std::string::npos);
    EXPECT_NE(errorOf(R"("legend": {"position": 3})").find("key legend.position:"), std::string::npos);
    EXPECT_NE(errorOf(R"("legend": {"title": 3})").find("key legend.title: expected a string"), std::string::npos);
    EXPECT_NE(errorOf(R"("legend": {"ticks": 1})").find("key legend.ticks: must lie in 2..20"), std::string::npos);
    EXPECT_NE(errorOf(R"("legend": {"ticks": 2.5})").find("key legend.ticks: expected an integer"), std::string::npos);
    EXPECT_NE(errorOf(R"("legend": {"enabled": "yes"})").find("key legend.enabled:"), std::string::npos);
    EXPECT_NE(errorOf(R"("title": ["a"])").find("key title: expected a string"), std::string::npos);
    EXPECT_NE(errorOf(R"("axes": "yes")").find("key axes: expected true or false"), std::string::npos);
}

TEST(AnnotationKeys, TheLabelFormatMustConvertExactlyOneNumber) {
    for (const char* good : {"%.3g", "%g", "%+.2e", "%8.1f", "%.0f %%", "p = %.4G Pa", "%#.3a"})
        EXPECT_EQ(checkLabelFormat(good), "") << good;
    for (const char* bad : {"%d", "%s", "%n", "no conversion", "%.3g %.3g", "%", "%.3", "%*g", "%lf", "%1234567890g"})
        EXPECT_NE(checkLabelFormat(bad), "") << bad;
    const std::string e = errorOf(R"("legend": {"format": "%s"})");
    EXPECT_NE(e.find("key legend.format:"), std::string::npos) << e;
    EXPECT_NE(e.find("'%s'"), std::string::npos) << e;
    EXPECT_NE(errorOf(R"("legend": {"format": 3})").find("key legend.format: expected a printf format"), std::string::npos);
}

TEST(AnnotationKeys, PositionNames) {
    LegendSpec::Position p{};
    for (const char* name : {"auto", "right", "left", "top", "bottom"}) EXPECT_TRUE(parseLegendPosition(name, p)) << name;
    EXPECT_TRUE(parseLegendPosition("left", p));
    EXPECT_EQ(p, LegendSpec::Position::Left);
    EXPECT_FALSE(parseLegendPosition("Right", p));
    EXPECT_FALSE(parseLegendPosition("", p));
}

} // namespace
} // namespace ugvr
