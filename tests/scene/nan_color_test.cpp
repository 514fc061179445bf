// "nan_color" and --nan-color: parsing, the colour map's NanColor ("preset"), the NaN substitute above the
// field and the transfer function, the NaN piece of the rendered transfer function, and the replacement of NaN
// values (cell data in place; point data by vertex copies that keep the vertex order).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ugvr/colormap.h"
#include "ugvr/error.h"
#include "ugvr/nan_color.h"
#include "ugvr/transfer_function.h"

namespace ugvr {
namespace {

const std::string kCamera = R"("camera": {"position": [0, 0, 5], "focal_point": [0, 0, 0]})";
const std::string kTf = R"("transfer_function": {"color_points": [[0, 0, 0, 1], [1, 1, 1, 1]], "opacity_points": [[0, 0.1], [1, 0.5]]})";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Scene sceneWith(const std::string& keys) { return parseScene("{" + kCamera + ", " + keys + "}", "scene.json"); }

template <class F>
std::string errorOf(F&& f) {
    try {
        f();
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

TEST(NanColor, SceneKeyAndOption) {
    Scene s = sceneWith(kTf + R"(, "nan_color": [1, 0.5, 0])");
    ASSERT_TRUE(s.nanColor.has_value());
    EXPECT_EQ(s.nanColor->rgb, (std::array<double, 3>{1, 0.5, 0}));
    EXPECT_EQ(s.nanColor->opacity, 1);
    EXPECT_EQ(sceneWith(kTf + R"(, "nan_color": [0, 0, 1, 3])").nanColor->opacity, 3);
    EXPECT_TRUE(sceneWith(kTf + R"(, "nan_color": "preset")").nanColor->fromColormap);
    EXPECT_FALSE(sceneWith(kTf).nanColor.has_value());
    EXPECT_NE(errorOf([&] { sceneWith(kTf + R"(, "nan_color": [1, 2, 0])"); }).find("key nan_color: colour components"),
              std::string::npos);
    EXPECT_NE(errorOf([&] { sceneWith(kTf + R"(, "nan_color": [1, 0, 0, -1])"); }).find("key nan_color[3]"), std::string::npos);
    EXPECT_NE(errorOf([&] { sceneWith(kTf + R"(, "nan_color": "red")"); }).find("key nan_color: expected"), std::string::npos);

    const NanColorSpec o = parseNanColor("0.25,0.5,1,0.75", "--nan-color");
    EXPECT_EQ(o.rgb, (std::array<double, 3>{0.25, 0.5, 1}));
    EXPECT_EQ(o.opacity, 0.75);
    EXPECT_TRUE(parseNanColor("preset", "--nan-color").fromColormap);
    for (const char* bad : {"1,0", "1,0,0,0,0", "1,x,0", "1,0,0,-2", "1,0,2", "", "1,,0", "1,0,nan"})
        EXPECT_THROW(parseNanColor(bad, "--nan-color"), UsageError) << bad;
}

TEST(NanColor, PresetTakesTheColormapsNanColor) {
    Scene s = sceneWith(R"("colormap": "Cool to Warm", "nan_color": "preset", "transfer_function": {"opacity_points": [[0, 0.5]]})");
    resolveColormap(s, 0, 1);
    ASSERT_TRUE(s.nanColor.has_value());
    EXPECT_FALSE(s.nanColor->fromColormap);
    EXPECT_EQ(s.nanColor->rgb, (std::array<double, 3>{1, 1, 0}));  // ParaView's NanColor of Cool to Warm
    Scene jet = sceneWith(R"("colormap": "Jet", "nan_color": "preset", "transfer_function": {"opacity_points": [[0, 0.5]]})");
    EXPECT_NE(errorOf([&] { resolveColormap(jet, 0, 1); }).find("\"Jet\" has no NanColor"), std::string::npos);
    // Without a colour map "preset" has nothing to take.
    Scene none = sceneWith(kTf + R"(, "nan_color": "preset")");
    TetMesh mesh;
    EXPECT_NE(errorOf([&] { applyNanColor(mesh, none); }).find("no colour map"), std::string::npos);
}

TEST(NanColor, SubstituteLiesAboveFieldAndTransferFunctionInAConstantPiece) {
    Scene s = sceneWith(kTf + R"(, "nan_color": [1, 0, 0, 2])");
    const double sub = nanSubstitute(s.transferFunction, -3, 0.5);  // the points reach 1, the data 0.5
    EXPECT_GT(sub, 1);
    s.nanSubstitute = sub;
    const TransferFunctionSpec spec = renderedTransferFunction(s);
    const TransferFunction tf(spec), plain(s.transferFunction);
    std::array<double, 3> rgb, want;
    double tau, wantTau;
    // Above the points (and the data), up to the jump, the last colour as without NaN cells.
    for (double v : {1.0, 1.5, 2.0}) {
        tf.evaluate(tf.pieceOf(v), v, rgb, tau);
        plain.evaluate(plain.pieceOf(v), v, want, wantTau);
        EXPECT_EQ(rgb, want) << v;
        EXPECT_EQ(tau, wantTau) << v;
    }
    // At the substitute, and at its float rounding either way: the NaN colour and opacity, constant.
    for (double v : {sub, double(std::nextafter(float(sub), 0.0f)), double(std::nextafter(float(sub), 1e30f))}) {
        tf.evaluate(tf.pieceOf(v), v, rgb, tau);
        EXPECT_EQ(rgb, (std::array<double, 3>{1, 0, 0})) << v;
        EXPECT_DOUBLE_EQ(tau, 2.0 / s.transferFunction.unitDistance) << v;
    }
    // A constant field at 0 and no spread in the points still gets a margin; huge values are refused.
    TransferFunctionSpec flat{{{0, {1, 1, 1}}}, {{0, 1}}, 1};
    EXPECT_GT(nanSubstitute(flat, 0, 0), 0.5);
    EXPECT_THROW(nanSubstitute(flat, 0, 1e300), InputError);
}

TetMesh twoTets(FieldAssociation association) {
    // Two tetrahedra sharing the face (1, 2, 3).
    TetMesh m;
    m.x = {0, 1, 0, 0, 1};
    m.y = {0, 0, 1, 0, 1};
    m.z = {0, 0, 0, 1, 1};
    m.tets = {{0, 1, 2, 3}, {4, 3, 2, 1}};
    m.association = association;
    return m;
}

TEST(NanColor, CellValuesReplacedInPlace) {
    TetMesh m = twoTets(FieldAssociation::Cell);
    m.scalars = {kNaN, 2};
    EXPECT_EQ(replaceNanValues(m, 9), 1u);
    EXPECT_EQ(m.scalars, (std::vector<double>{9, 2}));
    EXPECT_EQ(m.pointCount(), 5u);
}

TEST(NanColor, NanVertexMakesItsCellsHomogeneousOnCopies) {
    TetMesh m = twoTets(FieldAssociation::Point);
    m.scalars = {kNaN, 1, 2, 3, 4};  // vertex 0 is only in the first tetrahedron
    EXPECT_EQ(replaceNanValues(m, 9), 1u);
    // The second tetrahedron keeps its vertices and values; the first has copies of its own, in the same order.
    EXPECT_EQ(m.tets[1], (std::array<std::int32_t, 4>{4, 3, 2, 1}));
    EXPECT_EQ(m.tets[0], (std::array<std::int32_t, 4>{5, 6, 7, 8}));
    ASSERT_EQ(m.pointCount(), 9u);
    for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(m.x[5 + k], m.x[k]);
        EXPECT_EQ(m.y[5 + k], m.y[k]);
        EXPECT_EQ(m.z[5 + k], m.z[k]);
        EXPECT_EQ(m.scalars[5 + k], 9);
    }
    EXPECT_EQ(m.scalars[0], 9);  // used by no cell now, and no NaN is left anywhere
    EXPECT_EQ((std::vector<double>(m.scalars.begin() + 1, m.scalars.begin() + 5)), (std::vector<double>{1, 2, 3, 4}));

    TetMesh shared = twoTets(FieldAssociation::Point);
    shared.scalars = {0, 1, kNaN, 3, 4};  // vertex 2 is in both
    EXPECT_EQ(replaceNanValues(shared, 9), 2u);
    EXPECT_EQ(shared.pointCount(), 10u);
}

} // namespace
} // namespace ugvr
