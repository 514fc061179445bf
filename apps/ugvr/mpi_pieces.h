#pragma once
// Per-piece loading under mpirun (docs/distributed.md, "Input"): with --mpi-load every and a .pvtu input, every
// rank reads only its own pieces and renders their cells (segments) or re-partitions them spatially (composite).
#include <string>
#include <vector>

#include "commands.h"
#include "ugvr/scene.h"
#include "ugvr/tet_mesh.h"

namespace ugvr::cli {

// The .pvtu files whose pieces the ranks read one share each, with --mpi-load every: the input (or the chosen
// step of a series) when it is one .pvtu; with --time all, one per step when every step is one .pvtu. Empty
// otherwise (each file is read whole).
std::vector<std::string> perPieceInputs(const RenderArgs& a);

// Refuses, with a message, what per-piece loading cannot do yet: --mpi-partition (the pieces are the shares, or
// with composite the spatial regions), --merge-points and surfaces (both need the whole mesh on one rank).
void checkPerPieceLoading(const RenderArgs& a, const Scene& scene, bool composite);

// This rank's pieces of `pvtu` (piecesOfRank) as its mesh; none: an empty mesh.
TetMesh loadOwnPieces(const std::string& pvtu, int rank, int ranks, const RenderArgs& a, const Scene& scene);

} // namespace ugvr::cli
