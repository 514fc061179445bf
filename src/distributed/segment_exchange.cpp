// The `segments` strategy: Ma & Crockett's asynchronous segment exchange, with the threaded pipeline's
// projectors and mergers inside each rank (docs/distributed.md, "segments").
//
// Memory is bounded: projectors draw every buffer from one pool of fixed size (a full pool makes them wait,
// handing in their partly filled buffers first, as in the threaded pipeline: runtime/buffer_routing.h);
// buffers for other ranks are sent with MPI_Issend, whose completion means the receiver has taken the
// message, so no rank can run ahead and pile messages up in another's memory; each rank receives into a
// fixed number of posted buffers.
//
// No cycle of waits: mergers depend on nothing but their queues; a receive buffer is posted again as soon as
// every merger has read it; a send completes once its receiver has posted a buffer; a projector's pool
// buffer comes back when its send completes or a merger has merged it. The communicating thread never
// blocks in MPI: it polls with MPI_Testsome and naps briefly when nothing moved.
//
// Termination (per frame): when a rank's projectors are done and every buffer is posted for sending, it tells
// every other rank how many buffers it sent it ("done" message, a count). A rank's exchange is over when it
// has every rank's count, has received that many buffers from each, and its own sends have completed.
//
// Determinism: float compositing groups differently in different orders, so each owner merges in one fixed
// order whatever the order of arrival: by the senders' jobs (a job is one block of the sender's front-to-back
// queue), within a job by source rank, within that in the order the job filled the buffers. Projectors hand in
// their partly filled buffers at the end of each job; the communicating thread sends each rank's buffers in job
// order (a buffer carries its job in a trailing record), receives each source into its own posted buffers (so
// messages from one source are taken in the order sent and the next due is always the oldest), and queues own
// and received buffers to the mergers in the merge order; the mergers merge their queues first in, first out.
#include "distributed/segment_exchange.h"

#include "projection/surface_raster.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "distributed/mpi_comm.h"
#include "merging/interval_merger.h"
#include "projection/block_culling.h"
#include "projection/tet_projector.h"
#include "runtime/bounded_queue.h"
#include "runtime/buffer_routing.h"
#include "runtime/frame_gate.h"
#include "runtime/segment_pool.h"
#include "runtime/tile_map.h"

namespace ugvr::dist {

namespace {

// How long the communicating thread naps when a round of polling moved nothing: from short against a
// buffer's worth of projection (a millisecond or so), doubling while nothing moves, so that a rank waiting
// long for others does not steal a core from projectors (its own, or other ranks' on the same node).
constexpr long kIdleNapMinUs = 20, kIdleNapMaxUs = 1000;

// A merger's work: a pool buffer of this merger's own segments, or a received buffer (slot >= 0) that every
// merger of the rank reads, each taking the segments of its pixels.
struct WorkItem {
    SegmentBuffer* buffer = nullptr;
    int slot = -1;
};

// A bounded FIFO to one merger.
using WorkQueue = BoundedQueue<WorkItem>;

// From a projector to the communicating thread: a buffer for a destination (another rank, or ranks + a merger
// of this rank), or, with no buffer, the end of a job (every buffer of the job has been handed in before it).
struct OutboxEntry {
    int dest = 0;
    SegmentBuffer* buffer = nullptr;
    std::uint32_t job = 0;
    bool endsJob = false;  // the job's last buffer for `dest` (its partly filled one at the job's end)
};

// A buffer leaves with one record after its segments that names the job that filled it, and whether it is the
// job's last for the receiver (depthIn 1), so that the receiver need not wait for the next one to know.
RaySegment jobRecord(std::uint32_t job, bool endsJob) { return RaySegment{job, endsJob ? 1.0f : 0.0f, 0, 0, 0}; }

} // namespace

struct SegmentExchange::Impl {
    struct MergerState {
        IntervalMerger merger;
        std::mutex mutex;  // held by whoever merges into this state: its merger thread or a helping projector
        std::unique_ptr<WorkQueue> queue;
        double mergeMs = 0, compositeMs = 0;
    };

    // A posted receive buffer, one of those of its source rank. Only the communicating thread touches it, but
    // for `pending`: how many mergers have yet to read it.
    struct ReceiveSlot {
        std::unique_ptr<RaySegment[]> data;
        int source = 0;
        std::uint32_t count = 0, job = 0;
        bool endsJob = false;
        std::atomic<int> pending{0};
        bool posted = false;
        bool arrived = false;  // received, not yet queued to the mergers
        bool inUse = false;    // queued to the mergers, being read
    };

    // Where the merge order stands: every buffer of the jobs before `job`, and of `job` from the sources before
    // `source`, has been queued. `item` is being queued to mergers [nextMerger, endMerger).
    struct MergePosition {
        std::uint32_t job = 0;
        int source = 0;
        bool finished = false;  // every source has no more
        WorkItem item;
        int nextMerger = 0, endMerger = 0;
    };
    enum class Due { Buffer, SourceDone, Wait };

