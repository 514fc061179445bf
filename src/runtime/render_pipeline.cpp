// The threads of the renderer and how they hand work to each other (paper 3, 3.4, 3.5), and the image-space
// alternative (bands of rows, each thread projecting and merging its own). The geometry (projection/) and the
// per-pixel merging (merging/) know nothing of threads; this file only moves buffers and hands out work.
#include <algorithm>
#include <atomic>
#include <barrier>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>

#include "merging/interval_merger.h"
#include "projection/block_culling.h"
#include "projection/tet_projector.h"
#include "runtime/bounded_queue.h"
#include "runtime/frame_gate.h"
#include "runtime/segment_pool.h"
#include "runtime/tile_map.h"
#include "ugvr/renderer.h"

namespace ugvr {

void chooseThreads(int hardwareThreads, int& projectors, int& mergers) {
    // One thread: it projects and merges (no merger threads), so that one hardware thread is used. More: as
    // many projectors as mergers as hardware threads, the fastest measured on 2 cores, ahead of P1M1 and of
    // projectors that merge for themselves (whose cores then share both working sets; docs/benchmarks.md).
    const int n = std::max(1, hardwareThreads);
    projectors = n;
    mergers = n == 1 ? 0 : n;
}

int mergerAreas(const RenderOptions& o) { return o.mergers > 0 ? o.mergers : std::max(1, o.projectors); }

std::size_t defaultPoolBytes(const RenderOptions& o) {
    const std::size_t bufferBytes = static_cast<std::size_t>(o.bufferSize) * sizeof(RaySegment);
    const std::size_t areas = static_cast<std::size_t>(mergerAreas(o));
    const std::size_t minimum = (static_cast<std::size_t>(o.projectors) * areas + 2 * areas + 2) * bufferBytes;
    return std::max<std::size_t>(16u << 20, minimum);
}

namespace {

using Clock = std::chrono::steady_clock;
inline double msSince(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
constexpr long kWaitSliceUs = 200;

} // namespace

struct Renderer::Impl {
    struct MergerState {
        IntervalMerger merger;
        std::mutex mutex;  // held by whoever merges into this state: the merger thread or a helping projector
        std::unique_ptr<MergerQueue> queue;
        // Early ray termination for the projector threads: per local pixel the depth from which it is opaque
        // (+inf while it is not), published by the merger as it finds out (IntervalMerger::publishOpacity).
        std::unique_ptr<std::atomic<float>[]> opaqueDepth;
        std::size_t opaqueDepthSize = 0;
    };
    std::atomic<bool> anyOpaquePublished{false};

    // Routes a projector's segments into its per-merger buffers.
    struct RoutingSink {
        Impl* impl = nullptr;
        std::vector<SegmentBuffer*> current;
        double waitMs = 0;
        std::uint64_t poolWaits = 0;

        // A projector's segment (through StagedSink): into the buffer of the merger owning its tile.
        void take(int row, int col, const RaySegment& s) {
            const int m = impl->tiles.owner(row, col);
            SegmentBuffer*& b = current[m];
            if (!b) b = impl->acquireBuffer(*this);
            b->segments[b->count++] = RaySegment{impl->tiles.local(row, col), s.depthIn, s.depthOut, s.scalarIn, s.scalarOut};
            if (b->count == impl->bufferSize) {
                impl->submit(m, b, *this);
                b = nullptr;
            }
        }
        // Early ray termination (TetProjector and projectorMain ask): what the mergers have published so far. A
        // value read late only skips less; the mergers drop whatever lies behind an opaque interval anyway.
        bool mayHide() const { return impl->anyOpaquePublished.load(std::memory_order_relaxed); }
        bool hidden(int r0, int r1, int c0, int c1, float depth) const {
            for (int row = r0; row <= r1; ++row)
                for (int col = c0; col <= c1; ++col) {
                    const MergerState& m = *impl->mergers[impl->tiles.owner(row, col)];
                    if (!(depth >= m.opaqueDepth[impl->tiles.local(row, col)].load(std::memory_order_relaxed))) return false;
                }
            return true;
        }
        void flush() {
            for (std::size_t m = 0; m < current.size(); ++m)
                if (current[m]) {
                    if (current[m]->count > 0)
                        impl->submit(static_cast<int>(m), current[m], *this);
                    else
                        impl->pool->release(current[m]);
                    current[m] = nullptr;
                }
        }
    };

