#pragma once
// Internals of src/mesh shared between buildTetMesh and describeGrid.
#include "ugvr/mesh_io.h"

namespace ugvr::detail {

// A tetrahedron is degenerate when |6V| <= kDegenerateRelVolume * L^3, L its longest edge. A regular
// tetrahedron has 6V = 0.707 L^3; the legitimate slivers of real meshes are many orders of magnitude above this.
inline constexpr double kDegenerateRelVolume = 1e-12;

// buildTetMesh with an optional field: without one (nullptr) the scalars are point scalars, all 0, and no field
// is looked up; describeGrid uses that to report what the conversion would skip and drop.
TetMesh buildTetMeshImpl(const RawGrid& grid, const FieldSelection* field);
// meshField without the out-of-memory translation.
MeshField meshFieldImpl(const TetMesh& mesh, const RawGrid& grid, const FieldSelection& field);

} // namespace ugvr::detail
