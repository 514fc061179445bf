#include "mesh/cell_split.h"

#include <algorithm>

namespace ugvr::detail {

namespace {

using Vec3 = std::array<double, 3>;

double orient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    const double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
    return ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx);
}

// An integer chain of oriented triangles: the boundary of the region still to be filled.
struct Chain {
    struct Entry {
        std::array<std::uint8_t, 3> key;  // sorted
        int coeff;
    };
    std::vector<Entry> entries;

    void add(std::uint8_t a, std::uint8_t b, std::uint8_t c, int sign) {
        // Sort (a, b, c), flipping the sign once per transposition: an odd permutation reverses orientation.
        if (a > b) std::swap(a, b), sign = -sign;
        if (b > c) std::swap(b, c), sign = -sign;
        if (a > b) std::swap(a, b), sign = -sign;
        for (auto it = entries.begin(); it != entries.end(); ++it) {
            if (it->key == std::array<std::uint8_t, 3>{a, b, c}) {
                it->coeff += sign;
                if (it->coeff == 0) entries.erase(it);
                return;
            }
        }
        entries.push_back({{a, b, c}, sign});
    }
    // Adds (sign +1) or removes (-1) the outward boundary of the positive tetrahedron t.
    void addTetBoundary(const std::array<std::uint8_t, 4>& t, int sign) {
        add(t[0], t[2], t[1], sign);
        add(t[0], t[1], t[3], sign);
        add(t[1], t[2], t[3], sign);
        add(t[0], t[3], t[2], sign);
    }
};

struct Search {
    const SplitRule& rule;
    const Chain& boundary;                // the cell's triangulated boundary
    std::vector<std::uint8_t> facetMask;  // per vertex: bit f set when the vertex lies on face f
    std::vector<std::array<std::uint8_t, 4>> tets;

    Search(const SplitRule& r, const Chain& b) : rule(r), boundary(b), facetMask(r.vertices, 0) {
        int f = 0;
        for (int q = 0; q < r.quadCount; ++q, ++f) {
            for (auto v : r.quads[q]) facetMask[v] |= static_cast<std::uint8_t>(1u << f);
        }
        for (int t = 0; t < r.triangleCount; ++t, ++f) {
            for (auto v : r.triangles[t]) facetMask[v] |= static_cast<std::uint8_t>(1u << f);
        }
    }

    // A front triangle on a face of the cell can only be one of the cell's boundary triangles, as it was given:
    // anything else would need a tetrahedron outside the cell to close it.
    [[nodiscard]] bool viable(const Chain& front) const {
        for (const auto& e : front.entries) {
            if (e.coeff != 1 && e.coeff != -1) return false;
            if ((facetMask[e.key[0]] & facetMask[e.key[1]] & facetMask[e.key[2]]) == 0) continue;
            const bool given = std::any_of(boundary.entries.begin(), boundary.entries.end(),
                                           [&](const Chain::Entry& b) { return b.key == e.key && b.coeff == e.coeff; });
            if (!given) return false;
        }
        return true;
    }

    bool run(const Chain& front, int depth) {
        if (front.entries.empty()) return true;
        if (depth == 0 || !viable(front)) return false;
        // Any triangle of the front belongs to exactly one tetrahedron of any tiling of the rest: branch on its apex.
        const auto& e = front.entries.front();
        std::uint8_t a = e.key[0], b = e.key[1], c = e.key[2];
        if (e.coeff < 0) std::swap(b, c);  // (a, b, c) now faces out of the region
        for (int d = 0; d < rule.vertices; ++d) {
            if (d == a || d == b || d == c) continue;
            const std::array<std::uint8_t, 4> t{a, c, b, static_cast<std::uint8_t>(d)};
            if (orient(rule.reference[t[0]], rule.reference[t[1]], rule.reference[t[2]], rule.reference[t[3]]) <= 1e-9) {
                continue;
            }
            Chain next = front;
            next.addTetBoundary(t, -1);
            tets.push_back(t);
            if (run(next, depth - 1)) return true;
            tets.pop_back();
        }
        return false;
    }
};

