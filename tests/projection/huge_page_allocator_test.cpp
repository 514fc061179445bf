// HugePageAllocator: the memory of the partition's cell blocks. Arrays carved from shared chunks must not overlap,
// keep their alignment and their contents whichever thread allocated or frees them (a chunk outlives the thread
// that carved it while anything in it is alive), and large arrays (own mappings) behave as ordinary vectors.
// Whether big arrays ask for huge pages at all is decided by UGVR_HUGE_PAGES or the kernel's free page reporting.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <thread>
#include <vector>

#include "common/huge_page_allocator.h"

namespace ugvr {
namespace {

struct alignas(32) Wide {
    double v[4];
};

TEST(HugePageAllocator, SmallArraysDoNotOverlapAndKeepTheirValues) {
    std::vector<HugePageVector<std::uint32_t>> arrays;
    for (std::uint32_t i = 0; i < 2000; ++i) {  // about 40 MB: more than one chunk
        arrays.emplace_back(1 + (i * 37) % 9000);
        std::iota(arrays.back().begin(), arrays.back().end(), i * 100000u);
    }
    std::vector<std::pair<std::uintptr_t, std::uintptr_t>> ranges;
    for (std::uint32_t i = 0; i < arrays.size(); ++i) {
        const auto& a = arrays[i];
        for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], i * 100000u + k) << "array " << i;
        const auto begin = reinterpret_cast<std::uintptr_t>(a.data());
        ranges.emplace_back(begin, begin + a.size() * sizeof(std::uint32_t));
    }
    std::sort(ranges.begin(), ranges.end());
    for (std::size_t i = 1; i < ranges.size(); ++i) EXPECT_LE(ranges[i - 1].second, ranges[i].first);
}

TEST(HugePageAllocator, KeepsAlignment) {
    for (std::size_t n : {1u, 3u, 100u, 200000u}) {
        HugePageVector<std::uint8_t> pad(n % 7 + 1, 1);  // moves the chunk's bump pointer off alignment
        HugePageVector<Wide> w(n);
        EXPECT_EQ(reinterpret_cast<std::uintptr_t>(w.data()) % alignof(Wide), 0u) << n;
    }
}

TEST(HugePageAllocator, LargeArraysGrowAndCopyLikeVectors) {
    HugePageVector<double> a;
    for (int i = 0; i < 3'000'000; ++i) a.push_back(i * 0.5);  // through the small and the large paths
    HugePageVector<double> b = a;
    b.resize(b.size() + 10, -1.0);
    ASSERT_EQ(b.size(), a.size() + 10);
    for (std::size_t i = 0; i < a.size(); i += 9973) EXPECT_EQ(b[i], static_cast<double>(i) * 0.5);
    EXPECT_EQ(b.back(), -1.0);
    a.clear();
    a.shrink_to_fit();
    EXPECT_EQ(b[2'999'999], 2'999'999 * 0.5);
}

TEST(HugePageAllocator, ArraysOutliveTheThreadThatCarvedThemAndAreFreedOnAnother) {
    constexpr int kThreads = 4, kArrays = 300;
    std::vector<std::vector<HugePageVector<std::int32_t>>> made(kThreads);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
        threads.emplace_back([&made, t] {
            for (int i = 0; i < kArrays; ++i) made[t].emplace_back(50 + i * 13, t * 1000 + i);
        });
    for (auto& th : threads) th.join();
    for (int t = 0; t < kThreads; ++t)
        for (int i = 0; i < kArrays; ++i) {
            const auto& a = made[t][i];
            ASSERT_EQ(a.size(), static_cast<std::size_t>(50 + i * 13));
            EXPECT_TRUE(std::all_of(a.begin(), a.end(), [&](std::int32_t v) { return v == t * 1000 + i; }));
        }
    // Freed on other threads than the ones that carved them, concurrently.
    threads.clear();
    for (int t = 0; t < kThreads; ++t) threads.emplace_back([&made, t] { made[(t + 1) % kThreads].clear(); });
    for (auto& th : threads) th.join();
    for (const auto& m : made) EXPECT_TRUE(m.empty());
}

// The choice of huge pages: the variable decides when set; unset, huge pages for the arrays read at random
// (the cell blocks), and for the streamed ones (the readers') unless free memory is reported to a hypervisor in
// pieces of at most 4 MB (order 10), where each huge page is memory the host supplies anew.
TEST(HugePagePolicy, TheVariableDecidesElseFreePageReporting) {
    for (const bool streamed : {false, true}) {
        EXPECT_TRUE(hugePagesWantedFor("on", 9, streamed));
        EXPECT_FALSE(hugePagesWantedFor("off", -1, streamed));
        EXPECT_TRUE(hugePagesWantedFor(nullptr, -1, streamed)) << "no reporting";
        EXPECT_TRUE(hugePagesWantedFor(nullptr, 11, streamed)) << "beyond the largest free block: nothing is reported";
        EXPECT_TRUE(hugePagesWantedFor("", -1, streamed)) << "an empty or unknown value: the default";
    }
    EXPECT_FALSE(hugePagesWantedFor(nullptr, 9, true)) << "huge pages reported as they are freed";
    EXPECT_FALSE(hugePagesWantedFor(nullptr, 0, true));
    EXPECT_FALSE(hugePagesWantedFor(nullptr, 10, true));
    EXPECT_FALSE(hugePagesWantedFor("maybe", 9, true));
    EXPECT_TRUE(hugePagesWantedFor(nullptr, 9, false)) << "the cell blocks: the frames' TLB";
    const long order = freePageReportingOrder();
    EXPECT_TRUE(order == -1 || (order >= 0 && order <= 64)) << order;
}

} // namespace
} // namespace ugvr
