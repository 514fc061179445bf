// Image-space bands: the frame's per-block preparation shared out among the workers, then each band projected
// and merged by the worker that takes it.
#include "runtime/image_space_bands.h"

#include <algorithm>
#include <limits>

namespace ugvr {

namespace {

// Ordered across blocks where at least this share of the visible blocks would pay for sorting on their own
// (useVisibilityOrder: a close-up), every visible block then taking part. ONERA M6: about a third of them in
// the wing close-up, 0-2 of 128 in the full view (CHANGELOG.md, 0.1.0, "Visibility order").
constexpr std::size_t kAcrossBlocksShare = 8;
// Pixels a band may hold in the order across blocks before it is split further: the 400 x 400 close-up is
// fastest in 100-row bands (4: 1.3 % over 8), onera-m6-large's at 1024 x 1024 in 64- to 128-row ones (16 or
// 8 bands; 256 rows 4.5 % slower), its merger state then far beyond the caches.
constexpr std::size_t kAcrossBlocksBandPixels = 131072;
constexpr std::size_t kBandBufferSegments = 1024;  // a thread's segments between merges (L1-sized)

RenderOptions withoutMergers(RenderOptions o) {
    o.pipeline.mergers = 0;  // no segment hand-off: nothing for merger threads, the pool or the queues
    return o;
}

} // namespace

// Collects a band's segments into a small thread-local buffer and merges them when it is full.
struct ImageSpaceBands::BandSink {
    IntervalMerger* merger;
    int row0, rows, width;
    RaySegment* buffer;
    std::size_t count = 0;
    // Where a pixel can be opaque (the projector reads it per tetrahedron): until the volume turns a pixel
    // opaque, the rectangle holding the band's surface pixels (empty without surfaces) and no nearer than the
    // nearest of them, then the whole band at any depth.
    OcclusionHint hint;
    OcclusionHint& occlusionHint() { return hint; }
    bool mayHideWindow(int r0, int r1, int c0, int c1) const {
        const PixelWindow& w = hint.occludable;
        return r0 >= w.row0 && r1 <= w.row1 && c0 >= w.col0 && c1 <= w.col1;
    }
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
    // While only the surfaces are opaque: whether a block whose rays end by `farDepth` meets no surface pixel of
    // rows r0..r1, columns c0..c1 (its footprint in the band) at or before that depth. Then none of its
    // tetrahedra can reach one, and they are projected with the occludable window empty (no tests per
    // tetrahedron or segment: offSurfaces .. backOnSurfaces).
    bool beforeSurfaces(int r0, int r1, int c0, int c1, float farDepth) const {
        if (!hint.tiles || !(hint.nearestOpaque > 0)) return false;
        const PixelWindow& w = hint.occludable;
        r0 = std::max(r0, w.row0), r1 = std::min(r1, w.row1), c0 = std::max(c0, w.col0), c1 = std::min(c1, w.col1);
        return r0 > r1 || c0 > c1 || farDepth < hint.nearestOpaque || !hint.tiles->anyAtOrBefore(r0, r1, c0, c1, farDepth);
    }
    void offSurfaces() {
        surfaceWindow = hint.occludable;
        hint.occludable = PixelWindow{1, 0, 1, 0};
    }
    // Unless the volume turned opaque meanwhile (flush: then the whole band is occludable).
    void backOnSurfaces() {
        if (hint.nearestOpaque > 0) hint.occludable = surfaceWindow;
    }
    PixelWindow surfaceWindow{1, 0, 1, 0};
    // Whether every pixel of rows r0..r1, columns c0..c1 (inside the band) is opaque in front of `depth`.
    bool hidden(int r0, int r1, int c0, int c1, float depth) const {
        if (!mayHideWindow(r0, r1, c0, c1)) return false;
        for (int row = r0; row <= r1; ++row)
            for (int col = c0; col <= c1; ++col)
                if (!merger->behindOpaque(static_cast<std::uint32_t>((row - row0) * width + col), depth)) return false;
        return true;
    }
    // The buffer to the merger, which tests its segments against opaque depths only where a tetrahedron met the
    // occludable window (the one being projected goes on into the next buffer).
    void flush() {
        merger->addBuffer(buffer, count, hint.bufferMeets);
        count = 0;
        hint.bufferMeets = hint.tetMeets;
        if (merger->anyVolumeOpaque()) {  // opaque anywhere in the band, at any depth
            hint.occludable = PixelWindow{row0, row0 + rows - 1, 0, width - 1};
            hint.nearestOpaque = 0;
        }
    }
};

ImageSpaceBands::ImageSpaceBands(const Partition& partition, const TransferFunction& tf, const RenderOptions& options)
    : RenderStrategy(partition, tf, withoutMergers(options)),
      sortsDone_(std::make_unique<std::barrier<>>(options.projectors)) {
    surfacesInFrame_ = true;
    for (int i = 0; i < options_.projectors; ++i) {
        auto w = std::make_unique<Worker>();
        w->buffer.resize(kBandBufferSegments);
        workers_.push_back(std::move(w));
    }
    for (int i = 0; i < options_.projectors; ++i) addWorker([this, i] { workerFrame(i); });
}

ImageSpaceBands::~ImageSpaceBands() { stopWorkers(); }

// ---- the main thread -------------------------------------------------------------------------------

void ImageSpaceBands::prepareFrame(const View& view) {
    prepareBlocks(view);
    bandRows_ = chooseBandRows(view);
    orderBands((view.height + bandRows_ - 1) / bandRows_);
    while (static_cast<int>(bandMergers_.size()) < bandCount_) bandMergers_.push_back(std::make_unique<IntervalMerger>());
    if (acrossBlocks_) prepareOrderAcrossBlocks();
    surfaceRows_.assign(surfaceRaster() ? bandCount_ : 0, SurfaceRows{});
    nextSurfacePoints_.store(0);
    surfacePointsDone_.store(0);
    nextSurfaceTriangles_.store(0);
    nextBand_.store(0);
}

// Each block's visibility and footprint; whether to order across blocks.
void ImageSpaceBands::prepareBlocks(const View& view) {
    const std::size_t blocks = partition_.blocks().size();
    blockVisible_.assign(blocks, 0);
    blockFootprint_.resize(blocks);
    blockNearDepth_.resize(blocks);
    blockFarDepth_.resize(blocks);
    blockOrders_.resize(blocks);
    blockChunkRows_.resize(blocks);
    nextSort_.store(0);
    visibleTets_ = blocksSkipped_ = 0;
    std::size_t taking = 0, visible = 0;  // visible blocks, and those whose own sort pays
    for (std::size_t b = 0; b < blocks; ++b) {
        const CellBlock& block = partition_.blocks()[b];
        blockVisible_[b] = culling_.visible(static_cast<int>(b), setup_);
        blockFootprint_[b] = boxFootprint(block.bounds, setup_);
        blockNearDepth_[b] = nearestRayDepth(block.bounds, view);
        blockFarDepth_[b] = farthestRayDepth(block.bounds, view);
        if (blockVisible_[b])
            visibleTets_ += block.tetCount();
        else
            ++blocksSkipped_;
        visible += blockVisible_[b];
        taking += blockVisible_[b] && useVisibilityOrder(options_.cellOrder, culling_, static_cast<int>(b), blockFootprint_[b]);
    }
    // The fixed queue's alternating ends keep the blocks' own orders.
    acrossBlocks_ = options_.queueOrder == QueueOrder::View && taking >= 2 &&
                    (options_.cellOrder == CellOrder::Visibility || kAcrossBlocksShare * taking >= visible);
}

int ImageSpaceBands::chooseBandRows(const View& view) const {
    if (options_.bands.rows > 0) return options_.bands.rows;
    // One thread: three bands (merger state per band in cache, little duplicated work); more: four per
    // thread, which balance the last bands better. In the order across blocks (a close-up), where every
    // band walks the whole order and sets up again each tetrahedron it reaches, two per thread while a
    // band stays within kAcrossBlocksBandPixels (CHANGELOG.md, 0.1.0, "Pipeline and threads").
    const int threads = options_.projectors;
    const int acrossBlocksBands = std::max(
        2 * threads, static_cast<int>((static_cast<std::size_t>(view.width) * view.height + kAcrossBlocksBandPixels - 1) /
                                      kAcrossBlocksBandPixels));
    const int bands = threads == 1 ? 3 : acrossBlocks_ ? acrossBlocksBands : 4 * threads;
    return std::max(4, (view.height + bands - 1) / bands);
}

// The bands in the order they are handed out: costliest in the previous frame first.
void ImageSpaceBands::orderBands(int count) {
    if (count != bandCount_) {  // new geometry: no costs yet, natural order
        bandCount_ = count;
        bandMs_.assign(count, 0.0);
    }
    bandOrder_.resize(count);
    for (int b = 0; b < count; ++b) bandOrder_[b] = b;
    std::stable_sort(bandOrder_.begin(), bandOrder_.end(), [&](int x, int y) { return bandMs_[x] > bandMs_[y]; });
}

void ImageSpaceBands::prepareOrderAcrossBlocks() {
    // Every visible block takes part: no face between two of them left unconstrained.
    crossOrder_.beginFrame(partition_, blockVisible_);
    const std::size_t blocks = partition_.blocks().size();
    blockVertices_.resize(blocks);
    tetRows_.resize(blocks);
    const std::size_t most = CrossBlockOrder::maxRuns(partition_, blockVisible_);
    if (runCapacity_ < most) {
        runs_ = std::make_unique_for_overwrite<OrderRun[]>(most);
        runRows_ = std::make_unique_for_overwrite<RowSpan[]>(most);
        runCapacity_ = most;
    }
    publishedRuns_.store(0, std::memory_order_relaxed);
    orderDone_.store(false, std::memory_order_relaxed);
}

double ImageSpaceBands::surfaceWorkMs() const {
    double ms = 0;
    for (const auto& w : workers_) ms += w->surfaceMs;
    return ms;
}

void ImageSpaceBands::addStats(FrameStats& st) const {
    for (const auto& w : workers_) addWorkerStats(st, "band worker", w->stats);
    st.tets = visibleTets_;  // counted per block here: a block over several bands is looked at more than once
    st.blocksSkipped = blocksSkipped_;
    for (int b = 0; b < bandCount_; ++b) addMergerCounters(st, bandMergers_[b]->counters);
    // The threads' own small buffers.
    st.peakPoolBuffers = static_cast<std::uint64_t>(options_.projectors);
    st.peakPoolBytes = st.peakPoolBuffers * kBandBufferSegments * sizeof(RaySegment);
}

// ---- the workers -----------------------------------------------------------------------------------

void ImageSpaceBands::workerFrame(int index) {
    Worker& me = *workers_[index];
    me.projector.counters = ProjectorCounters{};
    me.stats.blocksOccluded = 0;
    const auto t0 = Clock::now();
    me.surfaceMs = 0;
    transformSurfaces(me);
    prepareBlockOrders(me);
    collectSurfaces(me);
    sortsDone_->arrive_and_wait();
    if (acrossBlocks_ && index == 0) orderAcrossBlocks();
    for (;;) {
        const int slot = nextBand_.fetch_add(1, std::memory_order_relaxed);
        if (slot >= bandCount_) break;
        projectBand(me, bandOrder_[slot]);
    }
    WorkerStats& st = me.stats;
    st.busyMs = msSince(t0);
    st.segments = me.projector.counters.segments;
    st.anomalies = me.projector.counters.anomalies;
    st.tetsHidden = me.projector.counters.tetsHidden;
}

// This worker's share of the surfaces' point transform. The binning (collectSurfaces) waits for all of it, but
// only after the block orders, by when the other workers' chunks are long done: no barrier between the two.
void ImageSpaceBands::transformSurfaces(Worker& me) {
    SurfaceRaster* raster = surfaceRaster();
    if (!raster) return;
    const auto t0 = Clock::now();
    for (std::size_t k; (k = nextSurfacePoints_.fetch_add(1, std::memory_order_relaxed)) < raster->pointChunks();) {
        raster->transformChunk(setup_, k);
        surfacePointsDone_.fetch_add(1, std::memory_order_release);
    }
    me.surfaceMs += msSince(t0);
}

// This worker's share of the surfaces' binning, once every point is transformed.
void ImageSpaceBands::collectSurfaces(Worker& me) {
    SurfaceRaster* raster = surfaceRaster();
    if (!raster) return;
    while (surfacePointsDone_.load(std::memory_order_acquire) < raster->pointChunks()) std::this_thread::yield();
    const auto t0 = Clock::now();
    for (std::size_t k; (k = nextSurfaceTriangles_.fetch_add(1, std::memory_order_relaxed)) < raster->triangleChunks();)
        raster->collectChunk(setup_, k);
    me.surfaceMs += msSince(t0);
}

// Each visible block's order for this frame, once for all the bands it spans: its visibility order, or its
// tree's order as a list (walking the tree of 8-tetrahedron leaves again in every band cost more than
// projecting from the list).
void ImageSpaceBands::prepareBlockOrders(Worker& me) {
    const View& view = *setup_.view;
    const std::vector<int>& queue = blockQueue();
    for (std::size_t j; (j = nextSort_.fetch_add(1, std::memory_order_relaxed)) < queue.size();) {
        const int b = queue[j];
        if (!blockVisible_[b]) continue;
        const CellBlock& block = partition_.blocks()[b];
        const PixelWindow& f = blockFootprint_[b];
        std::vector<ChunkRows>& rows = blockChunkRows_[b];
        rows.clear();
        if (acrossBlocks_) {  // (every visible block takes part)
            crossOrder_.prepare(partition_, b, view);
            transformBlock(block, setup_, blockVertices_[b]);
            boundTetRows(b);
        } else if (useVisibilityOrder(options_.cellOrder, culling_, b, f)) {
            me.sorter.sort(block, view, blockOrders_[b]);
        } else if (f.row0 / bandRows_ == f.row1 / bandRows_) {  // within one band
            frontToBackOrder(block, view, blockOrders_[b]);
        } else {
            frontToBackChunks(block, view, blockOrders_[b], me.chunks);
            for (const OrderChunk& c : me.chunks) {
                const PixelWindow w = boxFootprint(block.chunkBounds[c.chunk], setup_);
                rows.push_back({c.begin, c.end, w.row0, w.row1});
            }
        }
    }
}

void ImageSpaceBands::boundTetRows(int b) {
    const CellBlock& block = partition_.blocks()[b];
    const ProjectedVertices& pv = blockVertices_[b];
    std::vector<RowSpan>& rows = tetRows_[b];
    rows.resize(block.tetCount());
    const bool wide = block.wideIndices();
    for (std::size_t t = 0; t < rows.size(); ++t) {
        RowSpan r{std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::min()};
        bool inFront = true;
        for (int k = 0; k < 4; ++k) {
            const std::size_t v = wide ? block.tetVertices32[4 * t + k] : block.tetVertices16[4 * t + k];
            inFront = inFront && pv.front[v];
            r.row0 = std::min(r.row0, pv.bounds[v].rowLo);
            r.row1 = std::max(r.row1, -pv.bounds[v].negRowHi);
        }
        rows[t] = inFront ? r : RowSpan{std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max()};
    }
}

// The first worker, once every taking block is prepared: the runs, each published with its rows.
void ImageSpaceBands::orderAcrossBlocks() {
    std::size_t count = 0;
    crossOrder_.order(blockQueue(), [&](const OrderRun& run) {
        runs_[count] = run;
        runRows_[count] = rowsOf(run);
        publishedRuns_.store(++count, std::memory_order_release);
    });
    orderDone_.store(true, std::memory_order_release);
}

ImageSpaceBands::RowSpan ImageSpaceBands::rowsOf(const OrderRun& run) const {
    if (run.whole) return {std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max()};
    RowSpan span{std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::min()};
    const std::uint32_t* order = crossOrder_.blockOrder(run.block).data();
    const RowSpan* rows = tetRows_[run.block].data();
    for (std::uint32_t k = run.begin; k < run.end; ++k) {
        span.row0 = std::min(span.row0, rows[order[k]].row0);
        span.row1 = std::max(span.row1, rows[order[k]].row1);
    }
    return span;
}

// Projects every block that reaches the band into it, merges and composites the band's pixels.
void ImageSpaceBands::projectBand(Worker& me, int band) {
    const auto tBand = Clock::now();
    const View& view = *setup_.view;
    const int row0 = band * bandRows_, row1 = std::min(view.height, row0 + bandRows_) - 1;
    IntervalMerger& merger = *bandMergers_[band];
    const std::size_t bandPixels = static_cast<std::size_t>(row1 - row0 + 1) * view.width;
    merger.beginFrame(bandPixels, &tf_, options_.earlyTermination);
    BandSink sink{&merger, row0, row1 - row0 + 1, view.width, me.buffer.data(), 0, OcclusionHint{}};
    if (SurfaceRaster* raster = surfaceRaster()) {
        const auto tSurfaces = Clock::now();
        surfaceRows_[band] = raster->renderRows(setup_, surfaceImage(), row0, row1);
        seedSurfaces(merger, row0, row1, surfaceRows_[band], sink.hint, me.tiles);
        me.surfaceMs += msSince(tSurfaces);
    }
    me.projector.window = PixelWindow{row0, row1, 0, view.width - 1};
    if (acrossBlocks_) {
        for (std::size_t i = 0;;) {
            const std::size_t ready = publishedRuns_.load(std::memory_order_acquire);
            if (i == ready) {
                if (orderDone_.load(std::memory_order_acquire) && i == publishedRuns_.load(std::memory_order_acquire)) break;
                std::this_thread::yield();  // caught up with the worker that orders
                continue;
            }
            for (; i < ready; ++i)
                if (runRows_[i].row0 <= row1 && runRows_[i].row1 >= row0)
                    projectBlockInBand(me, sink, runs_[i].block, runs_[i].whole ? nullptr : &runs_[i]);
        }
    } else {
        for (std::size_t j = 0; j < queuedBlocks(); ++j) projectBlockInBand(me, sink, queuedBlock(j), nullptr);
    }
    sink.flush();
    Image& img = *image_;
    for (int row = row0; row <= row1; ++row)
        for (int col = 0; col < view.width; ++col)
            img.at(col, row) = merger.composite(static_cast<std::uint32_t>((row - row0) * view.width + col));
    bandMs_[band] = msSince(tBand);
}

// One block into the band (run: a run of the order across blocks, or null for the block in its own order).
void ImageSpaceBands::projectBlockInBand(Worker& me, BandSink& sink, int b, const OrderRun* run) {
    const int row0 = me.projector.window.row0, row1 = me.projector.window.row1;  // the band's
    const PixelWindow& f = blockFootprint_[b];
    if (!blockVisible_[b] || f.row1 < row0 || f.row0 > row1) return;
    // Early ray termination: skip a block hidden in this band. (Not per run: a run is a few dozen
    // tetrahedra, each tested on its own by the projector, and a flush per run would cut the
    // merger's batches short.)
    const int blockRow0 = std::max(row0, f.row0), blockRow1 = std::min(row1, f.row1);
    if (!run && sink.mayHide() && sink.mayHideWindow(blockRow0, blockRow1, f.col0, f.col1)) {
        if (sink.hint.tiles && sink.hint.tiles->hide(blockRow0, blockRow1, f.col0, f.col1, blockNearDepth_[b])) {
            ++me.stats.blocksOccluded;  // behind the surfaces
            return;
        }
        sink.flush();  // so that the merger's state is current
        if (sink.hidden(blockRow0, blockRow1, f.col0, f.col1, blockNearDepth_[b])) {
            ++me.stats.blocksOccluded;
            return;
        }
    }
    const CellBlock& block = partition_.blocks()[b];
    if (run) {
        me.projector.projectList(block, blockVertices_[b], crossOrder_.blockOrder(b).data() + run->begin,
                                 run->end - run->begin, setup_, sink);
        return;
    }
    // (Not per run either: a test of the footprint for a few dozen tetrahedra costs more than it saves.)
    const bool clear = sink.beforeSurfaces(blockRow0, blockRow1, f.col0, f.col1, blockFarDepth_[b]);
    if (clear) sink.offSurfaces();
    projectBlockInOwnOrder(me, sink, b);
    if (clear) sink.backOnSurfaces();
}

// The block in its own order (its visibility order or the tree's, whole or the chunks that reach the band).
void ImageSpaceBands::projectBlockInOwnOrder(Worker& me, BandSink& sink, int b) {
    const int row0 = me.projector.window.row0, row1 = me.projector.window.row1;
    const CellBlock& block = partition_.blocks()[b];
    const std::vector<ChunkRows>& rows = blockChunkRows_[b];
    if (rows.empty()) {
        me.projector.projectBlock(block, setup_, sink, blockOrders_[b].data());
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
            transformBlock(block, setup_, me.vertices);
            transformed = true;
        }
        me.projector.projectList(block, me.vertices, blockOrders_[b].data() + rows[k].begin,
                                 rows[e - 1].end - rows[k].begin, setup_, sink);
        k = e;
    }
}

} // namespace ugvr
