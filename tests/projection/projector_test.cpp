// The scan-conversion kernel on its own: every pixel ray through a conforming tetrahedral box must be cut
// into segments that meet exactly (bit-identical depths on shared faces), cover the box's depth range with
// no gap or overlap (watertight), including rays through shared faces, edges and vertices.
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "projection/block_culling.h"
#include "projection/tet_projector.h"
#include "test_meshes.h"
#include "partition/cell_blocks.h"

namespace ugvr {
namespace {

// Each pixel's segments in arrival order (a SegmentConsumer, through StagedSink).
struct CollectingSink {
    int width;
    std::map<std::uint32_t, std::vector<RaySegment>> byPixel;
    void take(int row, int col, const RaySegment& s) {
        EXPECT_EQ(s.pixel, static_cast<std::uint32_t>(row) * width + col);
        byPixel[s.pixel].push_back(s);
    }
    bool mayHide() const { return false; }
    bool hidden(int, int, int, int, float) const { return false; }
};

// A box of n^3 cubes, six tetrahedra each, vertices jittered and numbered at random.
template <class Field>
TetMesh jitteredShuffledBox(int n, Field field) {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = n;
    spec.jitter = 0.15;
    spec.shuffle = true;
    return test::boxGridMesh(spec, field);
}

CollectingSink projectAll(const TetMesh& mesh, const View& view, int levels) {
    const Partition partition = buildPartition(mesh, levels);
    const ProjectionSetup setup = makeProjectionSetup(view, 10.0);
    TetProjector projector;
    CollectingSink sink{view.width, {}};
    StagedSink<CollectingSink> staged(sink, view.width);
    for (const CellBlock& b : partition.blocks()) projector.projectBlock(b, setup, staged);
    EXPECT_EQ(projector.counters.anomalies, 0u);
    return sink;
}

// Checks that each pixel's segments chain exactly: sorted by entry, each one's exit is the next one's entry.
// Returns the number of pixels with a gap or overlap.
int brokenChains(const CollectingSink& sink, int* pixelsWithSegments = nullptr) {
    int broken = 0, covered = 0;
    for (const auto& [pixel, segs] : sink.byPixel) {
        auto s = segs;
        std::sort(s.begin(), s.end(), [](const RaySegment& a, const RaySegment& b) { return a.depthIn < b.depthIn; });
        ++covered;
        for (std::size_t i = 1; i < s.size(); ++i)
            if (s[i].depthIn != s[i - 1].depthOut || s[i].scalarIn != s[i - 1].scalarOut) {
                if (broken < 3) {
                    std::ostringstream text;  // not "[" + std::to_string(...): GCC 12 warns falsely (-Wrestrict)
                    for (const auto& x : s)
                        text << "[" << x.depthIn << "," << x.depthOut << " s " << x.scalarIn << "," << x.scalarOut << "] ";
                    ADD_FAILURE() << "pixel " << pixel << ": " << text.str();
                }
                ++broken;
                break;
            }
    }
    if (pixelsWithSegments) *pixelsWithSegments = covered;
    return broken;
}

TEST(TetProjector, SegmentsChainExactlyThroughAJitteredBox) {
    const TetMesh mesh = jitteredShuffledBox(7, [](double x, double y, double z) { return x + 2 * y - z; });
    const View view = makeView(test::lookAt({3.1, -2.2, 4.3}, {0.05, 0.1, 0}, {0, 0, 1}, 40), 96, 80);
    for (int levels : {0, 3}) {
        int covered = 0;
        const CollectingSink sink = projectAll(mesh, view, levels);
        EXPECT_EQ(brokenChains(sink, &covered), 0) << "levels " << levels;
        EXPECT_GT(covered, 96 * 80 / 4);
    }
}

// Early ray termination rests on two lower bounds of segment depth: the projector's per tetrahedron (asked
// through Sink::hidden just before the tetrahedron's pixels) and nearestRayDepth per block. Every segment must
// lie at or beyond both, and inside the window the projector asked about; and end by farthestRayDepth of its
// block (the image bands skip the surface tests of a block ending before every surface over it).
// Consumed through a StagedSink of one segment, so that every segment arrives before the next tetrahedron's question.
struct BoundCheckingSink {
    int width;
    mutable PixelWindow window{0, -1, 0, -1};
    mutable float tetBound = 0;
    float blockBound = 0, blockFarBound = 0;
    mutable int asked = 0;
    int segments = 0, belowTet = 0, belowBlock = 0, beyondBlock = 0, outsideWindow = 0;
    double slackSum = 0;  // how far the first segment of each tetrahedron lies behind its bound (tightness)
    mutable bool firstOfTet = false;
    bool mayHide() const { return true; }
    bool hidden(int r0, int r1, int c0, int c1, float depth) const {
        window = {r0, r1, c0, c1};
        tetBound = depth;
        ++asked;
        firstOfTet = true;
        return false;
    }
    void take(int row, int col, const RaySegment& s) {
        const float dIn = s.depthIn;
        ++segments;
        belowTet += dIn < tetBound;
        belowBlock += dIn < blockBound;
        beyondBlock += s.depthOut > blockFarBound;
        outsideWindow += row < window.row0 || row > window.row1 || col < window.col0 || col > window.col1;
        if (firstOfTet) slackSum += (dIn - tetBound) / dIn;
        firstOfTet = false;
    }
};

TEST(TetProjector, SegmentsLieBehindTheEarlyTerminationBounds) {
    const TetMesh mesh = jitteredShuffledBox(6, [](double x, double y, double z) { return x + y + z; });
    const Partition partition = buildPartition(mesh, 3);
    for (const View& view : {makeView(test::lookAt({3.1, -2.2, 4.3}, {0.05, 0.1, 0}, {0, 0, 1}, 40), 96, 80),
                             makeView(test::lookAt({-3, 2, 1.5}, {0, 0, 0}, {0, 0, 1}, 30, 1.6), 90, 70),
                             makeView(test::lookAt({0.05, -1.6, 0.1}, {0, 0, 0}, {0, 0, 1}, 60), 64, 64)}) {
        const ProjectionSetup setup = makeProjectionSetup(view, 10.0);
        TetProjector projector;
        BoundCheckingSink sink{view.width};
        StagedSink<BoundCheckingSink, 1> staged(sink, view.width);
        for (const CellBlock& b : partition.blocks()) {
            sink.blockBound = nearestRayDepth(b.bounds, view);
            sink.blockFarBound = farthestRayDepth(b.bounds, view);
            projector.projectBlock(b, setup, staged);
        }
        EXPECT_GT(sink.segments, 1000);
        EXPECT_EQ(projector.counters.tetsHidden, 0u);
        EXPECT_EQ(sink.belowTet, 0);
        EXPECT_EQ(sink.belowBlock, 0);
        EXPECT_EQ(sink.beyondBlock, 0);
        EXPECT_EQ(sink.outsideWindow, 0);
        EXPECT_EQ(static_cast<std::uint64_t>(sink.asked), projector.counters.tetsWithPixels + projector.counters.tetsHidden);
        EXPECT_LT(sink.slackSum / sink.asked, 0.25) << "a bound far in front of the tetrahedra would hide nothing";
    }
    // The eye inside a box: no bound at all.
    const View inside = makeView(test::lookAt({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, 60), 8, 8);
    EXPECT_EQ(nearestRayDepth(Bounds{{-1, -1, -1}, {1, 1, 1}}, inside), 0.0f);
    EXPECT_NEAR(nearestRayDepth(Bounds{{3, -1, -1}, {4, 1, 1}}, inside), 3.0f, 1e-4);
    EXPECT_NEAR(farthestRayDepth(Bounds{{3, -1, -1}, {4, 1, 1}}, inside), std::sqrt(18.0), 1e-4);
    EXPECT_GE(farthestRayDepth(Bounds{{3, -1, -1}, {4, 1, 1}}, inside), std::sqrt(18.0));
}

TEST(TetProjector, PixelCentresOnSharedFacesEdgesAndVerticesAreCountedOnce) {
    // An unjittered grid seen along an axis in parallel projection, shifted so pixel centres fall exactly on
    // grid lines and on the cubes' diagonal faces: every tie rule is exercised.
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 4;
    spec.shuffle = true;  // random vertex numbering: edges' canonical directions point every way
    const TetMesh mesh = test::boxGridMesh(spec, [](double, double, double) { return 1.0; });
    for (int axis = 0; axis < 3; ++axis) {
        Vec3 eye{0.03125, 0.03125, 0.03125}, up{0, 0, 1};
        if (axis == 0) eye.x = 5;
        if (axis == 1) eye.y = -5;
        if (axis == 2) {
            eye.z = 5;
            up = {0, 1, 0};
        }
        Vec3 focal = eye;
        if (axis == 0) focal.x = 0;
        if (axis == 1) focal.y = 0;
        if (axis == 2) focal.z = 0;
        // 32 pixels over [-1, 1] shifted by half a pixel: centres every 1/16 on the grid lines (1/2 apart) and diagonals.
        const View view = makeView(test::lookAt(eye, focal, up, 30, 1.0), 32, 32);
        const CollectingSink sink = projectAll(mesh, view, 2);
        int covered = 0;
        EXPECT_EQ(brokenChains(sink, &covered), 0) << "axis " << axis;
        // Each covered pixel: the chain spans the full depth of the box, exactly once.
        for (const auto& [pixel, segs] : sink.byPixel) {
            double total = 0;
            for (const auto& s : segs) total += double(s.depthOut) - double(s.depthIn);
            EXPECT_NEAR(total, 2.0, 1e-5) << "axis " << axis << " pixel " << pixel;
        }
        // Pixels strictly inside the box's silhouette must all be covered; here 30 x 30 at least.
        EXPECT_GE(covered, 31 * 31) << "axis " << axis;
    }
}

TEST(TetProjector, EyeInsideTheMeshStartsSegmentsAtTheEye) {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 5;
    spec.jitter = 0.15;
    const TetMesh mesh = test::boxGridMesh(spec, [](double x, double, double) { return x; });
    const View view = makeView(test::lookAt({0.13, -0.21, 0.07}, {1, 0.3, 0.2}, {0, 0, 1}, 60), 64, 48);
    const CollectingSink sink = projectAll(mesh, view, 2);
    EXPECT_EQ(brokenChains(sink), 0);
    // Every pixel sees the volume from the eye: its chain starts at depth 0.
    EXPECT_EQ(sink.byPixel.size(), 64u * 48u);
    for (const auto& [pixel, segs] : sink.byPixel) {
        float first = INFINITY;
        for (const auto& s : segs) first = std::min(first, s.depthIn);
        EXPECT_EQ(first, 0.0f) << "pixel " << pixel;
    }
}

// The block tree's front-to-back order, listed (frontToBackOrder, frontToBackChunks), is the tree's definition
// walked by recursion: at every split the child on the eye's side first (perspective) or the side the view comes
// from (parallel), a leaf's tetrahedra in their stored order; and the list is exactly the block's length.
TEST(BlockOrder, ListsTheTreesLeavesNearestFirst) {
    const TetMesh mesh = jitteredShuffledBox(9, [](double x, double y, double z) { return x + y + z; });
    const Partition partition = buildPartition(mesh, 2);
    for (const View& view : {makeView(test::lookAt({3.1, -2.2, 4.3}, {0.05, 0.1, 0}, {0, 0, 1}, 40), 96, 80),
                             makeView(test::lookAt({-3, 2, 1.5}, {0, 0, 0}, {0, 0, 1}, 30, 1.6), 90, 70),
                             makeView(test::lookAt({0.1, -0.2, 0.05}, {1, 0.5, 0.2}, {0, 0, 1}, 70), 80, 64)}) {
        for (const CellBlock& b : partition.blocks()) {
            ASSERT_FALSE(b.tree.empty());
            std::vector<std::uint32_t> expected;
            auto walk = [&](auto&& self, std::int32_t i) -> void {
                const BlockNode& n = b.tree[static_cast<std::size_t>(i)];
                if (n.axis < 0) {
                    for (std::uint32_t t = n.begin; t < n.end; ++t) expected.push_back(t);
                    return;
                }
                const bool lowerFirst = view.parallel ? view.forward[n.axis] > 0 : view.eye[n.axis] < n.split;
                self(self, n.child[lowerFirst ? 0 : 1]);
                self(self, n.child[lowerFirst ? 1 : 0]);
            };
            walk(walk, 0);
            ASSERT_EQ(expected.size(), b.tetCount());
            std::vector<std::uint32_t> order(3, 7), chunked;  // (a list that was longer or shorter before)
            std::vector<OrderChunk> chunks;
            frontToBackOrder(b, view, order);
            EXPECT_EQ(order, expected);
            frontToBackOrder(b, view, order);  // again into the same list
            EXPECT_EQ(order, expected);
            frontToBackChunks(b, view, chunked, chunks);
            EXPECT_EQ(chunked, expected);
        }
    }
}

// Image-space bands skip the chunks of a block that cannot reach their rows (runtime/image_space_bands.cpp), so a
// chunk must list exactly a run of the block's tree order, and its footprint must hold every segment its
// tetrahedra emit.
TEST(BlockChunks, RunsOfTheTreeOrderWhoseFootprintsHoldTheirSegments) {
    const TetMesh mesh = jitteredShuffledBox(9, [](double x, double y, double z) { return x + y + z; });
    for (int levels : {0, 2}) {
        const Partition partition = buildPartition(mesh, levels);
        for (const View& view : {makeView(test::lookAt({3.1, -2.2, 4.3}, {0.05, 0.1, 0}, {0, 0, 1}, 40), 96, 80),
                                 makeView(test::lookAt({-3, 2, 1.5}, {0, 0, 0}, {0, 0, 1}, 30, 1.6), 90, 70),
                                 makeView(test::lookAt({0.1, -0.2, 0.05}, {1, 0.5, 0.2}, {0, 0, 1}, 70), 80, 64)}) {
            const ProjectionSetup setup = makeProjectionSetup(view, 10.0);
            std::size_t chunksSeen = 0;
            for (const CellBlock& b : partition.blocks()) {
                std::vector<std::uint32_t> tree, order;
                std::vector<OrderChunk> chunks;
                frontToBackOrder(b, view, tree);
                frontToBackChunks(b, view, order, chunks);
                ASSERT_EQ(order, tree);
                ASSERT_EQ(chunks.size(), b.chunkBounds.size());
                std::vector<int> seen(chunks.size(), 0);
                std::uint32_t at = 0;
                for (const OrderChunk& c : chunks) {
                    ASSERT_EQ(c.begin, at) << "chunks follow each other through the order";
                    ASSERT_GT(c.end, c.begin);
                    EXPECT_LE(c.end - c.begin, kChunkTets);
                    at = c.end;
                    ++seen[c.chunk];
                    const Bounds& box = b.chunkBounds[c.chunk];
                    for (std::uint32_t i = c.begin; i < c.end; ++i)
                        for (int k = 0; k < 4; ++k) {
                            const std::size_t v = b.tetVertices16[4 * order[i] + k];
                            EXPECT_TRUE(b.x[v] >= box.lo[0] && b.x[v] <= box.hi[0] && b.y[v] >= box.lo[1] &&
                                        b.y[v] <= box.hi[1] && b.z[v] >= box.lo[2] && b.z[v] <= box.hi[2]);
                        }
                    // Every segment of the chunk's tetrahedra lies in the chunk's footprint.
                    const PixelWindow w = boxFootprint(box, setup);
                    struct WindowSink {
                        PixelWindow w;
                        int inside = 0, outside = 0;
                        void take(int row, int col, const RaySegment&) {
                            ++(row >= w.row0 && row <= w.row1 && col >= w.col0 && col <= w.col1 ? inside : outside);
                        }
                        bool mayHide() const { return false; }
                        bool hidden(int, int, int, int, float) const { return false; }
                    } windowSink{w};
                    StagedSink<WindowSink> sink(windowSink, setup.view->width);
                    TetProjector projector;
                    ProjectedVertices vertices;
                    transformBlock(b, setup, vertices);
                    projector.projectList(b, vertices, order.data() + c.begin, c.end - c.begin, setup, sink);
                    EXPECT_EQ(windowSink.outside, 0);
                    if (windowSink.inside > 0) ++chunksSeen;
                }
                EXPECT_EQ(at, b.tetCount()) << "the chunks cover the order";
                EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(seen.size())) << "each chunk once";
            }
            EXPECT_GT(chunksSeen, 10u);
        }
    }
}

// The cell order's choice (visibilityOrderPays) estimates a block's segments per tetrahedron from its cells' mean
// surface over its box's (blockCellAreaShare). Kuhn cubes of side h: each tetrahedron's surface is (1 + sqrt 2) h^2.
TEST(BlockCulling, CellAreaShareIsTheMeanTetrahedronSurfaceOverTheBoxSurface) {
    test::BoxGridSpec spec;  // 4 x 4 x 4 cubes of side 0.5 in [-1, 1]^3
    const Partition partition = buildPartition(test::boxGridMesh(spec, [](double x, double, double) { return x; }), 0);
    ASSERT_EQ(partition.blocks().size(), 1u);
    const double h = 0.5, expected = (1 + std::sqrt(2.0)) * h * h / (6 * 2.0 * 2.0);
    EXPECT_NEAR(blockCellAreaShare(partition.blocks()[0]), expected, 1e-12 * expected);
}

// The estimate, footprint pixels x share, against the segments counted, for compact and for thin cells from several
// sides: of the same order, between a third of it and one and a half times it (the box's screen rectangle
// over-estimates its projection, most where it is seen along a diagonal).
TEST(BlockCulling, CellAreaShareTimesFootprintEstimatesTheSegmentsPerTetrahedron) {
    for (const double thickness : {2.0, 0.1}) {
        test::BoxGridSpec spec;
        spec.nx = spec.ny = 8;
        spec.nz = 4;
        spec.lo = {-1, -1, -thickness / 2};
        spec.hi = {1, 1, thickness / 2};
        spec.jitter = 0.1;
        const TetMesh mesh = test::boxGridMesh(spec, [](double x, double y, double) { return x + y; });
        const Partition partition = buildPartition(mesh, 0);
        const CellBlock& block = partition.blocks()[0];
        for (const Vec3 eye : {Vec3{3, -2.5, 4}, Vec3{-4, 1, 2}, Vec3{0.5, 0.3, 5}}) {
            const View view = makeView(test::lookAt(eye, {0, 0, 0}, {0, 0, 1}, 30), 120, 100);
            const ProjectionSetup setup = makeProjectionSetup(view, 10.0);
            const PixelWindow f = boxFootprint(block.bounds, setup);
            const double estimate = double(f.row1 - f.row0 + 1) * double(f.col1 - f.col0 + 1) * blockCellAreaShare(block);
            std::size_t segments = 0;
            for (const auto& [pixel, segs] : projectAll(mesh, view, 0).byPixel) segments += segs.size();
            const double actual = double(segments) / double(block.tetCount());
            EXPECT_GT(actual, estimate / 3) << "thickness " << thickness << " eye " << eye.x << "," << eye.y << "," << eye.z;
            EXPECT_LT(actual, estimate * 1.5) << "thickness " << thickness << " eye " << eye.x << "," << eye.y << "," << eye.z;
        }
    }
}

// The kernels read the pixel sequence's buffers through ProjectorScratch::sequence: a copy or a move of the
// scratch (a projector copied, a vector of projectors grown) must point it at the scratch's own vectors.
TEST(ProjectorScratch, SequencePointsAtItsOwnVectorsAfterCopyAndMove) {
    auto pointsAtOwn = [](const ProjectorScratch& s) {
        return s.sequence.rowParts == s.rowParts.data() && s.sequence.column == s.sequenceColumn.data() &&
               s.sequence.part == s.sequencePart.data() && s.sequence.pixel == s.sequencePixel.data() &&
               s.sequence.rowPartCapacity == s.rowParts.size() && s.sequence.pixelCapacity == s.sequenceColumn.size();
    };
    ProjectorScratch a;
    a.grow(24, 40);
    ASSERT_GE(a.sequence.rowPartCapacity, 24u);
    ASSERT_GE(a.sequence.pixelCapacity, 40u);
    EXPECT_TRUE(pointsAtOwn(a));
    ProjectorScratch copy(a);
    EXPECT_TRUE(pointsAtOwn(copy));
    EXPECT_NE(copy.sequence.rowParts, a.sequence.rowParts);
    ProjectorScratch moved(std::move(copy));
    EXPECT_TRUE(pointsAtOwn(moved));
    EXPECT_TRUE(pointsAtOwn(copy));  // emptied: capacity 0, so the next tetrahedron grows it
    EXPECT_EQ(copy.sequence.pixelCapacity, 0u);
    ProjectorScratch assigned;
    assigned = a;
    EXPECT_TRUE(pointsAtOwn(assigned));
    a.grow(4000, 9000);  // reallocates: the record follows
    EXPECT_TRUE(pointsAtOwn(a));
    std::vector<TetProjector> projectors(1);
    projectors[0].scratch.grow(12, 16);
    projectors.resize(9);  // moves the first
    EXPECT_TRUE(pointsAtOwn(projectors[0].scratch));
    EXPECT_GE(projectors[0].scratch.sequence.pixelCapacity, 16u);
}

} // namespace
} // namespace ugvr
