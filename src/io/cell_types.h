#pragma once
// What ugvr knows about each VTK cell type id (vtkCellType.h, VTK 9.1): whether the id is defined at all, and
// how many vertices a cell of that type must have. Shared by the readers (which reject malformed cells with
// the file position) and by buildTetMesh (which re-checks grids built in memory).
#include <cstdint>

namespace ugvr::detail {

struct CellTypeInfo {
    bool defined = false;  // an id vtkCellType.h defines
    int fixedVertices = -1;  // >= 0: exactly this many vertices; -1: variable (polygon, polyhedron, Lagrange...)
    int minVertices = 0;     // for variable types: the least meaningful count
};

[[nodiscard]] CellTypeInfo cellTypeInfo(std::int64_t type);

// The cell types buildTetMesh turns into tetrahedra.
[[nodiscard]] constexpr bool isVolumeTypeSupported(std::int64_t type) {
    return type == 10 || type == 11 || type == 12 || type == 13 || type == 14;
}

} // namespace ugvr::detail
