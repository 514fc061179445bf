#pragma once
// What rendering a mesh will cost in memory, from its counts: the model of docs/architecture.md ("Memory"), so that
// a mesh that will not fit is refused before it is read (--max-memory) rather than part-way through.
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "ugvr/grid.h"

namespace ugvr {

struct MeshCounts {
    std::uint64_t points = 0;
    std::uint64_t cells = 0;
    std::uint64_t tetrahedra = 0;    // after splitting (a declared count of cells is taken as tetrahedra)
    std::uint64_t connectivity = 0;  // entries (declared: 4 a cell)
    std::uint64_t pointValues = 0;   // point-data values per point, over all arrays (the grid holds them as doubles)
    std::uint64_t cellValues = 0;    // the same per cell
    std::uint64_t fileBytes = 0;     // mapped while the file is read
};

// The peak of each stage, in bytes, for one process rendering a `pixels`-pixel image of the full view; `peak` is
// the largest, with the process's own code and libraries. The order across blocks of close-ups adds about 40 bytes
// a tetrahedron to `render` (not counted).
struct MemoryEstimate {
    std::uint64_t read = 0, build = 0, preprocess = 0, render = 0, peak = 0;
    double bytesPerTetrahedron = 0;  // of the mesh's structures, from read to render, at the peak
};
MemoryEstimate estimateMemory(const MeshCounts& counts, std::uint64_t pixels);

// How many tetrahedra (with this mesh's points per tetrahedron and arrays) fit in `bytes`.
std::uint64_t tetrahedraWithin(const MeshCounts& like, std::uint64_t bytes, std::uint64_t pixels);

// The counts a file declares, from its headers alone (no array is read): .vtu (every <Piece>); nullopt for the
// other formats, whose counts are known once read (countsOf).
std::optional<MeshCounts> declaredMeshCounts(const std::string& path);
// The same on a file's bytes already in memory (the fuzzer calls it).
std::optional<MeshCounts> declaredMeshCounts(std::span<const std::uint8_t> bytes);
// The counts of a grid already read, its tetrahedra counted from its cell types as buildTetMesh will make them.
MeshCounts countsOf(const RawGrid& grid);

} // namespace ugvr
