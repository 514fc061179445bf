#include "runtime/render_strategy.h"

#include <future>

namespace ugvr {

RenderStrategy::RenderStrategy(const Partition& partition, const TransferFunction& tf, const RenderOptions& options)
    : partition_(partition), tf_(tf), options_(options), culling_(partition, tf_, options.skipInvisibleBlocks) {}

RenderStrategy::~RenderStrategy() { stopWorkers(); }

void RenderStrategy::addWorker(std::function<void()> frameWork) {
    threads_.emplace_back([this, work = std::move(frameWork)] {
        std::uint64_t seen = 0;
        while (frameGate_.next(seen)) {
            work();
            frameGate_.finish();
        }
    });
}

void RenderStrategy::stopWorkers() {
    frameGate_.stop();
    for (auto& t : threads_) t.join();
    threads_.clear();
}

void RenderStrategy::setSurfaces(const SurfaceMesh* mesh, const SurfacesSpec& shading, bool depthOnly) {
    surfaceDepthOnly_ = depthOnly;
    surfaceRaster_ = mesh ? std::make_unique<SurfaceRaster>(*mesh, shading, tf_) : nullptr;
}

void RenderStrategy::setTransferFunction(const TransferFunction& tf) {
    tf_ = tf;
    culling_.update(tf_);
}

void RenderStrategy::render(const View& view, Image& out, FrameStats* stats) {
    const auto t0 = Clock::now();
    if (out.width != view.width || out.height != view.height) out = Image(view.width, view.height);
    updateProjectionSetup(setup_, view, culling_.sceneDiagonal());
    if (options_.clipToBox) setClipBox(setup_, view, options_.clipBox);
    // The surfaces are rasterised in the workers' frames, or else beside the rest of the frame's set-up, which
    // only reads the view too.
    std::future<void> rasterised;
    if (surfaceRaster_ && surfacesInFrame_)
        surfaceRaster_->beginFrame(setup_, surfaceImage_);
    else if (surfaceRaster_)
        rasterised = std::async(std::launch::async, [this] {
            const auto tSurfaces = Clock::now();
            surfaceRaster_->render(setup_, surfaceImage_);
            surfaceMs_ = msSince(tSurfaces);
        });
    if (options_.queueOrder == QueueOrder::View) {
        jobs_ = partition_.frontToBack(view);
        consumeFromBack_ = false;
    } else {
        if (fixedOrder_.empty()) fixedOrder_ = partition_.frontToBack(view);
        jobs_ = fixedOrder_;
        consumeFromBack_ = (frameNumber_ % 2) == 1;
    }
    prepareFrame(view);
    if (rasterised.valid()) {
        rasterised.get();
        seedSurfaceDepths();
    }
    image_ = &out;
    frameGate_.start();
    frameGate_.waitUntilFinished(static_cast<int>(threads_.size()));
    image_ = nullptr;
    if (surfaceRaster_ && surfacesInFrame_) surfaceRaster_->endFrame(surfaceImage_, surfaceRows_.data(), surfaceRows_.size());
    if (surfaceRaster_ && !surfaceDepthOnly_) compositeOverSurfaces(out, surfaceImage_);
    ++frameNumber_;
    if (stats) {
        *stats = FrameStats{};
        stats->ms = msSince(t0);
        addStats(*stats);
        if (surfaceRaster_) {
            stats->surfacePixels = surfaceImage_.pixelsHit;
            stats->surfaceMs = surfaceWorkMs();
        }
    }
}

void RenderStrategy::addWorkerStats(FrameStats& st, const char* role, const WorkerStats& w) {
    st.tets += w.tets;
    st.segments += w.segments;
    st.anomalies += w.anomalies;
    st.blocksSkipped += w.blocksSkipped;
    st.poolWaits += w.poolWaits;
    st.blocksOccluded += w.blocksOccluded;
    st.tetsHidden += w.tetsHidden;
    st.threads.push_back({role, w.busyMs, w.waitMs});
}

void RenderStrategy::addMergerCounters(FrameStats& st, const MergerCounters& c) {
    st.segmentsMergedOnArrival += c.mergedOnArrival;
    st.peakLiveIntervals += c.peakLiveIntervals;
    st.overlaps += c.overlaps;
    st.segmentsTerminated += c.terminated;
}

} // namespace ugvr
