// Median split by radix select (median_split.h): the k-th key found by histograms of its bits, then one
// partition pass around it. Instead of std::nth_element's passes of unpredictable comparisons, a histogram
// pass is a count per item; and the big splits at the top of the tree, which nth_element runs on one core,
// are cut into fixed chunks that any worker takes, so that the result does not depend on the worker count.
#include "partition/median_split.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <vector>

#include "common/on_workers.h"

namespace ugvr {
namespace {

// Items per chunk: the unit of parallel work and of the in-place partition (fixed, so that the order left
// behind does not depend on the workers).
constexpr std::size_t kChunk = std::size_t{1} << 16;

unsigned workersFor(std::size_t n, unsigned workers) {
    return static_cast<unsigned>(std::clamp<std::size_t>((n + kChunk - 1) / kChunk, 1, std::max(workers, 1u)));
}

// work(begin, end, worker) for every chunk of [0, n), on workersFor(n, workers) workers.
template <class Work>
void forChunks(std::size_t n, unsigned workers, Work&& work) {
    const std::size_t chunks = (n + kChunk - 1) / kChunk;
    std::atomic<std::size_t> next{0};
    onWorkers(workersFor(n, workers), [&](unsigned worker) {
        for (std::size_t c; (c = next.fetch_add(1, std::memory_order_relaxed)) < chunks;)
            work(c * kChunk, std::min(n, (c + 1) * kChunk), worker);
    });
}

struct Box {
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
};

Box boxOf(const Centroid* items, std::size_t begin, std::size_t end, Box b) {
    for (std::size_t i = begin; i < end; ++i)
        for (int a = 0; a < 3; ++a) {
            b.lo[a] = std::min(b.lo[a], items[i].c[a]);
            b.hi[a] = std::max(b.hi[a], items[i].c[a]);
        }
    return b;
}

Box centroidBox(const Centroid* items, std::size_t n, unsigned workers) {
    std::vector<Box> boxes(workersFor(n, workers));
    forChunks(n, workers, [&](std::size_t begin, std::size_t end, unsigned worker) {
        boxes[worker] = boxOf(items, begin, end, boxes[worker]);
    });
    Box all;
    for (const Box& b : boxes)
        for (int a = 0; a < 3; ++a) {
            all.lo[a] = std::min(all.lo[a], b.lo[a]);
            all.hi[a] = std::max(all.hi[a], b.hi[a]);
        }
    return all;
}

constexpr std::size_t kDirect = 128;  // keys selected among by std::nth_element

// The key with rank k among keys[0, n) (unique keys that share their first `known` bits), which it reorders:
// each round counts the next digit and keeps, in place, the keys whose digit holds rank k.
std::uint64_t selectAmong(std::uint64_t* keys, std::size_t n, std::size_t k, int known) {
    while (n > kDirect && known < 64) {
        const int bits = std::min(8, 64 - known);
        const int shift = 64 - known - bits;
        const std::uint64_t mask = (std::uint64_t{1} << bits) - 1;
        std::array<std::size_t, 256> count{};
        for (std::size_t i = 0; i < n; ++i) ++count[(keys[i] >> shift) & mask];
        std::uint64_t digit = 0;
        while (count[digit] <= k) k -= count[digit++];
        std::size_t kept = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint64_t key = keys[i];
            keys[kept] = key;
            kept += ((key >> shift) & mask) == digit ? 1 : 0;
        }
        n = kept;
        known += bits;
    }
    std::nth_element(keys, keys + static_cast<std::ptrdiff_t>(k), keys + static_cast<std::ptrdiff_t>(n));
    return keys[k];
}

// The key with rank k among items[0, n) (keys are unique: they end in the tetrahedron's index). A range of one
// chunk: its keys copied out and selected among. A larger one: rounds over the items count the next digit of
// the keys that share the bits found so far (all keys lie between the box's lowest and highest), and keep the
// digit where rank k falls, until few enough keys are left to copy out.
std::uint64_t kthKey(const Centroid* items, std::size_t n, std::size_t k, int axis, const Box& box, unsigned workers) {
    if (n <= kChunk) {
        thread_local std::vector<std::uint64_t> keys;
        keys.resize(n);
        std::uint64_t low = ~std::uint64_t{0}, high = 0;
        for (std::size_t i = 0; i < n; ++i) {
            keys[i] = splitKey(items[i], axis);
            low = std::min(low, keys[i]);
            high = std::max(high, keys[i]);
        }
        return selectAmong(keys.data(), n, k, std::countl_zero(low ^ high));
    }
    const Centroid lowItem{{box.lo[axis], box.lo[axis], box.lo[axis]}, 0};
    const Centroid highItem{{box.hi[axis], box.hi[axis], box.hi[axis]}, -1};
    const std::uint64_t low = splitKey(lowItem, axis), high = splitKey(highItem, axis);
    int known = std::countl_zero(low ^ high);  // the leading bits every key shares
    std::uint64_t prefix = known == 0 ? 0 : low >> (64 - known);
    auto hasPrefix = [&](std::uint64_t key) { return known == 0 || key >> (64 - known) == prefix; };
    std::size_t left = n;  // keys with the prefix
    bool lost = false;     // a key outside [low, high] (a NaN): select among all keys
    // Digits of up to 16 bits: about a bucket per 64 items (a count table small beside the items).
    const int digitBits = std::clamp(static_cast<int>(std::bit_width(n)) - 7, 8, 16);
    std::vector<std::vector<std::size_t>> counts(workersFor(n, workers));
    while (left > n / 16 && known < 64) {
        const int bits = std::min(digitBits, 64 - known);
        const int shift = 64 - known - bits;
        const std::size_t buckets = std::size_t{1} << bits;
        for (auto& count : counts) count.assign(buckets, 0);
        forChunks(n, workers, [&](std::size_t begin, std::size_t end, unsigned worker) {
            std::size_t* count = counts[worker].data();
            for (std::size_t i = begin; i < end; ++i) {
                const std::uint64_t key = splitKey(items[i], axis);
                if (hasPrefix(key)) ++count[(key >> shift) & (buckets - 1)];
            }
        });
        for (std::size_t w = 1; w < counts.size(); ++w)
            for (std::size_t b = 0; b < buckets; ++b) counts[0][b] += counts[w][b];
        std::size_t digit = 0, below = 0;
        while (digit < buckets && below + counts[0][digit] <= k) below += counts[0][digit++];
        if (digit == buckets) {
            lost = true;
            break;
        }
        k -= below;
        left = counts[0][digit];
        prefix = (prefix << bits) | digit;
        known += bits;
    }
    if (lost) {
        known = 0;
        k = n / 2;
    }
    std::vector<std::vector<std::uint64_t>> found(workersFor(n, workers));
    forChunks(n, workers, [&](std::size_t begin, std::size_t end, unsigned worker) {
        for (std::size_t i = begin; i < end; ++i) {
            const std::uint64_t key = splitKey(items[i], axis);
            if (hasPrefix(key)) found[worker].push_back(key);
        }
    });
    std::vector<std::uint64_t>& keys = found[0];
    for (std::size_t w = 1; w < found.size(); ++w) keys.insert(keys.end(), found[w].begin(), found[w].end());
    return selectAmong(keys.data(), keys.size(), k, known);
}

// Moves the items of [begin, end) with keys below `pivot` to its front; returns how many there are. Without
// a branch on the comparison (a coin toss per item): every item is swapped with the first of the right side,
// which moves on past it only when it belongs to the left.
std::size_t partitionChunk(Centroid* items, std::size_t begin, std::size_t end, std::uint64_t pivot, int axis) {
    std::size_t left = begin;
    for (std::size_t i = begin; i < end; ++i) {
        const Centroid item = items[i];
        items[i] = items[left];
        items[left] = item;
        left += splitKey(item, axis) < pivot ? 1 : 0;
    }
    return left;
}

struct Run {
    std::size_t begin, length;
};

// Swaps the j-th position of runs `a` with the j-th of runs `b`, for j in [from, to); `firstA` and `firstB`:
// the runs' first j.
void swapRuns(Centroid* items, const std::vector<Run>& a, const std::vector<std::size_t>& firstA, const std::vector<Run>& b,
              const std::vector<std::size_t>& firstB, std::size_t from, std::size_t to) {
    auto runOf = [from](const std::vector<std::size_t>& first) {
        return static_cast<std::size_t>(std::upper_bound(first.begin(), first.end(), from) - first.begin()) - 1;
    };
    std::size_t ra = runOf(firstA), rb = runOf(firstB);
    std::size_t pa = a[ra].begin + (from - firstA[ra]), pb = b[rb].begin + (from - firstB[rb]);
    for (std::size_t j = from; j < to; ++j) {
        std::swap(items[pa++], items[pb++]);
        if (pa == a[ra].begin + a[ra].length && ra + 1 < a.size()) pa = a[++ra].begin;
        if (pb == b[rb].begin + b[rb].length && rb + 1 < b.size()) pb = b[++rb].begin;
    }
}

// Moves the k items with keys below `pivot` (the k-th key) to the front: each chunk partitioned on its own,
// then the items on the wrong side of k, in runs, swapped pairwise in position order.
void partitionAround(Centroid* items, std::size_t n, std::size_t k, std::uint64_t pivot, int axis, unsigned workers) {
    if (n <= kChunk) {
        partitionChunk(items, 0, n, pivot, axis);
        return;
    }
    const std::size_t chunks = (n + kChunk - 1) / kChunk;
    std::vector<std::size_t> split(chunks);
    forChunks(n, workers, [&](std::size_t begin, std::size_t end, unsigned) {
        split[begin / kChunk] = partitionChunk(items, begin, end, pivot, axis);
    });
    std::vector<Run> wrongRight, wrongLeft;  // the right side's items before k, the left side's from k on
    for (std::size_t c = 0; c < chunks; ++c) {
        const std::size_t begin = c * kChunk, end = std::min(n, begin + kChunk), mid = split[c];
        if (mid < std::min(end, k)) wrongRight.push_back({mid, std::min(end, k) - mid});
        if (std::max(begin, k) < mid) wrongLeft.push_back({std::max(begin, k), mid - std::max(begin, k)});
    }
    auto firstOf = [](const std::vector<Run>& runs) {
        std::vector<std::size_t> first(runs.size());
        std::size_t j = 0;
        for (std::size_t r = 0; r < runs.size(); ++r) {
            first[r] = j;
            j += runs[r].length;
        }
        return std::pair{first, j};
    };
    // Not structured bindings: a lambda may not capture those before C++20 (clang refuses).
    const std::pair<std::vector<std::size_t>, std::size_t> right = firstOf(wrongRight), left = firstOf(wrongLeft);
    const std::size_t wrong = right.second;
    if (wrong == 0 || wrong != left.second) return;  // equal by the pivot's rank
    forChunks(wrong, workers, [&](std::size_t from, std::size_t to, unsigned) {
        swapRuns(items, wrongRight, right.first, wrongLeft, left.first, from, to);
    });
}

float coordinateOf(std::uint64_t key) {
    auto bits = static_cast<std::uint32_t>(key >> 32);
    bits = (bits & 0x80000000u) ? (bits ^ 0x80000000u) : ~bits;
    return std::bit_cast<float>(bits);
}

} // namespace

MedianSplit medianSplit(Centroid* items, std::size_t n, unsigned workers) {
    const Box box = n <= kChunk ? boxOf(items, 0, n, Box{}) : centroidBox(items, n, workers);
    int axis = 0;
    for (int a = 1; a < 3; ++a)
        if (box.hi[a] - box.lo[a] > box.hi[axis] - box.lo[axis]) axis = a;
    const std::size_t k = n / 2;
    const std::uint64_t pivot = kthKey(items, n, k, axis, box, workers);
    partitionAround(items, n, k, pivot, axis, workers);
    return {axis, coordinateOf(pivot)};
}

} // namespace ugvr
