// The vector projection kernels (AVX-512 and AVX2, where the build has them) must give the scalar kernel's
// segments bit for bit: the same pixels, faces and float depths and scalars. (A change of association in double would mostly
// vanish in the rounding to float; this catches wrong lanes, faces, masks and tie rules.)
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "scalar_kernel.h"
#include "test_meshes.h"
#include "test_support.h"
#include "ugvr/mesh_io.h"
#include "ugvr/scene.h"

namespace ugvr::test {

namespace {
struct BuildUnit {};
} // namespace

ProjectedSegments projectWithBuildKernel(const Partition& partition, const ProjectionSetup& setup, SinkKind sink) {
    return projectEveryBlock<BuildUnit>(partition, setup, sink);
}

bool buildKernelIsVector() { return UGVR_PROJECTOR_AVX512 || UGVR_PROJECTOR_AVX2; }

namespace {

void expectSameSegments(const TetMesh& mesh, const View& view, const char* what, const Bounds* clipBox = nullptr) {
    const Partition partition = buildPartition(mesh, 3);
    ProjectionSetup setup = makeProjectionSetup(view, 10.0);
    if (clipBox) setClipBox(setup, view, *clipBox);
    const ProjectedSegments scalar = projectWithScalarKernel(partition, setup, SinkKind::Emit);
    ASSERT_GT(scalar.segments.size(), 1000u) << what;
    std::vector<std::pair<const char*, ProjectedSegments>> vector;
    vector.emplace_back("scalar kernel, cursor", projectWithScalarKernel(partition, setup, SinkKind::Cursor));
    vector.emplace_back("build kernel", projectWithBuildKernel(partition, setup, SinkKind::Emit));
    vector.emplace_back("build kernel, cursor", projectWithBuildKernel(partition, setup, SinkKind::Cursor));
    if (avx2KernelBuilt()) {
        vector.emplace_back("AVX2 kernel", projectWithAvx2Kernel(partition, setup, SinkKind::Emit));
        vector.emplace_back("AVX2 kernel, cursor", projectWithAvx2Kernel(partition, setup, SinkKind::Cursor));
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
    if (!buildKernelIsVector() && !avx2KernelBuilt()) GTEST_SKIP() << "this build has only the scalar kernel";
    BoxGridSpec spec;
    spec.nx = spec.ny = spec.nz = 6;
    spec.jitter = 0.15;
    spec.shuffle = true;
    const TetMesh box = boxGridMesh(spec, [](double x, double y, double z) { return x + 2 * y - z; });
    expectSameSegments(box, makeView(lookAt({3.1, -2.2, 4.3}, {0.05, 0.1, 0}, {0, 0, 1}, 40), 96, 80), "outside");
    expectSameSegments(box, makeView(lookAt({0.13, -0.21, 0.07}, {1, 0.3, 0.2}, {0, 0, 1}, 60), 64, 48), "eye inside");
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

} // namespace
} // namespace ugvr::test
