#pragma once
// The faces of a tetrahedral mesh that exactly one tetrahedron holds (its boundary), matched on all cores.
//
// Each tetrahedron (vertex ids sorted, a < b < c < d) gives two records: its three faces through a, filed under
// a, and its face bcd, filed under b. The records are radix-partitioned by the range of vertex ids they are filed
// under (2^vertexRangeBits vertices a range): a counting pass, then each worker streams its share of the
// tetrahedra and writes them into place, so the mesh is read in order and the writes go to a few thousand
// sequential streams. Each range is then matched on its own, in cache: its faces bucketed by their smallest
// vertex and sorted there by the other two (hashed first where a vertex holds many); a face seen once is a
// boundary face. Ranges too many to hold at once
// are matched in waves (the tetrahedra streamed once a wave), so the scratch stays within scratchBytes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "ugvr/tet_mesh.h"

namespace ugvr::detail {

struct FaceMatchOptions {
    unsigned threads = 0;           // 0: all cores (at most 16)
    std::size_t scratchBytes = 0;   // the records held at once; 0: 12 bytes a tetrahedron, at least 16 MiB
    unsigned vertexRangeBits = 10;  // at least; raised so that there are at most 2^16 ranges
};

struct MatchedFace {
    std::array<std::int32_t, 3> v;  // ascending
    std::uint32_t tet;              // the one tetrahedron holding it
};

// The faces exactly one tetrahedron holds, in ascending order of their vertex triples: the same list whatever
// the options. A face two tetrahedra hold is interior; one three or more hold (non-manifold) is neither, and is
// not listed. Throws std::length_error for meshes of 2^32 tetrahedra or more.
std::vector<MatchedFace> matchBoundaryFaces(const TetMesh& mesh, const FaceMatchOptions& options = {});

} // namespace ugvr::detail
