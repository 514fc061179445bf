// The colour legend: its bar shows the transfer function's colours where they belong, its labels are drawn
// inside their boxes and nothing outside the legend's box, it keeps clear of the mesh's box on screen, and it
// is opaque in RGBA output.
#include <cmath>

#include <gtest/gtest.h>

#include "output/font_file.h"
#include "output/legend.h"
#include "output/screen_box.h"
#include "output/ticks.h"
#include "ugvr/annotate.h"
#include "ugvr/error.h"
#include "ugvr/view.h"

namespace ugvr {
namespace {
using Position = LegendSpec::Position;

const std::array<double, 3> kBackground{0.12, 0.12, 0.14};

// ONERA M6's Cp transfer function (data/onera-small-default.json), with a jump in opacity.
TransferFunctionSpec cpTransferFunction() {
    TransferFunctionSpec tf;
    tf.color = {{-1.08, {0.23, 0.299, 0.754}}, {-0.4, {0.552, 0.69, 0.996}}, {0.0, {0.865, 0.865, 0.865}},
                {0.4, {0.958, 0.604, 0.482}}, {0.97, {0.706, 0.016, 0.15}}};
    tf.opacity = {{-1.08, 1.0}, {-0.5, 0.35}, {-0.15, 0.002}, {0.15, 0.002}, {0.5, 0.35}, {0.97, 1.0}};
    tf.unitDistance = 0.05;
    return tf;
}

// The colour map by linear interpolation of the control points, written out again here.
std::array<double, 3> expectedColor(const TransferFunctionSpec& tf, double s) {
    const auto& c = tf.color;
    if (s <= c.front().s) return c.front().rgb;
    if (s >= c.back().s) return c.back().rgb;
    std::size_t k = 1;
    while (c[k].s < s) ++k;
    const double w = (s - c[k - 1].s) / (c[k].s - c[k - 1].s);
    std::array<double, 3> out;
    for (int i = 0; i < 3; ++i) out[i] = c[k - 1].rgb[i] + w * (c[k].rgb[i] - c[k - 1].rgb[i]);
    return out;
}

Image8 background(int w, int h, int channels) {
    Image8 img(w, h, channels);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            unsigned char* p = img.pixel(x, y);
            for (int k = 0; k < 3; ++k) p[k] = static_cast<unsigned char>(std::lround(kBackground[k] * 255));
            if (channels == 4) p[3] = 0;
        }
    return img;
}

bool differs(const Image8& a, const Image8& b, int x, int y) {
    for (int k = 0; k < a.channels; ++k)
        if (a.pixel(x, y)[k] != b.pixel(x, y)[k]) return true;
    return false;
}

struct LegendTest : ::testing::Test {
    TextRenderer text{findFont("")};
    TransferFunctionSpec spec = cpTransferFunction();
    TransferFunction tf{spec};
};

TEST_F(LegendTest, BarPixelsAreTheTransferFunctionsColoursAtTheirValues) {
    for (auto [w, h] : {std::pair{400, 400}, std::pair{640, 480}, std::pair{3840, 2160}})
        for (Position side : {Position::Right, Position::Left, Position::Top, Position::Bottom}) {
            SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " side " + std::to_string(int(side)));
            const LegendLayout L = layoutLegend(LegendSpec{}, tf, "Cp", w, h, side, LegendAlign::Center, text);
            Image8 img = background(w, h, 3);
            drawLegend(img, L, tf, spec.unitDistance, {1, 1, 1}, kBackground, text);
            EXPECT_DOUBLE_EQ(L.lo, -1.08);
            EXPECT_DOUBLE_EQ(L.hi, 0.97);
            const int n = L.vertical ? L.bar.height() : L.bar.width();
            EXPECT_GE(n, (L.vertical ? h : w) * 0.45);
            int checked = 0;
            for (int k = 0; k < n; ++k) {
                const double v = L.valueAt(k);
                EXPECT_GT(v, L.lo);
                EXPECT_LT(v, L.hi);
                const std::array<double, 3> want = expectedColor(spec, v);
                // Across the bar's whole thickness.
                const int thickness = L.vertical ? L.bar.width() : L.bar.height();
                for (int t = 0; t < thickness; ++t) {
                    const int x = L.vertical ? L.bar.x0 + t : L.bar.x0 + k, y = L.vertical ? L.bar.y1 - 1 - k : L.bar.y0 + t;
                    for (int c = 0; c < 3; ++c) ASSERT_LE(std::fabs(img.pixel(x, y)[c] - want[c] * 255), 1.0) << "pixel " << x << "," << y;
                    ++checked;
                }
            }
            EXPECT_GT(checked, 0);
            // The low end is where it belongs: bottom of a vertical bar, left of a horizontal one.
            const std::array<double, 3> blue = expectedColor(spec, -1.08);
            const unsigned char* end = L.vertical ? img.pixel(L.bar.x0, L.bar.y1 - 1) : img.pixel(L.bar.x0, L.bar.y0);
            EXPECT_NEAR(end[2], blue[2] * 255, 2);
        }
}

