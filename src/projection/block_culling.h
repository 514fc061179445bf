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

// Whether sorting a block's tetrahedra into visibility order (VisibilitySorter) is likely to pay for itself
// this frame, given its footprint. Sorting costs a fixed amount per tetrahedron; it saves merging work per
// segment that would otherwise arrive out of order, so it pays where tetrahedra cover many pixels (close-ups)
// and not where they cover few (a whole mesh in view). The measure is footprint pixels / tets^(2/3) (about
// the segments per tetrahedron for a block as deep as it is wide, over-estimated by its bounding box); the
// threshold was measured on ONERA M6 (CHANGELOG.md, 0.1.0, "Visibility order"): at 128 the full view sorts almost no block and
// the close-up almost all.
inline constexpr double kVisibilityOrderThreshold = 128;
bool visibilityOrderPays(const CellBlock& block, const PixelWindow& footprint);
// The choice of RenderOptions::cellOrder for one block this frame.
inline bool useVisibilityOrder(CellOrder order, const CellBlock& block, const PixelWindow& footprint) {
    return order == CellOrder::Visibility || (order == CellOrder::Auto && visibilityOrderPays(block, footprint));
}
// The order `projector` should project `block` in this frame: its visibility order (sorted by the projector,
// valid until its next sort) where useVisibilityOrder picks it, else null (the block tree's order).
inline const std::uint32_t* cellOrderFor(CellOrder order, TetProjector& projector, const CellBlock& block,
                                         const ProjectionSetup& setup) {
    return useVisibilityOrder(order, block, boxFootprint(block.bounds, setup)) ? projector.sortBlock(block, *setup.view)
                                                                                : nullptr;
}

class BlockCulling {
public:
    BlockCulling(const Partition& partition, const TransferFunction& tf, bool skipInvisible);
    // The blocks' extinction bounds again, for another transfer function or after the partition's field changed.
    void update(const TransferFunction& tf);

    // Whether block `index` may contribute to the frame set up in `setup`.
    [[nodiscard]] bool visible(int index, const ProjectionSetup& setup) const;
    // The diagonal of all blocks' bounds (1 without blocks): the scale of the projection setup's near plane.
    [[nodiscard]] double sceneDiagonal() const { return sceneDiagonal_; }

private:
    const Partition& partition_;
    bool skipInvisible_;
    std::vector<double> maxTau_;  // per block: the largest extinction its scalar range reaches
    double sceneDiagonal_ = 1;
};

} // namespace ugvr
