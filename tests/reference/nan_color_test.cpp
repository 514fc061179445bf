// NaN cells (ugvr/nan_color.h) rendered by the reference ray caster and the fast pipeline against the analytic
// image: a cube with a linear field whose vertices at x > 1/2 hold NaN, so that every cell with x >= 1/3 is a
// NaN cell (homogeneous, of the NaN colour and opacity) and the rest is the linear field.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "test_meshes.h"
#include "test_support.h"
#include "ugvr/nan_color.h"
#include "ugvr/partition.h"
#include "ugvr/reference.h"
#include "ugvr/renderer.h"

namespace ugvr {
namespace {

const std::array<double, 3> kBackground{0.12, 0.12, 0.14};

TEST(NanCells, RenderAsHomogeneousCellsOfTheNanColourInBothRenderers) {
    test::LinearField field;
    field.gradient = {0.4, -0.3, 0.25};
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 6;
    spec.shuffle = true;
    TetMesh mesh = test::boxGridMesh(spec, [&](double x, double y, double z) {
        return x > 0.5 ? std::numeric_limits<double>::quiet_NaN() : field(x, y, z);
    });
    mesh.scalarMin = -1;  // the finite values' range, as buildTetMesh gives it
    mesh.scalarMax = 1;

    Scene scene;
    scene.transferFunction = test::rampTransferFunction(-1, 1, 0.2, 0.9, 0.5);
    scene.nanColor = NanColorSpec{false, {1, 0.5, 0}, 2.5};
    // Cells in the two columns of cubes at x >= 1/3 touch a NaN vertex: 2 x 6 x 6 cubes of 6 tetrahedra.
    EXPECT_EQ(applyNanColor(mesh, scene), 2u * 6 * 6 * 6);
    const TransferFunction tf(renderedTransferFunction(scene));

    const std::vector<test::AnalyticBox> finite = {{{-1, -1, -1}, {1.0 / 3, 1, 1}}};
    const std::vector<test::AnalyticBox> nan = {{{1.0 / 3, -1, -1}, {1, 1, 1}}};
    test::LinearField nanField;  // what the NaN cells hold
    nanField.offset = *scene.nanSubstitute;
    // Eyes at x > 1 (outside) and at x > 1/3 (inside the NaN part): the NaN part is always in front.
    for (const Vec3 eye : {Vec3{2.6, -1.9, 1.3}, Vec3{0.8, 0.3, -0.2}}) {
        const View view = makeView(test::lookAt(eye, {-0.5, 0, 0}, {0, 0, 1}, 60), 72, 60);
        const Image front = test::analyticBoxesImage(nan, nanField, tf, view);
        const Image back = test::analyticBoxesImage(finite, field, tf, view);
        Image want(view.width, view.height);
        for (int j = 0; j < view.height; ++j)
            for (int i = 0; i < view.width; ++i) want.at(i, j) = over(front.at(i, j), back.at(i, j));
        const Image ref = renderReference(mesh, tf, view, 2);
        RenderOptions o;
        o.projectors = 2;
        o.pipeline.mergers = 2;
        const Image fast = test::renderPipeline(mesh, tf, view, o, 3);

        Image a = ref, b = want, c = fast;
        int nanPixels = 0;
        for (int j = 0; j < view.height; ++j)
            for (int i = 0; i < view.width; ++i) {
                if (test::rayGrazesBox(finite, view, i, j, 1e-6) || test::rayGrazesBox(nan, view, i, j, 1e-6)) {
                    a.at(i, j) = b.at(i, j) = c.at(i, j) = Rgba{};
                    continue;
                }
                nanPixels += front.at(i, j).a > 0.5;
            }
        EXPECT_GT(nanPixels, view.width * view.height / 8);  // the NaN colour is really in the picture
        const ImageDifference refErr = compareImages(a, b, kBackground);
        EXPECT_LE(refErr.rmse, 0.5);
        EXPECT_LE(refErr.maxAbs, 3.0);
        const ImageDifference fastErr = compareImages(fast, ref, kBackground);
        EXPECT_GE(fastErr.psnr, 50.0);
        EXPECT_LE(compareImages(c, b, kBackground).maxAbs, 3.0);
    }
}

} // namespace
} // namespace ugvr
