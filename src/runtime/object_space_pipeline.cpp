// The threads of the object-space pipeline and how they hand work to each other (paper 3, 3.4, 3.5). The
// geometry (projection/) and the per-pixel merging (merging/) know nothing of threads; this file only moves
// buffers and hands out work.
#include "runtime/object_space_pipeline.h"

#include <algorithm>
#include <limits>

namespace ugvr {

int mergerAreas(const RenderOptions& o) { return o.pipeline.mergers > 0 ? o.pipeline.mergers : std::max(1, o.projectors); }

std::size_t defaultPoolBytes(const RenderOptions& o) {
    const std::size_t bufferBytes = static_cast<std::size_t>(o.pipeline.bufferSize) * sizeof(RaySegment);
    const std::size_t areas = static_cast<std::size_t>(mergerAreas(o));
    const std::size_t minimum = (static_cast<std::size_t>(o.projectors) * areas + 2 * areas + 2) * bufferBytes;
    return std::max<std::size_t>(16u << 20, minimum);
}

namespace {

// A buffer held back until it is due, in the pending list's order: latest first, so that the next due is at the back.
void holdBack(std::vector<SegmentBuffer*>& pending, SegmentBuffer* b) {
    const auto later = [](const SegmentBuffer* x, const SegmentBuffer* y) { return x->job != y->job ? x->job > y->job : x->seq > y->seq; };
    pending.insert(std::upper_bound(pending.begin(), pending.end(), b, later), b);
}

std::unique_ptr<SegmentPool> makePool(const RenderOptions& o) {
    const std::size_t poolBytes = o.pipeline.poolMB > 0 ? static_cast<std::size_t>(o.pipeline.poolMB * 1024 * 1024) : defaultPoolBytes(o);
    const std::size_t bufferSegments = static_cast<std::size_t>(o.pipeline.bufferSize);
    const std::size_t count = std::max<std::size_t>(2, poolBytes / (bufferSegments * sizeof(RaySegment)));
    return std::make_unique<SegmentPool>(bufferSegments, count, o.pipeline.usePool);
}

} // namespace

ObjectSpacePipeline::ObjectSpacePipeline(const Partition& partition, const TransferFunction& tf, const RenderOptions& options)
    : RenderStrategy(partition, tf, options), areas_(mergerAreas(options)), mergerThreads_(options.pipeline.mergers > 0),
      bufferSize_(static_cast<std::uint32_t>(options.pipeline.bufferSize)), pool_(makePool(options)) {
    for (int m = 0; m < areas_; ++m) {
        auto s = std::make_unique<MergerState>();
        s->queue = std::make_unique<MergerQueue>(static_cast<std::size_t>(options_.pipeline.mergerQueueSize));
        mergers_.push_back(std::move(s));
    }
    mergerState_.resize(options_.pipeline.mergers);
    for (int i = 0; i < options_.projectors; ++i) {
        auto s = std::make_unique<ProjectorThread>();
        s->sink.pipeline = this;
        s->sink.current.assign(static_cast<std::size_t>(areas_), nullptr);
        s->sink.sent.assign(static_cast<std::size_t>(areas_), 0);
        projectorState_.push_back(std::move(s));
    }
    for (int i = 0; i < options_.projectors; ++i) addWorker([this, i] { projectorFrame(i); });
    for (int m = 0; m < options_.pipeline.mergers; ++m) addWorker([this, m] { mergerFrame(m); });
}

ObjectSpacePipeline::~ObjectSpacePipeline() { stopWorkers(); }

// ---- the main thread -------------------------------------------------------------------------------

void ObjectSpacePipeline::prepareFrame(const View& view) {
    if (view.width != tilesWidth_ || view.height != tilesHeight_) {
        tiles_ = TileMap(view.width, view.height, options_.pipeline.tileSize, areas_);
        tilesWidth_ = view.width;
        tilesHeight_ = view.height;
    }
    anyOpaquePublished_.store(false, std::memory_order_relaxed);
    for (int m = 0; m < areas_; ++m) {
        MergerState& state = *mergers_[m];
        state.merger.beginFrame(tiles_.localPixels(m), &tf_, options_.earlyTermination);
        state.queue->reset();
        state.pending.clear();
        state.nextJob = 0;
        state.nextSeq = 0;
        if (options_.earlyTermination) {
            const std::size_t pixels = tiles_.localPixels(m);
            if (state.opaqueDepthSize != pixels) {
                state.opaqueDepth = std::make_unique<std::atomic<float>[]>(pixels);
                state.opaqueDepthSize = pixels;
            }
            for (std::size_t i = 0; i < pixels; ++i)
                state.opaqueDepth[i].store(std::numeric_limits<float>::infinity(), std::memory_order_relaxed);
            state.merger.publishOpacity(state.opaqueDepth.get(), &anyOpaquePublished_);
        }
    }
    const std::size_t jobs = queuedBlocks();
    if (jobCapacity_ < jobs) {
        jobDone_ = std::make_unique<std::atomic<bool>[]>(jobs);
        jobCapacity_ = jobs;
    }
    for (std::size_t j = 0; j < jobs; ++j) jobDone_[j].store(false, std::memory_order_relaxed);
    jobBuffers_.assign(jobs * static_cast<std::size_t>(areas_), 0);
    firstOpenJob_.store(0);
    pool_->resetPeak();
    nextJob_.store(0);
    nextArea_.store(0);
    activeProjectors_.store(options_.projectors);
}

void ObjectSpacePipeline::seedSurfaceDepths() {
    const SurfaceImage& s = *surfaces();
    for (int m = 0; m < areas_; ++m)
        tiles_.forEachPixel(m, [&](int row, int col, std::uint32_t local) {
            const float d = s.depth[static_cast<std::size_t>(row) * s.width + col];
            if (d < std::numeric_limits<float>::infinity()) mergers_[m]->merger.setSurfaceDepth(local, d);
        });
}

void ObjectSpacePipeline::addStats(FrameStats& st) const {
    for (const auto& p : projectorState_) addWorkerStats(st, "projector", p->stats);
    for (const auto& m : mergers_) addMergerCounters(st, m->merger.counters);
    for (const MergerThread& m : mergerState_) st.threads.push_back({"merger", m.busyMs, m.waitMs});
    st.peakPoolBuffers = pool_->peakInUse();
    st.peakPoolBytes = st.peakPoolBuffers * bufferSize_ * sizeof(RaySegment);
}

// ---- buffer hand-off -------------------------------------------------------------------------------

bool ObjectSpacePipeline::RoutingSink::hidden(int r0, int r1, int c0, int c1, float depth) const {
    const TileMap& tiles = pipeline->tiles_;
    for (int row = r0; row <= r1; ++row)
        for (int col = c0; col <= c1; ++col) {
            const MergerState& m = *pipeline->mergers_[tiles.owner(row, col)];
            if (!(depth >= m.opaqueDepth[tiles.local(row, col)].load(std::memory_order_relaxed))) return false;
        }
    return true;
}

void ObjectSpacePipeline::RoutingSink::flush() {
    routing::flush(*pipeline->pool_, *this, [&](int m, SegmentBuffer* b) { pipeline->submit(m, b, *this); });
}

// Takes area m's queue into its pending list and merges what is due, in the merge order (`s.mutex` held);
// true if it took or merged anything.
bool ObjectSpacePipeline::mergeInOrder(MergerState& s, int m) {
    bool progress = false;
    SegmentBuffer* b = nullptr;
    while (s.queue->tryPop(b)) {
        progress = true;
        if (b) holdBack(s.pending, b);
    }
    const std::size_t jobs = queuedBlocks();
    for (;;) {
        if (!s.pending.empty() && s.pending.back()->job == s.nextJob && s.pending.back()->seq == s.nextSeq) {
            SegmentBuffer* next = s.pending.back();
            s.pending.pop_back();
            s.merger.addBuffer(next->segments, next->count);
            pool_->release(next);
            ++s.nextSeq;
            progress = true;
        } else if (s.nextJob < jobs && jobDone_[s.nextJob].load(std::memory_order_acquire) &&
                   jobBuffers_[s.nextJob * static_cast<std::size_t>(areas_) + static_cast<std::size_t>(m)] == s.nextSeq) {
            ++s.nextJob;
            s.nextSeq = 0;
        } else {
            return progress;
        }
    }
}

// Merges what is due in any area whose state is free, looking first at `preferred`; true if it did anything.
bool ObjectSpacePipeline::helpMerge(int preferred) {
    for (int k = 0; k < areas_; ++k) {
        const int m = (preferred + k) % areas_;
        MergerState& s = *mergers_[m];
        if (s.queue->empty() || !s.mutex.try_lock()) continue;
        const bool progress = mergeInOrder(s, m);
        s.mutex.unlock();
        if (progress) return true;
    }
    return false;
}

SegmentBuffer* ObjectSpacePipeline::acquireBuffer(RoutingSink& sink) {
    // The pool's last areas_ buffers are for the earliest unfinished job, whose buffers the mergers take next.
    const auto keep = [&] { return sink.job == firstOpenJob_.load() ? std::size_t{0} : static_cast<std::size_t>(areas_); };
    return routing::acquire(
        *pool_, sink, [&](int m, SegmentBuffer* b) { submit(m, b, sink); }, [this](int round) { return helpMerge(round); }, keep);
}

void ObjectSpacePipeline::submit(int m, SegmentBuffer* b, RoutingSink& sink) {
    b->job = static_cast<std::uint32_t>(sink.job);
    b->seq = sink.sent[static_cast<std::size_t>(m)]++;
    if (!mergerThreads_ && mergeNow(m, b)) return;
    routing::push(*mergers_[m]->queue, b, sink, [&] { return helpMerge(m); });
}

// The end of a job: its partly filled buffers handed in, how many went to each area recorded, the job marked
// done, and a tick queued for each area (a full queue needs none), so that whoever merges there looks again.
void ObjectSpacePipeline::finishJob(RoutingSink& sink) {
    for (std::size_t m = 0; m < sink.current.size(); ++m)
        if (SegmentBuffer*& b = sink.current[m]; b && b->count > 0) {
            SegmentBuffer* full = b;
            b = nullptr;
            submit(static_cast<int>(m), full, sink);
        }
    for (std::size_t m = 0; m < sink.sent.size(); ++m) {
        jobBuffers_[sink.job * static_cast<std::size_t>(areas_) + m] = sink.sent[m];
        sink.sent[m] = 0;
    }
    jobDone_[sink.job].store(true);  // sequentially consistent with the loads below: see the loop's comment
    // Advance the earliest open job over the done ones. Two projectors finishing jobs j and j + 1 at once: each
    // stores its flag before it reads the other's, so at least one of them sees both.
    std::size_t first = firstOpenJob_.load();
    while (first < queuedBlocks() && jobDone_[first].load())
        if (firstOpenJob_.compare_exchange_weak(first, first + 1)) ++first;
    for (auto& area : mergers_) (void)area->queue->tryPush(nullptr);
}

// No merger threads: merge a full buffer at once if its area is free (with what was queued for it while
// another projector held it, in the merge order); false if the area is busy (the buffer is then queued).
bool ObjectSpacePipeline::mergeNow(int m, SegmentBuffer* b) {
    MergerState& s = *mergers_[m];
    if (!s.mutex.try_lock()) return false;
    holdBack(s.pending, b);
    mergeInOrder(s, m);
    s.mutex.unlock();
    return true;
}

// No merger threads: once every projector is done (nothing more will be queued), the projectors share
// out the areas, each draining its queue and compositing its pixels.
void ObjectSpacePipeline::compositeAreas() {
    while (activeProjectors_.load(std::memory_order_acquire) > 0)
        if (!helpMerge(0)) std::this_thread::sleep_for(std::chrono::microseconds(20));
    for (;;) {
        const int m = nextArea_.fetch_add(1, std::memory_order_relaxed);
        if (m >= areas_) break;
        MergerState& s = *mergers_[m];
        std::lock_guard lock(s.mutex);
        mergeInOrder(s, m);  // every job done: all that is left is due
        compositeArea(m);
    }
}

void ObjectSpacePipeline::compositeArea(int m) {
    Image& img = *image_;
    const IntervalMerger& merger = mergers_[m]->merger;
    tiles_.forEachPixel(m, [&](int row, int col, std::uint32_t local) { img.at(col, row) = merger.composite(local); });
}

// ---- the workers -----------------------------------------------------------------------------------

void ObjectSpacePipeline::projectorFrame(int index) {
    ProjectorThread& me = *projectorState_[index];
    me.projector.counters = ProjectorCounters{};
    me.sink.waitMs = 0;
    me.sink.poolWaits = 0;
    me.stats.blocksSkipped = 0;
    me.stats.blocksOccluded = 0;
    const auto t0 = Clock::now();
    projectBlocks(me);
    me.sink.flush();
    if (activeProjectors_.fetch_sub(1) == 1)
        for (auto& m : mergers_) m->queue->close();
    // Out of blocks: help the mergers drain rather than sit idle.
    while (helpMerge(index)) {
    }
    if (!mergerThreads_) compositeAreas();
    const double total = msSince(t0);
    WorkerStats& st = me.stats;
    st.waitMs = me.sink.waitMs;
    st.busyMs = total - st.waitMs;
    st.tets = me.projector.counters.tets;
    st.segments = me.projector.counters.segments;
    st.anomalies = me.projector.counters.anomalies;
    st.tetsHidden = me.projector.counters.tetsHidden;
    st.poolWaits = me.sink.poolWaits;
}

// Takes blocks from the frame's queue until it is empty, projecting those neither invisible nor hidden.
void ObjectSpacePipeline::projectBlocks(ProjectorThread& me) {
    const std::size_t n = queuedBlocks();
    for (;;) {
        const std::size_t j = nextJob_.fetch_add(1, std::memory_order_relaxed);
        if (j >= n) break;
        me.sink.job = j;
        projectJob(me, queuedBlock(j));
        finishJob(me.sink);
    }
}

void ObjectSpacePipeline::projectJob(ProjectorThread& me, int blockIndex) {
    if (!culling_.visible(blockIndex, setup_)) {
        ++me.stats.blocksSkipped;
        return;
    }
    const CellBlock& block = partition_.blocks()[blockIndex];
    if (me.sink.mayHide()) {  // early ray termination: skip a block whose footprint is opaque in front of it
        const PixelWindow f = boxFootprint(block.bounds, setup_);  // clamped to the image, or empty
        if (f.row0 <= f.row1 && f.col0 <= f.col1 &&
            me.sink.hidden(f.row0, f.row1, f.col0, f.col1, nearestRayDepth(block.bounds, *setup_.view))) {
            ++me.stats.blocksOccluded;
            return;
        }
    }
    StagedSink<RoutingSink> staged(me.sink, setup_.view->width);
    me.projector.projectBlock(block, setup_, staged, cellOrderFor(options_.cellOrder, me.projector, culling_, blockIndex, block, setup_));
}

void ObjectSpacePipeline::mergerFrame(int m) {
    MergerState& s = *mergers_[m];
    MergerThread& me = mergerState_[m];
    me.busyMs = me.waitMs = 0;
    for (;;) {
        const auto tw = Clock::now();
        SegmentBuffer* b = nullptr;
        const bool got = s.queue->pop(b);
        me.waitMs += msSince(tw);
        if (!got) break;
        const auto tb = Clock::now();
        {
            std::lock_guard lock(s.mutex);
            if (b) holdBack(s.pending, b);
            mergeInOrder(s, m);
        }
        me.busyMs += msSince(tb);
    }
    const auto tc = Clock::now();
    {
        std::lock_guard lock(s.mutex);
        mergeInOrder(s, m);  // every job done: all that is left is due
        compositeArea(m);
    }
    me.busyMs += msSince(tc);
}

} // namespace ugvr
