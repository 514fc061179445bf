// Stress: 200 frames through the threaded renderer, each with a random configuration (projectors, mergers,
// segment buffer size, merger queue length, tile size, queue order, k-d depth) and a pool so small that the
// projectors keep running dry; every image must equal the first within 1/255. Small enough for CI and for
// ThreadSanitizer (a 6^3 box grid, a 40 x 32 image).
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "test_meshes.h"
#include "ugvr/partition.h"
#include "projection/ray_segment.h"
#include "ugvr/renderer.h"
#include "ugvr/view.h"

namespace ugvr {
namespace {

const std::array<double, 3> kBackground{0.1, 0.15, 0.2};

int frameCount() {
    // UGVR_STRESS_FRAMES overrides the 200 frames (a longer soak by hand, a shorter run under a slow sanitizer).
    if (const char* s = std::getenv("UGVR_STRESS_FRAMES")) {
        const int n = std::atoi(s);
        if (n > 0) return n;
    }
    return 200;
}

TEST(Stress, RandomConfigurationsAndTinyPoolGiveTheSameImage) {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 6;
    spec.jitter = 0.15;
    spec.shuffle = true;
    const test::LinearField field{{0.4, -0.3, 0.25}, 0.1};
    const TetMesh mesh = test::boxGridMesh(spec, field);
    TransferFunctionSpec tfs;
    tfs.color = {{-1, {0.1, 0.3, 0.9}}, {0.2, {0.9, 0.9, 0.8}}, {1, {0.9, 0.2, 0.1}}};
    tfs.opacity = {{-1, 0.9}, {-0.4, 0.1}, {0.0, 0.02}, {0.35, 0.5}, {1, 1.0}};
    tfs.unitDistance = 0.6;
    const TransferFunction tf(tfs);
    const View view = makeView(test::lookAt({2.6, -3.1, 2.2}, {0, 0, 0}, {0, 0, 1}, 45), 40, 32);

    const int levelsChoice[] = {0, 2, 3, 5};
    std::vector<Partition> partitions;
    for (int l : levelsChoice) partitions.push_back(buildPartition(mesh, l));

    std::mt19937 rng(20240605);
    auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    Image first;
    const int frames = frameCount();
    int frame = 0, renderers = 0;
    std::uint64_t poolWaits = 0;
    while (frame < frames) {
        RenderOptions o;
        o.projectors = pick(1, 4);
        o.pipeline.mergers = pick(0, 4);  // 0: no merger threads, the projectors merge
        const int bufferChoice[] = {1, 2, 3, 7, 16, 64, 200, 1024};
        o.pipeline.bufferSize = bufferChoice[pick(0, 7)];
        o.pipeline.mergerQueueSize = pick(1, 6);
        o.pipeline.tileSize = 1 << pick(0, 5);
        o.queueOrder = pick(0, 1) ? QueueOrder::Alternate : QueueOrder::View;
        o.pipeline.usePool = pick(0, 7) != 0;
        // Two to five buffers in all: far fewer than projectors x mergers, so the pool keeps running dry.
        o.pipeline.poolMB = pick(2, 5) * o.pipeline.bufferSize * double(sizeof(RaySegment)) / (1024.0 * 1024.0);
        const int p = pick(0, 3);
        o.imageSpace = pick(0, 4) == 0;  // image-space bands: the threads project and merge their own rows
        o.bands.rows = pick(0, 40);
        const CellOrder cellOrders[] = {CellOrder::Auto, CellOrder::Visibility, CellOrder::KdTree};
        o.cellOrder = cellOrders[pick(0, 2)];
        const std::string config = std::string(o.imageSpace ? "image bands " + std::to_string(o.bands.rows) + " " : "") + "P" + std::to_string(o.projectors) + " M" + std::to_string(o.pipeline.mergers) + " B" +
                                   std::to_string(o.pipeline.bufferSize) + " Q" + std::to_string(o.pipeline.mergerQueueSize) + " T" +
                                   std::to_string(o.pipeline.tileSize) + (o.queueOrder == QueueOrder::Alternate ? " alt" : " view") +
                                   (o.pipeline.usePool ? "" : " nopool") + " L" + std::to_string(levelsChoice[p]) +
                                   (o.cellOrder == CellOrder::KdTree ? " kd" : o.cellOrder == CellOrder::Visibility ? " sorted" : " auto");
        Renderer renderer(partitions[p], tf, o);
        ++renderers;
        const int runs = pick(1, 3);  // several frames per renderer: threads reused, the alternate order reversed
        Image img;
        for (int r = 0; r < runs && frame < frames; ++r, ++frame) {
            FrameStats stats;
            renderer.renderFrame(view, img, &stats);
            poolWaits += stats.poolWaits;
            EXPECT_EQ(stats.anomalies, 0u) << config;
            EXPECT_EQ(stats.overlaps, 0u) << config;
            if (frame == 0) {
                first = img;
                continue;
            }
            const ImageDifference d = compareImages(img, first, kBackground);
            ASSERT_LE(d.maxAbs, 1.0) << "frame " << frame << " (" << config << ") differs from frame 0 by " << d.maxAbs << "/255";
        }
    }
    std::printf("%d frames on %d renderers, %llu pool waits\n", frames, renderers, static_cast<unsigned long long>(poolWaits));
    EXPECT_GT(poolWaits, 0u) << "the pool never ran dry: the test does not stress what it should";
    // The image is not empty: the comparison means something.
    std::size_t lit = 0;
    for (const Rgba& px : first.pixels) lit += px.a > 0.05f;
    EXPECT_GT(lit, first.pixels.size() / 4);
}

} // namespace
} // namespace ugvr