// The boundary triangles of the reference cell for a pattern, outward.
std::vector<std::array<std::uint8_t, 3>> boundaryTriangles(const SplitRule& rule, unsigned pattern) {
    std::vector<std::array<std::uint8_t, 3>> tris;
    for (int t = 0; t < rule.triangleCount; ++t) tris.push_back(rule.triangles[t]);
    for (int q = 0; q < rule.quadCount; ++q) {
        const auto& f = rule.quads[q];
        if (pattern & (1u << q)) {
            tris.push_back({f[1], f[2], f[3]});
            tris.push_back({f[1], f[3], f[0]});
        } else {
            tris.push_back({f[0], f[1], f[2]});
            tris.push_back({f[0], f[2], f[3]});
        }
    }
    return tris;
}

void buildCases(SplitRule& rule) {
    const unsigned patterns = 1u << rule.quadCount;
    rule.cases.assign(patterns, SplitCase{});
    for (unsigned pattern = 0; pattern < patterns; ++pattern) {
        const auto tris = boundaryTriangles(rule, pattern);
        Chain boundary;
        for (const auto& t : tris) boundary.add(t[0], t[1], t[2], +1);
        SplitCase& sc = rule.cases[pattern];
        Search search(rule, boundary);
        bool found = false;
        for (int depth = 1; depth <= 6 && !found; ++depth) {
            search.tets.clear();
            found = search.run(boundary, depth);
        }
        if (found) {
            sc.tetCount = static_cast<std::uint8_t>(search.tets.size());
            std::copy(search.tets.begin(), search.tets.end(), sc.tets.begin());
        } else {
            // Steiner point: the centre, joined to every boundary triangle.
            sc.needsCentre = true;
            sc.tetCount = static_cast<std::uint8_t>(tris.size());
            const auto centre = static_cast<std::uint8_t>(rule.vertices);
            for (std::size_t i = 0; i < tris.size(); ++i) sc.tets[i] = {tris[i][0], tris[i][2], tris[i][1], centre};
        }
        rule.maxTets = std::max<int>(rule.maxTets, sc.tetCount);
    }
}

SplitRule makePyramid() {
    SplitRule r;
    r.vertices = 5;
    r.reference = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}}};
    r.quadCount = 1;
    r.quads[0] = {0, 3, 2, 1};  // base, outward: the apex is on the +z side
    r.triangleCount = 4;
    r.triangles = {{{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}}};
    buildCases(r);
    return r;
}

// VTK's wedge (as vtkCellTypeSource makes it): the normal of (0, 1, 2) by the right-hand rule points away from
// (3, 4, 5), i.e. det(v1 - v0, v2 - v0, v3 - v0) < 0 for a well-formed wedge.
SplitRule makeWedge() {
    SplitRule r;
    r.vertices = 6;
    r.reference = {{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}, {0, 1, 1}, {1, 0, 1}}};
    r.quadCount = 3;
    r.quads[0] = {0, 3, 4, 1};
    r.quads[1] = {0, 2, 5, 3};
    r.quads[2] = {1, 4, 5, 2};
    r.triangleCount = 2;
    r.triangles[0] = {0, 1, 2};
    r.triangles[1] = {3, 5, 4};
    buildCases(r);
    return r;
}

SplitRule makeHexahedron() {
    SplitRule r;
    r.vertices = 8;
    r.reference = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
    r.quadCount = 6;
    r.quads = {{{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
    r.triangleCount = 0;
    buildCases(r);
    return r;
}

} // namespace

const SplitRule& splitRule(SplitKind kind) {
    static const SplitRule pyramid = makePyramid();
    static const SplitRule wedge = makeWedge();
    static const SplitRule hexahedron = makeHexahedron();
    switch (kind) {
    case SplitKind::Pyramid: return pyramid;
    case SplitKind::Wedge: return wedge;
    case SplitKind::Hexahedron: break;
    }
    return hexahedron;
}

} // namespace ugvr::detail
