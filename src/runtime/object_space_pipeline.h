#pragma once
// The paper's object-space pipeline (3 to 3.5): projector threads take cell blocks from the frame's queue and
// scan-convert them into one segment buffer per image area (RoutingSink); full buffers go from the pool to the
// area's bounded job queue, where a merger thread (or, with no merger threads, a projector) integrates them into
// per-pixel intervals and finally composites the area's pixels. A projector that finds the pool dry or a queue
// full merges queued buffers itself meanwhile (help-merge).
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "runtime/bounded_queue.h"
#include "runtime/buffer_routing.h"
#include "runtime/render_strategy.h"
#include "runtime/segment_pool.h"
#include "runtime/tile_map.h"

namespace ugvr {

class ObjectSpacePipeline final : public RenderStrategy {
public:
    ObjectSpacePipeline(const Partition& partition, const TransferFunction& tf, const RenderOptions& options);
    ~ObjectSpacePipeline() override;
    [[nodiscard]] std::size_t poolBytes() const override { return pool_->bytes(); }

private:
    struct MergerState {
        IntervalMerger merger;
        std::mutex mutex;  // held by whoever merges into this state: the merger thread or a helping projector
        std::unique_ptr<MergerQueue> queue;
        // Early ray termination for the projector threads: per local pixel the depth from which it is opaque
        // (+inf while it is not), published by the merger as it finds out (IntervalMerger::publishOpacity).
        std::unique_ptr<std::atomic<float>[]> opaqueDepth;
        std::size_t opaqueDepthSize = 0;
    };

    // Routes a projector's segments into its per-area buffers.
    struct RoutingSink : OpenBuffers {
        ObjectSpacePipeline* pipeline = nullptr;

        // A projector's segment (through StagedSink): into the buffer of the area owning its tile.
        void take(int row, int col, const RaySegment& s) {
            const int m = pipeline->tiles_.owner(row, col);
            SegmentBuffer*& b = current[m];
            if (!b) b = pipeline->acquireBuffer(*this);
            b->segments[b->count++] = RaySegment{pipeline->tiles_.local(row, col), s.depthIn, s.depthOut, s.scalarIn, s.scalarOut};
            if (b->count == pipeline->bufferSize_) {
                pipeline->submit(m, b, *this);
                b = nullptr;
            }
        }
        // Early ray termination (TetProjector and projectBlocks ask): what the mergers have published so far. A
        // value read late only skips less; the mergers drop whatever lies behind an opaque interval anyway.
        bool mayHide() const { return pipeline->anyOpaquePublished_.load(std::memory_order_relaxed); }
        bool hidden(int r0, int r1, int c0, int c1, float depth) const;
        void flush();
    };

    struct ProjectorThread {
        TetProjector projector;
        RoutingSink sink;
        WorkerStats stats;
    };
    struct MergerThread {
        double busyMs = 0, waitMs = 0;
    };

    void prepareFrame(const View& view) override;
    void seedSurfaceDepths() override;
    void addStats(FrameStats& stats) const override;

    // Buffer hand-off.
    bool helpMerge(int preferred);
    SegmentBuffer* acquireBuffer(RoutingSink& sink);
    void submit(int area, SegmentBuffer* b, RoutingSink& sink);
    bool mergeNow(int area, SegmentBuffer* b);
    void compositeAreas();
    void compositeArea(int area);

    // The workers' frames.
    void projectorFrame(int index);
    void projectBlocks(ProjectorThread& me);
    void mergerFrame(int index);

    int areas_;           // merger states (image areas)
    bool mergerThreads_;  // false: the projectors merge
    std::uint32_t bufferSize_;

    std::unique_ptr<SegmentPool> pool_;
    std::vector<std::unique_ptr<MergerState>> mergers_;
    std::vector<std::unique_ptr<ProjectorThread>> projectorState_;
    std::vector<MergerThread> mergerState_;

    // The current frame.
    TileMap tiles_;
    int tilesWidth_ = -1, tilesHeight_ = -1;
    std::atomic<std::size_t> nextJob_{0};
    std::atomic<int> activeProjectors_{0};
    std::atomic<int> nextArea_{0};  // no merger threads: the next area to composite
    std::atomic<bool> anyOpaquePublished_{false};
};

} // namespace ugvr