    // Routes a projector's segments into one buffer per destination: another rank, or a merger of this rank.
    // Its open buffers: [0, ranks) for the ranks (its own entry unused), then this rank's mergers.
    struct Sink : NoOcclusion, OpenBuffers {
        Impl* impl = nullptr;
        std::uint32_t job = 0;  // the job being projected

        // A projector's segment (through StagedSink).
        void take(int row, int col, const RaySegment& s) {
            Impl& x = *impl;
            const int owner = x.tiles.owner(row, col);
            std::uint32_t pixel = x.tiles.local(row, col);
            int dest = owner;
            if (owner == x.me) {
                dest = x.ranks + x.mergerOf(pixel);
                pixel = x.mergerLocal(pixel);
            }
            SegmentBuffer*& b = current[static_cast<std::size_t>(dest)];
            if (!b) b = x.acquireBuffer(*this);
            b->segments[b->count++] = RaySegment{pixel, s.depthIn, s.depthOut, s.scalarIn, s.scalarOut};
            if (b->count == x.bufferSize) {
                x.submit(dest, b, *this);
                b = nullptr;
            }
        }
        // The end of a job: its partly filled buffers handed in, then the job's end.
        void endJob() {
            for (std::size_t d = 0; d < current.size(); ++d)
                if (SegmentBuffer*& b = current[d]; b && b->count > 0) {
                    SegmentBuffer* partial = b;
                    b = nullptr;
                    impl->submit(static_cast<int>(d), partial, *this, true);
                }
            impl->handIn(OutboxEntry{0, nullptr, job});
        }
        void flush() {
            routing::flush(*impl->pool, *this, [&](int d, SegmentBuffer* b) { impl->submit(d, b, *this); });
        }
    };

    struct ProjectorThread {
        TetProjector projector;
        Sink sink;
        std::uint64_t tets = 0, segments = 0;
    };

    MPI_Comm comm;
    int me = 0, ranks = 1;
    const Partition& partition;
    TransferFunction tf;
    RenderOptions options;
    std::uint32_t bufferSize;
    int projectorCount, mergerCount;
    int tileBits = 0;            // 2 x log2(tile size): the low bits of a local index, the pixel in its tile
    std::uint32_t tileMask = 0;
    BlockCulling culling;

    std::unique_ptr<SegmentPool> pool;  // buffers of bufferSize segments and room for the job record
    std::size_t poolReserve = 0;        // the pool's last buffers, for the earliest open job
    std::vector<std::unique_ptr<MergerState>> mergers;
    std::vector<std::unique_ptr<ProjectorThread>> projectorState;
    std::unique_ptr<ReceiveSlot[]> slots;  // slotsPerSource for each other rank
    int slotCount = 0, slotsPerSource = 0;
    std::vector<MPI_Request> slotRequests;
    std::vector<std::thread> threads;

    // Projectors -> communicating thread.
    std::mutex outboxMutex;
    std::condition_variable outboxSignal;
    bool signalled = false;
    std::deque<OutboxEntry> outbox;
    int projectorsDone = 0;
    Clock::time_point projectionEnd;
    std::atomic<std::uint32_t> firstOpenJob{0};  // as the communicating thread last saw it
    std::atomic<bool> waitingForRoom{false};     // the communicating thread found a merger's queue full

    FrameGate frameGate;  // frame hand-off between the communicating thread and the workers

    // The current frame (written before frameGate.start()).
    TileMap tiles;  // image tiles dealt to the ranks
    std::unique_ptr<SurfaceRaster> surfaceRaster;  // opaque surfaces, if any
    SurfaceImage surfaceImage;
    int tilesWidth = -1, tilesHeight = -1;
    ProjectionSetup setup;
    std::vector<int> jobs;
    std::atomic<std::size_t> nextJob{0};
    std::vector<Rgba> owned;  // this rank's pixels by rank-local index, composited by the mergers
    std::vector<Rgba> gathered;
    std::uint64_t frameNumber = 0;

    // The communicating thread's per-frame bookkeeping.
    double mpiMs = 0;  // in MPI calls
    std::vector<MPI_Request> sendRequests, doneSendRequests, doneRecvRequests;
    std::vector<SegmentBuffer*> sendBuffers;
    std::vector<std::int64_t> sentTo, receivedFrom, doneIn, announced, doneOut;  // announced: -1 until known
    std::vector<int> indices;
    std::vector<MPI_Status> statuses;
    std::vector<OutboxEntry> batch;
    std::vector<char> jobEnded;                      // this rank's jobs whose buffers have all been handed in
    std::uint32_t firstOpen = 0;                     // this rank's earliest job not ended
    std::vector<std::deque<OutboxEntry>> toSend;     // per rank, in job order
    std::vector<std::uint32_t> jobsEndedFrom;        // per source rank: its jobs before this one have all arrived
    std::deque<OutboxEntry> toMerge;                 // this rank's own buffers, in job order
    std::vector<std::deque<int>> postedFrom;         // per source rank: its slots in the order posted
    MergePosition order;

