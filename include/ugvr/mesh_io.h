#pragma once
// Mesh input: readers for VTK XML UnstructuredGrid (.vtu) and legacy VTK (.vtk), and the conversion of a
// RawGrid into the renderer's TetMesh. Every problem is an InputError naming the file, the position and
// what was expected.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "ugvr/grid.h"
#include "ugvr/tet_mesh.h"

namespace ugvr {

// Reads a file by its extension (.vtu or .vtk; the content is sniffed when the extension is unknown).
RawGrid readGrid(const std::string& path);

// The same readers on bytes already in memory; `name` is used in messages. The fuzzers call these.
RawGrid readVtu(std::span<const std::uint8_t> bytes, const std::string& name);
RawGrid readVtkLegacy(std::span<const std::uint8_t> bytes, const std::string& name);

// Splits hexahedra, voxels, wedges and pyramids into tetrahedra conformingly, skips unsupported cells,
// validates indices and values, drops degenerate tetrahedra, re-orients inverted ones and extracts the
// chosen field. Throws InputError for an unknown field (listing those that exist) or invalid data.
TetMesh buildTetMesh(const RawGrid& grid, const FieldSelection& field);

// Text for `ugvr info`: counts by cell type, bounds, arrays with their ranges, what would be dropped.
std::string describeGrid(const RawGrid& grid);

} // namespace ugvr