TEST_F(LegendTest, LabelsAreDrawnInTheirBoxesAndNothingOutsideTheLegend) {
    for (auto [w, h] : {std::pair{400, 400}, std::pair{3840, 2160}})
        for (Position side : {Position::Right, Position::Left, Position::Top, Position::Bottom}) {
            SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " side " + std::to_string(int(side)));
            LegendSpec ls;
            ls.position = side;
            const LegendLayout L = layoutLegend(ls, tf, "Pressure coefficient Cp", w, h, side, LegendAlign::Center, text);
            const Image8 before = background(w, h, 3);
            Image8 img = before;
            drawLegend(img, L, tf, spec.unitDistance, {1, 1, 1}, kBackground, text);
            ASSERT_GE(L.ticks.size(), 3u);  // the ends and nice values between
            EXPECT_EQ(L.ticks.front().text, "-1.08");
            EXPECT_EQ(L.ticks.back().text, "0.97");
            std::vector<LegendLabel> labels = L.ticks;
            labels.push_back(L.title);
            for (const LegendLabel& l : labels) {
                int ink = 0;
                for (int y = l.box.y0; y < l.box.y1; ++y)
                    for (int x = l.box.x0; x < l.box.x1; ++x) ink += differs(img, before, x, y);
                EXPECT_GT(ink, 4) << "label " << l.text;
                // The label's box lies in the legend's and in the image.
                EXPECT_EQ(draw::overlapArea(l.box, L.box), static_cast<long long>(l.box.width()) * l.box.height()) << l.text;
            }
            EXPECT_GE(L.box.x0, 0);
            EXPECT_GE(L.box.y0, 0);
            EXPECT_LE(L.box.x1, w);
            EXPECT_LE(L.box.y1, h);
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x)
                    if (!L.box.contains(x, y)) {
                        ASSERT_FALSE(differs(img, before, x, y)) << "pixel " << x << "," << y << " outside the legend";
                    }
        }
}

TEST_F(LegendTest, TickValuesAreNiceAndInsideTheRange) {
    const std::vector<double> t = niceTicks(-1.08, 0.97, 5);
    ASSERT_EQ(t.size(), 4u);
    EXPECT_DOUBLE_EQ(t[0], -1.0);
    EXPECT_DOUBLE_EQ(t[1], -0.5);
    EXPECT_EQ(t[2], 0.0);
    EXPECT_DOUBLE_EQ(t[3], 0.5);
    const std::vector<double> u = niceTicks(1013.2, 1042.9, 5);
    ASSERT_GE(u.size(), 3u);
    for (std::size_t i = 0; i < u.size(); ++i) {
        EXPECT_GE(u[i], 1013.2);
        EXPECT_LE(u[i], 1042.9);
        if (i) {
            EXPECT_NEAR(u[i] - u[i - 1], 10.0, 1e-9);
        }
    }
    EXPECT_TRUE(niceTicks(1, 1, 5).empty());
    EXPECT_EQ(formatLabel("%.3g", 1234.5678), "1.23e+03");
    EXPECT_EQ(formatLabel("%.1f kPa", 101.325), "101.3 kPa");
}

