#pragma once
// The k-d tree's median split of tetrahedron centroids: a radix select on the centroids' float keys, in place,
// on one or several threads, with the same result on any number of them.
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace ugvr {

// A tetrahedron and its centroid, moved together so that the splits read memory in sequence.
struct Centroid {
    float c[3];
    std::int32_t tet;
};

struct MedianSplit {
    int axis;     // the longest axis of the centroids' bounding box (the first of equal ones)
    float split;  // the median's coordinate on it
};

// Reorders items[0, n) (n >= 2) so that the n / 2 items first in (c[axis], tet) order (the coordinate compared
// as a float, ties by the tetrahedron's index) come first: what std::nth_element at n / 2 with that order
// leaves on each side, though in another order within each. That order is a function of the input alone, the
// same on any number of workers. The centroids are not NaN.
MedianSplit medianSplit(Centroid* items, std::size_t n, unsigned workers);

// The 64-bit key of that order: the float's bits mapped to an unsigned order (-0 as +0), then the index.
inline std::uint64_t splitKey(const Centroid& item, int axis) {
    std::uint32_t bits;
    static_assert(sizeof bits == sizeof item.c[0]);
    std::memcpy(&bits, &item.c[axis], sizeof bits);
    if (bits == 0x80000000u) bits = 0;
    bits = (bits & 0x80000000u) ? ~bits : (bits | 0x80000000u);
    return (std::uint64_t{bits} << 32) | static_cast<std::uint32_t>(item.tet);
}

} // namespace ugvr