    struct ProjectorThread {
        TetProjector projector;
        VisibilitySorter sorter;  // image-space bands: this thread's share of the frame's block orders
        std::vector<OrderChunk> chunks;
        ProjectedVertices vertices;  // image-space bands: the block being projected in parts
        RoutingSink sink;
        double busyMs = 0, waitMs = 0;
        std::uint64_t tets = 0, segments = 0, anomalies = 0, blocksSkipped = 0, poolWaits = 0, blocksOccluded = 0, tetsHidden = 0;
    };
    struct MergerThread {
        double busyMs = 0, waitMs = 0;
    };

    const Partition& partition;
    TransferFunction tf;
    RenderOptions options;
    int areas;           // merger states (image areas)
    bool mergerThreads;  // false: the projectors merge
    std::uint32_t bufferSize;
    BlockCulling culling;

    std::unique_ptr<SegmentPool> pool;
    std::vector<std::unique_ptr<MergerState>> mergers;
    std::vector<std::unique_ptr<ProjectorThread>> projectorState;
    std::vector<MergerThread> mergerState;
    std::vector<std::thread> threads;

    FrameGate frameGate;  // frame hand-off between the main thread and the workers

    // The current frame (written by the main thread before frameGate.start()).
    TileMap tiles;
    int tilesWidth = -1, tilesHeight = -1;
    ProjectionSetup setup;
    std::vector<int> jobs;          // block indices in queue order
    std::vector<int> fixedOrder;    // QueueOrder::Alternate: built once
    bool consumeFromBack = false;
    std::uint64_t frameNumber = 0;
    std::atomic<std::size_t> nextJob{0};
    std::atomic<int> activeProjectors{0};
    std::atomic<int> nextArea{0};  // no merger threads: the next area to composite
    Image* image = nullptr;

    // Image-space parallelism: per band of rows its own merger state; per block this frame's visibility and
    // the rows its bounds may cover.
    std::vector<std::unique_ptr<IntervalMerger>> bandMergers;
    int bandRows = 0, bandCount = 0;
    std::atomic<int> nextBand{0};
    // Bands are handed out costliest first, by their time in the previous frame (views change little from frame
    // to frame), so that the threads finish together (longest-processing-time-first scheduling).
    std::vector<int> bandOrder;
    std::vector<double> bandMs;
    std::vector<std::uint8_t> blockVisible;
    std::vector<PixelWindow> blockFootprint;
    std::vector<float> blockNearDepth;  // early ray termination: nearestRayDepth of each block's bounds
    // Per visible block this frame's order of its tetrahedra (visibility order where useVisibilityOrder picks it,
    // else the block tree's), found once by whichever thread takes the block before any band is projected.
    std::vector<std::vector<std::uint32_t>> blockOrders;
    // Where a block in tree order spans several bands: its chunks (partition.h) as runs of that order, with the
    // rows each may cover, so that a band projects only the chunks that reach it. Empty: the whole order.
    struct ChunkRows {
        std::uint32_t begin, end;
        int row0, row1;
    };
    std::vector<std::vector<ChunkRows>> blockChunkRows;
    // The visibility order across blocks (CrossBlockOrder): each visible block prepared (and its vertices
    // transformed, shared by every band) by whichever thread takes it before sortsDone; then the first worker
    // finds the runs, publishing each as it goes, and every band walks them, starting on those already out.
    bool acrossBlocks = false;
    // Ordered across blocks where at least this share of the visible blocks would pay for sorting on their own
    // (useVisibilityOrder: a close-up), every visible block then taking part. ONERA M6: about a third of them in
    // the wing close-up, 0-2 of 128 in the full view (CHANGELOG.md, 0.1.0, "Visibility order").
    static constexpr std::size_t kAcrossBlocksShare = 8;
    // Pixels a band may hold in the order across blocks before it is split further: the 400 x 400 close-up is
    // fastest in 100-row bands (4: 1.3 % over 8), onera-m6-large's at 1024 x 1024 in 64- to 128-row ones (16 or
    // 8 bands; 256 rows 4.5 % slower), its merger state then far beyond the caches.
    static constexpr std::size_t kAcrossBlocksBandPixels = 131072;
    CrossBlockOrder crossOrder;
    // Room for CrossBlockOrder::maxRuns, made before the frame so that nothing moves while read; left
    // uninitialised (a frame writes a few percent of it: the rest never becomes resident).
    std::unique_ptr<OrderRun[]> runs;
    std::size_t runCapacity = 0;
    std::vector<ProjectedVertices> blockVertices;
    // The rows each taking block's tetrahedra may cover, and each run's (so that a band skips the runs that
    // cannot reach it without looking at their tetrahedra): all rows for a tetrahedron not wholly in front.
    struct RowSpan {
        std::int32_t row0, row1;
    };
    std::vector<std::vector<RowSpan>> tetRows;
    std::unique_ptr<RowSpan[]> runRows;
    // Runs [0, publishedRuns) are final: the bands start on them while the first worker still orders the rest.
    std::atomic<std::size_t> publishedRuns{0};
    std::atomic<bool> orderDone{false};
    std::atomic<std::size_t> nextSort{0};
    std::unique_ptr<std::barrier<>> sortsDone;
    static constexpr std::size_t kBandBufferSegments = 1024;  // a thread's segments between merges (L1-sized)