// Cameras looking at a box from several directions, at several sizes: the legend (auto) keeps off its image.
TEST_F(LegendTest, KeepsClearOfTheMeshBoxOnScreen) {
    Bounds box;
    box.lo = {-1, -0.5, -0.25};
    box.hi = {1, 0.5, 0.25};
    struct Case {
        Vec3 eye;
        int w, h;
        bool parallel;
    };
    const Case cases[] = {{{0, -6, 2}, 640, 480, false}, {{5, 3, 4}, 400, 400, false}, {{0, 0, 6}, 1920, 1080, false},
                          {{-4, -4, -3}, 480, 640, false}, {{3, -5, 1}, 800, 600, true}};
    for (const Case& c : cases) {
        SCOPED_TRACE(std::to_string(c.eye.x) + "," + std::to_string(c.eye.y) + "," + std::to_string(c.eye.z));
        CameraSpec cam;
        cam.position = c.eye;
        cam.focalPoint = {0, 0, 0};
        cam.viewUp = std::fabs(c.eye.z) > 5 ? Vec3{0, 1, 0} : Vec3{0, 0, 1};
        cam.viewAngleDeg = 30;
        cam.parallel = c.parallel;
        cam.parallelScale = 1.6;
        const View view = makeView(cam, c.w, c.h);
        const draw::Rect onScreen = projectedBox(box, view);
        // The rectangle holds every pixel whose ray meets the box (slab test on the pixel's own ray).
        int hits = 0;
        for (int j = 0; j < c.h; j += 3)
            for (int i = 0; i < c.w; i += 3) {
                Vec3 o, d;
                view.pixelRay(i, j, o, d);
                double t0 = -1e300, t1 = 1e300;
                for (int a = 0; a < 3; ++a) {
                    const double lo = (box.lo[a] - o[a]) / d[a], hi = (box.hi[a] - o[a]) / d[a];
                    t0 = std::max(t0, std::min(lo, hi));
                    t1 = std::min(t1, std::max(lo, hi));
                }
                if (t0 <= t1 && t1 > 0) {
                    ++hits;
                    ASSERT_TRUE(onScreen.contains(i, j)) << "pixel " << i << "," << j << " sees the box outside " << onScreen.x0
                                                         << ".." << onScreen.x1 << " x " << onScreen.y0 << ".." << onScreen.y1;
                }
            }
        EXPECT_GT(hits, 0);
        const LegendLayout L = placeLegend(LegendSpec{}, tf, "Cp", c.w, c.h, LegendAvoid{{}, onScreen, {}}, text);
        EXPECT_EQ(draw::overlapArea(L.box, onScreen), 0) << "legend on side " << int(L.side);

        // Through the public entry: every pixel it changes lies in that legend's box, none in the mesh's.
        Scene scene;
        scene.field = "Cp";
        scene.width = c.w;
        scene.height = c.h;
        scene.background = kBackground;
        scene.transferFunction = spec;
        scene.annotations.legend.enabled = true;
        Annotator annotator(scene.annotations);
        const Image8 before = background(c.w, c.h, 3);
        Image8 img = before;
        annotator.annotate(img, scene, view, box);
        int changed = 0;
        for (int y = 0; y < c.h; ++y)
            for (int x = 0; x < c.w; ++x)
                if (differs(img, before, x, y)) {
                    ++changed;
                    ASSERT_TRUE(L.box.contains(x, y)) << x << "," << y;
                    ASSERT_FALSE(onScreen.contains(x, y)) << x << "," << y;
                }
        EXPECT_GT(changed, L.bar.width() * L.bar.height());
    }
}

TEST_F(LegendTest, AGivenSideIsKeptAndAnUnavoidableBoxIsCoveredAtTheLeastOverlap) {
    LegendSpec ls;
    ls.position = Position::Top;
    const LegendLayout top = placeLegend(ls, tf, "Cp", 640, 480, LegendAvoid{{}, {0, 200, 640, 480}, {}}, text);
    EXPECT_EQ(top.side, Position::Top);
    EXPECT_FALSE(top.vertical);
    EXPECT_LT(top.box.y1, 200);
    // The mesh fills the view: the legend goes where it always does first, on the right.
    const LegendLayout covered = placeLegend(LegendSpec{}, tf, "Cp", 640, 480, LegendAvoid{{}, {-100, -100, 800, 600}, {}}, text);
    EXPECT_EQ(covered.side, Position::Right);
    // A close-up (the box fills the view) whose rendered pixels lie in the right half: the legend goes left.
    LegendAvoid closeUp{{}, {-100, -100, 800, 600}, [](const draw::Rect& r) {
                            return draw::overlapArea(r, {320, 0, 640, 480});
                        }};
    EXPECT_EQ(placeLegend(LegendSpec{}, tf, "Cp", 640, 480, closeUp, text).side, Position::Left);
    // Other annotations come first: with the right half rendered and a title over the whole left side, the
    // legend hides rendered pixels rather than the title.
    closeUp.keepOff = {{0, 0, 320, 480}};
    EXPECT_EQ(draw::overlapArea(placeLegend(LegendSpec{}, tf, "Cp", 640, 480, closeUp, text).box, {0, 0, 320, 480}), 0);
    // Free only on the left: it goes there.
    const LegendLayout left = placeLegend(LegendSpec{}, tf, "Cp", 640, 480, LegendAvoid{{}, {200, -10, 650, 490}, {}}, text);
    EXPECT_EQ(left.side, Position::Left);
    EXPECT_LE(left.box.x1, 200);
}

