// The surface raster's tie rule and depths: watertight along shared edges and through shared vertices, and a
// wall's depth bit-identical to where the segment of the tetrahedron under it ends.
#include <bit>
#include <cmath>
#include <tuple>
#include <limits>
#include <map>

#include <gtest/gtest.h>

#include "kernel_runs.h"
#include "projection/surface_raster.h"
#include "test_meshes.h"
#include "ugvr/partition.h"
#include "ugvr/surface.h"

namespace ugvr {
namespace {

// A 4 x 4 x 4 grid of cubes over [-1, 1]^3 with a 2 x 2 x 2 cavity: the cavity's walls at +-0.5, their
// triangles' edges and vertices on a 0.25 grid.
TetMesh cavityMesh(bool shuffle) {
    test::BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 4;
    spec.shuffle = shuffle;
    spec.omitCell = [](int i, int j, int k) { return i >= 1 && i < 3 && j >= 1 && j < 3 && k >= 1 && k < 3; };
    test::LinearField f;
    f.gradient = {0.2, 0.1, -0.3};
    return test::boxGridMesh(spec, f);
}

const float kNone = std::numeric_limits<float>::infinity();

// Looking down z in parallel projection with pixel centres on a 0.125 grid: every ray inside the cavity's
// outline runs through an edge or a vertex of its top and bottom walls, or through the middle of a triangle.
TEST(SurfaceRaster, GridAlignedRaysMeetEachWallExactlyOnce) {
    for (const bool shuffle : {false, true}) {
        const TetMesh mesh = cavityMesh(shuffle);
        const SurfaceMesh walls = extractBoundary(mesh, BoundaryFaces::Walls);
        const TransferFunction tf(test::rampTransferFunction(-1, 1, 0.2, 0.9, 0.5));
        SurfaceRaster raster(walls, SurfacesSpec{}, tf);
        // 33 pixels over [-2.0625, 2.0625]: centres at multiples of 0.125, on the walls' edges (multiples of 0.5
        // and the cubes' face diagonals) and vertices.
        const View view = makeView(test::lookAt({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 30, 2.0625), 33, 33);
        const ProjectionSetup setup = makeProjectionSetup(view, 4);
        SurfaceImage image;
        raster.render(setup, image);
        int inside = 0;
        for (int j = 0; j < view.height; ++j)
            for (int i = 0; i < view.width; ++i) {
                Vec3 o, d;
                view.pixelRay(i, j, o, d);
                const float depth = image.depth[static_cast<std::size_t>(j) * view.width + i];
                if (std::abs(o.x) < 0.5 - 1e-9 && std::abs(o.y) < 0.5 - 1e-9) {
                    ++inside;
                    EXPECT_EQ(depth, 2.5f) << "pixel " << i << "," << j << ": no gap, the top wall at z = 0.5";
                } else if (std::abs(o.x) > 0.5 + 1e-9 || std::abs(o.y) > 0.5 + 1e-9) {
                    EXPECT_EQ(depth, kNone) << "pixel " << i << "," << j;
                }
            }
        EXPECT_EQ(inside, 49);
        // The top and bottom walls once each along every ray that meets them (the side walls lie along the rays).
        EXPECT_EQ(image.fragments, 2 * image.pixelsHit);
    }
}

// The distance in world units from (x, y) to the nearest edge of the top wall's triangle (z = 0.5) that holds it,
// found in the plane from the wall mesh's own corners; infinite where none holds it.
double topWallEdgeDistance(const SurfaceMesh& walls, double x, double y) {
    for (const auto& t : walls.triangles) {
        double px[3], py[3];
        bool top = true;
        for (int k = 0; k < 3; ++k) {
            px[k] = walls.x[t[k]], py[k] = walls.y[t[k]];
            top = top && walls.z[t[k]] == 0.5;
        }
        if (!top) continue;
        double nearest = INFINITY, sign = 0;
        bool inside = true;
        for (int k = 0; k < 3; ++k) {
            const int l = (k + 1) % 3;
            const double ex = px[l] - px[k], ey = py[l] - py[k];
            const double cross = ex * (y - py[k]) - ey * (x - px[k]);
            if (sign == 0) sign = cross > 0 ? 1 : -1;
            inside = inside && cross * sign >= -1e-12;
            nearest = std::min(nearest, std::abs(cross) / std::hypot(ex, ey));
        }
        if (inside) return nearest;
    }
    return INFINITY;
}

// Edges drawn over the walls: looking down z in parallel projection at the cavity's top wall, each pixel's colour
// is the shading mixed with the edge colour by surfaceEdgeCover of its centre's distance to the nearest edge of its
// triangle, measured here in the wall's plane (pixels 1.2 / 64 world units wide).
TEST(SurfaceRaster, EdgesCoverThePixelsNearTheTrianglesEdges) {
    const TetMesh mesh = cavityMesh(true);
    const SurfaceMesh walls = extractBoundary(mesh, BoundaryFaces::Walls);
    const TransferFunction tf(test::rampTransferFunction(-1, 1, 0.2, 0.9, 0.5));
    for (const double width : {1.0, 2.5}) {
        SurfacesSpec shading;
        shading.edges = true;
        shading.edgeWidth = width;
        shading.edgeColor = {0.05, 0.2, 0.6};
        SurfaceRaster raster(walls, shading, tf);
        const View view = makeView(test::lookAt({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 30, 0.6), 64, 64);
        SurfaceImage image;
        raster.render(makeProjectionSetup(view, 4), image);
        const double pixel = 1.2 / 64;
        int onEdges = 0, clear = 0;
        for (int j = 0; j < view.height; ++j)
            for (int i = 0; i < view.width; ++i) {
                Vec3 o, d;
                view.pixelRay(i, j, o, d);
                if (std::abs(o.x) > 0.5 - 1e-9 || std::abs(o.y) > 0.5 - 1e-9) continue;
                const double distance = topWallEdgeDistance(walls, o.x, o.y) / pixel;
                ASSERT_TRUE(std::isfinite(distance)) << "pixel " << i << "," << j;
                const double k = surfaceEdgeCover(distance, width);
                const Rgba& got = image.color[static_cast<std::size_t>(j) * view.width + i];
                // Lit head-on: the shading is the colour itself.
                const double want[3] = {(1 - k) * 0.85 + k * 0.05, (1 - k) * 0.85 + k * 0.2, (1 - k) * 0.85 + k * 0.6};
                EXPECT_NEAR(got.r, want[0], 1e-5) << "pixel " << i << "," << j << " distance " << distance;
                EXPECT_NEAR(got.g, want[1], 1e-5) << "pixel " << i << "," << j;
                EXPECT_NEAR(got.b, want[2], 1e-5) << "pixel " << i << "," << j;
                EXPECT_EQ(got.a, 1.0f);
                onEdges += k > 0.5;
                clear += k == 0;
            }
        // Both kinds of pixel are there: on the lines and inside the triangles.
        EXPECT_GT(onEdges, 100) << width;
        EXPECT_GT(clear, 100) << width;
    }
}

// In perspective, the centre ray runs through a vertex that six triangles share (and rays near it through
// their edges): each ray meets the top wall once and the bottom once, whatever the numbering.
TEST(SurfaceRaster, RaysThroughASharedVertexMeetOneTriangle) {
    for (const bool shuffle : {false, true}) {
        const TetMesh mesh = cavityMesh(shuffle);
        const SurfaceMesh walls = extractBoundary(mesh, BoundaryFaces::Walls);
        const TransferFunction tf(test::rampTransferFunction(-1, 1, 0.2, 0.9, 0.5));
        SurfaceRaster raster(walls, SurfacesSpec{}, tf);
        // Odd size: the centre pixel's ray is the view axis, through (0, 0, 0.5) and (0, 0, -0.5).
        const View view = makeView(test::lookAt({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 20), 41, 41);
        const ProjectionSetup setup = makeProjectionSetup(view, 4);
        SurfaceImage image;
        raster.render(setup, image);
        EXPECT_EQ(image.depth[20 * 41 + 20], 2.5f);
        EXPECT_EQ(image.fragments, 2 * image.pixelsHit);
        EXPECT_GT(image.pixelsHit, 100u);
    }
}

// Every kernel's segments: where a ray meets a wall from the volume's side, one of its segments ends exactly (to
// the bit) at the wall's depth, so that the surface neither leaves a gap nor lets the volume behind bleed in.
TEST(SurfaceRaster, WallDepthIsWhereTheSegmentUnderItEnds) {
    const TetMesh mesh = cavityMesh(true);
    const SurfaceMesh walls = extractBoundary(mesh, BoundaryFaces::Walls);
    const TransferFunction tf(test::rampTransferFunction(-1, 1, 0.2, 0.9, 0.5));
    const Partition partition = buildPartition(mesh, 2);
    SurfaceRaster raster(walls, SurfacesSpec{}, tf);
    for (const CameraSpec& camera : {test::lookAt({2.1, -2.6, 1.9}, {0, 0, 0}, {0, 0, 1}, 40),
                                    test::lookAt({-2.4, 1.3, -2.0}, {0.1, 0, 0}, {0, 0, 1}, 40, 1.3)}) {
        const View view = makeView(camera, 90, 70);
        const ProjectionSetup setup = makeProjectionSetup(view, 4);
        SurfaceImage image;
        raster.render(setup, image);
        ASSERT_GT(image.pixelsHit, 200u);
        for (const Isa isa : supportedIsas()) {
            SCOPED_TRACE(isaName(isa));
            const auto projected = test::projectWithKernel(isa, partition, setup, test::SinkKind::Staged);
            std::map<std::uint32_t, bool> endsAtWall;
            for (const RaySegment& s : projected.segments) {
                const float wall = image.depth[s.pixel];
                if (wall == kNone) continue;
                endsAtWall[s.pixel] = endsAtWall[s.pixel] || s.depthOut == wall;
            }
            std::size_t met = 0;
            for (std::size_t p = 0; p < image.depth.size(); ++p)
                if (image.depth[p] != kNone) {
                    EXPECT_TRUE(endsAtWall[static_cast<std::uint32_t>(p)]) << "pixel " << p;
                    ++met;
                }
            EXPECT_EQ(met, image.pixelsHit);
        }
    }
}

// The phases shared out as the image bands do (chunks of 7 points or triangles, taken in any order, rows in
// pieces rasterised in any order) give render()'s image to the bit, frame after frame (each clearing the last's
// hits), for grey and field-coloured walls and every boundary face.
TEST(SurfaceRaster, RowsInPiecesGiveTheWholeImage) {
    const TetMesh mesh = cavityMesh(true);
    const TransferFunction tf(test::rampTransferFunction(-1, 1, 0.2, 0.9, 0.5));
    for (const BoundaryFaces faces : {BoundaryFaces::Walls, BoundaryFaces::All}) {
        const SurfaceMesh surface = extractBoundary(mesh, faces);
        SurfacesSpec shading;
        shading.colorByField = faces == BoundaryFaces::All;
        SurfaceRaster whole(surface, shading, tf), pieces(surface, shading, tf, 7);
        ASSERT_GT(pieces.triangleChunks(), 3u);
        SurfaceImage expected, image;
        int frame = 0;
        for (const CameraSpec& camera : {test::lookAt({2.1, -2.6, 1.9}, {0, 0, 0}, {0, 0, 1}, 40),
                                        test::lookAt({0.3, 0.2, 0.1}, {1, 0.5, 0}, {0, 0, 1}, 70),
                                        test::lookAt({-2.4, 1.3, -2.0}, {0.1, 0, 0}, {0, 0, 1}, 40, 1.3)}) {
            SCOPED_TRACE(frame++);
            const View view = makeView(camera, 61, 47);
            const ProjectionSetup setup = makeProjectionSetup(view, 4);
            whole.render(setup, expected);
            pieces.beginFrame(setup, image);
            for (std::size_t k = pieces.pointChunks(); k-- > 0;) pieces.transformChunk(setup, k);
            for (std::size_t k = pieces.triangleChunks(); k-- > 0;) pieces.collectChunk(setup, k);
            const int cuts[] = {0, 5, 6, 20, 33, view.height};
            std::vector<SurfaceRows> rows;
            for (int k = 4; k >= 0; --k) rows.push_back(pieces.renderRows(setup, image, cuts[k], cuts[k + 1] - 1));
            pieces.endFrame(image, rows.data(), rows.size());
            ASSERT_GT(expected.pixelsHit, 100u);
            EXPECT_EQ(image.pixelsHit, expected.pixelsHit);
            EXPECT_EQ(image.fragments, expected.fragments);
            EXPECT_EQ(std::tie(image.row0, image.row1, image.col0, image.col1),
                      std::tie(expected.row0, expected.row1, expected.col0, expected.col1));
            for (std::size_t p = 0; p < expected.depth.size(); ++p) {
                ASSERT_EQ(std::bit_cast<std::uint32_t>(image.depth[p]), std::bit_cast<std::uint32_t>(expected.depth[p])) << p;
                const Rgba &a = image.color[p], &b = expected.color[p];
                ASSERT_TRUE(a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a) << p;
            }
        }
    }
}

} // namespace
} // namespace ugvr