    Impl(const Partition& p, const TransferFunction& t, const RenderOptions& o)
        : partition(p), tf(t), options(o), areas(o.imageSpace ? 0 : mergerAreas(o)), mergerThreads(o.mergers > 0),
          bufferSize(static_cast<std::uint32_t>(o.bufferSize)), culling(p, tf, o.skipInvisibleBlocks) {
        if (options.imageSpace) {  // no segment hand-off: nothing for merger threads, the pool or the queues
            options.mergers = 0;
            mergerThreads = false;
        }
        const std::size_t poolBytes = options.imageSpace ? 0
                                      : options.poolMB > 0 ? static_cast<std::size_t>(options.poolMB * 1024 * 1024)
                                                           : defaultPoolBytes(options);
        const std::size_t bufferBytes = bufferSize * sizeof(RaySegment);
        const std::size_t count = std::max<std::size_t>(2, poolBytes / bufferBytes);
        pool = options.imageSpace ? std::make_unique<SegmentPool>(1, 2, true)  // unused: nothing to hand off
                                  : std::make_unique<SegmentPool>(bufferSize, count, options.usePool);
        for (int m = 0; m < areas; ++m) {
            auto s = std::make_unique<MergerState>();
            s->queue = std::make_unique<MergerQueue>(static_cast<std::size_t>(options.mergerQueueSize));
            mergers.push_back(std::move(s));
        }
        mergerState.resize(options.mergers);
        for (int i = 0; i < options.projectors; ++i) {
            auto s = std::make_unique<ProjectorThread>();
            s->sink.impl = this;
            s->sink.current.assign(static_cast<std::size_t>(areas), nullptr);
            projectorState.push_back(std::move(s));
        }
        if (options.imageSpace) sortsDone = std::make_unique<std::barrier<>>(options.projectors);
        for (int i = 0; i < options.projectors; ++i)
            threads.emplace_back([this, i] { options.imageSpace ? bandWorkerMain(i) : projectorMain(i); });
        for (int m = 0; m < options.mergers; ++m) threads.emplace_back([this, m] { mergerMain(m); });
    }

    ~Impl() {
        frameGate.stop();
        for (auto& t : threads) t.join();
    }

    // ---- buffer hand-off ---------------------------------------------------------------------------

    // Merges one queued buffer of any merger whose state is free; true if it did.
    bool helpMerge(int preferred) {
        const int n = static_cast<int>(mergers.size());
        for (int k = 0; k < n; ++k) {
            MergerState& s = *mergers[(preferred + k) % n];
            if (s.queue->empty() || !s.mutex.try_lock()) continue;
            SegmentBuffer* b = nullptr;
            if (s.queue->tryPop(b)) s.merger.addBuffer(b->segments, b->count);
            s.mutex.unlock();
            if (b) {
                pool->release(b);
                return true;
            }
        }
        return false;
    }

    SegmentBuffer* acquireBuffer(RoutingSink& sink) {
        if (SegmentBuffer* b = pool->tryAcquire()) return b;
        // The pool is dry. Hand in this projector's partly filled buffers first, so that buffers held by
        // waiting projectors can never starve the mergers (no deadlock however small the pool), then merge
        // while waiting.
        ++sink.poolWaits;
        const auto t0 = Clock::now();
        for (std::size_t m = 0; m < sink.current.size(); ++m)
            if (sink.current[m] && sink.current[m]->count > 0) {
                SegmentBuffer* partial = sink.current[m];
                sink.current[m] = nullptr;
                submit(static_cast<int>(m), partial, sink);
            }
        SegmentBuffer* b = nullptr;
        int round = 0;
        while (!(b = pool->tryAcquire())) {
            if (helpMerge(round++)) continue;
            b = pool->acquireFor(kWaitSliceUs);
            if (b) break;
        }
        sink.waitMs += msSince(t0);
        return b;
    }

