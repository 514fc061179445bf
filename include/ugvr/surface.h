#pragma once
// Opaque surfaces drawn with the volume (docs/scene-format.md, "surfaces"): the mesh's walls, boundary or side
// sets, or a surface file (.vtp, .stl, .obj). A SurfaceMesh is triangles only; polygons and strips are fanned on reading.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "ugvr/tet_mesh.h"

namespace ugvr {

struct SurfaceMesh {
    // Points, structure-of-arrays (for walls and boundary: the tetrahedral mesh's points that the faces use).
    std::vector<double> x, y, z;
    std::vector<std::array<std::int32_t, 3>> triangles;
    // The field on the surface, for colouring by the transfer function: empty, or one per point
    // (pointScalars) or one per triangle (triangleScalars: cell data of the volume, the wall's cell's value).
    std::vector<double> pointScalars;
    std::vector<double> triangleScalars;
    std::string fieldName;  // of the scalars, when there are any
    std::string origin;     // "walls", "boundary", "sideset:..." or the file's name, for messages and reports

    [[nodiscard]] std::size_t pointCount() const { return x.size(); }
    [[nodiscard]] std::size_t triangleCount() const { return triangles.size(); }
    [[nodiscard]] bool hasField() const { return !pointScalars.empty() || !triangleScalars.empty(); }
};

enum class BoundaryFaces {
    All,    // every face of exactly one tetrahedron
    Walls,  // those not lying in one of the six planes of the mesh's bounding box (far field, symmetry planes)
};

// The mesh's boundary faces (faces of exactly one tetrahedron), with the mesh's field (point or cell data).
// Points are the mesh's own coordinates, those the faces use, renumbered in the mesh's order, so that a wall face
// and the tetrahedron under it give bit-identical depths.
SurfaceMesh extractBoundary(const TetMesh& mesh, BoundaryFaces which);
// Where a boundary's field comes from: each point's index among the mesh's points, each triangle's tetrahedron.
struct BoundaryFieldSource {
    std::vector<std::uint32_t> points, tets;
};
// extractBoundary, with where its field came from, for refreshBoundaryField.
SurfaceMesh extractBoundary(const TetMesh& mesh, BoundaryFaces which, BoundaryFieldSource& source);
// The field of `mesh` in place of the boundary's, as extractBoundary would give it: `mesh` has the points and
// tetrahedra the boundary was extracted from (a time step on a kept mesh) and perhaps another field. Only the
// field is read, so no face is matched again. A source of other counts is an std::logic_error.
void refreshBoundaryField(SurfaceMesh& boundary, const BoundaryFieldSource& source, const TetMesh& mesh);
// The walls among a mesh's boundary (`boundary`: extractBoundary(mesh, BoundaryFaces::All), `meshBounds`: the
// mesh's bounds): the faces, order, points and field of extractBoundary(mesh, BoundaryFaces::Walls), without
// matching the mesh's faces again.
SurfaceMesh wallsOf(const SurfaceMesh& boundary, const Bounds& meshBounds);
// The faces of the mesh's side sets (TetMesh::sideSets, from an Exodus II file) that `selector` names: side set
// names or ids, several separated by commas (a name is matched before an id). Each face comes out as the faces of
// its cell's tetrahedra that lie on it (a quadrilateral split as the cell split it), on the mesh's own points
// renumbered as extractBoundary does, with the mesh's field: watertight with the volume. Throws InputError when
// the mesh has no side sets, or names none `selector` gives (listing those it has).
SurfaceMesh sideSetSurface(const TetMesh& mesh, const std::string& selector);
// How many boundary faces and walls the mesh has (`ugvr info`), in one extraction.
struct BoundaryCounts {
    std::size_t boundary = 0, walls = 0;
};
BoundaryCounts countBoundaryFaces(const TetMesh& mesh);

// The volume mesh's field on a surface without one (a surface file): per point, interpolated linearly in the
// tetrahedron holding it (for cell data: per triangle, the value of the cell holding its centre). Points on the
// mesh's boundary count as inside. Throws InputError naming the first point that lies outside the mesh.
void sampleVolumeField(const TetMesh& mesh, SurfaceMesh& surface);

// Surface files, by extension: .vtp (VTK XML PolyData: polys and triangle strips), .stl (ASCII or binary),
// .obj (vertices and faces). `field` names a point-data array of a .vtp to take as pointScalars (component as in
// FieldSelection); an empty name, or a file without such an array, leaves the surface without a field. Every
// problem is an InputError naming the file, the position and what was expected.
SurfaceMesh readSurface(const std::string& path, const FieldSelection& field = {});
SurfaceMesh readVtp(std::span<const std::uint8_t> bytes, const std::string& name, const FieldSelection& field = {});
SurfaceMesh readStl(std::span<const std::uint8_t> bytes, const std::string& name);
SurfaceMesh readObj(std::span<const std::uint8_t> bytes, const std::string& name);

} // namespace ugvr
