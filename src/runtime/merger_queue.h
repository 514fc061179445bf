#pragma once
// A merger's job queue (paper 3.3): a bounded FIFO of full segment buffers from any projector to one merger.
// One lock per buffer handed over (thousands of segments), never per segment.
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <vector>

#include "runtime/segment_pool.h"

namespace ugvr {

class MergerQueue {
public:
    explicit MergerQueue(std::size_t capacity) : ring_(capacity) {}

    // Starts a frame: empty and open.
    void reset() {
        std::lock_guard lock(mutex_);
        head_ = size_ = 0;
        closed_ = false;
    }

    // Adds a buffer unless the queue is full; returns false when full.
    bool tryPush(SegmentBuffer* b) {
        {
            std::lock_guard lock(mutex_);
            if (size_ == ring_.size()) return false;
            ring_[(head_ + size_) % ring_.size()] = b;
            ++size_;
        }
        notEmpty_.notify_one();
        return true;
    }
    // Waits up to `timeoutUs` for room, then adds; false if still full.
    bool pushFor(SegmentBuffer* b, long timeoutUs) {
        {
            std::unique_lock lock(mutex_);
            if (!notFull_.wait_for(lock, std::chrono::microseconds(timeoutUs), [&] { return size_ < ring_.size(); }))
                return false;
            ring_[(head_ + size_) % ring_.size()] = b;
            ++size_;
        }
        notEmpty_.notify_one();
        return true;
    }

    // Takes the oldest buffer, waiting while the queue is empty and open; nullptr once closed and drained.
    SegmentBuffer* pop() {
        SegmentBuffer* b;
        {
            std::unique_lock lock(mutex_);
            notEmpty_.wait(lock, [&] { return size_ > 0 || closed_; });
            if (size_ == 0) return nullptr;
            b = takeLocked();
        }
        notFull_.notify_one();
        return b;
    }
    SegmentBuffer* tryPop() {
        SegmentBuffer* b;
        {
            std::lock_guard lock(mutex_);
            if (size_ == 0) return nullptr;
            b = takeLocked();
        }
        notFull_.notify_one();
        return b;
    }

    // No more buffers this frame: wakes the merger so it can finish once drained.
    void close() {
        {
            std::lock_guard lock(mutex_);
            closed_ = true;
        }
        notEmpty_.notify_all();
    }

    [[nodiscard]] bool empty() const {
        std::lock_guard lock(mutex_);
        return size_ == 0;
    }

private:
    SegmentBuffer* takeLocked() {
        SegmentBuffer* b = ring_[head_];
        head_ = (head_ + 1) % ring_.size();
        --size_;
        return b;
    }

    std::vector<SegmentBuffer*> ring_;
    std::size_t head_ = 0, size_ = 0;
    bool closed_ = false;
    mutable std::mutex mutex_;
    std::condition_variable notEmpty_, notFull_;
};

} // namespace ugvr
