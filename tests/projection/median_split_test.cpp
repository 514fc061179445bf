// medianSplit (the k-d tree's split) must leave on each side what std::nth_element at the middle leaves with the
// (coordinate, tetrahedron) order, whatever the keys (all equal, duplicates, sorted, reversed, signed zeros),
// and the same order on any number of workers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "partition/median_split.h"

namespace ugvr {
namespace {

// n centroids with x = key(i), the tetrahedron indices shuffled, y and z inside x's range (so that x is longest).
std::vector<Centroid> itemsOf(std::size_t n, const std::function<float(std::size_t)>& key) {
    std::vector<Centroid> items(n);
    std::vector<std::int32_t> tets(n);
    for (std::size_t i = 0; i < n; ++i) tets[i] = static_cast<std::int32_t>(i);
    std::mt19937 random(7);
    std::shuffle(tets.begin(), tets.end(), random);
    for (std::size_t i = 0; i < n; ++i) items[i] = {{key(i), 0.0f, 0.0f}, tets[i]};
    return items;
}

bool before(const Centroid& a, const Centroid& b) {
    return a.c[0] < b.c[0] || (a.c[0] == b.c[0] && a.tet < b.tet);
}

std::vector<std::int32_t> sortedTets(std::vector<Centroid>::const_iterator begin, std::vector<Centroid>::const_iterator end) {
    std::vector<std::int32_t> tets;
    for (auto i = begin; i != end; ++i) tets.push_back(i->tet);
    std::sort(tets.begin(), tets.end());
    return tets;
}

void expectNthElementsSides(const std::vector<Centroid>& input) {
    const std::size_t n = input.size(), k = n / 2;
    std::vector<Centroid> reference = input;
    std::nth_element(reference.begin(), reference.begin() + static_cast<std::ptrdiff_t>(k), reference.end(), before);
    std::vector<Centroid> first;
    for (unsigned workers : {1u, 2u, 3u, 7u}) {
        SCOPED_TRACE("workers " + std::to_string(workers));
        std::vector<Centroid> items = input;
        const MedianSplit s = medianSplit(items.data(), n, workers);
        EXPECT_EQ(s.axis, 0);
        EXPECT_EQ(s.split, reference[k].c[0]);
        const auto mid = items.begin() + static_cast<std::ptrdiff_t>(k);
        const Centroid& lastLeft = *std::max_element(items.begin(), mid, before);
        const Centroid& firstRight = *std::min_element(mid, items.end(), before);
        EXPECT_TRUE(before(lastLeft, firstRight));
        EXPECT_EQ(firstRight.tet, reference[k].tet);  // the median itself, first on the right
        EXPECT_EQ(sortedTets(items.begin(), mid), sortedTets(reference.begin(), reference.begin() + static_cast<std::ptrdiff_t>(k)));
        EXPECT_EQ(sortedTets(mid, items.end()), sortedTets(reference.begin() + static_cast<std::ptrdiff_t>(k), reference.end()));
        if (first.empty()) {
            first = items;
            continue;
        }
        for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(items[i].tet, first[i].tet) << "at " << i;
    }
}

// Small (one selection among all), medium (histogram rounds, one chunk) and large (several chunks, on several
// workers) counts.
const std::size_t kCounts[] = {2, 3, 64, 65, 1000, 5000, 200003};

TEST(MedianSplit, AllKeysEqual) {
    for (std::size_t n : kCounts) {
        SCOPED_TRACE("n " + std::to_string(n));
        expectNthElementsSides(itemsOf(n, [](std::size_t) { return 0.5f; }));
    }
}

TEST(MedianSplit, FewDistinctKeys) {
    for (std::size_t n : kCounts) {
        SCOPED_TRACE("n " + std::to_string(n));
        expectNthElementsSides(itemsOf(n, [](std::size_t i) { return static_cast<float>(i * 7919 % 5) - 2.0f; }));
    }
}

TEST(MedianSplit, SortedAndReversedKeys) {
    for (std::size_t n : kCounts) {
        SCOPED_TRACE("n " + std::to_string(n));
        expectNthElementsSides(itemsOf(n, [](std::size_t i) { return static_cast<float>(i) * 0.25f; }));
        expectNthElementsSides(itemsOf(n, [n](std::size_t i) { return static_cast<float>(n - i) * -1e-3f; }));
    }
}

TEST(MedianSplit, SignedZerosAreOneKey) {
    for (std::size_t n : kCounts) {
        SCOPED_TRACE("n " + std::to_string(n));
        expectNthElementsSides(itemsOf(n, [](std::size_t i) { return i % 3 == 0 ? -0.0f : i % 3 == 1 ? 0.0f : -1.0f; }));
    }
}

TEST(MedianSplit, ClusteredKeysAcrossExponents) {
    // Most keys in a narrow cluster, the rest spread over many powers of two and both signs: the digits the
    // selection reads first separate little.
    std::mt19937 random(3);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (std::size_t n : kCounts) {
        SCOPED_TRACE("n " + std::to_string(n));
        expectNthElementsSides(itemsOf(n, [&](std::size_t i) {
            const float u = unit(random);
            if (i % 10 != 0) return 1.0f + u * 1e-6f;
            return (i % 20 == 0 ? -1.0f : 1.0f) * std::ldexp(u, static_cast<int>(i % 40) - 20);
        }));
    }
}

TEST(MedianSplit, ChoosesTheLongestAxis) {
    std::vector<Centroid> items = itemsOf(1000, [](std::size_t i) { return static_cast<float>(i % 10); });
    for (std::size_t i = 0; i < items.size(); ++i) items[i].c[2] = static_cast<float>(i) * 0.5f;
    const MedianSplit s = medianSplit(items.data(), items.size(), 1);
    EXPECT_EQ(s.axis, 2);
    EXPECT_EQ(s.split, 250.0f);
    for (std::size_t i = 0; i < items.size(); ++i) EXPECT_EQ(items[i].c[2] < 250.0f, i < 500) << "at " << i;
}

} // namespace
} // namespace ugvr
