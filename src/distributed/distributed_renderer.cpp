// A rank's renderer: its own k-d blocks and threads, one of the two strategies, and the per-rank statistics
// gathered at rank 0 after every frame.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "distributed/mpi_comm.h"
#include "distributed/segment_exchange.h"
#include "distributed/sort_last.h"
#include "ugvr/error.h"
#include "partition/cell_blocks.h"
#include "projection/surface_raster.h"

namespace ugvr::dist {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
} // namespace

struct DistributedRenderer::Impl {
    Communicator comm;
    const LocalShare& share;
    TransferFunction tf;
    DistributedOptions options;
    Partition partition;
    int levels = 0;
    std::unique_ptr<SegmentExchange> exchange;
    std::unique_ptr<Renderer> renderer;
    std::unique_ptr<RadixKCompositor> compositor;
    std::vector<RankFrameStats> all;
    // Opaque surfaces: the composite strategy's own raster on rank 0, whose colours go under the composited image.
    std::unique_ptr<SurfaceRaster> surfaceRaster;
    ProjectionSetup surfaceSetup;
    SurfaceImage surfaceImage;
    double surfaceDiagonal = 0;

    void setSurfaces(const SurfaceMesh* mesh, const SurfacesSpec& shading) {
        if (exchange) {
            exchange->setSurfaces(mesh, shading);
            return;
        }
        renderer->setSurfaces(mesh, shading, /*depthOnly=*/true);
        surfaceRaster = mesh && comm.rank() == 0 ? std::make_unique<SurfaceRaster>(*mesh, shading, tf) : nullptr;
        if (mesh && mesh->pointCount() > 0) {  // the near-plane margin's scale: the surface's own extent
            const auto extent = [](const std::vector<double>& c) {
                const auto [lo, hi] = std::minmax_element(c.begin(), c.end());
                return *hi - *lo;
            };
            surfaceDiagonal = std::hypot(extent(mesh->x), extent(mesh->y), extent(mesh->z));
        }
    }

    Impl(const Communicator& c, const LocalShare& s, const TransferFunction& t, const DistributedOptions& o)
        : comm(c), share(s), tf(t), options(o) {
        collectively(comm, [&] {
            if (options.strategy == Strategy::Composite && !share.spatial)
                throw UsageError("--mpi-strategy composite needs --mpi-partition spatial");
            levels = options.kdLevels >= 0 ? options.kdLevels : defaultKdLevels(share.mesh.tetCount());
            partition = buildPartition(share.mesh, levels);
            if (options.strategy == Strategy::Segments) {
                exchange = std::make_unique<SegmentExchange>(mpiComm(comm), partition, tf, options.render, options.receiveBuffers);
            } else {
                RenderOptions ro = options.render;
                if (comm.size() > 1) {  // one rank: nothing to composite, render exactly as the threaded renderer
                    ro.clipToBox = true;
                    ro.clipBox = share.regions.boxes[static_cast<std::size_t>(comm.rank())];
                }
                renderer = std::make_unique<Renderer>(partition, tf, ro);
                compositor = std::make_unique<RadixKCompositor>(mpiComm(comm));
            }
            if (comm.rank() == 0) all.resize(static_cast<std::size_t>(comm.size()));
        });
    }

    void render(const View& view, Image& out, DistributedFrameStats* stats) {
        RankFrameStats mine;
        try {
            const auto t0 = Clock::now();
            if (exchange) {
                exchange->render(view, out, mine);
            } else {
                FrameStats fs;
                renderer->renderFrame(view, out, &fs);
                mine.projectMs = fs.ms;
                mine.tets = fs.tets;
                mine.segments = fs.segments;
                mine.segmentsMerged = fs.segments;
                mine.mergedOnArrival = fs.segmentsMergedOnArrival;
                mine.peakLiveIntervals = fs.peakLiveIntervals;
                for (const ThreadStats& t : fs.threads)
                    if (t.role == "merger") mine.mergeMs = std::max(mine.mergeMs, t.busyMs);
                const std::vector<int> order = comm.size() > 1 ? share.regions.frontToBack(view) : std::vector<int>{0};
                compositor->composite(out, order, mine);
                if (surfaceRaster) {
                    updateProjectionSetup(surfaceSetup, view, surfaceDiagonal);
                    surfaceRaster->render(surfaceSetup, surfaceImage);
                    compositeOverSurfaces(out, surfaceImage);
                }
                mine.frameMs = msSince(t0);
            }
            MPI_Gather(&mine, sizeof mine, MPI_BYTE, all.data(), sizeof mine, MPI_BYTE, 0, mpiComm(comm));
        } catch (const std::bad_alloc&) {
            abortJob(comm, "out of memory while rendering");
        } catch (const std::exception& e) {
            abortJob(comm, e.what());
        }
        if (!stats || comm.rank() != 0) return;
        DistributedFrameStats& s = *stats;
        s = DistributedFrameStats{};
        s.ms = mine.frameMs;
        s.ranks = all;
        double projectMax = 0, projectSum = 0, segMax = 0, segSum = 0;
        for (const RankFrameStats& r : all) {
            projectMax = std::max(projectMax, r.projectMs);
            projectSum += r.projectMs;
            segMax = std::max(segMax, double(r.segments));
            segSum += double(r.segments);
            s.bytesSent += r.bytesSent;
        }
        const double n = double(all.size());
        s.projectImbalance = projectSum > 0 ? projectMax / (projectSum / n) : 1;
        s.segmentImbalance = segSum > 0 ? segMax / (segSum / n) : 1;
    }
};

DistributedRenderer::DistributedRenderer(const Communicator& comm, const LocalShare& share, const TransferFunction& tf,
                                         const DistributedOptions& options)
    : impl_(std::make_unique<Impl>(comm, share, tf, options)) {}
DistributedRenderer::~DistributedRenderer() = default;
void DistributedRenderer::setSurfaces(const SurfaceMesh* mesh, const SurfacesSpec& shading) { impl_->setSurfaces(mesh, shading); }
void DistributedRenderer::renderFrame(const View& view, Image& out, DistributedFrameStats* stats) { impl_->render(view, out, stats); }
std::size_t DistributedRenderer::localBlocks() const { return impl_->partition.blocks().size(); }
int DistributedRenderer::localKdLevels() const { return impl_->partition.levels(); }
int DistributedRenderer::projectors() const { return std::max(1, impl_->options.render.projectors); }
// Merger threads per rank: the segment exchange always has them; the composite strategy's threaded
// renderer may have none (the projectors merge, RenderOptions::mergers = 0).
int DistributedRenderer::mergers() const {
    const int m = impl_->options.render.pipeline.mergers;
    return impl_->options.strategy == Strategy::Segments ? std::max(1, m) : std::max(0, m);
}

} // namespace ugvr::dist
