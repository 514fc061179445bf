#pragma once
// Mesh input: readers for VTK XML UnstructuredGrid (.vtu, and the parallel .pvtu), legacy VTK (.vtk) and Gmsh (.msh), and the conversion of a
// RawGrid into the renderer's TetMesh. Every problem is an InputError naming the file, the position and
// what was expected.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ugvr/grid.h"
#include "ugvr/tet_mesh.h"

namespace ugvr {

// How to read a file beyond its own content.
struct ReadOptions {
    // Grids joined from pieces (a .vtu's <Piece>s, .pvtu pieces, .pvd parts): merge the points with exactly
    // equal coordinates. Off, the points on the pieces' common faces are kept once per piece (the cells are disjoint,
    // so the image is the same; merging saves memory and lets cell splitting see the shared faces).
    bool mergePoints = false;
    // Time steps: of a .pvd (neither given: its first step, as ParaView opens it) or of a Gmsh file's
    // $NodeData / $ElementData (neither given: the last). The step nearest `time`, or step `timeIndex` (from 0).
    // Files without steps ignore both.
    std::optional<double> time;
    std::optional<std::size_t> timeIndex;
    // CGNS: the CGNSBase_t and the FlowSolution_t to read, each by name or by index (from 0, in file order).
    // Empty: the first 3-D base; the solution of the time step (BaseIterativeData / ZoneIterativeData), or else
    // the first solution at Vertex and the first at CellCenter.
    std::string cgnsBase;
    std::string cgnsSolution;
};

// Reads a file by its content (a legacy header, a VTK XML root's type, Gmsh's $MeshFormat) or, failing that, its
// extension: .vtu, .pvtu, .vtk, .msh. A .pvd collection gives the step `options` choose (default: the first;
// ugvr/time_series.h for the steps). Relative paths inside an index are resolved from the index's folder.
RawGrid readGrid(const std::string& path, const ReadOptions& options = {});

// A .pvtu index and the .vtu pieces it names, read in parallel and joined (the pieces' arrays must match the
// index's declarations).
RawGrid readPvtu(const std::string& path, const ReadOptions& options = {});
// Part of a .pvtu: its pieces first..end-1 (clamped to the index's; none: an empty grid), joined as readPvtu
// joins them all, so that the pieces' points and cells keep their relative order (the distributed renderer's
// per-piece loading, docs/distributed.md). Messages name pieces by their index in the whole file.
RawGrid readPvtuPieces(const std::string& path, const ReadOptions& options, std::size_t first, std::size_t end);
// The number of pieces a .pvtu index names (reads only the index).
std::size_t pvtuPieceCount(const std::string& path);

// The same readers on bytes already in memory; `name` is used in messages. The fuzzers call these.
RawGrid readVtu(std::span<const std::uint8_t> bytes, const std::string& name);
RawGrid readVtkLegacy(std::span<const std::uint8_t> bytes, const std::string& name);
// Gmsh .msh 2.2 and 4.1, ASCII and binary: tetrahedra, hexahedra, prisms and pyramids (other elements skipped,
// counted in the warnings), $NodeData / $ElementData of one time step (ReadOptions).
RawGrid readMsh(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options = {});
// CGNS (HDF5 or ADF, through the CGNS library, which reads files, not bytes): the unstructured zones of one base
// joined, their volume elements, and the Vertex and CellCenter solutions ReadOptions choose (docs/mesh-input.md).
RawGrid readCgns(const std::string& path, const ReadOptions& options = {});
// Exodus II (.exo, .e, ...; through the Exodus library, which reads the file itself): tetrahedra, hexahedra, wedges
// and pyramids (higher-order blocks by their corners; other blocks skipped, counted in the warnings), nodal and
// element variables of one time step (ReadOptions; neither given: the first). See docs/mesh-input.md.
RawGrid readExodus(const std::string& path, const ReadOptions& options = {});

// Splits hexahedra, voxels, wedges and pyramids into tetrahedra conformingly, skips unsupported cells,
// validates indices and values, drops degenerate tetrahedra, re-orients inverted ones and extracts the
// chosen field. Throws InputError for an unknown field (listing those that exist) or invalid data.
TetMesh buildTetMesh(const RawGrid& grid, const FieldSelection& field);

// A mesh's field alone: what buildTetMesh puts in the TetMesh's scalars, association, name and range.
struct MeshField {
    FieldAssociation association = FieldAssociation::Point;
    std::string name;
    std::vector<double> scalars;
    double min = 0, max = 0;
};
// The field of `grid`, a grid with the same points and cells as the one `mesh` was built from (a later time step of
// a fixed mesh), as buildTetMesh would give it, with the same checks of the values (InputError). Only reads `mesh`'s
// geometry (tetrahedra, their cells, the added points), so it may run while the mesh is rendered. A grid of other
// point or cell counts is an std::logic_error: the caller compares the geometry (sameGeometry).
MeshField meshField(const TetMesh& mesh, const RawGrid& grid, const FieldSelection& field);
// The same for a step read without its points and cells (SeriesReader's geometryAsBefore): its point and cell arrays
// in `arrays`, and the points and cells they belong to in `geometry` (the grid the mesh was built from, read only,
// not copied: it may be read by another thread meanwhile). Messages name `arrays`' source.
MeshField meshField(const TetMesh& mesh, const RawGrid& geometry, const RawGrid& arrays, const FieldSelection& field);
// Puts `field` in the mesh in place of its own; its points, tetrahedra and bounds are kept.
void replaceField(TetMesh& mesh, MeshField field);

// Whether two grids have the same points and cells, bit for bit (points, connectivity, offsets, types): a time
// step whose mesh can be kept.
bool sameGeometry(const RawGrid& a, const RawGrid& b);

// Text for `ugvr info`: counts by cell type, bounds, arrays with their ranges, what would be dropped.
std::string describeGrid(const RawGrid& grid);

} // namespace ugvr
