#pragma once
// Several big output arrays (a joined grid's) sized at once. Fresh memory is costly where every first touch of a
// page is a fault (in a VM most of all), and resizeLarge populates one array at a time, leaving arrays under its
// threshold to the one thread that resizes them. Here every array is reserved first (huge pages advised), the
// memory of all of them is populated together in 2 MB slices taken by every core in turn, and the arrays are
// resized (zeroing pages already there) on the same threads, the largest first.
#include <cstddef>
#include <functional>
#include <vector>

#include "io/io_common.h"

namespace ugvr::io {

class SizedTogether {
public:
    // `v` (empty) is to hold `n` values: its memory is reserved now, the vector resized by sizeAll.
    template <typename T>
    void add(std::vector<T>& v, std::size_t n) {
        v.reserve(n);
        adviseHugePages(v.data(), n * sizeof(T));
        arrays_.push_back({v.data(), n * sizeof(T), [&v, n] { v.resize(n); }});
    }
    // Populates the arrays' memory and resizes them, on up to `threads` threads (the calling one among them).
    void sizeAll(unsigned threads);

private:
    struct Array {
        void* data;
        std::size_t bytes;
        std::function<void()> resize;  // reserved: it allocates nothing and cannot throw
    };
    std::vector<Array> arrays_;
};

} // namespace ugvr::io
