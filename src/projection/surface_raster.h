#pragma once
// Opaque surfaces in one view (docs/scene-format.md, "surfaces"): per pixel-centre ray the depth of the first
// surface it meets and the shaded colour there.
//
// Coverage and depth are the tetrahedron projector's own expressions (tet_projector.h): homogeneous edge
// functions built from a face's vertices in ascending id order with the same tie rule, and the face's depth from
// its vertices in that order. So a ray through a shared edge of two triangles meets exactly one, and a wall (a
// face of the mesh's tetrahedra, on the mesh's own points) has the bit-identical depth at which the segment of
// the tetrahedron under it ends: no gap and no bleed where the volume meets the surface.
#include <cstdint>
#include <vector>

#include "projection/tet_projector.h"
#include "ugvr/image.h"
#include "ugvr/rgba.h"
#include "ugvr/scene.h"
#include "ugvr/surface.h"
#include "ugvr/transfer_function.h"

namespace ugvr {

struct SurfaceImage {
    int width = 0, height = 0;
    // Per pixel (row * width + column): distance along the ray to the first surface (+inf where none), as the
    // projector computes segment depths, and the shaded surface colour (opacity 1 where hit, 0 elsewhere).
    std::vector<float> depth;
    std::vector<Rgba> color;
    std::uint64_t pixelsHit = 0;
    // The rows and columns holding every pixel hit (row0 > row1 when none): the rest is +inf and transparent.
    int row0 = 1, row1 = 0, col0 = 1, col1 = 0;
    std::uint64_t fragments = 0;  // triangle-ray crossings in front of the eye (the tie rule's test counts them)
};

// The projector's arithmetic on a surface's points for one view, kept across frames.
class SurfaceRaster {
public:
    // `mesh` must outlive the raster. `shading` gives the base colour (or colour by field through `tf`) and the
    // headlight's ambient and diffuse terms.
    SurfaceRaster(const SurfaceMesh& mesh, const SurfacesSpec& shading, const TransferFunction& tf);

    // Rasterises every triangle for `setup`'s view into `out` (resized as needed).
    void render(const ProjectionSetup& setup, SurfaceImage& out);

private:
    struct Hit {
        std::int32_t triangle;
        float scalar;
    };
    void transformPoints(const ProjectionSetup& setup);
    void rasterizeTriangle(std::size_t t, const ProjectionSetup& setup, SurfaceImage& out);
    [[nodiscard]] Rgba shade(std::size_t pixel, int column, int row, const View& view) const;

    const SurfaceMesh& mesh_;
    SurfacesSpec shading_;
    const TransferFunction& tf_;
    std::vector<std::array<std::int32_t, 3>> sorted_;  // each triangle's vertex ids, ascending
    std::vector<Vec3> normals_;                        // unit, world space (zero for a degenerate triangle)
    // The points in the camera frame (ProjectedVertices' quantities).
    std::vector<double> hx_, hy_, hw_, depth_;
    // Each point's pixel bounds as transformBlock's, together, since a triangle's box reads all four of three
    // points (most triangles of a distant view cover no pixel centre: that test is the common path).
    struct PixelBounds {
        std::int32_t colLo, colHi, rowLo, rowHi;
    };
    std::vector<PixelBounds> bounds_;
    std::vector<std::uint8_t> front_;
    std::vector<Hit> hits_;  // per pixel, the nearest triangle so far
};

// Composites the image (premultiplied volume in front of the surfaces) over the surfaces' colours.
void compositeOverSurfaces(Image& image, const SurfaceImage& surfaces);

} // namespace ugvr