    // Within a rank, tile slot s (the s-th tile the rank owns) belongs to merger s mod mergers.
    [[nodiscard]] int mergerOf(std::uint32_t local) const {
        return static_cast<int>((local >> tileBits) % static_cast<std::uint32_t>(mergerCount));
    }
    [[nodiscard]] std::uint32_t mergerLocal(std::uint32_t local) const {
        const std::uint32_t slot = local >> tileBits;
        return ((slot / static_cast<std::uint32_t>(mergerCount)) << tileBits) | (local & tileMask);
    }

    Impl(MPI_Comm c, const Partition& p, const TransferFunction& t, const RenderOptions& o, int receiveBuffers)
        : comm(c), partition(p), tf(t), options(o), bufferSize(static_cast<std::uint32_t>(o.pipeline.bufferSize)),
          projectorCount(std::max(1, o.projectors)), mergerCount(std::max(1, o.pipeline.mergers)),
          culling(p, tf, o.skipInvisibleBlocks) {
        MPI_Comm_rank(comm, &me);
        MPI_Comm_size(comm, &ranks);
        int shift = 0;
        while ((1 << shift) < options.pipeline.tileSize) ++shift;
        tileBits = 2 * shift;
        tileMask = (1u << tileBits) - 1;
        makeBuffers(receiveBuffers);
        for (int m = 0; m < mergerCount; ++m) {
            auto s = std::make_unique<MergerState>();
            s->queue = std::make_unique<WorkQueue>(static_cast<std::size_t>(options.pipeline.mergerQueueSize));
            mergers.push_back(std::move(s));
        }
        for (int i = 0; i < projectorCount; ++i) {
            auto s = std::make_unique<ProjectorThread>();
            s->sink.impl = this;
            s->sink.current.assign(static_cast<std::size_t>(ranks + mergerCount), nullptr);
            projectorState.push_back(std::move(s));
        }
        try {
            for (int i = 0; i < projectorCount; ++i) threads.emplace_back([this, i] { projectorMain(i); });
            for (int m = 0; m < mergerCount; ++m) threads.emplace_back([this, m] { mergerMain(m); });
        } catch (...) {
            stopThreads();
            throw;
        }
    }

    // The segment pool and the receive buffers: `receiveBuffers` per other rank (0: 2, and at least 4 in all).
    void makeBuffers(int receiveBuffers) {
        // The pool as the threaded pipeline sizes it, counting every destination (other ranks and own mergers).
        RenderOptions sizing = options;
        sizing.projectors = projectorCount;
        sizing.pipeline.mergers = ranks - 1 + mergerCount;
        const std::size_t poolBytes =
            options.pipeline.poolMB > 0 ? static_cast<std::size_t>(options.pipeline.poolMB * 1024 * 1024) : defaultPoolBytes(sizing);
        const std::size_t bufferBytes = bufferSize * sizeof(RaySegment);
        pool = std::make_unique<SegmentPool>(bufferSize + 1, std::max<std::size_t>(2, poolBytes / bufferBytes), options.pipeline.usePool);
        poolReserve = static_cast<std::size_t>(ranks - 1 + mergerCount);
        if (ranks > 1) slotsPerSource = receiveBuffers > 0 ? receiveBuffers : std::max(2, (4 + ranks - 2) / (ranks - 1));
        slotCount = slotsPerSource * (ranks - 1);
        slots = std::make_unique<ReceiveSlot[]>(static_cast<std::size_t>(slotCount));
        for (int i = 0; i < slotCount; ++i) {
            const int other = i / slotsPerSource;
            slots[i].source = other < me ? other : other + 1;
            slots[i].data = std::make_unique<RaySegment[]>(bufferSize + 1);
        }
        slotRequests.assign(static_cast<std::size_t>(slotCount), MPI_REQUEST_NULL);
        indices.resize(static_cast<std::size_t>(std::max({slotCount, ranks, 1})));
        statuses.resize(indices.size());
        toSend.resize(static_cast<std::size_t>(ranks));
        postedFrom.resize(static_cast<std::size_t>(ranks));
    }

    ~Impl() { stopThreads(); }

    void stopThreads() {
        frameGate.stop();
        for (auto& t : threads) t.join();
        threads.clear();
    }

    void signalComm() {
        {
            std::lock_guard lock(outboxMutex);
            signalled = true;
        }
        outboxSignal.notify_one();
    }

    // ---- merging (merger threads, and projectors while they wait) --------------------------------------

    void merge(int m, MergerState& s, const WorkItem& w) {
        if (w.slot < 0) {
            s.merger.addBuffer(w.buffer->segments, w.buffer->count);
            return;
        }
        const ReceiveSlot& r = slots[w.slot];
        for (std::uint32_t i = 0; i < r.count; ++i) {
            RaySegment g = r.data[i];
            if (mergerOf(g.pixel) != m) continue;
            g.pixel = mergerLocal(g.pixel);
            s.merger.add(g);
        }
    }

