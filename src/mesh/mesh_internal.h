#pragma once
// Internals of src/mesh shared between buildTetMesh and describeGrid, and between the surfaces taken from a mesh.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <vector>

#include "ugvr/mesh_io.h"
#include "ugvr/surface.h"

namespace ugvr::detail {

// A tetrahedron is degenerate when |6V| <= kDegenerateRelVolume * L^3, L its longest edge. A regular
// tetrahedron has 6V = 0.707 L^3; the legitimate slivers of real meshes are many orders of magnitude above this.
inline constexpr double kDegenerateRelVolume = 1e-12;

// How buildTetMesh shares its work: the same mesh (and the same error) whatever these are.
struct BuildOptions {
    unsigned threads = 0;           // 0: all cores
    std::size_t cellsPerRange = 0;  // cells a thread takes at a time; 0: 32768
};

// The threads a build uses for `threads` (BuildOptions::threads).
inline unsigned buildThreads(unsigned threads) { return threads ? threads : std::max(1u, std::thread::hardware_concurrency()); }

// buildTetMesh with an optional field: without one (nullptr) the scalars are point scalars, all 0, and no field
// is looked up; describeGrid uses that to report what the conversion would skip and drop.
TetMesh buildTetMeshImpl(const RawGrid& grid, const FieldSelection* field, const BuildOptions& options = {});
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
