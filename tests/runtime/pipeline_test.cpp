// The whole threaded pipeline (k-d blocks, projectors, segment buffers, pool, mergers) against analytic
// answers, and its independence from the thread/buffer configuration.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "test_meshes.h"
#include "partition/cell_blocks.h"
#include "projection/ray_segment.h"
#include "ugvr/renderer.h"
#include "ugvr/view.h"

namespace ugvr {
namespace {

using test::AnalyticBox;
using test::LinearField;

const std::array<double, 3> kBackground{0.1, 0.15, 0.2};

// Differences on pixels whose ray does not graze a box edge (there the answer jumps).
ImageDifference compareAwayFromEdges(const Image& a, const Image& b, const View& view, const std::vector<AnalyticBox>& boxes,
                                     int* compared = nullptr) {
    Image ma = a, mb = b;
    int n = 0;
    for (int j = 0; j < view.height; ++j)
        for (int i = 0; i < view.width; ++i) {
            if (test::rayGrazesBox(boxes, view, i, j, 1e-6)) {
                ma.at(i, j) = mb.at(i, j) = Rgba{};
                continue;
            }
            ++n;
        }
    if (compared) *compared = n;
    return compareImages(ma, mb, kBackground);
}

struct Scenario {
    TetMesh mesh;
    TransferFunction tf;
    LinearField field;
    std::vector<AnalyticBox> boxes, holes;
};

Scenario jitteredCube(int n, std::function<bool(int, int, int)> omit = {}) {
    Scenario s;
    s.field.gradient = {0.4, -0.3, 0.25};
    s.field.offset = 0.1;
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = n;
    spec.jitter = 0.15;
    spec.shuffle = true;
    spec.omitCell = std::move(omit);
    s.mesh = test::boxGridMesh(spec, s.field);
    // Several opacity nodes that are not colour nodes, on purpose (VTK gets those wrong; we must not).
    TransferFunctionSpec tf;
    tf.color = {{-1, {0.1, 0.3, 0.9}}, {0.2, {0.9, 0.9, 0.8}}, {1, {0.9, 0.2, 0.1}}};
    tf.opacity = {{-1, 0.9}, {-0.4, 0.1}, {0.0, 0.02}, {0.35, 0.5}, {1, 1.0}};
    tf.unitDistance = 0.6;
    s.tf = TransferFunction(tf);
    s.boxes = {{{-1, -1, -1}, {1, 1, 1}}};
    return s;
}

RenderOptions options(int p, int m, int b = 256) {
    RenderOptions o;
    o.projectors = p;
    o.pipeline.mergers = m;
    o.pipeline.bufferSize = b;
    o.pipeline.mergerQueueSize = 8;
    return o;
}

void expectAnalytic(const Scenario& s, const View& view, const RenderOptions& o, int levels) {
    FrameStats stats;
    const Image got = test::renderPipeline(s.mesh, s.tf, view, o, levels, &stats);
    const Image want = test::analyticBoxesImage(s.boxes, s.field, s.tf, view, s.holes);
    int compared = 0;
    const ImageDifference d = compareAwayFromEdges(got, want, view, s.boxes, &compared);
    EXPECT_LE(d.rmse, 0.5) << "rmse in 1/255";
    std::printf("rmse %.4f max %.4f compared %d\n", d.rmse, d.maxAbs, compared);
    EXPECT_LE(d.maxAbs, 3.0) << "max in 1/255";
    EXPECT_GT(compared, view.width * view.height / 2);
    EXPECT_EQ(stats.anomalies, 0u);
    EXPECT_EQ(stats.overlaps, 0u);
    EXPECT_GT(stats.segments, 0u);
}

RenderOptions withCellOrder(RenderOptions o, CellOrder order) {
    o.cellOrder = order;
    return o;
}

TEST(Pipeline, JitteredCubePerspectiveMatchesTheAnalyticImage) {
    const Scenario s = jitteredCube(8);
    const View view = makeView(test::lookAt({2.6, -3.1, 2.2}, {0, 0, 0}, {0, 0, 1}, 45), 120, 100);
    for (CellOrder order : {CellOrder::Auto, CellOrder::Visibility, CellOrder::KdTree})
        expectAnalytic(s, view, withCellOrder(options(2, 3), order), 4);
}

TEST(Pipeline, JitteredCubeParallelMatchesTheAnalyticImage) {
    const Scenario s = jitteredCube(6);
    const View view = makeView(test::lookAt({-3, 2, 1.5}, {0, 0, 0}, {0, 0, 1}, 30, 1.6), 90, 70);
    for (CellOrder order : {CellOrder::Visibility, CellOrder::KdTree})
        expectAnalytic(s, view, withCellOrder(options(2, 2), order), 3);
}

TEST(Pipeline, CavityIsEmpty) {
    // A 6^3 grid with the central 2^3 cells left out: a cavity with no cells in it.
    Scenario s = jitteredCube(6, [](int i, int j, int k) { return i >= 2 && i < 4 && j >= 2 && j < 4 && k >= 2 && k < 4; });
    s.holes = {{{-1.0 / 3, -1.0 / 3, -1.0 / 3}, {1.0 / 3, 1.0 / 3, 1.0 / 3}}};
    // The jitter moves the cavity's walls; regenerate without jitter so the hole is an exact box.
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 6;
    spec.shuffle = true;
    spec.omitCell = [](int i, int j, int k) { return i >= 2 && i < 4 && j >= 2 && j < 4 && k >= 2 && k < 4; };
    s.mesh = test::boxGridMesh(spec, s.field);
    s.boxes.push_back(s.holes[0]);  // its edges are edges too, for the grazing test
    Scenario analytic = s;
    analytic.boxes = {{{-1, -1, -1}, {1, 1, 1}}};
    const View view = makeView(test::lookAt({2.2, -2.9, 1.7}, {0, 0, 0}, {0, 0, 1}, 40), 100, 90);
    FrameStats stats;
    const Image got = test::renderPipeline(s.mesh, s.tf, view, options(2, 2), 3, &stats);
    const Image want = test::analyticBoxesImage(analytic.boxes, s.field, s.tf, view, s.holes);
    const ImageDifference d = compareAwayFromEdges(got, want, view, s.boxes);
    EXPECT_LE(d.rmse, 0.5);
    EXPECT_LE(d.maxAbs, 3.0);
    // And the cavity matters: without the hole the image is clearly different.
    const Image solid = test::analyticBoxesImage(analytic.boxes, s.field, s.tf, view);
    EXPECT_GT(compareAwayFromEdges(got, solid, view, s.boxes).maxAbs, 10.0);
}

TEST(Pipeline, NonConvexLShape) {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 6;
    spec.shuffle = true;
    spec.omitCell = [](int i, int j, int) { return i >= 3 && j >= 3; };
    Scenario s = jitteredCube(6);
    s.mesh = test::boxGridMesh(spec, s.field);
    s.holes = {{{0, 0, -1}, {1, 1, 1}}};
    std::vector<AnalyticBox> edges = {{{-1, -1, -1}, {1, 1, 1}}, {{0, 0, -1}, {1, 1, 1}}};
    for (const Vec3 eye : {Vec3{3, 2.5, 1.2}, Vec3{-2.5, -3, -1}}) {
        const View view = makeView(test::lookAt(eye, {0, 0, 0}, {0, 0, 1}, 40), 90, 80);
        const Image got = test::renderPipeline(s.mesh, s.tf, view, options(2, 2), 3);
        const Image want = test::analyticBoxesImage(s.boxes, s.field, s.tf, view, s.holes);
        const ImageDifference d = compareAwayFromEdges(got, want, view, edges);
        EXPECT_LE(d.rmse, 0.5);
        EXPECT_LE(d.maxAbs, 3.0);
    }
}

TEST(Pipeline, EyeInsideTheMeshIntegratesTheVolumeInFront) {
    const Scenario s = jitteredCube(8);
    for (const Vec3 eye : {Vec3{0.31, -0.42, 0.17}, Vec3{-0.8, 0.75, -0.6}}) {
        const View view = makeView(test::lookAt(eye, {0.5, 0.4, 0.3}, {0, 0, 1}, 70), 80, 64);
        expectAnalytic(s, view, options(2, 2), 4);
        expectAnalytic(s, view, withCellOrder(options(2, 2), CellOrder::Visibility), 4);
    }
    // Parallel projection with the image plane through the volume.
    const View view = makeView(test::lookAt({0.1, 0.2, 0.05}, {1, 0.5, 0.2}, {0, 0, 1}, 30, 1.3), 64, 64);
    expectAnalytic(s, view, options(1, 2), 4);
    expectAnalytic(s, view, withCellOrder(options(1, 2), CellOrder::Visibility), 4);
}

TEST(Pipeline, ImageDoesNotDependOnThreadsBuffersOrQueueOrder) {
    const Scenario s = jitteredCube(8);
    const View view = makeView(test::lookAt({2.6, -3.1, 2.2}, {0, 0, 0}, {0, 0, 1}, 45), 96, 80);
    const Image base = test::renderPipeline(s.mesh, s.tf, view, options(1, 1, 4096), 4);
    struct Config {
        int p, m, b, levels;
        QueueOrder order;
        int tile;
        CellOrder cells;
    } configs[] = {{2, 2, 16, 4, QueueOrder::View, 16, CellOrder::Visibility},
                   {3, 1, 1, 2, QueueOrder::View, 8, CellOrder::KdTree},
                   {1, 4, 333, 6, QueueOrder::Alternate, 32, CellOrder::Auto},
                   {4, 3, 64, 0, QueueOrder::View, 4, CellOrder::Visibility},
                   {2, 5, 7, 5, QueueOrder::Alternate, 16, CellOrder::Visibility},
                   // No merger threads: the projectors merge (what --threads 1 picks).
                   {1, 0, 4096, 4, QueueOrder::View, 16, CellOrder::KdTree},
                   {2, 0, 16, 4, QueueOrder::View, 16, CellOrder::Visibility},
                   {3, 0, 5, 3, QueueOrder::Alternate, 8, CellOrder::Auto}};
    for (const Config& c : configs) {
        RenderOptions o = options(c.p, c.m, c.b);
        o.queueOrder = c.order;
        o.pipeline.tileSize = c.tile;
        o.cellOrder = c.cells;
        const Partition partition = buildPartition(s.mesh, c.levels);
        Renderer renderer(partition, s.tf, o);
        for (int frame = 0; frame < 2; ++frame) {  // the alternate order runs backwards on odd frames
            const Image img = renderer.renderFrame(view);
            const ImageDifference d = compareImages(img, base, kBackground);
            EXPECT_LE(d.maxAbs, 1.0) << "P" << c.p << " M" << c.m << " B" << c.b << " L" << c.levels << " frame " << frame;
        }
    }
}

TEST(Pipeline, TinyPoolIsSlowButRight) {
    const Scenario s = jitteredCube(6);
    const View view = makeView(test::lookAt({2.6, -3.1, 2.2}, {0, 0, 0}, {0, 0, 1}, 45), 80, 64);
    const Image base = test::renderPipeline(s.mesh, s.tf, view, options(1, 1), 3);
    for (int mergers : {3, 0})
        for (bool pool : {true, false}) {
            RenderOptions o = options(3, mergers, 8);
            o.pipeline.poolMB = 1e-6;  // rounds up to the minimum of two buffers
            o.pipeline.usePool = pool;
            o.pipeline.mergerQueueSize = 1;
            FrameStats stats;
            const Image img = test::renderPipeline(s.mesh, s.tf, view, o, 3, &stats);
            EXPECT_LE(compareImages(img, base, kBackground).maxAbs, 1.0) << "M" << mergers;
            EXPECT_GT(stats.poolWaits, 0u);
            EXPECT_LE(stats.peakPoolBuffers, 2u);
        }
}

TEST(Pipeline, ThreadsAreReusedAcrossFrames) {
    const Scenario s = jitteredCube(6);
    const Partition partition = buildPartition(s.mesh, 3);
    Renderer renderer(partition, s.tf, options(2, 2, 128));
    CameraSpec cam = test::lookAt({2.6, -3.1, 2.2}, {0, 0, 0}, {0, 0, 1}, 45);
    for (int k = 0; k < 4; ++k) {
        const View view = makeView(orbitCamera(cam, 36, k), 72, 60);
        const Image img = renderer.renderFrame(view);
        const Image fresh = test::renderPipeline(s.mesh, s.tf, view, options(1, 1), 3);
        EXPECT_LE(compareImages(img, fresh, kBackground).maxAbs, 1.0) << "frame " << k;
    }
}

TEST(Pipeline, MergingKeepsFewIntervals) {
    // Front-to-back blocks and merging on arrival keep the live intervals far below the segment count.
    const Scenario s = jitteredCube(10);
    const View view = makeView(test::lookAt({2.6, -3.1, 2.2}, {0, 0, 0}, {0, 0, 1}, 45), 96, 80);
    FrameStats stats, kd;
    test::renderPipeline(s.mesh, s.tf, view, withCellOrder(options(1, 1), CellOrder::Visibility), 5, &stats);
    test::renderPipeline(s.mesh, s.tf, view, withCellOrder(options(1, 1), CellOrder::KdTree), 5, &kd);
    EXPECT_GT(stats.segmentsMergedOnArrival, stats.segments * 6 / 10);
    std::printf("segments %llu merged %llu (kd order %llu) peak live %llu\n", (unsigned long long)stats.segments,
                (unsigned long long)stats.segmentsMergedOnArrival, (unsigned long long)kd.segmentsMergedOnArrival,
                (unsigned long long)stats.peakLiveIntervals);
    EXPECT_LT(stats.peakLiveIntervals, stats.segments / 5);
    // Inside a block a visibility order brings every ray's segments front to back: more of them join the
    // interval at the back at once than in the blocks' centroid order.
    EXPECT_EQ(kd.segments, stats.segments);
    EXPECT_GT(stats.segmentsMergedOnArrival, kd.segmentsMergedOnArrival);
}

} // namespace
} // namespace ugvr