    void done(const WorkItem& w) {
        if (waitingForRoom.exchange(false, std::memory_order_acq_rel)) signalComm();
        if (w.slot < 0)
            pool->release(w.buffer);
        else if (slots[w.slot].pending.fetch_sub(1, std::memory_order_acq_rel) == 1)
            signalComm();  // every merger has read it: the buffer can be posted again
    }

    bool helpMerge(int preferred) {
        return routing::helpMerge(
            mergers, preferred, [this](int m, MergerState& s, const WorkItem& w) { merge(m, s, w); },
            [this](const WorkItem& w) { done(w); });
    }

    SegmentBuffer* acquireBuffer(Sink& sink) {
        // Buffers of later jobs wait for the earliest open job's, so the pool's last buffers are kept for it
        // (one projector always works on the earliest).
        const auto keep = [&] {
            return projectorCount == 1 || sink.job <= firstOpenJob.load(std::memory_order_relaxed) ? std::size_t{0} : poolReserve;
        };
        return routing::acquire(
            *pool, sink, [&](int d, SegmentBuffer* b) { submit(d, b, sink); }, [this](int round) { return helpMerge(round); }, keep);
    }

    // Every buffer, for another rank or for a merger of this rank, goes to the communicating thread, which sends
    // or queues it in the merge order.
    void submit(int dest, SegmentBuffer* b, const Sink& sink, bool endsJob = false) {
        b->job = sink.job;
        handIn(OutboxEntry{dest, b, sink.job, endsJob});
    }
    void handIn(const OutboxEntry& entry) {
        {
            std::lock_guard lock(outboxMutex);
            outbox.push_back(entry);
            signalled = true;
        }
        outboxSignal.notify_one();
    }

    // ---- worker threads --------------------------------------------------------------------------------

    void projectorMain(int index) {
        ProjectorThread& self = *projectorState[static_cast<std::size_t>(index)];
        std::uint64_t seen = 0;
        while (frameGate.next(seen)) {
            self.projector.counters = ProjectorCounters{};
            self.sink.waitMs = 0;
            const std::size_t n = jobs.size();
            for (;;) {
                const std::size_t j = nextJob.fetch_add(1, std::memory_order_relaxed);
                if (j >= n) break;
                self.sink.job = static_cast<std::uint32_t>(j);
                if (culling.visible(jobs[j], setup)) {
                    const CellBlock& block = partition.blocks()[static_cast<std::size_t>(jobs[j])];
                    StagedSink<Sink> staged(self.sink, setup.view->width);
                    self.projector.projectBlock(block, setup, staged,
                                                cellOrderFor(options.cellOrder, self.projector, culling, jobs[j], block, setup));
                }
                self.sink.endJob();
            }
            self.sink.flush();
            self.tets = self.projector.counters.tets;
            self.segments = self.projector.counters.segments;
            {
                std::lock_guard lock(outboxMutex);
                if (++projectorsDone == projectorCount) projectionEnd = Clock::now();
                signalled = true;
            }
            outboxSignal.notify_one();
            while (helpMerge(index)) {
            }
            frameGate.finish();
        }
    }

    void mergerMain(int m) {
        MergerState& s = *mergers[static_cast<std::size_t>(m)];
        std::uint64_t seen = 0;
        while (frameGate.next(seen)) {
            s.mergeMs = s.compositeMs = 0;
            WorkItem w;
            while (s.queue->waitForItem()) {
                // Taken and merged under the lock, so that no helping projector merges a later item first.
                std::unique_lock lock(s.mutex);
                if (!s.queue->tryPop(w)) continue;  // a helping projector took it
                const auto t0 = Clock::now();
                merge(m, s, w);
                s.mergeMs += msSince(t0);
                lock.unlock();
                done(w);
            }
            const auto t0 = Clock::now();
            {
                std::lock_guard lock(s.mutex);
                const std::size_t slotCountOwned = tiles.tilesOf(me).size();
                const std::uint32_t area = tileMask + 1;
                for (std::size_t slot = static_cast<std::size_t>(m); slot < slotCountOwned; slot += static_cast<std::size_t>(mergerCount)) {
                    const std::uint32_t base = static_cast<std::uint32_t>(slot) << tileBits;
                    const std::uint32_t mbase = static_cast<std::uint32_t>(slot / static_cast<std::size_t>(mergerCount)) << tileBits;
                    for (std::uint32_t p = 0; p < area; ++p) owned[base | p] = s.merger.composite(mbase | p);
                }
            }
            s.compositeMs = msSince(t0);
            frameGate.finish();
        }
    }

    // ---- the communicating thread ----------------------------------------------------------------------

    template <class F>
    void timed(F&& f) {
        const auto t0 = Clock::now();
        f();
        mpiMs += msSince(t0);
    }

