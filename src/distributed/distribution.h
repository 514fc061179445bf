#pragma once
// How the distributed renderer shares the mesh and composites the image: the assignment of cells to ranks and
// the radix-k schedule (pure functions, tested on their own: tests/distributed/distribution_test.cpp).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "ugvr/distributed.h"
#include "ugvr/tet_mesh.h"

namespace ugvr::dist {

// Which tetrahedra (global indices, ascending) go to which rank.
struct Assignment {
    std::vector<std::vector<std::int32_t>> tets;  // per rank
    RegionTree regions;                           // Spatial only
};

// Round-robin blocks: a k-d split of the cell centroids into blocks of at most `blockCells` cells and at most
// an average block's estimated work (sum of volume^(2/3), a cell's projected area up to the view), dealt to
// the ranks in turn in a fixed pseudo-random order of the blocks (the same on every rank and every run).
Assignment assignRoundRobin(const TetMesh& mesh, int ranks, int blockCells);
// Spatial: a k-d split into `ranks` regions of about equal cell counts (any rank count: a region tree node
// over n ranks gives floor(n/2) to one side). With `overlapping`, a rank gets every cell whose bounding box
// meets its region (cells on a boundary go to both sides, to be clipped there: the composite strategy);
// otherwise each cell goes to exactly one region.
Assignment assignSpatial(const TetMesh& mesh, int ranks, bool overlapping);
// The spatial split of assignSpatial made from cell centroids alone (a sample of them will do: the planes are
// its medians), the outer boxes a little outside `meshBounds`. The same input gives the same tree on every rank.
RegionTree regionsOfCentroids(std::vector<double> x, std::vector<double> y, std::vector<double> z, int ranks,
                              const Bounds& meshBounds);
// The ranks whose regions cell `t`'s bounding box meets (closed intervals), into `out`: the overlapping rule.
void regionsMeetingCell(const RegionTree& tree, const TetMesh& mesh, std::size_t t, std::vector<int>& out);
// The sub-mesh of the given cells. Vertices keep their global order (so that the projector's canonical
// vertex order, and with it every shared face's bit-identical numbers, is the same as in the whole mesh);
// scalar range and field are the whole mesh's.
TetMesh extractTets(const TetMesh& mesh, const std::vector<std::int32_t>& tets);

// Radix-k compositing schedule: the rank count factored into rounds
// (its prime factors, smallest first: binary swap for powers of two), and the part of the image, as a
// half-open range of pixel indices, that the rank at visibility position `position` holds after all rounds.
std::vector<int> radixFactors(int ranks);
struct PixelRange {
    std::size_t begin = 0, end = 0;
};
PixelRange radixFinalRange(int ranks, int position, std::size_t pixels);

} // namespace ugvr::dist