    void submit(int m, SegmentBuffer* b, RoutingSink& sink) {
        if (!mergerThreads && mergeNow(m, b)) return;
        MergerQueue& q = *mergers[m]->queue;
        if (q.tryPush(b)) return;
        const auto t0 = Clock::now();
        for (;;) {
            if (helpMerge(m)) {
                if (q.tryPush(b)) break;
                continue;
            }
            if (q.pushFor(b, kWaitSliceUs)) break;
        }
        sink.waitMs += msSince(t0);
    }

    // No merger threads: merge a full buffer at once if its area is free, with what was queued for it
    // while another projector held it; false if the area is busy (the buffer is then queued).
    bool mergeNow(int m, SegmentBuffer* b) {
        MergerState& s = *mergers[m];
        if (!s.mutex.try_lock()) return false;
        s.merger.addBuffer(b->segments, b->count);
        pool->release(b);
        SegmentBuffer* queued = nullptr;
        while (s.queue->tryPop(queued)) {
            s.merger.addBuffer(queued->segments, queued->count);
            pool->release(queued);
        }
        s.mutex.unlock();
        return true;
    }

    // No merger threads: once every projector is done (nothing more will be queued), the projectors share
    // out the areas, each draining its queue and compositing its pixels.
    void compositeAreas() {
        while (activeProjectors.load(std::memory_order_acquire) > 0)
            if (!helpMerge(0)) std::this_thread::sleep_for(std::chrono::microseconds(20));
        for (;;) {
            const int m = nextArea.fetch_add(1, std::memory_order_relaxed);
            if (m >= areas) break;
            MergerState& s = *mergers[m];
            std::lock_guard lock(s.mutex);
            SegmentBuffer* b = nullptr;
            while (s.queue->tryPop(b)) {
                s.merger.addBuffer(b->segments, b->count);
                pool->release(b);
            }
            compositeArea(m);
        }
    }

    void compositeArea(int m) {
        Image& img = *image;
        const IntervalMerger& merger = mergers[m]->merger;
        tiles.forEachPixel(m, [&](int row, int col, std::uint32_t local) { img.at(col, row) = merger.composite(local); });
    }

    // ---- threads -----------------------------------------------------------------------------------

    void projectorMain(int index) {
        ProjectorThread& me = *projectorState[index];
        std::uint64_t seen = 0;
        while (frameGate.next(seen)) {
            me.projector.counters = ProjectorCounters{};
            me.sink.waitMs = 0;
            me.sink.poolWaits = 0;
            me.blocksSkipped = 0;
            me.blocksOccluded = 0;
            const auto t0 = Clock::now();
            const std::size_t n = jobs.size();
            for (;;) {
                const std::size_t j = nextJob.fetch_add(1, std::memory_order_relaxed);
                if (j >= n) break;
                const int blockIndex = jobs[consumeFromBack ? n - 1 - j : j];
                if (!culling.visible(blockIndex, setup)) {
                    ++me.blocksSkipped;
                    continue;
                }
                const CellBlock& block = partition.blocks()[blockIndex];
                if (me.sink.mayHide()) {  // early ray termination: skip a block whose footprint is opaque in front of it
                    const PixelWindow f = boxFootprint(block.bounds, setup);  // clamped to the image, or empty
                    if (f.row0 <= f.row1 && f.col0 <= f.col1 &&
                        me.sink.hidden(f.row0, f.row1, f.col0, f.col1, nearestRayDepth(block.bounds, *setup.view))) {
                        ++me.blocksOccluded;
                        continue;
                    }
                }
                StagedSink<RoutingSink> staged(me.sink, setup.view->width);
                me.projector.projectBlock(block, setup, staged, cellOrderFor(options.cellOrder, me.projector, block, setup));
            }
            me.sink.flush();
            if (activeProjectors.fetch_sub(1) == 1)
                for (auto& m : mergers) m->queue->close();
            // Out of blocks: help the mergers drain rather than sit idle.
            while (helpMerge(index)) {
            }
            if (!mergerThreads) compositeAreas();
            const double total = msSince(t0);
            me.waitMs = me.sink.waitMs;
            me.busyMs = total - me.waitMs;
            me.tets = me.projector.counters.tets;
            me.segments = me.projector.counters.segments;
            me.anomalies = me.projector.counters.anomalies;
            me.tetsHidden = me.projector.counters.tetsHidden;
            me.poolWaits = me.sink.poolWaits;
            frameGate.finish();
        }
    }