    void post(int i, int tag) {
        ReceiveSlot& s = slots[i];
        timed([&] {
            MPI_Irecv(s.data.get(), static_cast<int>((bufferSize + 1) * sizeof(RaySegment)), MPI_BYTE, s.source, tag, comm,
                      &slotRequests[static_cast<std::size_t>(i)]);
        });
        s.posted = true;
        postedFrom[static_cast<std::size_t>(s.source)].push_back(i);
    }

    // Source r has sent its count, and that many buffers have arrived.
    [[nodiscard]] bool sourceFinished(int r) const {
        const auto k = static_cast<std::size_t>(r);
        return announced[k] >= 0 && receivedFrom[k] == announced[k];
    }

    void beginExchange(int tagSegments, int tagDone) {
        const auto nr = static_cast<std::size_t>(ranks);
        sentTo.assign(nr, 0);
        receivedFrom.assign(nr, 0);
        doneIn.assign(nr, -1);
        announced.assign(nr, -1);
        doneOut.assign(nr, 0);
        doneSendRequests.assign(nr, MPI_REQUEST_NULL);
        doneRecvRequests.assign(nr, MPI_REQUEST_NULL);
        sendRequests.clear();
        sendBuffers.clear();
        jobsEndedFrom.assign(nr, 0);
        jobEnded.assign(jobs.size(), 0);
        firstOpen = 0;
        order = MergePosition{};
        for (auto& p : postedFrom) p.clear();
        // The last frame's buffers have all been read (its workers have finished).
        for (int i = 0; i < slotCount; ++i) slots[i].arrived = slots[i].inUse = false;
        if (ranks == 1) return;
        timed([&] {
            for (int r = 0; r < ranks; ++r)
                if (r != me) MPI_Irecv(&doneIn[static_cast<std::size_t>(r)], 1, MPI_INT64_T, r, tagDone, comm, &doneRecvRequests[static_cast<std::size_t>(r)]);
        });
        for (int i = 0; i < slotCount; ++i) post(i, tagSegments);
    }

    // Inserts after every entry of the same or an earlier job: job order, and within a job the order handed in.
    static void insertInJobOrder(std::deque<OutboxEntry>& list, const OutboxEntry& entry) {
        const auto later =
            std::upper_bound(list.begin(), list.end(), entry, [](const OutboxEntry& a, const OutboxEntry& b) { return a.job < b.job; });
        list.insert(later, entry);
    }

    void endJob(std::uint32_t job) {
        jobEnded[job] = 1;
        while (firstOpen < jobEnded.size() && jobEnded[firstOpen]) ++firstOpen;
        firstOpenJob.store(firstOpen, std::memory_order_relaxed);
    }

    // Takes what the projectors handed in: buffers for other ranks into their send lists, own buffers into the
    // merge list, job ends into `jobEnded`. True if there was anything.
    bool takeOutbox(bool& projectionOver, Clock::time_point& projectedAt) {
        {
            std::lock_guard lock(outboxMutex);
            batch.assign(outbox.begin(), outbox.end());
            outbox.clear();
            projectionOver = projectorsDone == projectorCount;  // and with that, `batch` holds the last entries
            if (projectionOver) projectedAt = projectionEnd;
            signalled = false;
        }
        for (const OutboxEntry& e : batch) {
            if (!e.buffer)
                endJob(e.job);
            else
                insertInJobOrder(e.dest < ranks ? toSend[static_cast<std::size_t>(e.dest)] : toMerge, e);
        }
        return !batch.empty();
    }

    // Sends each rank its buffers of the ended jobs and of the earliest open one (whose buffers all come from one
    // projector, in order): a later job's buffer waits, so that every rank receives a source's buffers in job order.
    // Synchronous mode, so that a send only completes once the receiver has taken it (no unbounded buffering there).
    bool sendDue(int tag, RankFrameStats& st) {
        bool progress = false;
        for (int r = 0; r < ranks; ++r) {
            auto& list = toSend[static_cast<std::size_t>(r)];
            for (; !list.empty() && list.front().job <= firstOpen; list.pop_front()) {
                SegmentBuffer* const b = list.front().buffer;
                b->segments[b->count] = jobRecord(b->job, list.front().endsJob);
                const int bytes = static_cast<int>((b->count + 1) * sizeof(RaySegment));
                MPI_Request request;
                timed([&] { MPI_Issend(b->segments, bytes, MPI_BYTE, r, tag, comm, &request); });
                sendRequests.push_back(request);
                sendBuffers.push_back(b);
                ++sentTo[static_cast<std::size_t>(r)];
                st.bytesSent += static_cast<std::uint64_t>(bytes);
                st.segmentsSent += b->count;
                ++st.messagesSent;
                progress = true;
            }
        }
        return progress;
    }

