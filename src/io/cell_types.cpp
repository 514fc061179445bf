#include "io/cell_types.h"

#include <string>

#include "ugvr/grid.h"

namespace ugvr {

namespace {

struct TypeRow {
    int id;
    const char* name;
    int fixedVertices;  // -1: variable
    int minVertices;
};

// vtkCellType.h of VTK 9.1 (checked against python3-vtk9's vtkCellTypes::GetClassNameFromTypeId).
constexpr TypeRow kTypes[] = {
    {0, "empty", 0, 0},
    {1, "vertex", 1, 1},
    {2, "poly vertex", -1, 1},
    {3, "line", 2, 2},
    {4, "poly line", -1, 2},
    {5, "triangle", 3, 3},
    {6, "triangle strip", -1, 3},
    {7, "polygon", -1, 3},
    {8, "pixel", 4, 4},
    {9, "quad", 4, 4},
    {10, "tetra", 4, 4},
    {11, "voxel", 8, 8},
    {12, "hexahedron", 8, 8},
    {13, "wedge", 6, 6},
    {14, "pyramid", 5, 5},
    {15, "pentagonal prism", 10, 10},
    {16, "hexagonal prism", 12, 12},
    {21, "quadratic edge", 3, 3},
    {22, "quadratic triangle", 6, 6},
    {23, "quadratic quad", 8, 8},
    {24, "quadratic tetra", 10, 10},
    {25, "quadratic hexahedron", 20, 20},
    {26, "quadratic wedge", 15, 15},
    {27, "quadratic pyramid", 13, 13},
    {28, "biquadratic quad", 9, 9},
    {29, "triquadratic hexahedron", 27, 27},
    {30, "quadratic linear quad", 6, 6},
    {31, "quadratic linear wedge", 12, 12},
    {32, "biquadratic quadratic wedge", 18, 18},
    {33, "biquadratic quadratic hexahedron", 24, 24},
    {34, "biquadratic triangle", 7, 7},
    {35, "cubic line", 4, 4},
    {36, "quadratic polygon", -1, 6},
    {37, "triquadratic pyramid", 19, 19},
    {41, "convex point set", -1, 1},
    {42, "polyhedron", -1, 4},
    {51, "parametric curve", -1, 1},
    {52, "parametric surface", -1, 1},
    {53, "parametric tri surface", -1, 1},
    {54, "parametric quad surface", -1, 1},
    {55, "parametric tetra region", -1, 1},
    {56, "parametric hex region", -1, 1},
    {60, "higher-order edge", -1, 2},
    {61, "higher-order triangle", -1, 3},
    {62, "higher-order quad", -1, 4},
    {63, "higher-order polygon", -1, 3},
    {64, "higher-order tetrahedron", -1, 4},
    {65, "higher-order wedge", -1, 6},
    {66, "higher-order pyramid", -1, 5},
    {67, "higher-order hexahedron", -1, 8},
    {68, "Lagrange curve", -1, 2},
    {69, "Lagrange triangle", -1, 3},
    {70, "Lagrange quadrilateral", -1, 4},
    {71, "Lagrange tetrahedron", -1, 4},
    {72, "Lagrange hexahedron", -1, 8},
    {73, "Lagrange wedge", -1, 6},
    {74, "Lagrange pyramid", -1, 5},
    {75, "Bezier curve", -1, 2},
    {76, "Bezier triangle", -1, 3},
    {77, "Bezier quadrilateral", -1, 4},
    {78, "Bezier tetrahedron", -1, 4},
    {79, "Bezier hexahedron", -1, 8},
    {80, "Bezier wedge", -1, 6},
    {81, "Bezier pyramid", -1, 5},
};

const TypeRow* findType(std::int64_t id) {
    for (const auto& row : kTypes) {
        if (row.id == id) return &row;
    }
    return nullptr;
}

} // namespace

std::string cellTypeName(int type) {
    if (const TypeRow* row = findType(type)) return row->name;
    return "type " + std::to_string(type);
}

namespace detail {

CellTypeInfo cellTypeInfo(std::int64_t type) {
    struct Table {
        CellTypeInfo info[256];
        Table() {
            for (const auto& row : kTypes) info[row.id] = {true, row.fixedVertices, row.minVertices};
        }
    };
    static const Table table;
    if (type < 0 || type > 255) return {};
    return table.info[type];
}

} // namespace detail
} // namespace ugvr
