// A scale test with a known answer: a mesh refined 1:8 (test::refineTets, as ../shared/tools/refine_tets.py does)
// describes the same geometry and the same piecewise-linear field, so it must render the same image (within
// 1/255) with 8 and 64 times the tetrahedra, through the default renderer (image bands, the cell order's choice
// per block, more blocks at each level).
#include <cmath>

#include <gtest/gtest.h>

#include "test_meshes.h"
#include "test_support.h"
#include "ugvr/mesh_io.h"
#include "ugvr/partition.h"
#include "ugvr/renderer.h"
#include "ugvr/view.h"

namespace ugvr {
namespace {

const std::array<double, 3> kBackground{0.1, 0.15, 0.2};

RenderOptions bands() {
    RenderOptions o;
    o.projectors = 2;
    o.imageSpace = true;
    return o;
}

Image render(const TetMesh& mesh, const TransferFunction& tf, const View& view) {
    return test::renderPipeline(mesh, tf, view, bands(), defaultKdLevels(mesh.tetCount()));
}

TEST(RefinedMesh, RefinementKeepsTheGeometryAndTheField) {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 3;
    spec.jitter = 0.2;
    spec.shuffle = true;
    const TetMesh mesh = test::boxGridMesh(spec, [](double x, double y, double z) { return std::sin(2 * x) * y + z * z; });
    const TetMesh once = test::refineTets(mesh);
    ASSERT_EQ(once.tetCount(), 8 * mesh.tetCount());
    // Points: the corners and one midpoint per edge (an edge shared by many tetrahedra gets one).
    EXPECT_GT(once.pointCount(), mesh.pointCount());
    EXPECT_LT(once.pointCount(), mesh.pointCount() + 6 * mesh.tetCount());
    auto volume = [](const TetMesh& m) {
        double v = 0;
        for (const auto& t : m.tets) {
            const double ax = m.x[t[1]] - m.x[t[0]], ay = m.y[t[1]] - m.y[t[0]], az = m.z[t[1]] - m.z[t[0]];
            const double bx = m.x[t[2]] - m.x[t[0]], by = m.y[t[2]] - m.y[t[0]], bz = m.z[t[2]] - m.z[t[0]];
            const double cx = m.x[t[3]] - m.x[t[0]], cy = m.y[t[3]] - m.y[t[0]], cz = m.z[t[3]] - m.z[t[0]];
            const double det = ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
            EXPECT_GT(det, 0);
            v += det / 6;
        }
        return v;
    };
    EXPECT_NEAR(volume(once), volume(mesh), 1e-12 * volume(mesh));
    EXPECT_EQ(once.scalarMin, mesh.scalarMin);  // midpoint values lie between their ends'
    EXPECT_EQ(once.scalarMax, mesh.scalarMax);
}

TEST(RefinedMesh, BoxRefinedOnceAndTwiceRendersTheSameImage) {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 7;
    spec.jitter = 0.15;
    spec.shuffle = true;
    // Not linear: only piecewise linear on the original tetrahedra, which refinement keeps.
    const TetMesh mesh = test::boxGridMesh(spec, [](double x, double y, double z) { return std::sin(3 * x) * std::cos(2 * y) + 0.3 * z; });
    const TetMesh once = test::refineTets(mesh);
    const TetMesh twice = test::refineTets(once);
    ASSERT_EQ(twice.tetCount(), 64 * mesh.tetCount());
    const TransferFunction tf(test::rampTransferFunction(mesh.scalarMin, mesh.scalarMax, 0.05, 0.9, 0.5));
    const View view = makeView(test::lookAt({2.4, -3.0, 2.1}, {0, 0, 0}, {0, 0, 1}, 40), 96, 80);
    const Image original = render(mesh, tf, view);
    for (const TetMesh* refined : {&once, &twice}) {
        const ImageDifference d = compareImages(original, render(*refined, tf, view), kBackground);
        EXPECT_LE(d.maxAbs, 1.0) << refined->tetCount() << " tetrahedra";
    }
    // Something was drawn: the comparison is not between two backgrounds.
    const ImageDifference fromEmpty = compareImages(original, Image(view.width, view.height), kBackground);
    EXPECT_GT(fromEmpty.maxAbs, 20.0);
}

TEST(RefinedMesh, BundledOneraRefinedOnceRendersTheSameImage) {
    const TetMesh mesh = buildTetMesh(readGrid((test::bundledDataDir() / "onera-m6-small.vtu").string()), FieldSelection{"p", -1});
    const TetMesh once = test::refineTets(mesh);
    ASSERT_EQ(once.tetCount(), 8 * mesh.tetCount());
    const TransferFunction tf(test::rampTransferFunction(mesh.scalarMin, mesh.scalarMax, 0.02, 0.6, 0.3));
    // The bundled scene's camera (data/onera-small-default.json): inside the mesh, near the wing.
    const View view = makeView(test::lookAt({0.35, -1.45, 0.75}, {0.6, 0.55, 0.0}, {0.0433, 0.346, 0.9372}, 30), 120, 96);
    const Image original = render(mesh, tf, view);
    const ImageDifference d = compareImages(original, render(once, tf, view), kBackground);
    EXPECT_LE(d.maxAbs, 1.0);
    const ImageDifference fromEmpty = compareImages(original, Image(view.width, view.height), kBackground);
    EXPECT_GT(fromEmpty.maxAbs, 20.0);
}

} // namespace
} // namespace ugvr