    // Completed sends give their buffers back to the pool.
    bool reapSends() {
        if (sendRequests.empty()) return false;
        int outcount = 0;
        if (indices.size() < sendRequests.size()) indices.resize(sendRequests.size());
        timed([&] { MPI_Testsome(static_cast<int>(sendRequests.size()), sendRequests.data(), &outcount, indices.data(), MPI_STATUSES_IGNORE); });
        if (outcount <= 0 || outcount == MPI_UNDEFINED) return false;
        for (int k = 0; k < outcount; ++k) pool->release(sendBuffers[static_cast<std::size_t>(indices[static_cast<std::size_t>(k)])]);
        std::size_t keep = 0;
        for (std::size_t i = 0; i < sendRequests.size(); ++i)
            if (sendRequests[i] != MPI_REQUEST_NULL) {
                sendRequests[keep] = sendRequests[i];
                sendBuffers[keep] = sendBuffers[i];
                ++keep;
            }
        sendRequests.resize(keep);
        sendBuffers.resize(keep);
        return true;
    }

    // Arrived buffers wait in their source's list of posted buffers for their turn in the merge order.
    bool takeArrivals(RankFrameStats& st) {
        if (slotCount == 0) return false;
        int outcount = 0;
        timed([&] { MPI_Testsome(slotCount, slotRequests.data(), &outcount, indices.data(), statuses.data()); });
        if (outcount <= 0 || outcount == MPI_UNDEFINED) return false;
        for (int k = 0; k < outcount; ++k) {
            ReceiveSlot& s = slots[indices[static_cast<std::size_t>(k)]];
            int bytes = 0;
            MPI_Get_count(&statuses[static_cast<std::size_t>(k)], MPI_BYTE, &bytes);
            if (bytes < static_cast<int>(sizeof(RaySegment)) || bytes % static_cast<int>(sizeof(RaySegment)) != 0)
                throw std::logic_error("segment exchange: a message of " + std::to_string(bytes) + " bytes, not segments and a job record");
            s.count = static_cast<std::uint32_t>(bytes / static_cast<int>(sizeof(RaySegment))) - 1;
            s.job = s.data[s.count].pixel;
            s.endsJob = s.data[s.count].depthIn != 0;
            s.posted = false;
            s.arrived = true;
            ++receivedFrom[static_cast<std::size_t>(s.source)];
            st.segmentsReceived += s.count;
        }
        return true;
    }

    // Posts again the received buffers that every merger has read, while more may come from their source.
    bool repostRead(int tag) {
        bool progress = false;
        for (int i = 0; i < slotCount; ++i) {
            ReceiveSlot& s = slots[i];
            if (!s.inUse || s.pending.load(std::memory_order_acquire) != 0) continue;
            s.inUse = false;
            if (!sourceFinished(s.source)) post(i, tag);
            progress = true;
        }
        return progress;
    }

    // ---- the merge order: by job, then by source rank, then as the job filled the buffers ----------------

    void startQueuing(const WorkItem& item, int firstMerger, int endMerger) {
        order.item = item;
        order.nextMerger = firstMerger;
        order.endMerger = endMerger;
    }

    // This rank's next buffer of the current job.
    Due nextOwn() {
        if (!toMerge.empty() && toMerge.front().job == order.job) {
            const OutboxEntry e = toMerge.front();
            toMerge.pop_front();
            startQueuing(WorkItem{e.buffer, -1}, e.dest - ranks, e.dest - ranks + 1);
            return Due::Buffer;
        }
        return order.job >= jobEnded.size() || jobEnded[order.job] ? Due::SourceDone : Due::Wait;
    }

    // Source r's next buffer of the current job: the oldest of its posted buffers, once arrived (a source's
    // messages fill its posted buffers in the order sent, and it sends in job order).
    Due nextReceived(int r) {
        std::deque<int>& posted = postedFrom[static_cast<std::size_t>(r)];
        if (posted.empty() || !slots[posted.front()].arrived)
            return sourceFinished(r) || order.job < jobsEndedFrom[static_cast<std::size_t>(r)] ? Due::SourceDone : Due::Wait;
        const int i = posted.front();
        ReceiveSlot& s = slots[i];
        if (s.job < order.job) throw std::logic_error("segment exchange: rank " + std::to_string(r) + " sent a buffer out of job order");
        if (s.job > order.job) return Due::SourceDone;
        posted.pop_front();
        if (s.endsJob) jobsEndedFrom[static_cast<std::size_t>(r)] = s.job + 1;
        s.arrived = false;
        s.inUse = true;
        s.pending.store(mergerCount, std::memory_order_relaxed);  // published by the queue's lock
        startQueuing(WorkItem{nullptr, i}, 0, mergerCount);
        return Due::Buffer;
    }

    // No source has anything left for the current job or any later one.
    [[nodiscard]] bool everySourceDrained() const {
        for (int r = 0; r < ranks; ++r) {
            if (r == me) {
                if (order.job < jobEnded.size() || !toMerge.empty()) return false;
            } else {
                const std::deque<int>& posted = postedFrom[static_cast<std::size_t>(r)];
                if (!sourceFinished(r) || (!posted.empty() && slots[posted.front()].arrived)) return false;
            }
        }
        return true;
    }

