// The mesh's boundary faces (faces of exactly one tetrahedron) as a SurfaceMesh, and the walls among them.
//
// Faces are grouped by their smallest vertex id (the tetrahedra in a counting sort by their two smallest vertices,
// linear) and, within a group, sorted by the other two (a few dozen faces: an insertion sort of 64-bit keys): a
// face seen twice is interior. On a mesh of tens of millions of faces this needs no hash table, no global sort
// and 8 bytes of scratch a tetrahedron.
#include <algorithm>
#include <cmath>
#include <thread>

#include "mesh/mesh_internal.h"
#include "ugvr/surface.h"

namespace ugvr {

void detail::keepUsedPoints(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z,
                            const std::vector<double>* scalars, std::vector<std::uint32_t>& scratch, SurfaceMesh& out) {
    constexpr std::uint32_t kUnused = ~0u;
    std::fill(scratch.begin(), scratch.end(), kUnused);
    for (const auto& t : out.triangles)
        for (const std::int32_t v : t) scratch[static_cast<std::size_t>(v)] = 0;
    std::uint32_t next = 0;
    for (std::size_t p = 0; p < scratch.size(); ++p) {
        if (scratch[p] == kUnused) continue;
        scratch[p] = next++;
        out.x.push_back(x[p]);
        out.y.push_back(y[p]);
        out.z.push_back(z[p]);
        if (scalars) out.pointScalars.push_back((*scalars)[p]);
    }
    for (auto& t : out.triangles)
        for (std::int32_t& v : t) v = static_cast<std::int32_t>(scratch[static_cast<std::size_t>(v)]);
}

namespace {

// The tetrahedron's vertex ids, ascending (a sorting network): its faces are then the sorted triples that leave one
// out, and each face's smallest id is the first of them.
std::array<std::int32_t, 4> sortedIds(const std::array<std::int32_t, 4>& t) {
    std::array<std::int32_t, 4> v = t;
    auto order = [&](int i, int j) {
        if (v[j] < v[i]) std::swap(v[i], v[j]);
    };
    order(0, 1), order(2, 3), order(0, 2), order(1, 3), order(1, 2);
    return v;
}
// Face f of the sorted tetrahedron leaves out vertex f: {1,2,3}, {0,2,3}, {0,1,3}, {0,1,2}.
constexpr int kFace[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};

std::uint64_t otherTwo(const std::array<std::int32_t, 4>& v, int f) {
    return static_cast<std::uint64_t>(static_cast<std::uint32_t>(v[kFace[f][1]])) << 32 |
           static_cast<std::uint32_t>(v[kFace[f][2]]);
}

// Whether all three vertices lie in one of the six planes of the bounding box (docs/scene-format.md: within
// 1e-6 of the box's largest extent).
bool inBoxPlane(const Bounds& b, const std::vector<double>* const coord[3], const std::array<std::int32_t, 3>& v) {
    const double extent = std::max({b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]});
    const double tol = 1e-6 * extent;
    for (int axis = 0; axis < 3; ++axis)
        for (const double plane : {b.lo[axis], b.hi[axis]}) {
            bool all = true;
            for (const std::int32_t id : v) all = all && std::abs((*coord[axis])[id] - plane) <= tol;
            if (all) return true;
        }
    return false;
}

// Sorts a bucket's faces by their other two ids (insertion sort: a bucket holds a vertex's faces, a few dozen).
void sortBucket(std::uint64_t* key, std::uint32_t* tetFace, std::size_t n) {
    if (n > 64) {
        std::vector<std::size_t> idx(n);
        for (std::size_t i = 0; i < n; ++i) idx[i] = i;
        std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
        std::vector<std::uint64_t> k(n);
        std::vector<std::uint32_t> t(n);
        for (std::size_t i = 0; i < n; ++i) k[i] = key[idx[i]], t[i] = tetFace[idx[i]];
        std::copy(k.begin(), k.end(), key);
        std::copy(t.begin(), t.end(), tetFace);
        return;
    }
    for (std::size_t i = 1; i < n; ++i) {
        const std::uint64_t k = key[i];
        const std::uint32_t t = tetFace[i];
        std::size_t j = i;
        for (; j > 0 && key[j - 1] > k; --j) key[j] = key[j - 1], tetFace[j] = tetFace[j - 1];
        key[j] = k;
        tetFace[j] = t;
    }
}

// One thread's share of the buckets, [first, last), and the boundary faces found there.
struct BucketRange {
    std::size_t first = 0, last = 0;
    std::vector<std::array<std::int32_t, 3>> triangles;
    std::vector<double> triangleScalars;
};

// Lists each bucket's faces, sorts them and keeps those seen once (and, for walls, not in a plane of the box).
void scanBuckets(const TetMesh& mesh, BoundaryFaces which, const std::vector<std::uint32_t>& start,
                 const std::vector<std::uint32_t>& entries, BucketRange& range) {
    const bool cellData = mesh.association == FieldAssociation::Cell;
    const std::vector<double>* const coord[3] = {&mesh.x, &mesh.y, &mesh.z};
    std::vector<std::uint64_t> key;
    std::vector<std::uint32_t> tetFace;
    for (std::size_t p = range.first; p < range.last; ++p) {
        key.clear();
        tetFace.clear();
        for (std::uint32_t k = start[p]; k < start[p + 1]; ++k) {
            const std::size_t t = entries[k] / 2;
            const auto v = sortedIds(mesh.tets[t]);
            const bool secondSmallest = entries[k] & 1;  // its one face without the smallest vertex
            for (int f = secondSmallest ? 0 : 1; f < (secondSmallest ? 1 : 4); ++f) {
                key.push_back(otherTwo(v, f));
                tetFace.push_back(static_cast<std::uint32_t>(4 * t + f));
            }
        }
        sortBucket(key.data(), tetFace.data(), key.size());
        for (std::size_t g = 0; g < key.size();) {
            std::size_t h = g + 1;
            while (h < key.size() && key[h] == key[g]) ++h;
            if (h - g == 1) {  // a face of one tetrahedron
                const std::array<std::int32_t, 3> v{static_cast<std::int32_t>(p), static_cast<std::int32_t>(key[g] >> 32),
                                                    static_cast<std::int32_t>(key[g] & 0xffffffffu)};
                if (which == BoundaryFaces::All || !inBoxPlane(mesh.bounds, coord, v)) {
                    range.triangles.push_back(v);
                    if (cellData) range.triangleScalars.push_back(mesh.scalars[tetFace[g] / 4]);
                }
            }
            g = h;
        }
    }
}

} // namespace