namespace ugvr {
namespace {

TEST(Pipeline, ClippedRegionsCompositeToTheWholeImage) {
    // Sort-last: two renderers each clip to one half of the box (split at x = 0.1, through cells); compositing
    // the halves front to back gives the whole image.
    const Scenario s = jitteredCube(6);
    const Vec3 eye{2.6, -3.1, 2.2};
    const View view = makeView(test::lookAt(eye, {0, 0, 0}, {0, 0, 1}, 45), 90, 72);
    const Image whole = test::renderPipeline(s.mesh, s.tf, view, options(2, 2), 3);
    RenderOptions lo = options(1, 2), hi = options(2, 1);
    lo.clipToBox = hi.clipToBox = true;
    lo.clipBox = {{-2, -2, -2}, {0.1, 2, 2}};
    hi.clipBox = {{0.1, -2, -2}, {2, 2, 2}};
    const Image a = test::renderPipeline(s.mesh, s.tf, view, lo, 3);
    const Image b = test::renderPipeline(s.mesh, s.tf, view, hi, 3);
    Image composed(view.width, view.height);
    for (std::size_t i = 0; i < composed.pixels.size(); ++i)
        composed.pixels[i] = over(b.pixels[i], a.pixels[i]);  // the eye is at x > 0.1: the high half is in front
    EXPECT_LE(compareImages(composed, whole, kBackground).maxAbs, 1.0);
    // Each half alone is clearly not the whole.
    EXPECT_GT(compareImages(a, whole, kBackground).maxAbs, 10.0);
    EXPECT_GT(compareImages(b, whole, kBackground).maxAbs, 10.0);
}

} // namespace
} // namespace ugvr

