// The vector projection kernels (AVX-512 and AVX2, each where the processor can run it) must give the scalar
// kernel's segments bit for bit: the same pixels, faces and float depths and scalars. (A change of association in double would mostly
// vanish in the rounding to float; this catches wrong lanes, faces, masks and tie rules.)
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "kernel_runs.h"
#include "partition/cell_blocks.h"
#include "test_meshes.h"
#include "test_support.h"
#include "ugvr/error.h"
#include "ugvr/isa.h"
#include "ugvr/mesh_io.h"
#include "ugvr/scene.h"

namespace ugvr::test {

namespace {

void expectSameSegments(const TetMesh& mesh, const View& view, const char* what, const Bounds* clipBox = nullptr) {
    const Partition partition = buildPartition(mesh, 3);
    ProjectionSetup setup = makeProjectionSetup(view, 10.0);
    if (clipBox) setClipBox(setup, view, *clipBox);
    const ProjectedSegments scalar = projectWithKernel(Isa::Scalar, partition, setup, SinkKind::Staged);
    ASSERT_GT(scalar.segments.size(), 1000u) << what;
    std::vector<std::pair<std::string, ProjectedSegments>> vector;
    for (const Isa isa : supportedIsas())
        for (const SinkKind kind : {SinkKind::Staged, SinkKind::Cursor}) {
            if (isa == Isa::Scalar && kind == SinkKind::Staged) continue;  // the reference itself
            vector.emplace_back(std::string(isaName(isa)) + (kind == SinkKind::Cursor ? " kernel, cursor" : " kernel, staged"),
                                projectWithKernel(isa, partition, setup, kind));
        }
    for (const auto& [kernel, build] : vector) {
        ASSERT_EQ(build.segments.size(), scalar.segments.size()) << what << ", " << kernel;
        EXPECT_EQ(build.anomalies, scalar.anomalies) << what << ", " << kernel;
        for (std::size_t i = 0; i < scalar.segments.size(); ++i) {
            const RaySegment &a = scalar.segments[i], &b = build.segments[i];
            ASSERT_TRUE(a.pixel == b.pixel && a.depthIn == b.depthIn && a.depthOut == b.depthOut &&
                        a.scalarIn == b.scalarIn && a.scalarOut == b.scalarOut)
                << what << ", " << kernel << ": segment " << i << " pixel " << a.pixel << " vs " << b.pixel
                << ", depth " << a.depthIn << ".." << a.depthOut << " vs " << b.depthIn << ".." << b.depthOut;
        }
    }
}

TEST(ProjectorKernels, VectorKernelGivesTheScalarKernelsBits) {
    if (supportedIsas().size() == 1) GTEST_SKIP() << "this build or processor runs only the scalar kernel";
    BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 6;
    spec.jitter = 0.15;
    spec.shuffle = true;
    const TetMesh box = boxGridMesh(spec, [](double x, double y, double z) { return x + 2 * y - z; });
    expectSameSegments(box, makeView(lookAt({3.1, -2.2, 4.3}, {0.05, 0.1, 0}, {0, 0, 1}, 40), 96, 80), "outside");
    expectSameSegments(box, makeView(lookAt({0.13, -0.21, 0.07}, {1, 0.3, 0.2}, {0, 0, 1}, 60), 64, 48), "eye inside");
    // Tetrahedra of about a pixel: most boxes hold one pixel centre or none (the vector kernels' one-pixel path).
    expectSameSegments(box, makeView(lookAt({3.1, -2.2, 4.3}, {0.05, 0.1, 0}, {0, 0, 1}, 40), 28, 24), "about a pixel");
    // A sort-last region's box cuts segments at both ends (the eye outside and inside it).
    Bounds region;
    region.lo = {-0.35, -1.0, -0.2};
    region.hi = {0.4, 0.3, 1.0};
    expectSameSegments(box, makeView(lookAt({3.1, -2.2, 4.3}, {0.05, 0.1, 0}, {0, 0, 1}, 40), 96, 80), "region clip", &region);
    expectSameSegments(box, makeView(lookAt({0.13, -0.21, 0.07}, {1, 0.3, 0.2}, {0, 0, 1}, 60), 64, 48),
                       "region clip, eye inside", &region);
    // Cell data: one constant per tetrahedron.
    TetMesh cells = box;
    cells.association = FieldAssociation::Cell;
    cells.scalars.resize(cells.tetCount());
    for (std::size_t t = 0; t < cells.tetCount(); ++t) cells.scalars[t] = std::sin(0.37 * double(t));
    expectSameSegments(cells, makeView(lookAt({3.1, -2.2, 4.3}, {0.05, 0.1, 0}, {0, 0, 1}, 40), 96, 80), "cell data");
    BoxGridSpec grid;
    grid.nx = grid.ny = grid.nz = 4;
    grid.shuffle = true;
    const TetMesh aligned = boxGridMesh(grid, [](double, double, double) { return 1.0; });
    expectSameSegments(aligned, makeView(lookAt({0.03125, 0.03125, 5}, {0.03125, 0.03125, 0}, {0, 1, 0}, 30, 1.0), 32, 32),
                       "parallel, pixel centres on faces and edges");

    const auto onera = bundledDataDir() / "onera-m6-small.vtu";
    if (!std::filesystem::exists(onera)) return;
    const TetMesh wing = buildTetMesh(readGrid(onera.string()), {"U", -1});
    const Scene scene = loadScene((bundledDataDir() / "onera-small-default.json").string());
    expectSameSegments(wing, makeView(scene.camera, 160, 120), "onera-m6-small");
}

// Vertices exactly on pixel-centre rays (a mesh's interior points snapped onto the nearest one): there the edge
// functions of the edges through the vertex are zero but for rounding, and their signs fall any way, so that some
// pixels see an inconsistent set of sides (no face pair, or four faces). Every kernel must count the same
// anomalies and emit the same segments.
TEST(ProjectorKernels, VerticesOnPixelRaysGiveTheSameAnomaliesInEveryKernel) {
    BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 5;
    spec.jitter = 0.2;
    TetMesh mesh = boxGridMesh(spec, [](double x, double y, double z) { return x - y + 0.5 * z; });
    const View view = makeView(lookAt({2.3, -1.7, 3.1}, {0.02, -0.03, 0.01}, {0, 0, 1}, 45), 64, 56);
    for (std::size_t v = 0; v < mesh.pointCount(); ++v) {
        const Vec3 c = view.toCamera({mesh.x[v], mesh.y[v], mesh.z[v]});
        const int i = static_cast<int>(std::lround((c.x / c.z / view.tanX + 1) * 0.5 * view.width - 0.5));
        const int j = static_cast<int>(std::lround((1 - c.y / c.z / view.tanY) * 0.5 * view.height - 0.5));
        if (i < 0 || j < 0 || i >= view.width || j >= view.height) continue;
        Vec3 origin, direction;
        view.pixelRay(i, j, origin, direction);
        const Vec3 p = origin + direction * c.z;
        mesh.x[v] = p.x;
        mesh.y[v] = p.y;
        mesh.z[v] = p.z;
    }
    finalizeMesh(mesh);
    const ProjectedSegments scalar =
        projectWithKernel(Isa::Scalar, buildPartition(mesh, 3), makeProjectionSetup(view, 10.0), SinkKind::Staged);
    EXPECT_GT(scalar.anomalies, 0u) << "no pixel saw an inconsistent set of sides: the test tests nothing";
    expectSameSegments(mesh, view, "vertices on pixel rays");
    // The pipeline counts each anomalous pixel once, whatever the threads and bands (a tetrahedron reaching two
    // bands is projected in both, each its own rows).
    const TransferFunction tf(rampTransferFunction(-3, 3, 0.1, 0.6, 1.0));
    for (const int threads : {1, 2}) {
        RenderOptions options;
        options.projectors = threads;
        options.imageSpace = true;
        FrameStats stats;
        renderPipeline(mesh, tf, view, options, 3, &stats);
        EXPECT_EQ(stats.anomalies, scalar.anomalies) << threads << " threads";
    }
}

// The visibility orders' face test: every kernel the eye's side of every face with the scalar kernel's bits, seen
// from outside, from inside and in parallel projection, on a jittered, shuffled box and on ONERA M6.
TEST(VisibilityKernels, EyeSidesGiveTheScalarKernelsBits) {
    BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 6;
    spec.jitter = 0.2;
    spec.shuffle = true;
    std::vector<TetMesh> meshes{boxGridMesh(spec, [](double x, double, double) { return x; })};
    const auto onera = bundledDataDir() / "onera-m6-small.vtu";
    if (std::filesystem::exists(onera)) meshes.push_back(buildTetMesh(readGrid(onera.string()), {"U", -1}));
    for (const TetMesh& mesh : meshes) {
        const Partition partition = buildPartition(mesh, 3);
        for (const View& view : {makeView(lookAt({3.1, -2.2, 4.3}, {0.05, 0.1, 0}, {0, 0, 1}, 40), 64, 48),
                                 makeView(lookAt({0.13, -0.21, 0.07}, {1, 0.3, 0.2}, {0, 0, 1}, 60), 64, 48),
                                 makeView(lookAt({0.5, 0.5, 5}, {0.5, 0.5, 0}, {0, 1, 0}, 30, 1.0), 32, 32)}) {
            int mixed = 0;
            for (const CellBlock& b : partition.blocks()) {
                std::vector<std::uint8_t> scalar(b.tetCount()), other(b.tetCount());
                eyeSidesKernel(Isa::Scalar)(b, view, scalar.data());
                for (const std::uint8_t s : scalar) mixed += s != 0 && s != 15;
                for (const Isa isa : supportedIsas()) {
                    eyeSidesKernel(isa)(b, view, other.data());
                    EXPECT_TRUE(other == scalar) << isaName(isa);
                }
            }
            EXPECT_GT(mixed, 0) << "every face seen from one side: the test tests nothing";
        }
    }
}

// The point transform (the blocks' vertices and the walls' points): every kernel gives the scalar one's bits, for
// points in front of the eye, behind it and at the eye itself (a projection of 0 / 0), perspective and parallel, on runs of every length
// (the vector loops' remainders).
TEST(PointTransformKernels, GiveTheScalarKernelsBits) {
    std::vector<double> x, y, z;
    for (int i = 0; i < 203; ++i) {
        x.push_back(std::sin(0.37 * i) * 3.0);
        y.push_back(std::cos(0.91 * i) * 2.0);
        z.push_back(0.01 * (i % 17) - 0.05);
    }
    const View onPoints = makeView(lookAt({0.1, -0.2, 0.3}, {1, 0.3, 0.2}, {0, 0, 1}, 60), 64, 48);
    for (const View& view : {onPoints, makeView(lookAt({3.1, -2.2, 4.3}, {0.05, 0.1, 0}, {0, 0, 1}, 40), 64, 48),
                             makeView(lookAt({0.5, 0.5, 5}, {0.5, 0.5, 0}, {0, 1, 0}, 30, 1.0), 32, 32)}) {
        const ProjectionSetup setup = makeProjectionSetup(view, 10.0);
        std::vector<double> px = x, py = y, pz = z;
        px.push_back(view.eye.x), py.push_back(view.eye.y), pz.push_back(view.eye.z);
        for (const std::size_t count : {px.size(), std::size_t{1}, std::size_t{7}, std::size_t{13}}) {
            ProjectedVertices scalar, other;
            scalar.resize(count);
            transformPointsKernel(Isa::Scalar)(px.data(), py.data(), pz.data(), count, setup, scalar.from(0));
            int front = 0;
            for (std::size_t i = 0; i < count; ++i) front += scalar.front[i];
            if (count == px.size() && !view.parallel) {
                EXPECT_GT(front, 0);
                EXPECT_LT(front, static_cast<int>(count)) << "every point in front: the test tests nothing";
                EXPECT_EQ(scalar.front.back(), 0) << "the eye itself is not in front of the near plane";
            }
            for (const Isa isa : supportedIsas()) {
                other.resize(count);
                transformPointsKernel(isa)(px.data(), py.data(), pz.data(), count, setup, other.from(0));
                EXPECT_EQ(other.front, scalar.front) << isaName(isa);
                for (std::size_t i = 0; i < count; ++i) {
                    EXPECT_EQ(std::bit_cast<std::uint64_t>(other.hx[i]), std::bit_cast<std::uint64_t>(scalar.hx[i]));
                    EXPECT_EQ(std::bit_cast<std::uint64_t>(other.hy[i]), std::bit_cast<std::uint64_t>(scalar.hy[i]));
                    EXPECT_EQ(std::bit_cast<std::uint64_t>(other.hw[i]), std::bit_cast<std::uint64_t>(scalar.hw[i]));
                    EXPECT_EQ(std::bit_cast<std::uint64_t>(other.depth[i]),
                              std::bit_cast<std::uint64_t>(scalar.depth[i]));
                    if (!scalar.front[i]) continue;  // the projection and bounds matter only in front
                    EXPECT_EQ(std::bit_cast<std::uint64_t>(other.u[i]), std::bit_cast<std::uint64_t>(scalar.u[i]));
                    EXPECT_EQ(std::bit_cast<std::uint64_t>(other.v[i]), std::bit_cast<std::uint64_t>(scalar.v[i]));
                    const VertexPixelBounds &a = other.bounds[i], &b = scalar.bounds[i];
                    EXPECT_TRUE(a.rowLo == b.rowLo && a.negRowHi == b.negRowHi && a.colLo == b.colLo &&
                                a.negColHi == b.negColHi)
                        << isaName(isa) << " point " << i;
                }
            }
        }
    }
}

// The dispatch table holds what the processor can run: every kernel the build has whose instructions the processor
// reports, so that the tests above run each of them here (on an AVX-512 machine all three; under
// qemu-x86_64 -cpu max, which has AVX2 but not AVX-512, two).
TEST(KernelDispatch, SupportedKernelsFollowTheProcessorsFeatures) {
    const std::string features = " " + cpuFeatures() + " ";
    const std::vector<Isa> supported = supportedIsas();
    ASSERT_FALSE(supported.empty());
    EXPECT_EQ(supported.front(), Isa::Scalar);
    EXPECT_EQ(bestIsa(), supported.back());
    auto has = [&](const char* f) { return features.find(std::string(" ") + f + " ") != std::string::npos; };
    if (isaCompiled(Isa::Avx2)) {
        EXPECT_EQ(isaSupported(Isa::Avx2), has("avx2") && has("fma") && has("bmi") && has("bmi2") && has("popcnt"))
            << features;
    }
    if (isaCompiled(Isa::Avx512)) {
        EXPECT_EQ(isaSupported(Isa::Avx512), isaSupported(Isa::Avx2) && has("avx512f") && has("avx512vl") &&
                                                 has("avx512dq") && has("avx512bw") && has("avx512cd"))
            << features;
    }
    for (const Isa isa : supported) {
        TetProjector projector;
        projector.setIsa(isa);
        EXPECT_EQ(projector.isa(), isa);
        EXPECT_EQ(projectTetsKernel(isa) != nullptr, true);
    }
}

TEST(KernelDispatch, NamesParseAndUnsupportedChoicesAreRefused) {
    for (const Isa isa : {Isa::Scalar, Isa::Avx2, Isa::Avx512}) EXPECT_EQ(parseIsa(isaName(isa)), isa);
    EXPECT_FALSE(parseIsa("sse9").has_value());
    EXPECT_FALSE(parseIsa("AVX2").has_value());
    const Isa before = activeIsa();
    for (const Isa isa : {Isa::Scalar, Isa::Avx2, Isa::Avx512}) {
        if (isaSupported(isa)) {
            EXPECT_NO_THROW(setActiveIsa(isa));
            EXPECT_EQ(activeIsa(), isa);
            EXPECT_EQ(TetProjector().isa(), isa);  // a new projector takes the active kernels
        } else {
            try {
                setActiveIsa(isa);
                ADD_FAILURE() << isaName(isa) << " accepted on a processor without it";
            } catch (const UsageError& e) {
                EXPECT_NE(std::string(e.what()).find(isaName(isa)), std::string::npos) << e.what();
                EXPECT_NE(std::string(e.what()).find("processor features"), std::string::npos) << e.what();
            }
        }
    }
    setActiveIsa(before);
}

} // namespace
} // namespace ugvr::test
