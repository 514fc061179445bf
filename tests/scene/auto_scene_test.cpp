// The automatic scene (include/ugvr/auto_scene.h): the field it picks, the camera that frames the walls or the
// mesh, and the opacity ramp, judged by the images it gives on ONERA M6, the bundled mesh, a hexahedral mesh and a
// mesh with only cell data: neither empty nor an opaque block, within the bounds docs/scene-format.md states.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "test_meshes.h"
#include "test_support.h"
#include "ugvr/auto_scene.h"
#include "ugvr/camera_fit.h"
#include "ugvr/colormap.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"
#include "ugvr/partition.h"
#include "ugvr/renderer.h"
#include "ugvr/scene_checks.h"
#include "ugvr/scene_writer.h"
#include "ugvr/surface.h"
#include "ugvr/transfer_function.h"
#include "ugvr/view.h"

namespace ugvr {
namespace {

// docs/scene-format.md, "The automatic scene": what its image holds on meshes like these.
constexpr double kMinCovered = 0.2;       // pixels that are not background
constexpr double kMinMeanOpacity = 0.15;  // mean opacity of the covered pixels
constexpr double kMaxMeanOpacity = 0.75;
constexpr double kMaxOpaqueShare = 0.25;  // of the covered pixels, opacity >= 0.99

struct ImageFigures {
    double covered = 0, meanOpacity = 0, opaqueShare = 0;
};

ImageFigures figures(const Image& image) {
    ImageFigures f;
    std::size_t covered = 0, opaque = 0;
    double sum = 0;
    for (const Rgba& p : image.pixels) {
        if (p.a < 0.5f / 255) continue;
        ++covered;
        sum += p.a;
        opaque += p.a >= 0.99f;
    }
    f.covered = static_cast<double>(covered) / static_cast<double>(image.pixels.size());
    f.meanOpacity = covered ? sum / static_cast<double>(covered) : 0;
    f.opaqueShare = covered ? static_cast<double>(opaque) / static_cast<double>(covered) : 0;
    return f;
}

struct AutoRender {
    Scene scene;
    Image volume;             // the volume alone
    FrameStats withWalls;     // the scene as it is (walls drawn when there are any)
};

// The automatic scene of a mesh file, rendered small: once without surfaces, once as chosen.
AutoRender renderAuto(const std::filesystem::path& path) {
    const RawGrid grid = readGrid(path.string());
    const TetMesh mesh = buildTetMesh(grid, FieldSelection{chooseField(grid).name, -1});
    const SurfaceMesh walls = extractBoundary(mesh, BoundaryFaces::Walls);
    AutoSceneOptions o;
    o.width = 200;
    o.height = 150;
    o.lo = mesh.scalarMin;
    o.hi = mesh.scalarMax;
    o.colors = rescaleColors(findColormap("Cool to Warm"), o.lo, o.hi);
    AutoRender r;
    r.scene = autoScene(mesh, &walls, o);
    validateScene(r.scene, "the automatic scene");
    const Partition partition = buildPartition(mesh, defaultKdLevels(mesh.tetCount()));
    const TransferFunction tf(r.scene.transferFunction);
    RenderOptions opt;
    opt.projectors = 2;
    opt.imageSpace = true;
    opt.pipeline.mergers = 0;
    Renderer renderer(partition, tf, opt);
    const View view = makeView(r.scene.camera, r.scene.width, r.scene.height);
    r.volume = renderer.renderFrame(view);
    if (r.scene.surfaces.source != SurfacesSpec::Source::None) {
        renderer.setSurfaces(&walls, r.scene.surfaces);
        (void)renderer.renderFrame(view, &r.withWalls);
    }
    return r;
}

void expectGoodImage(const AutoRender& r, const std::string& what) {
    const ImageFigures f = figures(r.volume);
    EXPECT_GE(f.covered, kMinCovered) << what;
    EXPECT_GE(f.meanOpacity, kMinMeanOpacity) << what;
    EXPECT_LE(f.meanOpacity, kMaxMeanOpacity) << what;
    EXPECT_LE(f.opaqueShare, kMaxOpaqueShare) << what;
    // The warnings agree: none of them fires on the automatic scene.
    EXPECT_TRUE(checkImage(r.volume).empty()) << what;
    std::printf("%s: covered %.3f, mean opacity %.3f, opaque %.3f\n", what.c_str(), f.covered, f.meanOpacity, f.opaqueShare);
}

std::filesystem::path waveletMeshes(const test::TempDir& dir) {
    const std::string cmd = std::string(UGVR_PYTHON) + " '" + (test::testsSourceDir() / "scene" / "make_auto_scene_meshes.py").string() +
                            "' '" + dir.path().string() + "'";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("make_auto_scene_meshes.py failed");
    return dir.path();
}

TEST(AutoScene, OneraM6ShowsTheWingInAVolumeNeitherEmptyNorOpaque) {
    const auto path = test::sharedDataDir() / "onera-m6" / "onera-m6.vtu";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is missing";
    const AutoRender r = renderAuto(path);
    expectGoodImage(r, "onera-m6.vtu");
    ASSERT_EQ(r.scene.surfaces.source, SurfacesSpec::Source::Walls);
    EXPECT_GT(r.withWalls.surfacePixels, 0u) << "the wing is not on screen";
    // The camera frames the wing (its box, about 1.2 x 1.2 x 0.1), not the far field (tens of chords).
    EXPECT_LT(length(r.scene.camera.position - r.scene.camera.focalPoint), 10.0);
}

TEST(AutoScene, BundledMeshShowsTheWing) {
    const AutoRender r = renderAuto(test::bundledDataDir() / "onera-m6-small.vtu");
    expectGoodImage(r, "onera-m6-small.vtu");
    EXPECT_GT(r.withWalls.surfacePixels, 0u);
}

TEST(AutoScene, HexahedralAndCellDataMeshes) {
    const test::TempDir dir;
    const auto folder = waveletMeshes(dir);
    const AutoRender hex = renderAuto(folder / "wavelet-hex.vtu");
    expectGoodImage(hex, "wavelet-hex.vtu");
    EXPECT_EQ(hex.scene.surfaces.source, SurfacesSpec::Source::None) << "a box has no walls";
    const AutoRender cells = renderAuto(folder / "wavelet-cells.vtu");
    expectGoodImage(cells, "wavelet-cells.vtu");
    EXPECT_EQ(cells.scene.field, "RTData");
}

TEST(AutoScene, RampIsTransparentAtTheDominantValueAndRisesToTheEnds) {
    // A field that is 0 over most of the box (the "freestream") and rises in one corner.
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 8;
    const TetMesh mesh = test::boxGridMesh(spec, [](double x, double y, double z) {
        const double r = std::sqrt((x - 1) * (x - 1) + (y - 1) * (y - 1) + (z - 1) * (z - 1));
        return r < 1 ? 1 - r : 0.0;
    });
    const double u = autoUnitDistance(mesh);
    const auto ramp = autoOpacityRamp(mesh, mesh.scalarMin, mesh.scalarMax, mesh.bounds, u);
    ASSERT_GE(ramp.size(), 3u);
    EXPECT_EQ(ramp.front().s, 0.0);
    EXPECT_EQ(ramp.front().a, 0.0) << "the dominant value (the minimum here) is transparent";
    EXPECT_EQ(ramp.back().s, 1.0);
    EXPECT_GT(ramp.back().a, 0.0);
    for (std::size_t k = 1; k < ramp.size(); ++k) EXPECT_GE(ramp[k].a, ramp[k - 1].a) << "rises towards the tail";
    // The scale: the volume-weighted mean extinction times the box's sphere's mean chord is the target depth.
    const TransferFunction tf([&] {
        TransferFunctionSpec s;
        s.color = {{0, {1, 1, 1}}};
        s.opacity = ramp;
        s.unitDistance = u;
        return s;
    }());
    double depth = 0, volume = 0;
    for (std::size_t t = 0; t < mesh.tetCount(); ++t) {
        const auto& v = mesh.tets[t];
        auto p = [&](int k) { return Vec3{mesh.x[v[k]], mesh.y[v[k]], mesh.z[v[k]]}; };
        const double vol = std::abs(dot(p(1) - p(0), cross(p(2) - p(0), p(3) - p(0)))) / 6;
        for (int k = 0; k < 4; ++k) {
            std::array<double, 3> rgb;
            double tau;
            const double s = mesh.scalars[v[k]];
            tf.evaluate(tf.pieceOf(s), s, rgb, tau);
            depth += vol / 4 * tau;
        }
        volume += vol;
    }
    const double chord = 4.0 / 3.0 * std::sqrt(3.0);  // the sphere around the box [-1, 1]^3
    EXPECT_NEAR(depth / volume * chord, OpacityRampRule::kTargetOpticalDepth, 0.01);  // the peak is rounded to 3 digits
}

TEST(AutoScene, UnitDistanceIsTheTypicalCellSize) {
    test::BoxGridSpec spec;  // 4^3 cubes of side 0.5, six tetrahedra each: 384
    const TetMesh mesh = test::boxGridMesh(spec, [](double x, double, double) { return x; });
    EXPECT_DOUBLE_EQ(autoUnitDistance(mesh), std::round(2 * std::sqrt(3.0) / std::cbrt(384.0) * 1000) / 1000);
}

TEST(AutoScene, FieldChoiceFollowsActiveScalarsThenPointThenCellArrays) {
    RawGrid g;
    g.source = "g.vtu";
    EXPECT_THROW(chooseField(g), InputError);
    g.cellData.push_back({"c", 1, {}});
    EXPECT_EQ(chooseField(g).name, "c");
    EXPECT_EQ(chooseField(g).reason, "the first cell array");
    g.pointData.push_back({"p1", 1, {}});
    g.pointData.push_back({"p2", 1, {}});
    EXPECT_EQ(chooseField(g).name, "p1");
    g.activeCellScalars = "c";
    EXPECT_EQ(chooseField(g).name, "c");
    g.activePointScalars = "p2";
    EXPECT_EQ(chooseField(g).name, "p2");
    EXPECT_EQ(chooseField(g).reason, "the file's active point scalars");
}

TEST(AutoScene, FocusBoxIsTheWallsBoxWhenThereAreWalls) {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 6;
    spec.omitCell = [](int i, int j, int k) { return i >= 2 && i < 4 && j >= 2 && j < 4 && k >= 2 && k < 4; };
    const TetMesh mesh = test::boxGridMesh(spec, [](double x, double, double) { return x; });
    const SurfaceMesh walls = extractBoundary(mesh, BoundaryFaces::Walls);
    ASSERT_GT(walls.triangleCount(), 0u);
    const Bounds b = focusBox(mesh, &walls);
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(b.lo[k], -1.0 / 3, 1e-12);
        EXPECT_NEAR(b.hi[k], 1.0 / 3, 1e-12);
    }
    const SurfaceMesh none;
    EXPECT_EQ(focusBox(mesh, &none).lo, mesh.bounds.lo);
}

TEST(AutoScene, WrittenSceneReadsBackBitForBit) {
    test::BoxGridSpec spec;
    const TetMesh mesh = test::boxGridMesh(spec, [](double x, double y, double) { return std::sin(3 * x) + y / 7; });
    AutoSceneOptions o;
    o.lo = -0.3;
    o.hi = 1.1;
    o.colors = rescaleColors(findColormap("viridis"), o.lo, o.hi);
    Scene s = autoScene(mesh, nullptr, o);
    s.component = 2;
    s.orbit = {12, 30};
    s.surfaces.source = SurfacesSpec::Source::Boundary;
    s.surfaces.color = {0.1, 0.2, 0.3};
    s.surfaces.edges = true;
    s.surfaces.edgeColor = {0.5, 0.25, 0.125};
    s.surfaces.edgeWidth = 1.75;
    const Scene r = parseScene(sceneToJson(s), "written.json");
    EXPECT_TRUE(r.warnings.empty());
    EXPECT_EQ(r.field, s.field);
    EXPECT_EQ(r.component, 2);
    EXPECT_EQ(r.width, s.width);
    EXPECT_EQ(r.background, s.background);
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(r.camera.position[k], s.camera.position[k]);
        EXPECT_EQ(r.camera.focalPoint[k], s.camera.focalPoint[k]);
        EXPECT_EQ(r.camera.viewUp[k], s.camera.viewUp[k]);
    }
    EXPECT_EQ(r.camera.viewAngleDeg, s.camera.viewAngleDeg);
    ASSERT_EQ(r.transferFunction.color.size(), s.transferFunction.color.size());
    for (std::size_t k = 0; k < s.transferFunction.color.size(); ++k) {
        EXPECT_EQ(r.transferFunction.color[k].s, s.transferFunction.color[k].s);
        EXPECT_EQ(r.transferFunction.color[k].rgb, s.transferFunction.color[k].rgb);
    }
    ASSERT_EQ(r.transferFunction.opacity.size(), s.transferFunction.opacity.size());
    for (std::size_t k = 0; k < s.transferFunction.opacity.size(); ++k) {
        EXPECT_EQ(r.transferFunction.opacity[k].s, s.transferFunction.opacity[k].s);
        EXPECT_EQ(r.transferFunction.opacity[k].a, s.transferFunction.opacity[k].a);
    }
    EXPECT_EQ(r.transferFunction.unitDistance, s.transferFunction.unitDistance);
    EXPECT_EQ(r.orbit.frames, 12);
    EXPECT_EQ(r.orbit.azimuthDeg, 30);
    EXPECT_EQ(r.surfaces.source, SurfacesSpec::Source::Boundary);
    EXPECT_EQ(r.surfaces.color, s.surfaces.color);
    EXPECT_TRUE(r.surfaces.edges);
    EXPECT_EQ(r.surfaces.edgeColor, s.surfaces.edgeColor);
    EXPECT_EQ(r.surfaces.edgeWidth, 1.75);
}

