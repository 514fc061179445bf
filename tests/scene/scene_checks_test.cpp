// The warnings that explain an empty or flat picture (include/ugvr/scene_checks.h): each fires on a case made
// for it, and none fires on the shipped scenes (data/*.json on the bundled mesh, bench/scenes/*.json on ONERA M6).
#include <gtest/gtest.h>

#include <filesystem>

#include "test_meshes.h"
#include "test_support.h"
#include "ugvr/mesh_io.h"
#include "ugvr/partition.h"
#include "ugvr/renderer.h"
#include "ugvr/scene_checks.h"
#include "ugvr/surface.h"
#include "ugvr/transfer_function.h"
#include "ugvr/view.h"

namespace ugvr {
namespace {

TetMesh unitBox() {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 6;
    return test::boxGridMesh(spec, [](double x, double, double) { return 0.5 * (x + 1); });  // 0 .. 1
}

TransferFunctionSpec tfSpec(std::vector<OpacityPoint> opacity, double unitDistance = 1) {
    TransferFunctionSpec s;
    s.color = {{opacity.front().s, {0, 0, 1}}, {opacity.back().s, {1, 0, 0}}};
    s.opacity = std::move(opacity);
    s.unitDistance = unitDistance;
    return s;
}

bool mentions(const std::vector<std::string>& warnings, const std::string& text) {
    return warnings.size() == 1 && warnings[0].find(text) != std::string::npos;
}

TEST(SceneChecks, ZeroOpacityOverNearlyAllValues) {
    const TetMesh mesh = unitBox();
    EXPECT_TRUE(mentions(checkTransferFunction(mesh, tfSpec({{0, 0}, {1, 0}})), "opacity is zero over 100.0 %"));
    EXPECT_TRUE(mentions(checkTransferFunction(mesh, tfSpec({{0, 0}, {1, 0}, {2, 1}})), "opacity is zero over 100.0 %"));
    // The points' values are k / 6: above 0.9 lies a seventh of them.
    EXPECT_TRUE(checkTransferFunction(mesh, tfSpec({{0, 0}, {0.9, 0}, {1, 1}})).empty());
}

TEST(SceneChecks, RangeThatMissesTheField) {
    const TetMesh mesh = unitBox();
    const auto w = checkTransferFunction(mesh, tfSpec({{10, 1}, {20, 1}}));
    EXPECT_TRUE(mentions(w, "range 10 .. 20 holds 0.0 %")) << (w.empty() ? "" : w[0]);
    EXPECT_TRUE(mentions(w, "--range 0,1"));
    EXPECT_TRUE(checkTransferFunction(mesh, tfSpec({{0.5, 1}, {20, 1}})).empty()) << "half the values inside";
    EXPECT_TRUE(checkTransferFunction(mesh, tfSpec({{10, 1}})).empty()) << "one point: a constant on purpose";
}

TEST(SceneChecks, OpaqueFirstCell) {
    const TetMesh mesh = unitBox();  // cells of side 1/3: a boundary face's regular height about 0.3
    EXPECT_TRUE(mentions(checkFirstCellOpacity(mesh, tfSpec({{0, 100}, {1, 100}})), "opaque within its first cell"));
    EXPECT_NEAR(firstCellOpaqueShare(mesh, tfSpec({{0, 100}, {1, 100}})), 1.0, 1e-12);
    // Opaque only where the field is above 0.6 (x > 0.2): more than the face x = 1 (a sixth of the area), less
    // than the half x > 0.
    const double share = firstCellOpaqueShare(mesh, tfSpec({{0, 0}, {0.599, 0}, {0.6, 100}, {1, 100}}));
    EXPECT_GT(share, 1.0 / 6);
    EXPECT_LT(share, 0.5);
    EXPECT_TRUE(checkFirstCellOpacity(mesh, tfSpec({{0, 0}, {0.599, 0}, {0.6, 100}, {1, 100}})).empty());
    EXPECT_TRUE(checkFirstCellOpacity(mesh, tfSpec({{0, 1}, {1, 1}})).empty());
}

TEST(SceneChecks, ImageOfBackground) {
    Image image(100, 100);
    EXPECT_TRUE(mentions(checkImage(image), "100.0 % background"));
    for (int i = 0; i < 99; ++i) image.pixels[static_cast<std::size_t>(i)].a = 0.01f;  // 99.01 % background
    EXPECT_TRUE(mentions(checkImage(image), "99.0 % background"));
    image.pixels[99].a = 0.5f;  // 99 %: not more
    EXPECT_TRUE(checkImage(image).empty());
}

// The shipped scene's image, rendered at a quarter of its size (the share of background does not depend on it).
Image renderSmall(const TetMesh& mesh, const Scene& scene) {
    const Partition partition = buildPartition(mesh, defaultKdLevels(mesh.tetCount()));
    const TransferFunction tf(scene.transferFunction);
    RenderOptions opt;
    opt.projectors = 2;
    opt.imageSpace = true;
    opt.pipeline.mergers = 0;
    Renderer renderer(partition, tf, opt);
    std::unique_ptr<SurfaceMesh> walls;
    if (scene.surfaces.source == SurfacesSpec::Source::Walls) {
        walls = std::make_unique<SurfaceMesh>(extractBoundary(mesh, BoundaryFaces::Walls));
        renderer.setSurfaces(walls.get(), scene.surfaces);
    }
    return renderer.renderFrame(makeView(scene.camera, scene.width / 4, scene.height / 4));
}

void expectNoWarnings(const std::filesystem::path& meshPath, const std::filesystem::path& scenePath) {
    SCOPED_TRACE(scenePath.string());
    const Scene scene = loadScene(scenePath.string());
    const TetMesh mesh = buildTetMesh(readGrid(meshPath.string()), FieldSelection{scene.field, scene.component});
    for (const auto& w : checkTransferFunction(mesh, scene.transferFunction)) ADD_FAILURE() << w;
    for (const auto& w : checkFirstCellOpacity(mesh, scene.transferFunction)) ADD_FAILURE() << w;
    for (const auto& w : checkImage(renderSmall(mesh, scene))) ADD_FAILURE() << w;
}

TEST(SceneChecks, NoneFiresOnTheShippedScenes) {
    for (const auto& e : std::filesystem::directory_iterator(test::bundledDataDir()))
        if (e.path().extension() == ".json") expectNoWarnings(test::bundledDataDir() / "onera-m6-small.vtu", e.path());
    const auto onera = test::sharedDataDir() / "onera-m6" / "onera-m6.vtu";
    if (!std::filesystem::exists(onera)) GTEST_SKIP() << onera << " is missing";
    for (const auto& e : std::filesystem::directory_iterator(test::benchScenesDir()))
        if (e.path().extension() == ".json") expectNoWarnings(onera, e.path());
}

} // namespace
} // namespace ugvr