    // Collects a band's segments into a small thread-local buffer and merges them when it is full.
    struct BandSink {
        IntervalMerger* merger;
        int row0, width;
        RaySegment* buffer;
        std::size_t count = 0;
        // The projector writes through a cursor of its own (tet_projector.h, SegmentCursor): local pixel index
        // (row - row0) * width + column.
        SegmentCursor openCursor() {
            return {buffer + count, buffer + kBandBufferSegments, static_cast<std::uint32_t>(row0 * width)};
        }
        SegmentCursor flushCursor(RaySegment* next) {
            closeCursor(next);
            flush();
            return openCursor();
        }
        void closeCursor(RaySegment* next) { count = static_cast<std::size_t>(next - buffer); }
        bool mayHide() const { return merger->anyOpaque(); }
        // Whether every pixel of rows r0..r1, columns c0..c1 (inside the band) is opaque in front of `depth`.
        bool hidden(int r0, int r1, int c0, int c1, float depth) const {
            for (int row = r0; row <= r1; ++row)
                for (int col = c0; col <= c1; ++col)
                    if (!merger->behindOpaque(static_cast<std::uint32_t>((row - row0) * width + col), depth)) return false;
            return true;
        }
        void flush() {
            merger->addBuffer(buffer, count);
            count = 0;
        }
    };

    void boundTetRows(int b) {
        const CellBlock& block = partition.blocks()[b];
        const ProjectedVertices& pv = blockVertices[b];
        std::vector<RowSpan>& rows = tetRows[b];
        rows.resize(block.tetCount());
        const bool wide = block.wideIndices();
        for (std::size_t t = 0; t < rows.size(); ++t) {
            RowSpan r{std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::min()};
            bool inFront = true;
            for (int k = 0; k < 4; ++k) {
                const std::size_t v = wide ? block.tetVertices32[4 * t + k] : block.tetVertices16[4 * t + k];
                inFront = inFront && pv.front[v];
                r.row0 = std::min(r.row0, pv.rowLo[v]);
                r.row1 = std::max(r.row1, pv.rowHi[v]);
            }
            rows[t] = inFront ? r : RowSpan{std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max()};
        }
    }

    // The first worker, once every taking block is prepared: the runs, each published with its rows.
    void orderAcrossBlocks() {
        std::size_t count = 0;
        crossOrder.order(jobs, [&](const OrderRun& run) {
            runs[count] = run;
            runRows[count] = rowsOf(run);
            publishedRuns.store(++count, std::memory_order_release);
        });
        orderDone.store(true, std::memory_order_release);
    }

    RowSpan rowsOf(const OrderRun& run) const {
        if (run.whole) return {std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max()};
        RowSpan span{std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::min()};
        const std::uint32_t* order = crossOrder.blockOrder(run.block).data();
        const RowSpan* rows = tetRows[run.block].data();
        for (std::uint32_t k = run.begin; k < run.end; ++k) {
            span.row0 = std::min(span.row0, rows[order[k]].row0);
            span.row1 = std::max(span.row1, rows[order[k]].row1);
        }
        return span;
    }

