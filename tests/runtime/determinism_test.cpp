// The same scene and options give the same image, to the bit, on every run: whatever the threads' timing, in
// every strategy and thread layout (more threads than cores included, where the timing varies most), with and
// without early ray termination and opaque surfaces. The pipeline's mergers take buffers from several
// projectors in whatever order they come, and merge them in the frame's job order (docs/architecture.md).
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_meshes.h"
#include "ugvr/renderer.h"
#include "ugvr/surface.h"
#include "ugvr/view.h"

namespace ugvr {
namespace {

// A jittered, shuffled box grid with a cavity (its walls are the surfaces), dense enough that rays turn opaque
// (early ray termination drops segments) but not everywhere.
struct Scene {
    TetMesh mesh;
    TransferFunction tf;
    SurfaceMesh walls;
};

Scene cubeWithCavity() {
    Scene s;
    test::LinearField field;
    field.gradient = {0.4, -0.3, 0.25};
    field.offset = 0.1;
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 9;
    spec.jitter = 0.15;
    spec.shuffle = true;
    spec.omitCell = [](int i, int j, int k) { return i >= 3 && i <= 5 && j >= 3 && j <= 5 && k >= 3 && k <= 5; };
    s.mesh = test::boxGridMesh(spec, field);
    TransferFunctionSpec tf;
    tf.color = {{-1, {0.1, 0.3, 0.9}}, {0.2, {0.9, 0.9, 0.8}}, {1, {0.9, 0.2, 0.1}}};
    tf.opacity = {{-1, 0.9}, {-0.3, 0.2}, {0.1, 0.05}, {0.4, 0.6}, {1, 1.0}};
    tf.unitDistance = 0.15;
    s.tf = TransferFunction(tf);
    s.walls = extractBoundary(s.mesh, BoundaryFaces::Walls);
    return s;
}

struct Layout {
    std::string name;
    RenderOptions options;
};

std::vector<Layout> layouts() {
    std::vector<Layout> all;
    for (int threads : {1, 2, 3, 5}) {
        RenderOptions o;
        o.imageSpace = true;
        o.projectors = threads;
        o.pipeline.mergers = 0;
        all.push_back({"bands T" + std::to_string(threads), o});
    }
    struct Pipeline {
        int projectors, mergers;
    };
    for (const Pipeline p : {Pipeline{1, 1}, Pipeline{1, 2}, Pipeline{2, 0}, Pipeline{2, 1}, Pipeline{3, 2}, Pipeline{4, 1}, Pipeline{5, 3}}) {
        RenderOptions o;
        o.projectors = p.projectors;
        o.pipeline.mergers = p.mergers;
        o.pipeline.bufferSize = 64;  // many hand-offs a frame, each a chance for another order
        o.pipeline.tileSize = 8;
        all.push_back({"pipeline P" + std::to_string(p.projectors) + " M" + std::to_string(p.mergers), o});
    }
    // A pool of a few buffers: projectors hand in part-filled ones (buffers cut wherever the pool ran dry).
    RenderOptions tiny;
    tiny.projectors = 3;
    tiny.pipeline.mergers = 2;
    tiny.pipeline.bufferSize = 32;
    tiny.pipeline.poolMB = 6.0 * 32 * 20 / (1024.0 * 1024.0);  // six buffers of 20-byte segments
    tiny.pipeline.mergerQueueSize = 2;
    all.push_back({"pipeline P3 M2, six buffers", tiny});
    return all;
}

bool sameBits(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(Rgba)) == 0;
}

int pixelsDiffering(const Image& a, const Image& b) {
    int n = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) n += std::memcmp(&a.pixels[i], &b.pixels[i], sizeof(Rgba)) != 0;
    return n;
}

TEST(Determinism, RepeatedRendersAreBitIdenticalInEveryLayout) {
    const Scene s = cubeWithCavity();
    ASSERT_GT(s.walls.triangles.size(), 0u);
    const Partition partition = buildPartition(s.mesh, 5);
    const View view = makeView(test::lookAt({2.2, -2.7, 1.9}, {0, 0, 0}, {0, 0, 1}, 45), 96, 80);
    SurfacesSpec shading;
    shading.color = {0.9, 0.6, 0.3};
    constexpr int kRenderers = 2, kFrames = 3;
    for (const bool surfaces : {false, true})
        for (const bool early : {true, false})
            for (Layout layout : layouts()) {
                layout.options.earlyTermination = early;
                const std::string what = layout.name + (early ? "" : ", no early termination") + (surfaces ? ", walls" : "");
                Image first;
                std::uint64_t terminated = 0;
                for (int r = 0; r < kRenderers; ++r) {
                    Renderer renderer(partition, s.tf, layout.options);
                    if (surfaces) renderer.setSurfaces(&s.walls, shading);
                    for (int f = 0; f < kFrames; ++f) {
                        FrameStats stats;
                        const Image img = renderer.renderFrame(view, &stats);
                        terminated += stats.segmentsTerminated;
                        if (r == 0 && f == 0) {
                            first = img;
                            continue;
                        }
                        EXPECT_TRUE(sameBits(img, first))
                            << what << ": renderer " << r << " frame " << f << ", " << pixelsDiffering(img, first) << " pixels differ";
                    }
                }
                if (early && !surfaces) {
                    EXPECT_GT(terminated, 0u) << what << ": the scene must exercise early termination";
                }
            }
}

} // namespace
} // namespace ugvr
