#pragma once
// The cells of a grid split into tetrahedra (mesh/cell_split.h) on all threads, into the places a one-thread
// build in file order would give them.
//
// The cells are taken in ranges, in two passes: the first checks each range's cells (type, vertex count,
// indices) and counts its tetrahedra with four distinct vertices (its slots) and its added cell centres; prefix
// sums place each range's output; the second splits the cells into place (volume test, orientation, the cell's
// value). A tetrahedron the volume test drops leaves a hole, closed afterwards in order. Of the errors, the one
// of the lowest cell is thrown, as one pass in file order would: the second pass stops before the first pass's
// first bad cell, so that its own errors (a refused cell value, too many points), all from earlier cells, win.
#include <string>

#include "mesh/mesh_internal.h"
#include "mesh/selected_field.h"

namespace ugvr::detail {

// Fills mesh's tets, tetCells, addedPointCells, the cell field's scalars (or a point field's values at the added
// centres) and the report's cell counts; mesh's x, y, z (and point scalars) hold the grid's points already.
void splitCells(const RawGrid& grid, TetMesh& mesh, const SelectedField& field, const std::string& file, const BuildOptions& options);

} // namespace ugvr::detail