    void bandWorkerMain(int index) {
        ProjectorThread& me = *projectorState[index];
        std::vector<RaySegment> buffer(kBandBufferSegments);
        std::uint64_t seen = 0;
        while (frameGate.next(seen)) {
            me.projector.counters = ProjectorCounters{};
            me.blocksOccluded = 0;
            const auto t0 = Clock::now();
            const View& view = *setup.view;
            const std::size_t n = jobs.size();
            // Each visible block's order for this frame, once for all the bands it spans: its visibility order, or
            // its tree's order as a list (walking the tree of 8-tetrahedron leaves again in every band cost more
            // than projecting from the list).
            for (std::size_t j; (j = nextSort.fetch_add(1, std::memory_order_relaxed)) < n;) {
                const int b = jobs[j];
                if (!blockVisible[b]) continue;
                const CellBlock& block = partition.blocks()[b];
                const PixelWindow& f = blockFootprint[b];
                std::vector<ChunkRows>& rows = blockChunkRows[b];
                rows.clear();
                if (acrossBlocks) {  // (every visible block takes part)
                    crossOrder.prepare(partition, b, view);
                    transformBlock(block, setup, blockVertices[b]);
                    boundTetRows(b);
                } else if (useVisibilityOrder(options.cellOrder, block, f)) {
                    me.sorter.sort(block, view, blockOrders[b]);
                } else if (f.row0 / bandRows == f.row1 / bandRows) {  // within one band
                    frontToBackOrder(block, view, blockOrders[b]);
                } else {
                    frontToBackChunks(block, view, blockOrders[b], me.chunks);
                    for (const OrderChunk& c : me.chunks) {
                        const PixelWindow w = boxFootprint(block.chunkBounds[c.chunk], setup);
                        rows.push_back({c.begin, c.end, w.row0, w.row1});
                    }
                }
            }
            sortsDone->arrive_and_wait();
            if (acrossBlocks && index == 0) orderAcrossBlocks();
            for (;;) {
                const int slot = nextBand.fetch_add(1, std::memory_order_relaxed);
                if (slot >= bandCount) break;
                const int band = bandOrder[slot];
                const auto tBand = Clock::now();
                const int row0 = band * bandRows, row1 = std::min(view.height, row0 + bandRows) - 1;
                IntervalMerger& merger = *bandMergers[band];
                merger.beginFrame(static_cast<std::size_t>(row1 - row0 + 1) * view.width, &tf, options.earlyTermination);
                BandSink sink{&merger, row0, view.width, buffer.data()};
                me.projector.window = PixelWindow{row0, row1, 0, view.width - 1};
                // One block (run: a run of the order across blocks, or null for the block in its own order).
                auto project = [&](int b, const OrderRun* run) {
                    const PixelWindow& f = blockFootprint[b];
                    if (!blockVisible[b] || f.row1 < row0 || f.row0 > row1) return;
                    // Early ray termination: skip a block hidden in this band. (Not per run: a run is a few dozen
                    // tetrahedra, each tested on its own by the projector, and a flush per run would cut the
                    // merger's batches short.)
                    if (!run && sink.mayHide()) {
                        sink.flush();  // so that the merger's state is current
                        if (sink.hidden(std::max(row0, f.row0), std::min(row1, f.row1), f.col0, f.col1, blockNearDepth[b])) {
                            ++me.blocksOccluded;
                            return;
                        }
                    }
                    const CellBlock& block = partition.blocks()[b];
                    if (run) {
                        me.projector.projectList(block, blockVertices[b], crossOrder.blockOrder(b).data() + run->begin,
                                                 run->end - run->begin, setup, sink);
                        return;
                    }
                    const std::vector<ChunkRows>& rows = blockChunkRows[b];
                    if (rows.empty()) {
                        me.projector.projectBlock(block, setup, sink, blockOrders[b].data());
                        return;
                    }
                    // Only the chunks that reach this band, consecutive ones in one call.
                    bool transformed = false;
                    auto reaches = [&](const ChunkRows& c) { return c.row0 <= row1 && c.row1 >= row0; };
                    for (std::size_t k = 0; k < rows.size();) {
                        if (!reaches(rows[k])) {
                            ++k;
                            continue;
                        }
                        std::size_t e = k + 1;
                        while (e < rows.size() && reaches(rows[e])) ++e;
                        if (!transformed) {
                            transformBlock(block, setup, me.vertices);
                            transformed = true;
                        }
                        me.projector.projectList(block, me.vertices, blockOrders[b].data() + rows[k].begin,
                                                 rows[e - 1].end - rows[k].begin, setup, sink);
                        k = e;
                    }
                };
                if (acrossBlocks) {
                    for (std::size_t i = 0;;) {
                        const std::size_t ready = publishedRuns.load(std::memory_order_acquire);
                        if (i == ready) {
                            if (orderDone.load(std::memory_order_acquire) && i == publishedRuns.load(std::memory_order_acquire)) break;
                            std::this_thread::yield();  // caught up with the worker that orders
                            continue;
                        }
                        for (; i < ready; ++i)
                            if (runRows[i].row0 <= row1 && runRows[i].row1 >= row0)
                                project(runs[i].block, runs[i].whole ? nullptr : &runs[i]);
                    }
                } else {
                    for (std::size_t j = 0; j < n; ++j) project(jobs[consumeFromBack ? n - 1 - j : j], nullptr);
                }
                sink.flush();
                Image& img = *image;
                for (int row = row0; row <= row1; ++row)
                    for (int col = 0; col < view.width; ++col)
                        img.at(col, row) = merger.composite(static_cast<std::uint32_t>((row - row0) * view.width + col));
                bandMs[band] = msSince(tBand);
            }
            me.busyMs = msSince(t0);
            me.waitMs = 0;
            me.tets = 0;  // counted per block by the main thread (a block over several bands is looked at more than once)
            me.segments = me.projector.counters.segments;
            me.anomalies = me.projector.counters.anomalies;
            me.tetsHidden = me.projector.counters.tetsHidden;
            me.poolWaits = 0;
            me.blocksSkipped = 0;
            frameGate.finish();
        }
    }