SurfaceMesh extractBoundary(const TetMesh& mesh, BoundaryFaces which) {
    const std::size_t points = mesh.pointCount(), tets = mesh.tetCount();
    // Each tetrahedron in two buckets (a counting sort): its smallest vertex's, for the three faces that hold it
    // (entry 2t), and its second smallest's, for the face without the smallest (2t + 1). 8 bytes a tetrahedron:
    // the faces themselves are listed a bucket at a time.
    std::vector<std::uint32_t> start(points + 1, 0);
    for (std::size_t t = 0; t < tets; ++t) {
        const auto v = sortedIds(mesh.tets[t]);
        ++start[v[0] + 1];
        ++start[v[1] + 1];
    }
    for (std::size_t p = 0; p < points; ++p) start[p + 1] += start[p];
    std::vector<std::uint32_t> entries(start[points]);
    {
        std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
        for (std::size_t t = 0; t < tets; ++t) {
            const auto v = sortedIds(mesh.tets[t]);
            entries[fill[v[0]]++] = static_cast<std::uint32_t>(2 * t);
            entries[fill[v[1]]++] = static_cast<std::uint32_t>(2 * t + 1);
        }
    }

    SurfaceMesh out;
    out.origin = which == BoundaryFaces::Walls ? "walls" : "boundary";
    out.fieldName = mesh.fieldName;
    // The buckets on all cores, in ranges of about equal entry counts; the ranges' faces joined in order.
    const unsigned threads = static_cast<unsigned>(std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, 16));
    std::vector<BucketRange> ranges(threads);
    std::vector<std::thread> pool;
    std::size_t p0 = 0;
    for (unsigned r = 0; r < threads; ++r) {
        const std::uint64_t target = static_cast<std::uint64_t>(start[points]) * (r + 1) / threads;
        std::size_t p1 = r + 1 == threads ? points : p0;
        while (p1 < points && start[p1] < target) ++p1;
        ranges[r].first = p0;
        ranges[r].last = p1;
        p0 = p1;
    }
    for (unsigned r = 1; r < threads; ++r)
        pool.emplace_back([&, r] { scanBuckets(mesh, which, start, entries, ranges[r]); });
    scanBuckets(mesh, which, start, entries, ranges[0]);
    for (auto& t : pool) t.join();
    for (const BucketRange& r : ranges) {
        out.triangles.insert(out.triangles.end(), r.triangles.begin(), r.triangles.end());
        out.triangleScalars.insert(out.triangleScalars.end(), r.triangleScalars.begin(), r.triangleScalars.end());
    }
    start.resize(points);  // scratch for the renumbering: one entry a point
    const bool pointData = mesh.association == FieldAssociation::Point;
    detail::keepUsedPoints(mesh.x, mesh.y, mesh.z, pointData ? &mesh.scalars : nullptr, start, out);
    return out;
}

SurfaceMesh wallsOf(const SurfaceMesh& boundary, const Bounds& meshBounds) {
    const std::vector<double>* const coord[3] = {&boundary.x, &boundary.y, &boundary.z};
    SurfaceMesh out;
    out.origin = "walls";
    out.fieldName = boundary.fieldName;
    const bool cellData = !boundary.triangleScalars.empty();
    for (std::size_t t = 0; t < boundary.triangleCount(); ++t) {
        if (inBoxPlane(meshBounds, coord, boundary.triangles[t])) continue;
        out.triangles.push_back(boundary.triangles[t]);
        if (cellData) out.triangleScalars.push_back(boundary.triangleScalars[t]);
    }
    // The points the walls use, in the boundary's order (the mesh's), as extractBoundary numbers them.
    std::vector<std::uint32_t> scratch(boundary.pointCount());
    const bool pointData = !boundary.pointScalars.empty();
    detail::keepUsedPoints(boundary.x, boundary.y, boundary.z, pointData ? &boundary.pointScalars : nullptr, scratch, out);
    return out;
}

BoundaryCounts countBoundaryFaces(const TetMesh& mesh) {
    const SurfaceMesh boundary = extractBoundary(mesh, BoundaryFaces::All);
    const std::vector<double>* const coord[3] = {&boundary.x, &boundary.y, &boundary.z};
    BoundaryCounts counts{boundary.triangleCount(), 0};
    for (const auto& t : boundary.triangles) counts.walls += !inBoxPlane(mesh.bounds, coord, t);
    return counts;
}

} // namespace ugvr
