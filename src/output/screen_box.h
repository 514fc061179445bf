#pragma once
// Where a box in the world lands on screen: the pixel rectangle holding the projections of its corners.
#include "output/draw.h"
#include "ugvr/tet_mesh.h"
#include "ugvr/view.h"

namespace ugvr {

// The rectangle (not clipped to the image) that holds the box's image; the whole image when a corner lies at or
// behind the eye's plane (the box then fills the view or wraps around the eye).
draw::Rect projectedBox(const Bounds& box, const View& view);

} // namespace ugvr