namespace ugvr {
namespace {

TEST(Pipeline, SkippingInvisibleBlocksLeavesTheImageUnchanged) {
    // Opacity zero for s < 0.2: the blocks on that side of the linear field are skipped, the image is the same.
    Scenario s = jitteredCube(8);
    TransferFunctionSpec spec;
    spec.color = {{-1, {0.2, 0.4, 0.9}}, {1, {0.9, 0.3, 0.2}}};
    spec.opacity = {{0.2, 0.0}, {1.0, 0.9}};
    spec.unitDistance = 0.5;
    s.tf = TransferFunction(spec);
    const View view = makeView(test::lookAt({2.6, -3.1, 2.2}, {0, 0, 0}, {0, 0, 1}, 45), 80, 64);
    RenderOptions on = options(2, 2), off = options(2, 2);
    off.skipInvisibleBlocks = false;
    FrameStats a, b;
    const Image skipped = test::renderPipeline(s.mesh, s.tf, view, on, 5, &a);
    const Image full = test::renderPipeline(s.mesh, s.tf, view, off, 5, &b);
    EXPECT_GT(a.blocksSkipped, 0u);
    EXPECT_LT(a.segments, b.segments);
    EXPECT_LE(compareImages(skipped, full, kBackground).maxAbs, 1.0);
}

} // namespace
} // namespace ugvr

