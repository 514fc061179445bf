#pragma once
// Internals of src/mesh shared between buildTetMesh and describeGrid, and between the surfaces taken from a mesh.
#include <cstdint>
#include <vector>

#include "ugvr/mesh_io.h"
#include "ugvr/surface.h"

namespace ugvr::detail {

// A tetrahedron is degenerate when |6V| <= kDegenerateRelVolume * L^3, L its longest edge. A regular
// tetrahedron has 6V = 0.707 L^3; the legitimate slivers of real meshes are many orders of magnitude above this.
inline constexpr double kDegenerateRelVolume = 1e-12;

// buildTetMesh with an optional field: without one (nullptr) the scalars are point scalars, all 0, and no field
// is looked up; describeGrid uses that to report what the conversion would skip and drop.
TetMesh buildTetMeshImpl(const RawGrid& grid, const FieldSelection* field);
// meshField without the out-of-memory translation.
MeshField meshFieldImpl(const TetMesh& mesh, const RawGrid& grid, const RawGrid& arrays, const FieldSelection& field);

// The points out's triangles use, from the point arrays x, y, z (and `scalars`, if given), kept in their order (so
// that ascending ids stay ascending, as the surface raster's tie rule wants them: a face of the mesh then gives the
// depths of the tetrahedron under it), and the triangles renumbered to match; `scratch` holds one entry a source point.
// `kept`, if given, receives each kept point's source index.
void keepUsedPoints(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z,
                    const std::vector<double>* scalars, std::vector<std::uint32_t>& scratch, SurfaceMesh& out,
                    std::vector<std::uint32_t>* kept = nullptr);

} // namespace ugvr::detail
