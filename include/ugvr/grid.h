#pragma once
// The unstructured grid as a file holds it, before any conversion: every cell type, every array. The readers
// (src/io) produce it; src/mesh turns it into the tetrahedral mesh the renderer works on.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ugvr {

// VTK cell type ids (vtkCellType.h) that ugvr recognises by name.
enum VtkCellType : std::uint8_t {
    kVtkEmptyCell = 0,
    kVtkVertex = 1,
    kVtkPolyVertex = 2,
    kVtkLine = 3,
    kVtkPolyLine = 4,
    kVtkTriangle = 5,
    kVtkTriangleStrip = 6,
    kVtkPolygon = 7,
    kVtkPixel = 8,
    kVtkQuad = 9,
    kVtkTetra = 10,
    kVtkVoxel = 11,
    kVtkHexahedron = 12,
    kVtkWedge = 13,
    kVtkPyramid = 14,
    kVtkPolyhedron = 42,
};

// Human-readable name of a VTK cell type id ("tetra", "hexahedron", "type 25").
std::string cellTypeName(int type);

// One named array of point or cell data, `components` values per tuple, stored as double whatever the file
// held (Float32, Int32, ...).
struct DataArray {
    std::string name;
    int components = 1;
    std::vector<double> values;  // tuples * components
    [[nodiscard]] std::size_t tuples() const { return components > 0 ? values.size() / components : 0; }
};

// A named set of cell faces the file declares (an Exodus II side set: a wall, an inlet, an interface), drawn as
// `surfaces: "sideset:NAME"` (ugvr/surface.h).
struct SideSet {
    std::int64_t id = 0;
    std::string name;  // may be empty
    // One face: the grid's cell and the face's corners as point indices, in the file's order around the face (a
    // triangle has corners[3] == -1).
    struct Face {
        std::uint32_t cell = 0;
        std::array<std::int32_t, 4> corners{-1, -1, -1, -1};
    };
    std::vector<Face> faces;
    std::size_t skippedFaces = 0;  // faces of elements the grid does not hold (blocks of skipped element types)
};

// A point's number in a cell's vertex list. ugvr numbers points in 32 bits (at most 2^31 - 2 of them, as TetMesh
// does), so the file's 64-bit vertex numbers are held in half the memory; the readers check each against the
// points as they convert it.
using VertexIndex = std::int32_t;

struct RawGrid {
    std::string source;                   // file name, for messages
    std::vector<double> points;           // 3 per point, interleaved x y z
    std::vector<VertexIndex> connectivity;  // each in [0, pointCount())
    std::vector<std::int64_t> offsets;    // cells + 1 entries, offsets[0] == 0, the end of cell i is offsets[i + 1]
    std::vector<std::uint8_t> types;      // one VTK cell type per cell
    std::vector<DataArray> pointData;
    std::vector<DataArray> cellData;

    // Added for the mesh input stage (src/io):
    std::string activePointScalars;  // the file's active point scalars (VTK XML Scalars="p", legacy SCALARS), or ""
    std::string activeCellScalars;   // the same for cell data
    std::size_t pieces = 1;          // .vtu pieces joined into this grid (their indices offset)
    std::vector<std::string> warnings;  // what the reader skipped (unsupported arrays...), one line each
    std::vector<SideSet> sideSets;      // Exodus II side sets, in the file's order (other formats: none)

    [[nodiscard]] std::size_t pointCount() const { return points.size() / 3; }
    [[nodiscard]] std::size_t cellCount() const { return types.size(); }
};

} // namespace ugvr