TEST_F(LegendTest, InRgbaOutputTheBarIsOpaqueTheTextCompositedAndTheRestUntouched) {
    Scene scene;
    scene.field = "Cp";
    scene.width = 400;
    scene.height = 300;
    scene.background = kBackground;
    scene.transferFunction = spec;
    scene.annotations.legend.enabled = true;
    scene.annotations.legend.position = Position::Right;
    Annotator annotator(scene.annotations);
    CameraSpec cam;
    cam.position = {0, -6, 0};
    cam.focalPoint = {0, 0, 0};
    cam.viewUp = {0, 0, 1};
    const View view = makeView(cam, 400, 300);
    Image8 img = background(400, 300, 4);
    Bounds tiny;  // a point at the origin
    annotator.annotate(img, scene, view, tiny);
    const LegendLayout L = layoutLegend(scene.annotations.legend, tf, "Cp", 400, 300, Position::Right, LegendAlign::Center, text);
    for (int y = L.bar.y0; y < L.bar.y1; ++y)
        for (int x = L.bar.x0; x < L.bar.x1; ++x) ASSERT_EQ(img.pixel(x, y)[3], 255);
    for (int y = L.panel.y0; y < L.panel.y1; ++y)
        for (int x = L.panel.x0; x < L.panel.x1; ++x) ASSERT_EQ(img.pixel(x, y)[3], 255);
    // Text is composited "over" the transparent pixels: its alpha is its coverage, so that the antialiased
    // edges stay right on whatever the image is later laid over.
    int textPixels = 0, solid = 0;
    for (const LegendLabel& l : L.ticks)
        for (int y = l.box.y0; y < l.box.y1; ++y)
            for (int x = l.box.x0; x < l.box.x1; ++x) {
                textPixels += img.pixel(x, y)[3] > 0;
                solid += img.pixel(x, y)[3] > 160;
                if (img.pixel(x, y)[3] > 0) {
                    EXPECT_EQ(img.pixel(x, y)[0], 255) << "white text keeps its colour, un-premultiplied";
                }
            }
    EXPECT_GT(textPixels, 40);
    EXPECT_GT(solid, 10);
    for (int y = 0; y < 300; ++y)
        for (int x = 0; x < 400; ++x)
            if (!L.box.contains(x, y)) {
                ASSERT_EQ(img.pixel(x, y)[3], 0);
            }
}

// The transfer function and field are taken when the first frame is annotated (a scene may get them from the
// mesh after the annotator opened its font).
TEST_F(LegendTest, TheLegendShowsTheSceneAsItIsAtTheFirstFrame) {
    Scene scene;
    scene.annotations.legend.enabled = true;
    scene.annotations.legend.position = Position::Right;
    Annotator annotator(scene.annotations);
    scene.field = "Mach";
    scene.transferFunction.color = {{2, {0, 1, 0}}, {4, {0, 1, 0}}};  // all green, from 2 to 4
    scene.transferFunction.opacity = {{2, 0.5}};
    CameraSpec cam;
    cam.position = {0, -6, 0};
    cam.viewUp = {0, 0, 1};
    Image8 img = background(300, 200, 3);
    annotator.annotate(img, scene, makeView(cam, 300, 200), Bounds{});
    const TransferFunction green(scene.transferFunction);
    const LegendLayout L = layoutLegend(scene.annotations.legend, green, "Mach", 300, 200, Position::Right, LegendAlign::Center, text);
    EXPECT_EQ(L.ticks.front().text, "2");
    EXPECT_EQ(L.ticks.back().text, "4");
    const unsigned char* p = img.pixel((L.bar.x0 + L.bar.x1) / 2, (L.bar.y0 + L.bar.y1) / 2);
    EXPECT_EQ(p[0], 0);
    EXPECT_EQ(p[1], 255);
    EXPECT_EQ(p[2], 0);
}

TEST_F(LegendTest, NothingAskedNothingDrawnAndNoFontNeeded) {
    Scene scene;
    scene.transferFunction = spec;
    scene.annotations.font = "/no/such/font.ttf";
    Annotator annotator(scene.annotations);  // no annotation asked: the font is not even looked for
    EXPECT_FALSE(annotator.active());
    CameraSpec cam;
    cam.position = {0, -6, 0};
    cam.viewUp = {0, 0, 1};
    Image8 img = background(64, 48, 3);
    const Image8 before = img;
    annotator.annotate(img, scene, makeView(cam, 64, 48), Bounds{});
    EXPECT_EQ(img.bytes, before.bytes);
    scene.annotations.legend.enabled = true;
    EXPECT_THROW(Annotator{scene.annotations}, InputError);
}

} // namespace
} // namespace ugvr
