// Boundary face matching, radix-partitioned by vertex range (face_matching.h).
#include "mesh/face_matching.h"

#include "common/on_workers.h"
#include "io/io_common.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <limits>
#include <stdexcept>
#include <thread>

namespace ugvr::detail {
namespace {

// Record sizes in 32-bit words: a tetrahedron's faces through its smallest vertex (a, b, c, d, tet), filed under
// a, and its face without it (b, c, d, tet), filed under b.
constexpr std::size_t kThreeWords = 5, kOneWords = 4;

// The tetrahedron's vertex ids, ascending (a sorting network without branches).
std::array<std::uint32_t, 4> sortedIds(const std::array<std::int32_t, 4>& t) {
    std::array<std::uint32_t, 4> v{static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[1]),
                                   static_cast<std::uint32_t>(t[2]), static_cast<std::uint32_t>(t[3])};
    auto order = [&](int i, int j) {
        const std::uint32_t lo = std::min(v[i], v[j]), hi = std::max(v[i], v[j]);
        v[i] = lo;
        v[j] = hi;
    };
    order(0, 1), order(2, 3), order(0, 2), order(1, 3), order(1, 2);
    return v;
}

// A face in its smallest vertex's bucket: the other two vertices, (b << 32) | c, and its tetrahedron.
struct Face {
    std::uint64_t key;
    std::uint32_t tet;
};

// An insertion sort by key: for the few dozen faces a vertex's bucket holds, or the few of them seen once.
void sortFaces(Face* f, std::size_t n) {
    for (std::size_t i = 1; i < n; ++i) {
        const Face x = f[i];
        std::size_t j = i;
        for (; j > 0 && f[j - 1].key > x.key; --j) f[j] = f[j - 1];
        f[j] = x;
    }
}

// A slot of matchBucket's hash table: a face and how often it was seen (0: empty).
struct Slot {
    std::uint64_t key;
    std::uint32_t tet, seen;
};
// Buckets up to this many faces are sorted whole; larger ones (a high-valence vertex's hundreds) are matched in a
// hash table first, so that only the few faces seen once are sorted.
constexpr std::size_t kSortedBucket = 24;

// Puts the faces of `bucket` seen once first, ascending by key, and returns how many there are.
std::size_t onceSeenFaces(Face* bucket, std::size_t n, std::vector<Slot>& table) {
    std::size_t once = 0;
    if (n <= kSortedBucket) {
        sortFaces(bucket, n);
        for (std::size_t g = 0; g < n;) {
            std::size_t h = g + 1;
            while (h < n && bucket[h].key == bucket[g].key) ++h;
            if (h - g == 1) bucket[once++] = bucket[g];
            g = h;
        }
        return once;
    }
    const std::size_t size = std::bit_ceil(2 * n), mask = size - 1;
    table.assign(size, Slot{0, 0, 0});
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t k = bucket[i].key;
        for (std::size_t s = (k * 0x9E3779B97F4A7C15ull) >> 40 & mask;; s = (s + 1) & mask) {
            Slot& slot = table[s];
            if (slot.seen == 0) {
                slot = {k, bucket[i].tet, 1};
                break;
            }
            if (slot.key == k) {
                ++slot.seen;
                break;
            }
        }
    }
    for (const Slot& slot : table)
        if (slot.seen == 1) bucket[once++] = {slot.key, slot.tet};
    sortFaces(bucket, once);
    return once;
}

class Matcher {
public:
    Matcher(const TetMesh& mesh, const FaceMatchOptions& options);
    std::vector<MatchedFace> run();

private:
    void countRecords();
    void matchWave(std::size_t r0, std::size_t r1);
    void scatter(unsigned w, std::size_t r0, std::size_t r1, std::size_t* cursor3, std::size_t* cursor1);
    void matchRange(std::size_t r, std::vector<std::uint32_t>& bucketEnd, std::vector<Face>& faces, std::vector<Slot>& table);
    [[nodiscard]] std::size_t tetBegin(unsigned w) const { return mesh_.tetCount() * w / workers_; }
    [[nodiscard]] std::size_t rangeWords(std::size_t r) const { return kThreeWords * three_[r] + kOneWords * one_[r]; }

