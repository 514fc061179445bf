// Opaque surfaces with the volume (docs/scene-format.md, "surfaces"): the fast renderer, in both strategies, and the
// reference renderer against the analytic answer of a solid with an enclosed cavity and open corner notches; and
// the fast renderer against the reference on the ONERA M6 wing.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "test_meshes.h"
#include "test_support.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"
#include "ugvr/partition.h"
#include "ugvr/reference.h"
#include "ugvr/renderer.h"
#include "ugvr/surface.h"

namespace ugvr {
namespace {

const std::array<double, 3> kBackground{0.12, 0.12, 0.14};

// A 6 x 6 x 6 grid of cubes over [-1, 1]^3 less a 2 x 2 x 2 cavity in the middle and two corner notches of one
// cube, each open to the outside; a linear field.
struct CavitySolid {
    test::LinearField field;
    TetMesh mesh;
    test::AnalyticBox box{{-1, -1, -1}, {1, 1, 1}};
    std::vector<test::AnalyticBox> holes;
    CavitySolid() {
        field.gradient = {0.4, -0.3, 0.25};
        test::BoxGridSpec spec;
        spec.nx = spec.ny = spec.nz = 6;
        spec.shuffle = true;
        spec.omitCell = [](int i, int j, int k) {
            return (i >= 2 && i < 4 && j >= 2 && j < 4 && k >= 2 && k < 4) || (i == 0 && j == 0 && k == 5) ||
                   (i == 5 && j == 5 && k == 5);
        };
        mesh = test::boxGridMesh(spec, field);
        const double third = 1.0 / 3, twoThirds = 2.0 / 3;
        holes = {{{-third, -third, -third}, {third, third, third}},
                 {{-1, -1, twoThirds}, {-twoThirds, -twoThirds, 1}},
                 {{twoThirds, twoThirds, twoThirds}, {1, 1, 1}}};
    }
    // Pixels whose ray grazes an edge of the box or of a hole, where one ulp decides what the ray meets.
    [[nodiscard]] bool grazes(const View& view, int i, int j) const {
        return test::rayGrazesBox({box}, view, i, j, 1e-6) || test::rayGrazesBox(holes, view, i, j, 1e-6);
    }
};

struct Difference {
    double rmse, maxAbs;
};
Difference caredDifference(const CavitySolid& solid, const View& view, Image a, Image b) {
    for (int j = 0; j < view.height; ++j)
        for (int i = 0; i < view.width; ++i)
            if (solid.grazes(view, i, j)) a.at(i, j) = b.at(i, j) = Rgba{};
    const ImageDifference d = compareImages(a, b, kBackground);
    return {d.rmse, d.maxAbs};
}

struct AnalyticCase {
    const char* name;
    Vec3 eye;
    double parallelScale;  // 0: perspective
    bool byField;
    bool boundary;
};

TEST(Surfaces, EveryRendererMatchesTheAnalyticSolidWithCavity) {
    const CavitySolid solid;
    const TransferFunction tf(test::rampTransferFunction(-1, 1, 0.2, 0.9, 0.5));
    const Partition partition = buildPartition(solid.mesh, 3);
    const AnalyticCase cases[] = {
        {"perspective, grey walls", {2.2, -2.9, 1.7}, 0, false, false},
        {"perspective, walls by field", {2.2, -2.9, 1.7}, 0, true, false},
        {"orthographic, walls by field", {-2.5, 2.0, 2.6}, 1.4, true, false},
        {"eye inside the solid", {0.6, 0.7, 0.5}, 0, true, false},
        {"eye inside the cavity", {0.1, -0.15, 0.05}, 0, false, false},
        {"boundary, perspective", {2.2, -2.9, 1.7}, 0, true, true},
        {"boundary, eye inside the solid", {0.6, 0.7, 0.5}, 0, false, true},
    };
    for (const AnalyticCase& c : cases) {
        SCOPED_TRACE(c.name);
        SurfacesSpec shading;
        shading.source = c.boundary ? SurfacesSpec::Source::Boundary : SurfacesSpec::Source::Walls;
        shading.colorByField = c.byField;
        shading.color = {0.9, 0.6, 0.3};
        const SurfaceMesh surfaces = extractBoundary(solid.mesh, c.boundary ? BoundaryFaces::All : BoundaryFaces::Walls);
        const View view = makeView(test::lookAt(c.eye, {0, 0, 0}, {0, 0, 1}, 60, c.parallelScale), 96, 80);
        const Image want = test::analyticBoxSurfacesImage(solid.box, solid.holes, solid.field, tf, view, shading, c.boundary);
        // The surfaces must matter in this view.
        const Image without = test::analyticBoxesImage({solid.box}, solid.field, tf, view, solid.holes);
        EXPECT_GT(caredDifference(solid, view, want, without).rmse, 5.0);

        const Image ref = renderReference(solid.mesh, tf, view, 2, nullptr, &surfaces, &shading);
        const Difference dRef = caredDifference(solid, view, ref, want);
        EXPECT_LE(dRef.rmse, 0.5) << "reference";
        EXPECT_LE(dRef.maxAbs, 3.0) << "reference";
        for (const bool imageSpace : {true, false}) {
            RenderOptions o;
            o.projectors = 2;
            o.pipeline.mergers = imageSpace ? 0 : 2;
            o.imageSpace = imageSpace;
            Renderer renderer(partition, tf, o);
            renderer.setSurfaces(&surfaces, shading);
            FrameStats stats;
            const Image fast = renderer.renderFrame(view, &stats);
            const Difference d = caredDifference(solid, view, fast, want);
            EXPECT_LE(d.rmse, 0.5) << (imageSpace ? "image bands" : "pipeline");
            EXPECT_LE(d.maxAbs, 3.0) << (imageSpace ? "image bands" : "pipeline");
            EXPECT_GT(stats.surfacePixels, 0u);
            // Opacity 1 where a surface is hit (--alpha writes it), and only there.
            std::size_t opaque = 0;
            for (int j = 0; j < view.height; ++j)
                for (int i = 0; i < view.width; ++i) {
                    if (solid.grazes(view, i, j)) continue;
                    EXPECT_EQ(fast.at(i, j).a == 1.0f, want.at(i, j).a == 1.0f) << "pixel " << i << "," << j;
                    opaque += fast.at(i, j).a == 1.0f;
                }
            EXPECT_GT(opaque, 0u);
        }
    }
}

// The ONERA M6 wing drawn with the flow around it: the fast renderer against the reference, grey and coloured by
// Cp, and every strategy and thread layout within 1/255 of each other.
void expectWingMatchesReference(const char* file, const char* sceneName, int size, bool edges = false) {
    const auto meshPath = test::sharedDataDir() / file;
    auto scenePath = test::benchScenesDir() / sceneName;
    if (!std::filesystem::exists(scenePath)) scenePath = test::bundledDataDir() / sceneName;
    // The small mesh is bundled too: the test runs without ../shared.
    const auto mesh = std::filesystem::exists(meshPath) ? meshPath : test::bundledDataDir() / std::filesystem::path(file).filename();
    if (!std::filesystem::exists(mesh) || !std::filesystem::exists(scenePath)) GTEST_SKIP() << "data not found: " << meshPath;
    const Scene scene = loadScene(scenePath.string());
    const TetMesh tets = buildTetMesh(readGrid(mesh.string()), FieldSelection{scene.field, scene.component});
    const TransferFunction tf(scene.transferFunction);
    const View view = makeView(scene.camera, size, size * scene.height / scene.width);
    const Partition partition = buildPartition(tets, defaultKdLevels(tets.tetCount()));
    const SurfaceMesh walls = extractBoundary(tets, BoundaryFaces::Walls);
    for (const bool byField : {false, true}) {
        SurfacesSpec shading;
        shading.source = SurfacesSpec::Source::Walls;
        shading.colorByField = byField;
        shading.edges = edges;
        const Image ref = renderReference(tets, tf, view, 2, nullptr, &walls, &shading);
        Image first;
        struct Layout {
            bool imageSpace;
            int projectors, mergers;
        };
        for (const Layout l : {Layout{true, 2, 0}, Layout{true, 1, 0}, Layout{false, 2, 2}, Layout{false, 1, 1}, Layout{false, 2, 0}}) {
            RenderOptions o;
            o.imageSpace = l.imageSpace;
            o.projectors = l.projectors;
            o.pipeline.mergers = l.mergers;
            Renderer renderer(partition, tf, o);
            renderer.setSurfaces(&walls, shading);
            FrameStats stats;
            const Image fast = renderer.renderFrame(view, &stats);
            const ImageDifference d = compareImages(fast, ref, scene.background);
            std::printf("%s %s walls %s%s, %s %d+%d: PSNR %.1f dB, max %.2f/255, %llu surface pixels\n", file, sceneName,
                        byField ? "by field" : "grey", edges ? " with edges" : "", l.imageSpace ? "bands" : "pipeline", l.projectors, l.mergers, d.psnr,
                        d.maxAbs, static_cast<unsigned long long>(stats.surfacePixels));
            EXPECT_GE(d.psnr, 50.0);
            EXPECT_GT(stats.surfacePixels, 0u);
            if (first.pixels.empty())
                first = fast;
            else
                EXPECT_LE(compareImages(fast, first, scene.background).maxAbs, 1.0);
        }
    }
}

TEST(Surfaces, OneraSmallWingMatchesTheReference) {
    expectWingMatchesReference("onera-m6-small/onera-m6-small.vtu", "onera-small-default.json", 320);
}
// The triangles' edges drawn over the walls (surfaces.edges): the reference projects each triangle's corners and
// measures the distance in the image plane, the fast renderer takes it from its homogeneous edge functions.
TEST(Surfaces, OneraSmallWingWithEdgesMatchesTheReference) {
    expectWingMatchesReference("onera-m6-small/onera-m6-small.vtu", "onera-small-default.json", 320, true);
}
TEST(Surfaces, OneraWingCloseUpMatchesTheReference) { expectWingMatchesReference("onera-m6/onera-m6.vtu", "onera-wing.json", 160); }
TEST(Surfaces, OneraFullViewMatchesTheReference) { expectWingMatchesReference("onera-m6/onera-m6.vtu", "onera-full.json", 200); }

// The wing's walls extracted and written by VTK (its own boundary filter and writers) give the image of `source:
// walls`: .vtp and .obj keep full precision (the .obj has no field: it comes from the volume), .stl rounds to float.
TEST(Surfaces, WallFilesWrittenByVtkGiveTheWallsImage) {
    if (std::system((std::string(UGVR_PYTHON) + " -c 'import vtk' >/dev/null 2>&1").c_str()) != 0)
        GTEST_SKIP() << "python3-vtk9 not available";
    const test::TempDir dir;
    const auto meshPath = test::bundledDataDir() / "onera-m6-small.vtu";
    const std::string cmd = std::string(UGVR_PYTHON) + " '" + (test::testsSourceDir() / "reference" / "write_walls.py").string() +
                            "' '" + meshPath.string() + "' '" + dir.path().string() + "' >/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const Scene scene = loadScene((test::bundledDataDir() / "onera-small-default.json").string());
    const TetMesh mesh = buildTetMesh(readGrid(meshPath.string()), FieldSelection{scene.field, scene.component});
    const TransferFunction tf(scene.transferFunction);
    const Partition partition = buildPartition(mesh, defaultKdLevels(mesh.tetCount()));
    const View view = makeView(scene.camera, 320, 240);
    RenderOptions o;
    o.projectors = 2;
    o.imageSpace = true;
    Renderer renderer(partition, tf, o);
    SurfacesSpec shading;
    shading.colorByField = true;
    const SurfaceMesh walls = extractBoundary(mesh, BoundaryFaces::Walls);
    renderer.setSurfaces(&walls, shading);
    FrameStats stats;
    const Image want = renderer.renderFrame(view, &stats);
    ASSERT_GT(stats.surfacePixels, 5000u);
    for (const char* file : {"walls.vtp", "walls.obj", "walls.stl"}) {
        SCOPED_TRACE(file);
        SurfaceMesh surface = readSurface((dir / file).string(), FieldSelection{scene.field, -1});
        EXPECT_EQ(surface.triangleCount(), walls.triangleCount());
        EXPECT_EQ(surface.hasField(), std::string(file) == "walls.vtp");
        if (!surface.hasField()) sampleVolumeField(mesh, surface);
        renderer.setSurfaces(&surface, shading);
        const Image got = renderer.renderFrame(view, &stats);
        const ImageDifference d = compareImages(got, want, scene.background);
        std::printf("%s: max %.2f/255, RMSE %.4f/255\n", file, d.maxAbs, d.rmse);
        EXPECT_LE(d.maxAbs, 1.0);
    }
    // Cell data on the triangles: each triangle coloured by its own value, here the mean of its corners'.
    SurfaceMesh flat = walls;
    for (const auto& t : flat.triangles)
        flat.triangleScalars.push_back((flat.pointScalars[t[0]] + flat.pointScalars[t[1]] + flat.pointScalars[t[2]]) / 3);
    flat.pointScalars.clear();
    renderer.setSurfaces(&flat, shading);
    const Image wantFlat = renderer.renderFrame(view, &stats);
    const SurfaceMesh cells = readSurface((dir / "walls-cells.vtp").string(), FieldSelection{scene.field, -1});
    ASSERT_TRUE(cells.pointScalars.empty());
    ASSERT_EQ(cells.triangleScalars.size(), walls.triangleCount());
    renderer.setSurfaces(&cells, shading);
    const ImageDifference d = compareImages(renderer.renderFrame(view, &stats), wantFlat, scene.background);
    EXPECT_LE(d.maxAbs, 1.0);
    EXPECT_GT(compareImages(wantFlat, want, scene.background).maxAbs, 2.0);  // flat colours differ from smooth ones
}

// A surface file outside the mesh cannot take the volume's field: an error that names a point outside.
TEST(Surfaces, FieldFromTheVolumeNeedsTheSurfaceInTheMesh) {
    test::BoxGridSpec spec;
    const TetMesh mesh = test::boxGridMesh(spec, test::LinearField{{1, 0, 0}, 0});
    SurfaceMesh inside, outside;
    inside.x = {0, 1, 0}, inside.y = {0, 0, 1}, inside.z = {1, 1, 1};  // on the box's top face
    inside.triangles = {{0, 1, 2}};
    inside.origin = "inside.stl";
    sampleVolumeField(mesh, inside);
    ASSERT_EQ(inside.pointScalars.size(), 3u);
    EXPECT_NEAR(inside.pointScalars[1], 1.0, 1e-12);
    outside = inside;
    outside.origin = "outside.stl";
    outside.z[2] = 1.5;
    try {
        sampleVolumeField(mesh, outside);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("outside.stl"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("point 2"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace ugvr