namespace ugvr {
namespace {

// Image-space parallelism: threads take bands of rows, project every block over their band and merge their own.
RenderOptions imageSpace(int threads, int bandRows) {
    RenderOptions o;
    o.projectors = threads;
    o.pipeline.mergers = 0;
    o.imageSpace = true;
    o.bands.rows = bandRows;
    return o;
}

TEST(PipelineImageSpace, MatchesTheAnalyticImages) {
    const Scenario s = jitteredCube(8);
    expectAnalytic(s, makeView(test::lookAt({2.6, -3.1, 2.2}, {0, 0, 0}, {0, 0, 1}, 45), 120, 100), imageSpace(2, 7), 4);
    expectAnalytic(s, makeView(test::lookAt({-3, 2, 1.5}, {0, 0, 0}, {0, 0, 1}, 30, 1.6), 90, 70), imageSpace(3, 0), 3);
    // The eye inside the mesh: every block straddles or surrounds the eye, so every band projects them.
    expectAnalytic(s, makeView(test::lookAt({0.31, -0.42, 0.17}, {0.5, 0.4, 0.3}, {0, 0, 1}, 70), 80, 64), imageSpace(2, 5), 4);
    expectAnalytic(s, makeView(test::lookAt({0.31, -0.42, 0.17}, {0.5, 0.4, 0.3}, {0, 0, 1}, 70), 80, 64),
                   withCellOrder(imageSpace(2, 5), CellOrder::Visibility), 4);
}

TEST(PipelineImageSpace, OrderAcrossBlocksBringsEveryRayFrontToBack) {
    // A convex mesh in 32 blocks: ordered across blocks (CrossBlockOrder), every ray's segments arrive front to
    // back, so each pixel keeps one interval and every segment but its first joins it on arrival. Block by block
    // (the fixed queue keeps the blocks' own orders) rays crossing from block to block arrive out of order, and
    // fewer segments join on arrival.
    const Scenario s = jitteredCube(10);
    const struct {
        const char* what;
        View view;
    } views[] = {
        {"close-up", makeView(test::lookAt({1.3, -1.6, 1.1}, {0, 0, 0}, {0, 0, 1}, 45), 96, 80)},
        {"eye inside", makeView(test::lookAt({0.31, -0.42, 0.17}, {0.5, 0.4, 0.3}, {0, 0, 1}, 70), 80, 64)},
    };
    for (const auto& v : views)
        for (int threads : {1, 2}) {
            FrameStats across, blockwise;
            RenderOptions o = withCellOrder(imageSpace(threads, 0), CellOrder::Visibility);
            const Image a = test::renderPipeline(s.mesh, s.tf, v.view, o, 5, &across);
            o.queueOrder = QueueOrder::Alternate;
            const Image b = test::renderPipeline(s.mesh, s.tf, v.view, o, 5, &blockwise);
            EXPECT_EQ(across.segments, blockwise.segments) << v.what;
            EXPECT_GT(across.segments, 100000u) << v.what;
            EXPECT_EQ(across.segmentsMergedOnArrival + across.peakLiveIntervals, across.segments) << v.what << ", " << threads;
            EXPECT_LT(blockwise.segmentsMergedOnArrival, across.segmentsMergedOnArrival) << v.what;
            EXPECT_LE(compareImages(a, b, kBackground).maxAbs, 1.0) << v.what;
        }
}

TEST(PipelineImageSpace, SameSegmentsAndImageAsTheProjectorMergerPipeline) {
    // A band only leaves pixels out, it never changes which pixels a tetrahedron covers: the same segments,
    // none lost or doubled at band edges, whatever the band height and thread count.
    const Scenario s = jitteredCube(8);
    const View view = makeView(test::lookAt({2.6, -3.1, 2.2}, {0, 0, 0}, {0, 0, 1}, 45), 96, 80);
    FrameStats objectStats;
    const Image base = test::renderPipeline(s.mesh, s.tf, view, options(1, 1, 4096), 4, &objectStats);
    for (int threads : {1, 2, 4})
        for (int rows : {1, 3, 16, 80, 200, 0}) {
            const Partition partition = buildPartition(s.mesh, 4);
            RenderOptions o = imageSpace(threads, rows);
            o.queueOrder = rows == 3 ? QueueOrder::Alternate : QueueOrder::View;
            o.cellOrder = rows == 16 ? CellOrder::KdTree : (rows % 2 ? CellOrder::Visibility : CellOrder::Auto);
            Renderer renderer(partition, s.tf, o);
            for (int frame = 0; frame < 2; ++frame) {
                FrameStats st;
                const Image img = renderer.renderFrame(view, &st);
                EXPECT_EQ(st.segments, objectStats.segments) << threads << " threads, " << rows << " rows";
                EXPECT_EQ(st.tets, objectStats.tets);
                EXPECT_LE(compareImages(img, base, kBackground).maxAbs, 1.0) << threads << " threads, " << rows << " rows";
                EXPECT_EQ(st.anomalies, 0u);
                EXPECT_LE(st.peakPoolBuffers, static_cast<std::uint64_t>(threads));  // no shared pool, one buffer each
            }
        }
}

// A dense medium for early ray termination: most of every ray lies behind a nearly opaque front.
Scenario denseCube() {
    Scenario s = jitteredCube(10);
    TransferFunctionSpec spec;
    spec.color = {{-1, {0.1, 0.3, 0.9}}, {0.2, {0.9, 0.9, 0.8}}, {1, {0.9, 0.2, 0.1}}};
    spec.opacity = {{-1, 1.0}, {0.0, 0.6}, {1, 1.0}};
    spec.unitDistance = 0.05;
    s.tf = TransferFunction(spec);
    return s;
}
View closeToAFace() { return makeView(test::lookAt({0.05, -1.6, 0.1}, {0, 0, 0}, {0, 0, 1}, 60), 64, 64); }

TEST(PipelineImageSpace, EarlyTerminationLeavesTheImageUnchanged) {
    // A dense medium: most of every ray lies behind a nearly opaque front. Dropping it (segments in the
    // mergers, whole tetrahedra and blocks in the bands) must keep the analytic image and stay within 1/255 of
    // the image without early termination, in every mode; and it must actually drop something.
    const Scenario s = denseCube();
    const View outside = makeView(test::lookAt({2.6, -3.1, 2.2}, {0, 0, 0}, {0, 0, 1}, 45), 96, 80);
    const View inside = makeView(test::lookAt({0.31, -0.42, 0.17}, {0.5, 0.4, 0.3}, {0, 0, 1}, 70), 80, 64);
    const View parallel = makeView(test::lookAt({-3, 2, 1.5}, {0, 0, 0}, {0, 0, 1}, 30, 1.6), 90, 70);
    // Close to a face: the cube fills the image, so whole blocks' footprints turn opaque and blocks are skipped.
    const View close = closeToAFace();
    for (const View* view : {&outside, &inside, &parallel, &close}) {
        RenderOptions exactOptions = options(2, 2);
        exactOptions.earlyTermination = false;
        FrameStats exactStats;
        const Image exact = test::renderPipeline(s.mesh, s.tf, *view, exactOptions, 5, &exactStats);
        EXPECT_EQ(exactStats.segmentsTerminated, 0u);
        for (RenderOptions o : {options(2, 2), options(3, 0), imageSpace(2, 7), withCellOrder(imageSpace(1, 0), CellOrder::KdTree)}) {
            ASSERT_TRUE(o.earlyTermination) << "the default";
            FrameStats st;
            expectAnalytic(s, *view, o, 5);
            const Image img = test::renderPipeline(s.mesh, s.tf, *view, o, 5, &st);
            EXPECT_LE(compareImages(img, exact, kBackground).maxAbs, 1.0);
            EXPECT_GT(st.segmentsTerminated, exactStats.segments / 10) << (o.imageSpace ? "image" : "object");
            if (o.imageSpace && view != &inside) {  // hidden tetrahedra are not even projected
                EXPECT_GT(st.tetsHidden, 0u);
            }
            // Whole blocks are skipped where the bands take blocks in their own orders (the tree's order here; in
            // the order across blocks, which auto picks for this close view, hidden tetrahedra one by one).
            if (o.imageSpace && view == &close && o.cellOrder == CellOrder::KdTree) {
                EXPECT_GT(st.blocksOccluded, 0u);
            }
            // The paper's alternating queue: every other frame takes the blocks back to front, so the far side
            // turns opaque first and what arrives in front of it later must not be taken as hidden.
            o.queueOrder = QueueOrder::Alternate;
            const Partition partition = buildPartition(s.mesh, 5);
            Renderer renderer(partition, s.tf, o);
            for (int frame = 0; frame < 2; ++frame)
                EXPECT_LE(compareImages(renderer.renderFrame(*view), exact, kBackground).maxAbs, 1.0) << "frame " << frame;
        }
    }
}

TEST(PipelineObjectSpace, ProjectorsSkipWhatTheMergersFoundOpaque) {
    // The projector / merger pipeline: merger threads publish each pixel's opaque depth as they find it, and
    // projectors skip blocks and tetrahedra behind it. A pool of a few small buffers keeps the projector from
    // running far ahead of the merging (it helps merge when the pool is dry), so that the dense cube's front
    // is known opaque before its back is projected, whatever the scheduling. The image stays within 1/255 of
    // the one without early termination, in every frame (the alternating queue included).
    const Scenario s = denseCube();
    const View close = closeToAFace();
    RenderOptions exactOptions = options(1, 1);
    exactOptions.earlyTermination = false;
    const Image exact = test::renderPipeline(s.mesh, s.tf, close, exactOptions, 5);
    for (const QueueOrder order : {QueueOrder::View, QueueOrder::Alternate}) {
        RenderOptions o = options(1, 1, 64);
        o.pipeline.mergerQueueSize = 1;
        o.pipeline.poolMB = 4.0 * 64 * sizeof(RaySegment) / (1024.0 * 1024.0);  // four buffers
        o.queueOrder = order;
        const Partition partition = buildPartition(s.mesh, 5);
        Renderer renderer(partition, s.tf, o);
        for (int frame = 0; frame < 2; ++frame) {
            FrameStats st;
            const Image img = renderer.renderFrame(close, &st);
            EXPECT_LE(compareImages(img, exact, kBackground).maxAbs, 1.0) << "frame " << frame;
            if (order == QueueOrder::View) {  // front to back: the front turns opaque first
                EXPECT_GT(st.tetsHidden + st.blocksOccluded, 0u) << "frame " << frame;
                EXPECT_GT(st.blocksOccluded, 0u) << "frame " << frame;
            }
        }
    }
}

TEST(PipelineImageSpace, ClipsAndSkipsLikeTheProjectorMergerPipeline) {
    const Scenario s = jitteredCube(6);
    const View view = makeView(test::lookAt({2.6, -3.1, 2.2}, {0, 0, 0}, {0, 0, 1}, 45), 90, 72);
    RenderOptions object = options(2, 2), image = imageSpace(2, 9);
    object.clipToBox = image.clipToBox = true;
    object.clipBox = image.clipBox = {{-2, -2, -2}, {0.1, 2, 2}};
    EXPECT_LE(compareImages(test::renderPipeline(s.mesh, s.tf, view, image, 3),
                            test::renderPipeline(s.mesh, s.tf, view, object, 3), kBackground).maxAbs, 1.0);

    Scenario t = jitteredCube(8);
    TransferFunctionSpec spec;
    spec.color = {{-1, {0.2, 0.4, 0.9}}, {1, {0.9, 0.3, 0.2}}};
    spec.opacity = {{0.2, 0.0}, {1.0, 0.9}};
    spec.unitDistance = 0.5;
    t.tf = TransferFunction(spec);
    FrameStats a, b;
    const Image skipped = test::renderPipeline(t.mesh, t.tf, view, imageSpace(2, 0), 5, &a);
    const Image full = test::renderPipeline(t.mesh, t.tf, view, options(2, 2), 5, &b);
    EXPECT_GT(a.blocksSkipped, 0u);
    EXPECT_EQ(a.blocksSkipped, b.blocksSkipped);
    EXPECT_LE(compareImages(skipped, full, kBackground).maxAbs, 1.0);
}

} // namespace
} // namespace ugvr