// "edges": true with the defaults, an object turns them on, false or absent leaves them off; an unknown key of the
// object is a warning naming it.
TEST(AutoScene, SurfaceEdgesAreReadAsDocumented) {
    auto surfaces = [](const std::string& value) {
        return parseScene(R"({"field": "s", "camera": {"position": [0, 0, 5], "focal_point": [0, 0, 0], "view_up": [0, 1, 0]},
                             "transfer_function": {"color_points": [[0, 1, 1, 1], [1, 1, 1, 1]], "opacity_points": [[0, 1], [1, 1]]},
                             "surfaces": )" + value + "}",
                          "edges.json");
    };
    EXPECT_FALSE(surfaces(R"({"source": "walls"})").surfaces.edges);
    EXPECT_FALSE(surfaces(R"({"edges": false})").surfaces.edges);
    const Scene on = surfaces(R"({"edges": true})");
    EXPECT_TRUE(on.surfaces.edges);
    EXPECT_EQ(on.surfaces.edgeWidth, 1.0);
    EXPECT_EQ(on.surfaces.edgeColor, (std::array<double, 3>{0.1, 0.1, 0.1}));
    const Scene styled = surfaces(R"({"edges": {"color": [1, 0, 0], "width": 3}})");
    EXPECT_TRUE(styled.surfaces.edges);
    EXPECT_EQ(styled.surfaces.edgeWidth, 3.0);
    EXPECT_EQ(styled.surfaces.edgeColor, (std::array<double, 3>{1, 0, 0}));
    const Scene misspelt = surfaces(R"({"edges": {"colour": [1, 0, 0]}})");
    ASSERT_EQ(misspelt.warnings.size(), 1u);
    EXPECT_NE(misspelt.warnings[0].find("surfaces.edges.colour"), std::string::npos) << misspelt.warnings[0];
    EXPECT_THROW(surfaces(R"({"edges": {"width": 17}})"), InputError);
    EXPECT_THROW(surfaces(R"({"edges": {"color": [0, 0, 2]}})"), InputError);
}

} // namespace
} // namespace ugvr
