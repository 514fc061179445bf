#pragma once
// The paper's object-space pipeline (3 to 3.5): projector threads take cell blocks from the frame's queue and
// scan-convert them into one segment buffer per image area (RoutingSink); full buffers go from the pool to the
// area's bounded job queue, where a merger thread (or, with no merger threads, a projector) integrates them into
// per-pixel intervals and finally composites the area's pixels. A projector that finds the pool dry or a queue
// full merges queued buffers itself meanwhile (help-merge).
//
// The merge order. Float compositing groups differently in different orders, and early ray termination drops a
// segment depending on what was merged before it, so each area merges its buffers in one order whatever the
// threads' timing: that of the frame's jobs, then of each job's buffers (SegmentBuffer::job, seq). A projector
// hands in its partly filled buffers at the end of each job and records how many it sent each area; buffers that
// arrive before their turn wait in the area's `pending` list. So that the earliest unfinished job (whose buffers
// are always next) can never be starved of buffers by later ones, only its projector may take the pool's last
// `areas_` buffers.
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
        std::unique_ptr<MergerQueue> queue;  // buffers as they come, and null ticks: a job has ended
        // Under `mutex`: buffers taken off the queue before their turn, sorted latest first; the next to merge.
        std::vector<SegmentBuffer*> pending;
        std::size_t nextJob = 0;
        std::uint32_t nextSeq = 0;
        // Early ray termination for the projector threads: per local pixel the depth from which it is opaque
        // (+inf while it is not), published by the merger as it finds out (IntervalMerger::publishOpacity).
        std::unique_ptr<std::atomic<float>[]> opaqueDepth;
        std::size_t opaqueDepthSize = 0;
    };

    // Routes a projector's segments into its per-area buffers.
    struct RoutingSink : OpenBuffers {
        ObjectSpacePipeline* pipeline = nullptr;
        std::size_t job = 0;         // the job being projected
        std::vector<std::uint32_t> sent;  // per area: buffers submitted in this job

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
    bool mergeInOrder(MergerState& s, int area);
    void finishJob(RoutingSink& sink);
    void compositeAreas();
    void compositeArea(int area);

    // The workers' frames.
    void projectorFrame(int index);
    void projectBlocks(ProjectorThread& me);
    void projectJob(ProjectorThread& me, int blockIndex);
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
    // The merge order: per job and area the buffers the job sent there (written before the job's done flag), the
    // done flags, and the earliest job not done.
    std::vector<std::uint32_t> jobBuffers_;
    std::unique_ptr<std::atomic<bool>[]> jobDone_;
    std::size_t jobCapacity_ = 0;
    std::atomic<std::size_t> firstOpenJob_{0};
};

} // namespace ugvr
