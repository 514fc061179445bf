#pragma once
// Conforming splitting of pyramids, wedges and hexahedra (voxels are re-ordered to hexahedra) into tetrahedra.
//
// The rule (Dompierre et al. 1999): every quadrilateral face is cut along the diagonal through its vertex with
// the smallest *global* id, so two cells sharing a quadrilateral cut it the same way whatever their own vertex
// order. For each pattern of face diagonals a cell kind can show (2^quads patterns), the tetrahedra are found
// once, at first use, by an exact search on the VTK reference cell: the smallest set of positively oriented
// tetrahedra on the cell's own vertices whose boundary is exactly the cell's triangulated boundary (then they
// tile the cell: every point inside has winding number 1 and is covered by exactly one of them). Patterns with
// no such set (a hexahedron whose three diagonals at one corner avoid it and meet the opposite ones in a
// "twisted" way; the twisted prism, which the min-vertex rule never produces) get the cell centre as a Steiner
// point and one tetrahedron per boundary triangle.
#include <array>
#include <cstdint>
#include <vector>

namespace ugvr::detail {

enum class SplitKind : std::uint8_t { Pyramid = 0, Wedge = 1, Hexahedron = 2 };

struct SplitCase {
    std::uint8_t tetCount = 0;
    bool needsCentre = false;  // local vertex id `vertices` (8 for a hexahedron) is the centre
    std::array<std::array<std::uint8_t, 4>, 12> tets{};
};

struct SplitRule {
    int vertices = 0;
    int quadCount = 0;
    std::array<std::array<std::uint8_t, 4>, 6> quads{};  // quadrilateral faces as vertex loops
    int triangleCount = 0;
    std::array<std::array<std::uint8_t, 3>, 4> triangles{};  // triangular faces (outward)
    std::array<std::array<double, 3>, 8> reference{};        // VTK reference coordinates
    std::vector<SplitCase> cases;                            // indexed by splitPattern()
    int maxTets = 0;                                         // the most tetrahedra any case makes
};

// The rule of a kind, built on first use (thread-safe).
[[nodiscard]] const SplitRule& splitRule(SplitKind kind);

// Bit q set: quadrilateral q is cut along its diagonal (v1, v3), else along (v0, v2); the diagonal is the one
// through the smallest global id of the face.
[[nodiscard]] inline unsigned splitPattern(const SplitRule& rule, const std::int64_t* ids) {
    unsigned bits = 0;
    for (int q = 0; q < rule.quadCount; ++q) {
        const auto& f = rule.quads[q];
        const std::int64_t a = ids[f[0]], b = ids[f[1]], c = ids[f[2]], d = ids[f[3]];
        const std::int64_t even = a < c ? a : c, odd = b < d ? b : d;
        if (odd < even) bits |= 1u << q;
    }
    return bits;
}

// VTK voxel vertex i is hexahedron vertex kVoxelToHex[i] (and vice versa: the permutation is its own inverse).
inline constexpr std::array<int, 8> kVoxelToHex{0, 1, 3, 2, 4, 5, 7, 6};

} // namespace ugvr::detail
