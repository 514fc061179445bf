#include "runtime/segment_pool.h"

#include <chrono>

#include "ugvr/renderer.h"

namespace ugvr {

std::size_t raySegmentBytes() { return sizeof(RaySegment); }

SegmentPool::SegmentPool(std::size_t bufferSegments, std::size_t bufferCount, bool usePool)
    : bufferSegments_(bufferSegments), usePool_(usePool), buffers_(bufferCount) {
    if (usePool_) storage_ = std::make_unique<RaySegment[]>(bufferSegments * bufferCount);
    for (std::size_t i = 0; i < bufferCount; ++i) {
        if (usePool_) buffers_[i].segments = storage_.get() + i * bufferSegments;
        buffers_[i].nextFree = free_;
        free_ = &buffers_[i];
    }
}

SegmentPool::~SegmentPool() {
    if (!usePool_)
        for (auto& b : buffers_) delete[] b.segments;
}

SegmentBuffer* SegmentPool::popLocked(std::size_t keep) {
    SegmentBuffer* b = free_;
    if (!b || buffers_.size() - inUse_ <= keep) return nullptr;
    free_ = b->nextFree;
    b->nextFree = nullptr;
    b->count = 0;
    if (++inUse_ > peak_) peak_ = inUse_;
    return b;
}

SegmentBuffer* SegmentPool::tryAcquire(std::size_t keep) {
    SegmentBuffer* b;
    {
        std::lock_guard lock(mutex_);
        b = popLocked(keep);
    }
    if (b && !usePool_) b->segments = new RaySegment[bufferSegments_];
    return b;
}

SegmentBuffer* SegmentPool::acquireFor(long timeoutUs, std::size_t keep) {
    SegmentBuffer* b;
    {
        std::unique_lock lock(mutex_);
        available_.wait_for(lock, std::chrono::microseconds(timeoutUs), [&] { return buffers_.size() - inUse_ > keep; });
        b = popLocked(keep);
    }
    if (b && !usePool_) b->segments = new RaySegment[bufferSegments_];
    return b;
}

void SegmentPool::release(SegmentBuffer* b) {
    if (!usePool_) {
        delete[] b->segments;
        b->segments = nullptr;
    }
    {
        std::lock_guard lock(mutex_);
        b->nextFree = free_;
        free_ = b;
        --inUse_;
    }
    available_.notify_one();
}

std::size_t SegmentPool::peakInUse() const {
    std::lock_guard lock(mutex_);
    return peak_;
}

void SegmentPool::resetPeak() {
    std::lock_guard lock(mutex_);
    peak_ = inUse_;
}

} // namespace ugvr
