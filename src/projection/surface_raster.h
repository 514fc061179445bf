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

// What rasterising some rows of a SurfaceImage found (SurfaceRaster::renderRows).
struct SurfaceRows {
    std::uint64_t pixelsHit = 0, fragments = 0;
    int row0 = 1, row1 = 0, col0 = 1, col1 = 0;  // the rows and columns holding its hits (row0 > row1: none)
};

// The projector's arithmetic on a surface's points for one view, kept across frames.
class SurfaceRaster {
public:
    // `mesh` must outlive the raster. `shading` gives the base colour (or colour by field through `tf`) and the
    // headlight's ambient and diffuse terms.
    // `chunk`: the points or triangles each call of a phase below takes.
    SurfaceRaster(const SurfaceMesh& mesh, const SurfacesSpec& shading, const TransferFunction& tf,
                  std::size_t chunk = 4096);

    // Rasterises every triangle for `setup`'s view into `out` (resized as needed): the phases below in turn.
    void render(const ProjectionSetup& setup, SurfaceImage& out);

    // The same shared out among threads (image bands), each phase's calls in any order and on any threads once
    // the one before has returned: beginFrame; transformChunk for every k < pointChunks(); collectChunk for every
    // k < triangleChunks(); renderRows once for each of some row ranges that together cover the image once; then
    // endFrame with their results. A pixel's nearest triangle is the same whatever the rows' split: every row
    // range meets the triangles in the same ascending order.
    void beginFrame(const ProjectionSetup& setup, SurfaceImage& out);
    [[nodiscard]] std::size_t pointChunks() const { return (mesh_.pointCount() + chunk_ - 1) / chunk_; }
    void transformChunk(const ProjectionSetup& setup, std::size_t k);
    [[nodiscard]] std::size_t triangleChunks() const { return candidates_.size(); }
    // The chunk's triangles that may cover a pixel centre, with their pixel boxes.
    void collectChunk(const ProjectionSetup& setup, std::size_t k);
    // Clears rows [row0, row1] of the previous frame's hits, rasterises the candidates into them and shades them.
    SurfaceRows renderRows(const ProjectionSetup& setup, SurfaceImage& out, int row0, int row1);
    void endFrame(SurfaceImage& out, const SurfaceRows* rows, std::size_t count);

private:
    struct Hit {
        std::int32_t triangle;
        float scalar;
    };
    struct Candidate {
        std::int32_t triangle, c0, c1, r0, r1;
    };
    void rasterizeTriangle(const Candidate& box, int row0, int row1, const ProjectionSetup& setup, SurfaceImage& out,
                           SurfaceRows& found);
    [[nodiscard]] Rgba shade(std::size_t pixel, int column, int row, const View& view) const;
    // The pixel centre's distance in pixels from the nearest edge of triangle t, in the image plane.
    [[nodiscard]] double edgeDistance(std::size_t t, int column, int row, const View& view) const;

    const SurfaceMesh& mesh_;
    SurfacesSpec shading_;
    const TransferFunction& tf_;
    std::size_t chunk_;
    std::vector<std::array<std::int32_t, 3>> sorted_;  // each triangle's vertex ids, ascending
    std::vector<Vec3> normals_;                        // unit, world space (zero for a degenerate triangle)
    // The points in the camera frame, by the transform of the tetrahedra's vertices (transformPoints).
    ProjectedVertices points_;
    std::vector<Hit> hits_;  // per pixel, the nearest triangle so far
    std::vector<std::vector<Candidate>> candidates_;  // per chunk of triangles, this frame's (collectChunk)
    SurfaceRows previous_;                            // the last frame's hits, to be cleared (beginFrame)
};

// Composites the image (premultiplied volume in front of the surfaces) over the surfaces' colours.
void compositeOverSurfaces(Image& image, const SurfaceImage& surfaces);

} // namespace ugvr
