// The reference renderer against the analytic answers, and the fast pipeline against the reference on the
// real ONERA M6 meshes (PSNR >= 50 dB).
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "test_meshes.h"
#include "test_support.h"
#include "ugvr/mesh_io.h"
#include "ugvr/partition.h"
#include "ugvr/reference.h"
#include "ugvr/renderer.h"

namespace ugvr {
namespace {

const std::array<double, 3> kBackground{0.12, 0.12, 0.14};

TEST(Reference, MatchesTheAnalyticCubeAndCavity) {
    test::LinearField field;
    field.gradient = {0.4, -0.3, 0.25};
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 6;
    spec.shuffle = true;
    spec.omitCell = [](int i, int j, int k) { return i >= 2 && i < 4 && j >= 2 && j < 4 && k >= 2 && k < 4; };
    const TetMesh mesh = test::boxGridMesh(spec, field);
    const TransferFunction tf(test::rampTransferFunction(-1, 1, 0.2, 0.9, 0.5));
    const std::vector<test::AnalyticBox> box = {{{-1, -1, -1}, {1, 1, 1}}};
    const std::vector<test::AnalyticBox> hole = {{{-1.0 / 3, -1.0 / 3, -1.0 / 3}, {1.0 / 3, 1.0 / 3, 1.0 / 3}}};
    for (const Vec3 eye : {Vec3{2.2, -2.9, 1.7}, Vec3{0.6, 0.7, 0.5} /* inside, in the solid part */}) {
        const View view = makeView(test::lookAt(eye, {0, 0, 0}, {0, 0, 1}, 50), 80, 64);
        const Image ref = renderReference(mesh, tf, view, 2);
        const Image want = test::analyticBoxesImage(box, field, tf, view, hole);
        Image a = ref, b = want;
        for (int j = 0; j < view.height; ++j)
            for (int i = 0; i < view.width; ++i)
                if (test::rayGrazesBox(box, view, i, j, 1e-6) || test::rayGrazesBox(hole, view, i, j, 1e-6))
                    a.at(i, j) = b.at(i, j) = Rgba{};
        const ImageDifference d = compareImages(a, b, kBackground);
        EXPECT_LE(d.rmse, 0.5);
        EXPECT_LE(d.maxAbs, 3.0);
    }
}

struct RealScene {
    const char* file;
    const char* scene;
    int size;
};

// Renders a shared dataset with a scene of bench/scenes or data/ (at a reduced size to keep the test quick) both ways.
void expectPipelineMatchesReference(const RealScene& rs) {
    const auto mesh_path = test::sharedDataDir() / rs.file;
    auto scene_path = test::benchScenesDir() / rs.scene;
    if (!std::filesystem::exists(scene_path)) scene_path = test::bundledDataDir() / rs.scene;  // the bundled scene
    if (!std::filesystem::exists(mesh_path) || !std::filesystem::exists(scene_path))
        GTEST_SKIP() << "shared data not found: " << mesh_path;
    const Scene scene = loadScene(scene_path.string());
    const RawGrid grid = readGrid(mesh_path.string());
    const TetMesh mesh = buildTetMesh(grid, FieldSelection{scene.field, scene.component});
    const TransferFunction tf(scene.transferFunction);
    const int w = rs.size, h = rs.size * scene.height / scene.width;
    const View view = makeView(scene.camera, w, h);
    const Image ref = renderReference(mesh, tf, view, 2);
    const Partition partition = buildPartition(mesh, defaultKdLevels(mesh.tetCount()));
    RenderOptions o;
    o.projectors = 2;
    o.pipeline.mergers = 2;
    Renderer renderer(partition, tf, o);
    FrameStats stats;
    const Image fast = renderer.renderFrame(view, &stats);
    const ImageDifference d = compareImages(fast, ref, scene.background);
    std::printf("%s %s %dx%d: PSNR %.1f dB, RMSE %.3f/255, max %.2f/255, %llu segments\n", rs.file, rs.scene, w, h, d.psnr,
                d.rmse, d.maxAbs, static_cast<unsigned long long>(stats.segments));
    EXPECT_GE(d.psnr, 50.0);
    EXPECT_EQ(stats.overlaps, 0u);
}

TEST(PipelineVsReference, OneraSmallCloseUp) {
    expectPipelineMatchesReference({"onera-m6-small/onera-m6-small.vtu", "onera-small-default.json", 320});
}
TEST(PipelineVsReference, OneraWing) { expectPipelineMatchesReference({"onera-m6/onera-m6.vtu", "onera-wing.json", 160}); }
TEST(PipelineVsReference, OneraFull) { expectPipelineMatchesReference({"onera-m6/onera-m6.vtu", "onera-full.json", 200}); }

} // namespace
} // namespace ugvr