    void nextPosition() {
        if (++order.source < ranks) return;
        order.source = 0;
        ++order.job;
        order.finished = everySourceDrained();
    }

    // Queues own and received buffers to the mergers in the merge order, as far as they are due and the queues
    // have room. True if it queued anything or moved on.
    bool advanceMergeOrder() {
        bool progress = false;
        while (!order.finished) {
            if (order.nextMerger < order.endMerger) {
                if (!mergers[static_cast<std::size_t>(order.nextMerger)]->queue->tryPush(order.item)) {
                    waitingForRoom.store(true, std::memory_order_release);
                    return progress;
                }
                ++order.nextMerger;
                progress = true;
                continue;
            }
            const Due due = order.source == me ? nextOwn() : nextReceived(order.source);
            if (due == Due::Wait) return progress;
            if (due == Due::SourceDone) nextPosition();
            progress = true;
        }
        return progress;
    }

    // ---- counts and the frame's loop ----------------------------------------------------------------------

    // Counts announced by the other ranks.
    bool takeCounts() {
        int outcount = 0;
        timed([&] { MPI_Testsome(ranks, doneRecvRequests.data(), &outcount, indices.data(), MPI_STATUSES_IGNORE); });
        if (outcount <= 0 || outcount == MPI_UNDEFINED) return false;
        for (int k = 0; k < outcount; ++k) {
            const auto r = static_cast<std::size_t>(indices[static_cast<std::size_t>(k)]);
            announced[r] = doneIn[r];
        }
        return true;
    }

    // Everything of ours is on its way: tells every other rank how many buffers it gets from us.
    void announceCounts(RankFrameStats& st, int tagDone) {
        timed([&] {
            for (int r = 0; r < ranks; ++r) {
                if (r == me) continue;
                doneOut[static_cast<std::size_t>(r)] = sentTo[static_cast<std::size_t>(r)];
                MPI_Isend(&doneOut[static_cast<std::size_t>(r)], 1, MPI_INT64_T, r, tagDone, comm, &doneSendRequests[static_cast<std::size_t>(r)]);
                st.bytesSent += sizeof(std::int64_t);
                ++st.messagesSent;
            }
        });
    }

    [[nodiscard]] bool allSent() const {
        for (const auto& list : toSend)
            if (!list.empty()) return false;
        return true;
    }

    // Runs while the projectors work; returns when this rank has sent and received everything of the frame and
    // queued all of it to its mergers.
    void exchange(RankFrameStats& st, Clock::time_point& projectedAt) {
        const int parity = static_cast<int>(frameNumber & 1);
        const int tagSegments = kTagSegments + parity, tagDone = kTagDone + parity;
        beginExchange(tagSegments, tagDone);
        bool countsSent = false;
        long nap = kIdleNapMinUs;
        for (;;) {
            bool projectionOver = false;
            bool progress = takeOutbox(projectionOver, projectedAt);
            progress |= sendDue(tagSegments, st);
            progress |= reapSends();
            progress |= takeArrivals(st);
            progress |= ranks > 1 && takeCounts();
            progress |= advanceMergeOrder();
            progress |= repostRead(tagSegments);
            if (!countsSent && projectionOver && allSent()) {
                announceCounts(st, tagDone);
                countsSent = progress = true;
            }
            if (countsSent && sendRequests.empty() && order.finished) {
                int sent = 1;
                if (ranks > 1) timed([&] { MPI_Testall(ranks, doneSendRequests.data(), &sent, MPI_STATUSES_IGNORE); });
                if (sent) break;
            }
            if (progress) {
                nap = kIdleNapMinUs;
            } else {
                std::unique_lock lock(outboxMutex);
                outboxSignal.wait_for(lock, std::chrono::microseconds(nap), [&] { return signalled; });
                nap = std::min(2 * nap, kIdleNapMaxUs);
            }
        }
        cancelReceives();
    }

    // Every buffer of this frame has arrived, so what is still posted can only be cancelled.
    void cancelReceives() {
        timed([&] {
            for (int i = 0; i < slotCount; ++i) {
                if (!slots[i].posted) continue;
                MPI_Cancel(&slotRequests[static_cast<std::size_t>(i)]);
                MPI_Status status;
                MPI_Wait(&slotRequests[static_cast<std::size_t>(i)], &status);
                slots[i].posted = false;
                int cancelled = 0;
                MPI_Test_cancelled(&status, &cancelled);
                if (!cancelled) throw std::logic_error("segment exchange: a buffer arrived after its sender's count");
            }
        });
    }