    void mergerMain(int m) {
        MergerState& s = *mergers[m];
        MergerThread& me = mergerState[m];
        std::uint64_t seen = 0;
        while (frameGate.next(seen)) {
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
                    s.merger.addBuffer(b->segments, b->count);
                }
                pool->release(b);
                me.busyMs += msSince(tb);
            }
            const auto tc = Clock::now();
            {
                std::lock_guard lock(s.mutex);
                compositeArea(m);
            }
            me.busyMs += msSince(tc);
            frameGate.finish();
        }
    }

    // ---- the main thread ---------------------------------------------------------------------------

    void render(const View& view, Image& out, FrameStats* stats) {
        const auto t0 = Clock::now();
        if (out.width != view.width || out.height != view.height) out = Image(view.width, view.height);
        updateProjectionSetup(setup, view, culling.sceneDiagonal());
        if (options.clipToBox) setClipBox(setup, view, options.clipBox);
        if (!options.imageSpace && (view.width != tilesWidth || view.height != tilesHeight)) {
            tiles = TileMap(view.width, view.height, options.tileSize, areas);
            tilesWidth = view.width;
            tilesHeight = view.height;
        }
        if (options.queueOrder == QueueOrder::View) {
            jobs = partition.frontToBack(view);
            consumeFromBack = false;
        } else {
            if (fixedOrder.empty()) fixedOrder = partition.frontToBack(view);
            jobs = fixedOrder;
            consumeFromBack = (frameNumber % 2) == 1;
        }
        std::uint64_t imageSpaceTets = 0, imageSpaceSkipped = 0;
        if (options.imageSpace) {
            const std::size_t blocks = partition.blocks().size();
            blockVisible.assign(blocks, 0);
            blockFootprint.resize(blocks);
            blockNearDepth.resize(blocks);
            blockOrders.resize(blocks);
            blockChunkRows.resize(blocks);
            nextSort.store(0);
            std::size_t taking = 0, visible = 0;  // visible blocks, and those whose own sort pays
            for (std::size_t b = 0; b < blocks; ++b) {
                blockVisible[b] = culling.visible(static_cast<int>(b), setup);
                blockFootprint[b] = boxFootprint(partition.blocks()[b].bounds, setup);
                blockNearDepth[b] = nearestRayDepth(partition.blocks()[b].bounds, view);
                if (blockVisible[b])
                    imageSpaceTets += partition.blocks()[b].tetCount();
                else
                    ++imageSpaceSkipped;
                visible += blockVisible[b];
                taking += blockVisible[b] && useVisibilityOrder(options.cellOrder, partition.blocks()[b], blockFootprint[b]);
            }
            // The fixed queue's alternating ends keep the blocks' own orders.
            acrossBlocks = options.queueOrder == QueueOrder::View && taking >= 2 &&
                           (options.cellOrder == CellOrder::Visibility || kAcrossBlocksShare * taking >= visible);
            // One thread: three bands (merger state per band in cache, little duplicated work); more: four per
            // thread, which balance the last bands better. In the order across blocks (a close-up), where every
            // band walks the whole order and sets up again each tetrahedron it reaches, two per thread while a
            // band stays within kAcrossBlocksBandPixels (CHANGELOG.md, 0.1.0, "Pipeline and threads").
            const int acrossBlocksBands = std::max(
                2 * options.projectors, static_cast<int>((static_cast<std::size_t>(view.width) * view.height +
                                                          kAcrossBlocksBandPixels - 1) / kAcrossBlocksBandPixels));
            const int defaultBands = options.projectors == 1 ? 3 : acrossBlocks ? acrossBlocksBands : 4 * options.projectors;
            bandRows = options.bandRows > 0 ? options.bandRows
                                            : std::max(4, (view.height + defaultBands - 1) / defaultBands);
            const int count = (view.height + bandRows - 1) / bandRows;
            if (count != bandCount) {  // new geometry: no costs yet, natural order
                bandCount = count;
                bandMs.assign(count, 0.0);
            }
            bandOrder.resize(count);
            for (int b = 0; b < count; ++b) bandOrder[b] = b;
            std::stable_sort(bandOrder.begin(), bandOrder.end(), [&](int x, int y) { return bandMs[x] > bandMs[y]; });
            while (static_cast<int>(bandMergers.size()) < bandCount) bandMergers.push_back(std::make_unique<IntervalMerger>());
            if (acrossBlocks) {
                // Every visible block takes part: no face between two of them left unconstrained.
                crossOrder.beginFrame(partition, blockVisible);
                blockVertices.resize(blocks);
                tetRows.resize(blocks);
                const std::size_t most = CrossBlockOrder::maxRuns(partition, blockVisible);
                if (runCapacity < most) {
                    runs = std::make_unique_for_overwrite<OrderRun[]>(most);
                    runRows = std::make_unique_for_overwrite<RowSpan[]>(most);
                    runCapacity = most;
                }
                publishedRuns.store(0, std::memory_order_relaxed);
                orderDone.store(false, std::memory_order_relaxed);
            }
            nextBand.store(0);
        }
        anyOpaquePublished.store(false, std::memory_order_relaxed);
        for (int m = 0; m < areas; ++m) {  // none with image-space bands
            MergerState& state = *mergers[m];
            state.merger.beginFrame(tiles.localPixels(m), &tf, options.earlyTermination);
            state.queue->reset();
            if (options.earlyTermination) {
                const std::size_t pixels = tiles.localPixels(m);
                if (state.opaqueDepthSize != pixels) {
                    state.opaqueDepth = std::make_unique<std::atomic<float>[]>(pixels);
                    state.opaqueDepthSize = pixels;
                }
                for (std::size_t i = 0; i < pixels; ++i)
                    state.opaqueDepth[i].store(std::numeric_limits<float>::infinity(), std::memory_order_relaxed);
                state.merger.publishOpacity(state.opaqueDepth.get(), &anyOpaquePublished);
            }
        }
        pool->resetPeak();
        nextJob.store(0);
        nextArea.store(0);
        activeProjectors.store(options.projectors);
        image = &out;
        frameGate.start();
        frameGate.waitUntilFinished(options.projectors + options.mergers);
        image = nullptr;
        ++frameNumber;
        if (stats) {
            FrameStats& st = *stats;
            st = FrameStats{};
            st.ms = msSince(t0);
            for (int i = 0; i < options.projectors; ++i) {
                const ProjectorThread& p = *projectorState[i];
                st.tets += p.tets;
                st.segments += p.segments;
                st.anomalies += p.anomalies;
                st.blocksSkipped += p.blocksSkipped;
                st.poolWaits += p.poolWaits;
                st.blocksOccluded += p.blocksOccluded;
                st.tetsHidden += p.tetsHidden;
                st.threads.push_back({options.imageSpace ? "band worker" : "projector", p.busyMs, p.waitMs});
            }
            if (options.imageSpace) {
                st.tets = imageSpaceTets;
                st.blocksSkipped = imageSpaceSkipped;
            }
            auto addMerger = [&](const MergerCounters& c) {
                st.segmentsMergedOnArrival += c.mergedOnArrival;
                st.peakLiveIntervals += c.peakLiveIntervals;
                st.overlaps += c.overlaps;
                st.segmentsTerminated += c.terminated;
            };
            for (int b = 0; b < bandCount; ++b) addMerger(bandMergers[b]->counters);  // image-space bands
            for (int m = 0; m < areas; ++m) addMerger(mergers[m]->merger.counters);   // the pipeline's areas
            for (int m = 0; m < options.mergers; ++m)
                st.threads.push_back({"merger", mergerState[m].busyMs, mergerState[m].waitMs});
            if (options.imageSpace) {  // the threads' own small buffers
                st.peakPoolBuffers = static_cast<std::uint64_t>(options.projectors);
                st.peakPoolBytes = st.peakPoolBuffers * kBandBufferSegments * sizeof(RaySegment);
            } else {
                st.peakPoolBuffers = pool->peakInUse();
                st.peakPoolBytes = st.peakPoolBuffers * bufferSize * sizeof(RaySegment);
            }
        }
    }
};

Renderer::Renderer(const Partition& partition, const TransferFunction& tf, const RenderOptions& options)
    : impl_(std::make_unique<Impl>(partition, tf, options)) {}
Renderer::~Renderer() = default;
void Renderer::renderFrame(const View& view, Image& out, FrameStats* stats) { impl_->render(view, out, stats); }
Image Renderer::renderFrame(const View& view, FrameStats* stats) {
    Image out;
    impl_->render(view, out, stats);
    return out;
}
const RenderOptions& Renderer::options() const { return impl_->options; }
std::size_t Renderer::poolBytes() const { return impl_->pool->bytes(); }

} // namespace ugvr
