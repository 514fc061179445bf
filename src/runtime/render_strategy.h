#pragma once
// What the renderer's two strategies (ObjectSpacePipeline, ImageSpaceBands) share: the worker threads that live
// across frames and the frame gate between them and the main thread, each frame's view set-up and block queue,
// and the frame statistics. A strategy adds its own per-frame preparation, its workers' per-frame work and its
// share of the statistics.
#include <algorithm>
#include <functional>
#include <limits>
#include <memory>
#include <thread>
#include <vector>

#include "merging/interval_merger.h"
#include "projection/block_culling.h"
#include "projection/surface_raster.h"
#include "projection/tet_projector.h"
#include "runtime/clock.h"
#include "runtime/frame_gate.h"
#include "ugvr/renderer.h"

namespace ugvr {

// One worker thread's share of a frame's statistics.
struct WorkerStats {
    double busyMs = 0, waitMs = 0;
    std::uint64_t tets = 0, segments = 0, anomalies = 0, blocksSkipped = 0, poolWaits = 0, blocksOccluded = 0, tetsHidden = 0;
};

class RenderStrategy {
public:
    virtual ~RenderStrategy();
    RenderStrategy(const RenderStrategy&) = delete;
    RenderStrategy& operator=(const RenderStrategy&) = delete;

    void render(const View& view, Image& out, FrameStats* stats);
    [[nodiscard]] const RenderOptions& options() const { return options_; }
    [[nodiscard]] virtual std::size_t poolBytes() const = 0;
    // Opaque surfaces drawn with the volume from the next frame on (nullptr: none). `mesh` must outlive them.
    void setSurfaces(const SurfaceMesh* mesh, const SurfacesSpec& shading, bool depthOnly);
    // Renderer::setTransferFunction.
    void setTransferFunction(const TransferFunction& tf);

protected:
    RenderStrategy(const Partition& partition, const TransferFunction& tf, const RenderOptions& options);

    // Starts a worker thread that runs `frameWork` once per frame, until stopWorkers.
    void addWorker(std::function<void()> frameWork);
    // Every strategy's destructor calls this first: the workers run its own members. (The base's destructor
    // calls it too, for a strategy whose constructor threw after starting workers that never ran a frame.)
    void stopWorkers();

    // The main thread, after the shared set-up and before the workers start: the strategy's own preparation.
    virtual void prepareFrame(const View& view) = 0;
    // The main thread, after prepareFrame, once this frame's surfaces are rasterised (surfaces()): a strategy whose
    // mergers begin their frame in prepareFrame gives them the surfaces' depths here (the image bands' workers do
    // it as they begin a band).
    virtual void seedSurfaceDepths() {}
    // The main thread, after the frame: the strategy's share of the statistics (`stats` holds the time).
    virtual void addStats(FrameStats& stats) const = 0;

    // This frame's surfaces (nullptr when there are none): the strategy gives each merger its pixels' depths
    // (seedSurfaces) after beginFrame; render() composites the image over their colours.
    [[nodiscard]] const SurfaceImage* surfaces() const { return surfaceRaster_ ? &surfaceImage_ : nullptr; }
    // A strategy that sets surfacesInFrame_ rasterises the surfaces in its workers' frames (SurfaceRaster's
    // phases, from the transform on; render() calls beginFrame before prepareFrame and endFrame with
    // surfaceRows_ after the workers), and reports the time its threads spent on them in surfaceWorkMs.
    [[nodiscard]] SurfaceRaster* surfaceRaster() const { return surfaceRaster_.get(); }
    [[nodiscard]] SurfaceImage& surfaceImage() { return surfaceImage_; }
    [[nodiscard]] virtual double surfaceWorkMs() const { return surfaceMs_; }
    bool surfacesInFrame_ = false;
    std::vector<SurfaceRows> surfaceRows_;
    // Every pixel of an image band's merger whose ray meets a surface: the band is rows [row0, row1], its local
    // pixels row by row, `found` its rows' surface pixels (SurfaceRaster::renderRows). Sets `hint`'s window and
    // depth bounds to them (tet_projector.h), its tiles built in `tiles`.
    void seedSurfaces(IntervalMerger& merger, int row0, int row1, const SurfaceRows& found, OcclusionHint& hint,
                      OcclusionTiles& tiles) const {
        if (!surfaceRaster_) return;
        const SurfaceImage& s = surfaceImage_;
        const bool parallel = setup_.view->parallel;
        float nearest = std::numeric_limits<float>::infinity(), farScale = 1;
        for (int row = std::max(row0, found.row0); row <= std::min(row1, found.row1); ++row)
            for (int col = found.col0; col <= found.col1; ++col) {
                const std::size_t p = static_cast<std::size_t>(row) * s.width + col;
                const float d = s.depth[p];
                if (!(d < std::numeric_limits<float>::infinity())) continue;
                merger.setSurfaceDepth(static_cast<std::uint32_t>((row - row0) * s.width + col), d);
                nearest = std::min(nearest, d);
                if (!parallel) farScale = std::max(farScale, setup_.depthScale[p]);
            }
        hint.occludable = PixelWindow{std::max(row0, found.row0), std::min(row1, found.row1), found.col0, found.col1};
        hint.nearestOpaque = nearest;
        hint.farScale = double(farScale) * (1 + kDepthBoundMargin);
        tiles.build(row0, row1, s.width, s.depth.data(), found.row0, found.row1, found.col0, found.col1);
        hint.tiles = &tiles;
    }

    // The k-th block in this frame's queue order.
    [[nodiscard]] int queuedBlock(std::size_t k) const { return jobs_[consumeFromBack_ ? jobs_.size() - 1 - k : k]; }
    [[nodiscard]] std::size_t queuedBlocks() const { return jobs_.size(); }
    // The queue as built: front to back for this view under QueueOrder::View, where only the consuming end changes.
    [[nodiscard]] const std::vector<int>& blockQueue() const { return jobs_; }

    static void addWorkerStats(FrameStats& stats, const char* role, const WorkerStats& worker);
    static void addMergerCounters(FrameStats& stats, const MergerCounters& counters);

    const Partition& partition_;
    TransferFunction tf_;  // the mergers and the surfaces read it each frame
    RenderOptions options_;
    BlockCulling culling_;

    // The current frame (written by the main thread before the workers start).
    ProjectionSetup setup_;
    Image* image_ = nullptr;

private:
    std::vector<int> jobs_;        // block indices in queue order
    std::vector<int> fixedOrder_;  // QueueOrder::Alternate: built once
    bool consumeFromBack_ = false;
    std::uint64_t frameNumber_ = 0;
    std::unique_ptr<SurfaceRaster> surfaceRaster_;
    SurfaceImage surfaceImage_;
    double surfaceMs_ = 0;
    bool surfaceDepthOnly_ = false;  // Renderer::setSurfaces

    FrameGate frameGate_;  // frame hand-off between the main thread and the workers
    std::vector<std::thread> threads_;
};

} // namespace ugvr
