#pragma once
// Which cell blocks a frame need not project: those whose scalar range maps to zero opacity everywhere
// (the transfer function's business, known once), and those wholly behind the eye or outside the image
// (the view's, per frame). Shared by the threaded pipeline and the distributed segment exchange.
#include <vector>

#include "projection/tet_projector.h"
#include "partition/cell_blocks.h"
#include "ugvr/cell_order.h"
#include "ugvr/transfer_function.h"

namespace ugvr {

// False when a box lies wholly behind the eye or outside the image. Conservative: a box straddling the
// eye's plane counts as visible.
bool boxMayBeVisible(const Bounds& box, const ProjectionSetup& setup);

// The rows and columns of the image that a box's projection may cover, with a margin of two pixels; the
// whole image when the box straddles the eye's plane; empty (row0 > row1) when it is behind the eye or outside.
PixelWindow boxFootprint(const Bounds& box, const ProjectionSetup& setup);

// A lower bound on the depth (distance along the ray, as segments carry it) at which any pixel's ray can meet
// a box: the distance from the eye to the box in perspective, the nearest corner's view depth in parallel
// projection; 0 when the eye (or image plane) is inside. Early ray termination skips a block whose footprint
// is opaque in front of it.
float nearestRayDepth(const Bounds& box, const View& view);
// An upper bound on the depth at which any pixel's ray can leave a box (nearestRayDepth's measure): the distance
// from the eye to its farthest corner in perspective, the farthest corner's view depth in parallel projection.
// A block that ends before every surface over its footprint cannot meet one.
float farthestRayDepth(const Bounds& box, const View& view);

// Whether sorting a block's tetrahedra into visibility order (VisibilitySorter) is likely to pay for itself
// this frame, given its footprint. Sorting costs a fixed amount per tetrahedron; it saves merging work per
// segment that would otherwise arrive out of order, so it pays where tetrahedra cover many pixels (close-ups)
// and not where they cover few (a whole mesh in view). The measure is the segments per tetrahedron: footprint
// pixels x `cellAreaShare` (blockCellAreaShare: by Cauchy's formula a convex body's mean projected area is a
// quarter of its surface, so a tetrahedron covers about that share of its block's box; over-estimated by the
// box's screen rectangle). For a box filled with equal, compact cells the share is about tets^(-2/3); graded
// cells (ONERA M6's, small at the wing and large far from it) cover less than that suggests. The threshold: at
// 24, ONERA M6's full view sorts about one block in twenty (too few to order across blocks), its close-up and the
// VTKData grids (Blunt Fin, combustor: blocks of thin cells, out of order in the tree's order) enough to order
// across blocks (CHANGELOG.md, "Visibility order from the cells' surface").
inline constexpr double kVisibilityOrderThreshold = 24;
bool visibilityOrderPays(double cellAreaShare, const PixelWindow& footprint);
// A block's mean tetrahedron surface area over its bounding box's surface area (visibilityOrderPays); 0 for an
// empty or flat box.
double blockCellAreaShare(const CellBlock& block);

class BlockCulling {
public:
    BlockCulling(const Partition& partition, const TransferFunction& tf, bool skipInvisible);
    // The blocks' extinction bounds again, for another transfer function or after the partition's field changed.
    void update(const TransferFunction& tf);

    // Whether block `index` may contribute to the frame set up in `setup`.
    [[nodiscard]] bool visible(int index, const ProjectionSetup& setup) const;
    // The diagonal of all blocks' bounds (1 without blocks): the scale of the projection setup's near plane.
    [[nodiscard]] double sceneDiagonal() const { return sceneDiagonal_; }
    // Block `index`'s blockCellAreaShare, computed once.
    [[nodiscard]] double cellAreaShare(int index) const { return cellAreaShare_[static_cast<std::size_t>(index)]; }

private:
    const Partition& partition_;
    bool skipInvisible_;
    std::vector<double> maxTau_;  // per block: the largest extinction its scalar range reaches
    std::vector<double> cellAreaShare_;  // per block: blockCellAreaShare
    double sceneDiagonal_ = 1;
};

// The choice of RenderOptions::cellOrder for block `index` this frame.
inline bool useVisibilityOrder(CellOrder order, const BlockCulling& culling, int index, const PixelWindow& footprint) {
    return order == CellOrder::Visibility ||
           (order == CellOrder::Auto && visibilityOrderPays(culling.cellAreaShare(index), footprint));
}
// The order `projector` should project block `index` in this frame: its visibility order (sorted by the projector,
// valid until its next sort) where useVisibilityOrder picks it, else null (the block tree's order).
inline const std::uint32_t* cellOrderFor(CellOrder order, TetProjector& projector, const BlockCulling& culling, int index,
                                         const CellBlock& block, const ProjectionSetup& setup) {
    return useVisibilityOrder(order, culling, index, boxFootprint(block.bounds, setup)) ? projector.sortBlock(block, *setup.view)
                                                                                          : nullptr;
}

} // namespace ugvr
