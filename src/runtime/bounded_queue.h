#pragma once
// A bounded FIFO between threads: a merger's job queue (paper 3.3) of full segment buffers from any projector
// to one merger, and the distributed renderer's queue of local and received buffers (src/distributed).
// One lock per item handed over (a buffer of thousands of segments), never per segment.
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <vector>

#include "runtime/segment_pool.h"

namespace ugvr {

template <class T>
class BoundedQueue {
public:
    using Item = T;
    explicit BoundedQueue(std::size_t capacity) : ring_(capacity) {}

    // Starts a frame: empty and open.
    void reset() {
        std::lock_guard lock(mutex_);
        head_ = size_ = 0;
        closed_ = false;
    }

    // Adds an item unless the queue is full; returns false when full.
    bool tryPush(const T& item) {
        {
            std::lock_guard lock(mutex_);
            if (size_ == ring_.size()) return false;
            ring_[(head_ + size_) % ring_.size()] = item;
            ++size_;
        }
        notEmpty_.notify_one();
        return true;
    }
    // Waits up to `timeoutUs` for room, then adds; false if still full.
    bool pushFor(const T& item, long timeoutUs) {
        {
            std::unique_lock lock(mutex_);
            if (!notFull_.wait_for(lock, std::chrono::microseconds(timeoutUs), [&] { return size_ < ring_.size(); }))
                return false;
            ring_[(head_ + size_) % ring_.size()] = item;
            ++size_;
        }
        notEmpty_.notify_one();
        return true;
    }

    // Takes the oldest item, waiting while the queue is empty and open; false once closed and drained.
    bool pop(T& item) {
        {
            std::unique_lock lock(mutex_);
            notEmpty_.wait(lock, [&] { return size_ > 0 || closed_; });
            if (size_ == 0) return false;
            item = takeLocked();
        }
        notFull_.notify_one();
        return true;
    }
    // Waits while the queue is empty and open; false once closed and drained. For a consumer that takes its
    // items with tryPop under a lock of its own.
    bool waitForItem() {
        std::unique_lock lock(mutex_);
        notEmpty_.wait(lock, [&] { return size_ > 0 || closed_; });
        return size_ > 0;
    }
    bool tryPop(T& item) {
        {
            std::lock_guard lock(mutex_);
            if (size_ == 0) return false;
            item = takeLocked();
        }
        notFull_.notify_one();
        return true;
    }

    // No more items this frame: wakes the consumer so it can finish once drained.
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
    T takeLocked() {
        T item = ring_[head_];
        head_ = (head_ + 1) % ring_.size();
        --size_;
        return item;
    }

    std::vector<T> ring_;
    std::size_t head_ = 0, size_ = 0;
    bool closed_ = false;
    mutable std::mutex mutex_;
    std::condition_variable notEmpty_, notFull_;
};

// The paper's merger job queue: full segment buffers for one merger.
using MergerQueue = BoundedQueue<SegmentBuffer*>;

} // namespace ugvr
