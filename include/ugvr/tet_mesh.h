#pragma once
// The tetrahedral mesh the renderer works on: what is left of a RawGrid after cells are split into
// tetrahedra, validated, oriented, and one scalar field is chosen.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ugvr/grid.h"

namespace ugvr {

enum class FieldAssociation { Point, Cell };

// Which array to render. `component` < 0 means: the only component of a scalar array, or the magnitude of a
// multi-component one (docs/scene-format.md: null or "magnitude").
struct FieldSelection {
    std::string name;
    int component = -1;
    // NaN values of the field are kept (to be replaced by replaceNanValues, ugvr/nan_color.h) instead of being
    // an error; they do not count in the mesh's scalar range. Infinities are errors either way.
    bool keepNaN = false;
};

// What happened to the cells on the way in; `ugvr info` and `--stats` report it.
struct MeshReport {
    std::size_t pointsIn = 0;
    std::size_t cellsIn = 0;
    std::map<int, std::size_t> cellsByType;    // VTK type id -> count, as read
    std::map<int, std::size_t> skippedByType;  // unsupported types (2-D, quadratic, polyhedra), skipped
    std::size_t skippedCells = 0;
    std::size_t degenerateDropped = 0;  // tetrahedra of near-zero volume (after splitting), dropped
    std::size_t invertedFixed = 0;      // tetrahedra with negative volume, re-oriented
    std::size_t addedPoints = 0;        // points inserted by cell splitting (cell centres), if any
    std::size_t tetsOut = 0;
    std::vector<std::string> warnings;  // one line each, already formatted
};

struct Bounds {
    std::array<double, 3> lo{0, 0, 0};
    std::array<double, 3> hi{0, 0, 0};
};

struct TetMesh {
    // Points, structure-of-arrays.
    std::vector<double> x, y, z;
    // Every tetrahedron positively oriented: det(v1 - v0, v2 - v0, v3 - v0) > 0.
    std::vector<std::array<std::int32_t, 4>> tets;

    FieldAssociation association = FieldAssociation::Point;
    std::vector<double> scalars;  // one per point (Point) or one per tetrahedron (Cell)
    std::string fieldName;
    double scalarMin = 0, scalarMax = 0;

    Bounds bounds;  // of the points used by tetrahedra
    MeshReport report;

    // Where the field's values came from, for replaceField (ugvr/mesh_io.h): the grid's cell of each tetrahedron
    // (empty while tetrahedron i is cell i, as in a grid of tetrahedra only), and of each added point (a cell
    // centre, the mean of the cell's corners; point pointsIn + k is added point k).
    std::vector<std::uint32_t> tetCells;
    std::vector<std::uint32_t> addedPointCells;
    // The grid's side sets (RawGrid::sideSets; their cells are the grid's, their corners the first points), for
    // the surfaces they name (sideSetSurface, ugvr/surface.h).
    std::vector<SideSet> sideSets;

    [[nodiscard]] std::size_t pointCount() const { return x.size(); }
    [[nodiscard]] std::size_t tetCount() const { return tets.size(); }
};

} // namespace ugvr
