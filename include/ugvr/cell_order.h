#pragma once
// The order in which a block's tetrahedra are projected (RenderOptions::cellOrder): a choice of the projection
// stage, named apart from the renderer so that the projection does not depend on the renderer.

namespace ugvr {

enum class CellOrder {
    Auto,        // Visibility for blocks where it pays this frame (visibilityOrderPays), KdTree for the others
    Visibility,  // per block and view, a visibility order of its tetrahedra (VisibilitySorter): segments reach
                 // the mergers in depth order along each ray inside a block
    KdTree,      // the block's own k-d tree, front to back (centroid order: free, but often out of order)
};

} // namespace ugvr
