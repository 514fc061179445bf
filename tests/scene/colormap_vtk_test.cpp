// ParaView presets sampled by ugvr against VTK's own evaluation (vtkColorTransferFunction and
// vtkPiecewiseFunction through python3-vtk9, vtk_colormap_reference.py): the colour and opacity the renderer
// takes from a preset agree with ParaView's within 1/255 at 1,000 values across (and a little beyond) each
// preset's nodes, in every colour space, for the test presets and for the built-in maps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "test_support.h"
#include "ugvr/colormap.h"
#include "ugvr/transfer_function.h"

namespace ugvr {
namespace {

struct Reference {
    std::map<int, std::vector<std::array<double, 4>>> color;    // preset -> (x, r, g, b)
    std::map<int, std::vector<std::array<double, 2>>> opacity;  // preset -> (x, a)
};

bool haveVtk() {
    return std::system((std::string(UGVR_PYTHON) + " -c 'import vtk' >/dev/null 2>&1").c_str()) == 0;
}

Reference vtkReference(const std::filesystem::path& presets, const test::TempDir& dir, int samples) {
    const auto out = dir / "reference.txt";
    const std::string cmd = std::string(UGVR_PYTHON) + " '" + (test::testsSourceDir() / "scene" / "vtk_colormap_reference.py").string() +
                            "' '" + presets.string() + "' '" + out.string() + "' " + std::to_string(samples);
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("vtk_colormap_reference.py failed");
    Reference ref;
    std::ifstream in(out);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream is(line);
        std::string kind;
        int index;
        is >> kind >> index;
        if (kind == "color") {
            std::array<double, 4> v;
            is >> v[0] >> v[1] >> v[2] >> v[3];
            ref.color[index].push_back(v);
        } else if (kind == "opacity") {
            std::array<double, 2> v;
            is >> v[0] >> v[1];
            ref.opacity[index].push_back(v);
        }
    }
    return ref;
}

// Largest difference between the renderer's transfer function built from `map` and VTK's values.
void expectMatchesVtk(const Colormap& map, const std::vector<std::array<double, 4>>& color,
                      const std::vector<std::array<double, 2>>& opacity) {
    TransferFunctionSpec spec;
    spec.color = map.color;
    spec.opacity = map.opacity.empty() ? std::vector<OpacityPoint>{{0, 1}} : map.opacity;
    const TransferFunction tf(spec);
    double worstColor = 0, worstAlpha = 0, worstAt = 0;
    for (const auto& r : color) {
        std::array<double, 3> rgb;
        double tau;
        tf.evaluate(tf.pieceOf(r[0]), r[0], rgb, tau);
        for (int c = 0; c < 3; ++c)
            if (std::abs(rgb[c] - r[1 + c]) > worstColor) {
                worstColor = std::abs(rgb[c] - r[1 + c]);
                worstAt = r[0];
            }
    }
    for (const auto& r : opacity) {
        std::array<double, 3> rgb;
        double tau;
        tf.evaluate(tf.pieceOf(r[0]), r[0], rgb, tau);
        worstAlpha = std::max(worstAlpha, std::abs(tau - r[1]));  // unit_distance 1: tau is the opacity
    }
    EXPECT_FALSE(color.empty()) << map.name;
    EXPECT_LE(worstColor, 1.0 / 255) << map.name << ": colour differs from VTK's by " << worstColor * 255
                                     << "/255 at " << worstAt << " (" << map.color.size() << " nodes)";
    EXPECT_LE(worstAlpha, 1.0 / 255) << map.name << ": opacity differs from VTK's by " << worstAlpha * 255 << "/255";
}

void checkPresetFile(const std::filesystem::path& presets) {
    if (!haveVtk()) GTEST_SKIP() << "python3-vtk9 not available";
    test::TempDir dir;
    const Reference ref = vtkReference(presets, dir, 1000);
    const auto maps = loadParaViewPresets(presets.string());
    ASSERT_EQ(maps.size(), ref.color.size());
    for (std::size_t i = 0; i < maps.size(); ++i) {
        const auto op = ref.opacity.find(static_cast<int>(i));
        EXPECT_EQ(op != ref.opacity.end(), !maps[i].opacity.empty()) << maps[i].name;
        expectMatchesVtk(maps[i], ref.color.at(static_cast<int>(i)),
                         op == ref.opacity.end() ? std::vector<std::array<double, 2>>{} : op->second);
    }
}

TEST(ColormapVsVtk, EveryColorSpaceAndOpacityShapeWithinOneStep) {
    checkPresetFile(test::testsSourceDir() / "scene" / "presets" / "color_spaces.json");
}

TEST(ColormapVsVtk, BuiltinMapsWithinOneStep) {
    checkPresetFile(test::testsSourceDir().parent_path() / "src" / "scene" / "presets" / "builtin_presets.json");
}

} // namespace
} // namespace ugvr
