#pragma once
// Joining grids read from separate files (the pieces of a .pvtu, the parts of a .pvd time step) into one grid,
// and merging points with exactly the same coordinates.
#include <string>
#include <vector>

#include "ugvr/grid.h"

namespace ugvr::io {

// What an array looks like in its file: its name, components and VTK XML type ("Float32").
struct ArraySignature {
    std::string name;
    int components = 1;
    std::string type;
    bool operator==(const ArraySignature&) const = default;
};
[[nodiscard]] std::string signatureList(const std::vector<ArraySignature>& arrays);

// Appends the parts into one grid: points one after another, connectivity offset by the points before, arrays
// concatenated (every part must have the same arrays in the same order: the caller checks). The first part's
// source, active scalars and warnings are kept; `pieces` is the sum.
[[nodiscard]] RawGrid joinGrids(std::vector<RawGrid>&& parts);

// Replaces points with exactly equal coordinates (-0 equals 0) by the first of them, renumbering the
// connectivity; point data are those of the first. Returns how many points were removed.
std::size_t mergeEqualPoints(RawGrid& grid);

} // namespace ugvr::io
