#pragma once
// The reference renderer: deliberately simple and separate from the fast pipeline, to check it. One
// double-precision ray per pixel centre is intersected with every tetrahedron whose projected bounding box
// covers the pixel (ray/plane clipping against the four faces), each crossing is integrated with the same
// optical model, and the crossings are sorted by depth and composited front to back. No k-d tree, no
// buffers, no merging, no tie rules: a different way to the same image.
#include "ugvr/image.h"
#include "ugvr/surface.h"
#include "ugvr/tet_mesh.h"
#include "ugvr/transfer_function.h"
#include "ugvr/view.h"

namespace ugvr {

struct ReferenceStats {
    std::uint64_t segments = 0;
};

// With `surfaces` (and their `shading`): each pixel ray's nearest hit on a triangle (double-precision ray/triangle
// intersection, no tie rule) bounds the crossings, and the volume in front is composited over the shaded surface.
Image renderReference(const TetMesh& mesh, const TransferFunction& tf, const View& view, int threads,
                      ReferenceStats* stats = nullptr, const SurfaceMesh* surfaces = nullptr,
                      const SurfacesSpec* shading = nullptr);

} // namespace ugvr
