// See sized_together.h.
#include "io/sized_together.h"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <numeric>

#include "common/on_workers.h"

namespace ugvr::io {

void SizedTogether::sizeAll(unsigned threads) {
    std::vector<std::size_t> order(arrays_.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return arrays_[a].bytes > arrays_[b].bytes; });
    // The work, in the order it is taken: every array's 2 MB slices, the largest array's first, then the resizes
    // (an array's resize may start while its last slice is being populated: that slice's pages fault in as before).
    struct Slice {
        std::byte* begin;
        std::size_t bytes;
    };
    constexpr std::uintptr_t kSlice = std::uintptr_t{2} << 20;  // a huge page
    std::vector<Slice> slices;
    std::size_t total = 0;
    for (const std::size_t k : order) {
        // Cut at the huge pages' boundaries: no two threads fault in the same one.
        const auto begin = reinterpret_cast<std::uintptr_t>(arrays_[k].data), end = begin + arrays_[k].bytes;
        for (std::uintptr_t a = begin; a < end;) {
            const std::uintptr_t b = std::min(end, (a + kSlice) & ~(kSlice - 1));
            slices.push_back({reinterpret_cast<std::byte*>(a), b - a});
            a = b;
        }
        total += arrays_[k].bytes;
    }
    if (total < 8 * kSlice) {  // small: faulted in as they are resized
        for (Array& a : arrays_) a.resize();
        arrays_.clear();
        return;
    }
    std::atomic<std::size_t> next{0};
    std::atomic<bool> populating{true};
    auto worker = [&] {
        for (std::size_t i = next++; i < slices.size() + order.size(); i = next++) {
            if (i < slices.size()) {
                if (populating && !populateNow(slices[i].begin, slices[i].bytes)) populating = false;  // the resizes fault them in
            } else {
                arrays_[order[i - slices.size()]].resize();
            }
        }
    };
    onAvailableThreads(threads, worker);
    arrays_.clear();
}

} // namespace ugvr::io