    const TetMesh& mesh_;
    unsigned bits_ = 0, workers_ = 1;
    std::size_t ranges_ = 0, budgetWords_ = 0;
    // Records of each kind per worker and range (worker w's at w * ranges_ + r), and their totals per range.
    std::vector<std::size_t> threeOf_, oneOf_, three_, one_;
    std::vector<std::uint32_t> words_;        // the wave's records, range after range
    std::size_t waveBase_ = 0;                // the wave's first range
    std::vector<std::size_t> begin_;          // per range of the wave, where its records start in words_
    std::vector<std::vector<MatchedFace>> found_;  // per range
};

Matcher::Matcher(const TetMesh& mesh, const FaceMatchOptions& options) : mesh_(mesh) {
    const std::size_t n = mesh.tetCount(), points = mesh.pointCount();
    if (n > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("too many tetrahedra to match faces");
    const int pointBits = points < 2 ? 0 : std::bit_width(points - 1);
    bits_ = static_cast<unsigned>(std::clamp<int>(std::max<int>(static_cast<int>(options.vertexRangeBits), pointBits - 16), 0, 31));
    ranges_ = std::max<std::size_t>(1, (points + (std::size_t{1} << bits_) - 1) >> bits_);
    const unsigned cores = std::clamp(std::thread::hardware_concurrency(), 1u, 16u);
    // All cores once there is enough work to share; an explicit count is taken as given (tests exercise it).
    workers_ = options.threads ? options.threads : static_cast<unsigned>(std::clamp<std::size_t>(n / 16384, 1, cores));
    const std::size_t budget = options.scratchBytes ? options.scratchBytes : std::max<std::size_t>(std::size_t{16} << 20, 12 * n);
    budgetWords_ = std::max<std::size_t>(1, budget / sizeof(std::uint32_t));
}

void Matcher::countRecords() {
    threeOf_.assign(workers_ * ranges_, 0);
    oneOf_.assign(workers_ * ranges_, 0);
    onWorkers(workers_, [&](unsigned w) {
        std::size_t* three = &threeOf_[w * ranges_];
        std::size_t* one = &oneOf_[w * ranges_];
        for (std::size_t t = tetBegin(w); t < tetBegin(w + 1); ++t) {
            const auto v = sortedIds(mesh_.tets[t]);
            ++three[v[0] >> bits_];
            ++one[v[1] >> bits_];
        }
    });
    three_.assign(ranges_, 0);
    one_.assign(ranges_, 0);
    for (unsigned w = 0; w < workers_; ++w)
        for (std::size_t r = 0; r < ranges_; ++r) {
            three_[r] += threeOf_[w * ranges_ + r];
            one_[r] += oneOf_[w * ranges_ + r];
        }
}

std::vector<MatchedFace> Matcher::run() {
    if (mesh_.tets.empty()) return {};
    countRecords();
    // Waves of consecutive ranges, each within the budget (a range alone may exceed it).
    std::vector<std::size_t> waveStart{0};
    std::size_t words = 0, largest = 0;
    for (std::size_t r = 0; r < ranges_; ++r) {
        if (r > waveStart.back() && words + rangeWords(r) > budgetWords_) {
            waveStart.push_back(r);
            words = 0;
        }
        words += rangeWords(r);
        largest = std::max(largest, words);
    }
    waveStart.push_back(ranges_);
    io::resizeLarge(words_, largest);  // huge pages, faulted in on all cores: fresh memory is costly in a VM
    found_.assign(ranges_, {});
    for (std::size_t k = 0; k + 1 < waveStart.size(); ++k) matchWave(waveStart[k], waveStart[k + 1]);
    std::vector<std::uint32_t>().swap(words_);
    std::size_t total = 0;
    for (const auto& f : found_) total += f.size();
    std::vector<MatchedFace> out;
    out.reserve(total);
    for (auto& f : found_) {
        out.insert(out.end(), f.begin(), f.end());
        std::vector<MatchedFace>().swap(f);
    }
    return out;
}

void Matcher::matchWave(std::size_t r0, std::size_t r1) {
    const std::size_t span = r1 - r0;
    // Where each worker writes its records of each range: the range's three-face records, worker after worker,
    // then its one-face records.
    std::vector<std::size_t> cursor3(workers_ * span), cursor1(workers_ * span);
    waveBase_ = r0;
    begin_.assign(span + 1, 0);
    for (std::size_t i = 0; i < span; ++i) {
        const std::size_t r = r0 + i;
        std::size_t at = begin_[i];
        for (unsigned w = 0; w < workers_; ++w) cursor3[w * span + i] = at, at += kThreeWords * threeOf_[w * ranges_ + r];
        for (unsigned w = 0; w < workers_; ++w) cursor1[w * span + i] = at, at += kOneWords * oneOf_[w * ranges_ + r];
        begin_[i + 1] = at;
    }
    onWorkers(workers_, [&](unsigned w) { scatter(w, r0, r1, &cursor3[w * span], &cursor1[w * span]); });
    std::atomic<std::size_t> next{r0};
    onWorkers(static_cast<unsigned>(std::min<std::size_t>(workers_, span)), [&](unsigned) {
        std::vector<std::uint32_t> bucketEnd;
        std::vector<Face> faces;
        std::vector<Slot> table;
        for (std::size_t r; (r = next.fetch_add(1)) < r1;) matchRange(r, bucketEnd, faces, table);
    });
}

void Matcher::scatter(unsigned w, std::size_t r0, std::size_t r1, std::size_t* cursor3, std::size_t* cursor1) {
    std::uint32_t* const words = words_.data();
    const std::size_t span = r1 - r0;
    for (std::size_t t = tetBegin(w); t < tetBegin(w + 1); ++t) {
        const auto v = sortedIds(mesh_.tets[t]);
        const auto tet = static_cast<std::uint32_t>(t);
        if (const std::size_t i = (v[0] >> bits_) - r0; i < span) {
            std::uint32_t* q = words + cursor3[i];
            cursor3[i] += kThreeWords;
            q[0] = v[0], q[1] = v[1], q[2] = v[2], q[3] = v[3], q[4] = tet;
        }
        if (const std::size_t i = (v[1] >> bits_) - r0; i < span) {
            std::uint32_t* q = words + cursor1[i];
            cursor1[i] += kOneWords;
            q[0] = v[1], q[1] = v[2], q[2] = v[3], q[3] = tet;
        }
    }
}

void Matcher::matchRange(std::size_t r, std::vector<std::uint32_t>& bucketEnd, std::vector<Face>& faces,
                         std::vector<Slot>& table) {
    const std::uint32_t lo = static_cast<std::uint32_t>(r << bits_);
    const std::size_t width = std::min<std::size_t>(std::size_t{1} << bits_, mesh_.pointCount() - lo);
    const std::uint32_t* const three = words_.data() + begin_[r - waveBase_];
    const std::uint32_t* const one = three + kThreeWords * three_[r];
    const std::uint32_t* const end = one + kOneWords * one_[r];
    // The range's faces bucketed by their smallest vertex (a counting sort: bucket v ends at bucketEnd[v] once
    // filled), then each bucket sorted.
    bucketEnd.assign(width + 1, 0);
    for (const std::uint32_t* q = three; q < one; q += kThreeWords) bucketEnd[q[0] - lo + 1] += 3;
    for (const std::uint32_t* q = one; q < end; q += kOneWords) bucketEnd[q[0] - lo + 1] += 1;
    for (std::size_t v = 0; v < width; ++v) bucketEnd[v + 1] += bucketEnd[v];
    faces.resize(bucketEnd[width]);
    auto key = [](std::uint32_t b, std::uint32_t c) { return std::uint64_t{b} << 32 | c; };
    for (const std::uint32_t* q = three; q < one; q += kThreeWords) {
        Face* f = &faces[bucketEnd[q[0] - lo]];
        bucketEnd[q[0] - lo] += 3;
        f[0] = {key(q[1], q[2]), q[4]}, f[1] = {key(q[1], q[3]), q[4]}, f[2] = {key(q[2], q[3]), q[4]};
    }
    for (const std::uint32_t* q = one; q < end; q += kOneWords) faces[bucketEnd[q[0] - lo]++] = {key(q[1], q[2]), q[3]};
    std::vector<MatchedFace>& out = found_[r];
    for (std::size_t v = 0, first = 0; v < width; first = bucketEnd[v++]) {
        Face* const bucket = faces.data() + first;
        const std::size_t once = onceSeenFaces(bucket, bucketEnd[v] - first, table);
        for (std::size_t g = 0; g < once; ++g)
            out.push_back({{static_cast<std::int32_t>(lo + v), static_cast<std::int32_t>(bucket[g].key >> 32),
                            static_cast<std::int32_t>(bucket[g].key & 0xffffffffu)},
                           bucket[g].tet});
    }
}

} // namespace

std::vector<MatchedFace> matchBoundaryFaces(const TetMesh& mesh, const FaceMatchOptions& options) {
    return Matcher(mesh, options).run();
}

} // namespace ugvr::detail
