#pragma once
// Memory-on-demand (paper 3.4): every segment buffer of a frame comes from one block of memory allocated when
// the renderer starts, and goes back to the pool's free list once a merger has consumed it, to be reused.
// No allocation per buffer or per segment. With usePool = false each acquire/release goes to the system
// allocator instead (the paper's ablation); the number of buffers in flight is bounded the same way.
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "projection/ray_segment.h"

namespace ugvr {

struct SegmentBuffer {
    RaySegment* segments = nullptr;
    std::uint32_t count = 0;
    // Where the buffer stands in its merger's order (the pipeline merges in the order of the frame's jobs, then of
    // the job's buffers): the job it was filled in and its number among that job's buffers for that merger.
    std::uint32_t job = 0, seq = 0;
    SegmentBuffer* nextFree = nullptr;
};

class SegmentPool {
public:
    SegmentPool(std::size_t bufferSegments, std::size_t bufferCount, bool usePool);
    ~SegmentPool();
    SegmentPool(const SegmentPool&) = delete;
    SegmentPool& operator=(const SegmentPool&) = delete;

    // A free buffer, or nullptr when all are in use or no more than `keep` are free (kept for a caller that asks
    // with a smaller `keep`).
    SegmentBuffer* tryAcquire(std::size_t keep = 0);
    // Waits up to `timeoutUs` for a buffer (more than `keep` free); nullptr on timeout.
    SegmentBuffer* acquireFor(long timeoutUs, std::size_t keep = 0);
    void release(SegmentBuffer* buffer);

    [[nodiscard]] std::size_t bufferSegments() const { return bufferSegments_; }
    [[nodiscard]] std::size_t bufferCount() const { return buffers_.size(); }
    [[nodiscard]] std::size_t bytes() const { return buffers_.size() * bufferSegments_ * sizeof(RaySegment); }
    // Most buffers in use at once since the last resetPeak.
    [[nodiscard]] std::size_t peakInUse() const;
    void resetPeak();

private:
    SegmentBuffer* popLocked(std::size_t keep);

    std::size_t bufferSegments_;
    bool usePool_;
    std::unique_ptr<RaySegment[]> storage_;
    std::vector<SegmentBuffer> buffers_;
    mutable std::mutex mutex_;
    std::condition_variable available_;
    SegmentBuffer* free_ = nullptr;
    std::size_t inUse_ = 0, peak_ = 0;
};

} // namespace ugvr