    void gather(Image& out, RankFrameStats& st) {
        const auto t0 = Clock::now();
        const int mine = static_cast<int>(tiles.localPixels(me) * sizeof(Rgba));
        std::vector<int> counts, displs;
        if (me == 0) {
            counts.resize(static_cast<std::size_t>(ranks));
            displs.resize(static_cast<std::size_t>(ranks));
            std::size_t total = 0;
            for (int r = 0; r < ranks; ++r) {
                displs[static_cast<std::size_t>(r)] = static_cast<int>(total * sizeof(Rgba));
                counts[static_cast<std::size_t>(r)] = static_cast<int>(tiles.localPixels(r) * sizeof(Rgba));
                total += tiles.localPixels(r);
            }
            gathered.resize(total);
        }
        MPI_Gatherv(owned.data(), mine, MPI_BYTE, gathered.data(), counts.data(), displs.data(), MPI_BYTE, 0, comm);
        mpiMs += msSince(t0);
        if (me != 0) {
            st.bytesSent += static_cast<std::uint64_t>(mine);
            ++st.messagesSent;
            return;
        }
        const auto tu = Clock::now();
        for (int r = 0; r < ranks; ++r) {
            const Rgba* src = gathered.data() + displs[static_cast<std::size_t>(r)] / static_cast<int>(sizeof(Rgba));
            tiles.forEachPixel(r, [&](int row, int col, std::uint32_t local) { out.at(col, row) = src[local]; });
        }
        st.compositeMs += msSince(tu);
    }

    void render(const View& view, Image& out, RankFrameStats& st) {
        const auto t0 = Clock::now();
        st = RankFrameStats{};
        if (me == 0 && (out.width != view.width || out.height != view.height)) out = Image(view.width, view.height);
        updateProjectionSetup(setup, view, culling.sceneDiagonal());
        if (view.width != tilesWidth || view.height != tilesHeight) {
            tiles = TileMap(view.width, view.height, options.pipeline.tileSize, ranks);
            tilesWidth = view.width;
            tilesHeight = view.height;
            owned.assign(tiles.localPixels(me), Rgba{});
        }
        jobs = partition.frontToBack(view);
        const std::size_t ownedTiles = tiles.tilesOf(me).size();
        for (int m = 0; m < mergerCount; ++m) {
            const auto mm = static_cast<std::size_t>(m), mc = static_cast<std::size_t>(mergerCount);
            const std::size_t mergerTiles = ownedTiles > mm ? (ownedTiles - mm + mc - 1) / mc : 0;
            mergers[mm]->merger.beginFrame(mergerTiles << tileBits, &tf, options.earlyTermination);
            mergers[mm]->queue->reset();
        }
        if (surfaceRaster) {
            surfaceRaster->render(setup, surfaceImage);
            tiles.forEachPixel(me, [&](int row, int col, std::uint32_t local) {
                const float d = surfaceImage.depth[static_cast<std::size_t>(row) * view.width + col];
                if (d < std::numeric_limits<float>::infinity())
                    mergers[static_cast<std::size_t>(mergerOf(local))]->merger.setSurfaceDepth(mergerLocal(local), d);
            });
        }
        nextJob.store(0);
        firstOpenJob.store(0);
        {
            std::lock_guard lock(outboxMutex);
            projectorsDone = 0;
            signalled = false;
        }
        frameGate.start();

        mpiMs = 0;
        Clock::time_point projectedAt = t0;
        exchange(st, projectedAt);
        const auto exchanged = Clock::now();
        for (auto& m : mergers) m->queue->close();
        frameGate.waitUntilFinished(projectorCount + mergerCount);
        gather(out, st);
        if (surfaceRaster && me == 0) compositeOverSurfaces(out, surfaceImage);
        ++frameNumber;

        st.frameMs = msSince(t0);
        st.projectMs = std::chrono::duration<double, std::milli>(projectedAt - t0).count();
        st.waitMs = std::max(0.0, std::chrono::duration<double, std::milli>(exchanged - projectedAt).count());
        st.commMs = mpiMs;
        double compositeMs = 0;
        for (const auto& m : mergers) {
            st.mergeMs = std::max(st.mergeMs, m->mergeMs);
            compositeMs = std::max(compositeMs, m->compositeMs);
            st.segmentsMerged += m->merger.counters.segments;
            st.mergedOnArrival += m->merger.counters.mergedOnArrival;
            st.peakLiveIntervals += m->merger.counters.peakLiveIntervals;
        }
        st.compositeMs += compositeMs;
        for (const auto& p : projectorState) {
            st.tets += p->tets;
            st.segments += p->segments;
        }
    }
};

SegmentExchange::SegmentExchange(MPI_Comm comm, const Partition& partition, const TransferFunction& tf,
                                 const RenderOptions& options, int receiveBuffers)
    : impl_(std::make_unique<Impl>(comm, partition, tf, options, receiveBuffers)) {}
SegmentExchange::~SegmentExchange() = default;
void SegmentExchange::setSurfaces(const SurfaceMesh* mesh, const SurfacesSpec& shading) {
    impl_->surfaceRaster = mesh ? std::make_unique<SurfaceRaster>(*mesh, shading, impl_->tf) : nullptr;
}
void SegmentExchange::render(const View& view, Image& out, RankFrameStats& stats) { impl_->render(view, out, stats); }

} // namespace ugvr::dist
