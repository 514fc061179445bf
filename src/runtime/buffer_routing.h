#pragma once
// The hand-off of projectors' segment buffers to the mergers' bounded queues (paper 3.3, 3.4), shared by the
// threaded pipeline (ObjectSpacePipeline) and the distributed segment exchange's ranks. Two rules keep it free
// of deadlock however small the pool and the queues: a projector that finds the pool dry first hands in its
// own partly filled buffers, so that buffers held by waiting projectors can never starve the mergers; and a
// projector that must wait (for a buffer, or for room in a queue) merges queued buffers meanwhile (help-merge).
//
// An area is what one merger owns: its IntervalMerger `merger`, the `mutex` held by whoever merges into it and
// its `queue` (a BoundedQueue of the caller's items). The callers say how an item is merged and given back.
#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

#include "runtime/bounded_queue.h"
#include "runtime/clock.h"
#include "runtime/segment_pool.h"

namespace ugvr {

// How long a waiting projector blocks before it looks again for something to merge.
inline constexpr long kRoutingWaitSliceUs = 200;

// A projector's buffers being filled, one per destination (null: none yet), and its time spent waiting.
struct OpenBuffers {
    std::vector<SegmentBuffer*> current;
    double waitMs = 0;
    std::uint64_t poolWaits = 0;  // times the pool was dry
};

namespace routing {

// Merges one queued item of any area whose state is free, looking first at `preferred`: merge(index, area,
// item) under the area's lock, then done(item) after it; true if it did.
template <class Area, class Merge, class Done>
bool helpMerge(std::vector<std::unique_ptr<Area>>& areas, int preferred, Merge&& merge, Done&& done) {
    const int n = static_cast<int>(areas.size());
    for (int k = 0; k < n; ++k) {
        const int m = (preferred + k) % n;
        Area& a = *areas[m];
        if (a.queue->empty() || !a.mutex.try_lock()) continue;
        typename std::remove_reference_t<decltype(*a.queue)>::Item item{};
        const bool got = a.queue->tryPop(item);
        if (got) merge(m, a, item);
        a.mutex.unlock();
        if (got) {
            done(item);
            return true;
        }
    }
    return false;
}

// Queues `item`, merging queued items (helpMerge() -> bool) while the queue is full.
template <class Item, class HelpMerge>
void push(BoundedQueue<Item>& queue, const Item& item, OpenBuffers& own, HelpMerge&& helpMerge) {
    if (queue.tryPush(item)) return;
    const auto t0 = Clock::now();
    for (;;) {
        if (helpMerge()) {
            if (queue.tryPush(item)) break;
            continue;
        }
        if (queue.pushFor(item, kRoutingWaitSliceUs)) break;
    }
    own.waitMs += msSince(t0);
}

// A buffer from the pool, taken only while more than keep() buffers are free. When there is none: hands in
// `own`'s partly filled buffers (submit(destination, buffer)), then merges (helpMerge(round) -> bool) while
// waiting for one.
template <class Submit, class HelpMerge, class Keep>
SegmentBuffer* acquire(SegmentPool& pool, OpenBuffers& own, Submit&& submit, HelpMerge&& helpMerge, Keep&& keep) {
    if (SegmentBuffer* b = pool.tryAcquire(keep())) return b;
    ++own.poolWaits;
    const auto t0 = Clock::now();
    for (std::size_t d = 0; d < own.current.size(); ++d)
        if (own.current[d] && own.current[d]->count > 0) {
            SegmentBuffer* partial = own.current[d];
            own.current[d] = nullptr;
            submit(static_cast<int>(d), partial);
        }
    SegmentBuffer* b = nullptr;
    int round = 0;
    while (!(b = pool.tryAcquire(keep()))) {
        if (helpMerge(round++)) continue;
        if ((b = pool.acquireFor(kRoutingWaitSliceUs, keep()))) break;
    }
    own.waitMs += msSince(t0);
    return b;
}
template <class Submit, class HelpMerge>
SegmentBuffer* acquire(SegmentPool& pool, OpenBuffers& own, Submit&& submit, HelpMerge&& helpMerge) {
    return acquire(pool, own, submit, helpMerge, [] { return std::size_t{0}; });
}

// At the end of a projector's blocks: submits its partly filled buffers, gives back the empty ones.
template <class Submit>
void flush(SegmentPool& pool, OpenBuffers& own, Submit&& submit) {
    for (std::size_t d = 0; d < own.current.size(); ++d) {
        if (!own.current[d]) continue;
        if (own.current[d]->count > 0)
            submit(static_cast<int>(d), own.current[d]);
        else
            pool.release(own.current[d]);
        own.current[d] = nullptr;
    }
}

} // namespace routing
} // namespace ugvr
