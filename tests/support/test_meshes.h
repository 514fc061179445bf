#pragma once
// Meshes with known answers for the tests: boxes tetrahedralized many ways, with scalars linear in position
// (exact on any tetrahedralization), and the analytic images they must give.
#include <array>
#include <cstdint>
#include <functional>

#include "ugvr/image.h"
#include "ugvr/renderer.h"
#include "ugvr/scene.h"
#include "ugvr/tet_mesh.h"
#include "ugvr/transfer_function.h"
#include "ugvr/view.h"

namespace ugvr::test {

struct BoxGridSpec {
    int nx = 4, ny = 4, nz = 4;           // cubes per axis
    std::array<double, 3> lo{-1, -1, -1};
    std::array<double, 3> hi{1, 1, 1};
    double jitter = 0;                    // interior points moved by up to jitter x cell size
    std::uint32_t seed = 1;
    bool shuffle = false;                 // random point numbering and vertex order in each tet
    // Cells (i, j, k) for which this returns true are left out (a cavity, a non-convex shape).
    std::function<bool(int, int, int)> omitCell;
};

// A box of nx x ny x nz cubes, each split into six tetrahedra around its main diagonal (Kuhn), so the
// tetrahedralization is conforming. Point scalar = field(x, y, z).
TetMesh boxGridMesh(const BoxGridSpec& spec, const std::function<double(double, double, double)>& field);

// Orients, bounds and counts a mesh built by hand.
void finalizeMesh(TetMesh& mesh);

// Conforming 1:8 (red) refinement, as ../shared/tools/refine_tets.py does it: every edge gets its midpoint (shared by
// the tetrahedra around it) with the mean of its ends' point scalars, every tetrahedron becomes its 4 corner
// tetrahedra and the 4 of its inner octahedron cut along the shortest diagonal. The same geometry and the same
// piecewise-linear field (point data; cell data is copied to the children) with 8 x the tetrahedra.
TetMesh refineTets(const TetMesh& mesh);

// Analytic image of a union of axis-aligned boxes (disjoint or touching) holding a scalar linear in
// position: along each ray the path through each box is integrated in closed form with integrateSegment.
struct LinearField {
    std::array<double, 3> gradient{0, 0, 0};
    double offset = 0;
    double operator()(double x, double y, double z) const {
        return gradient[0] * x + gradient[1] * y + gradient[2] * z + offset;
    }
};
struct AnalyticBox {
    std::array<double, 3> lo, hi;
};
// `holes` are cut out of the boxes (a cavity).
Image analyticBoxesImage(const std::vector<AnalyticBox>& boxes, const LinearField& field, const TransferFunction& tf,
                         const View& view, const std::vector<AnalyticBox>& holes = {});

// The same solid (one box less `holes`) with opaque surfaces (SCENE.md's model): `walls` the faces of the holes
// (the box's own faces lie in its bounding planes), or with `boundary` every face of the solid. Each pixel: the
// volume from the eye to the first such face, over the face's shade (`shading`'s colour or the transfer
// function's colour of the field there, times min(1, ambient + diffuse |n . d|)).
Image analyticBoxSurfacesImage(const AnalyticBox& box, const std::vector<AnalyticBox>& holes, const LinearField& field,
                               const TransferFunction& tf, const View& view, const SurfacesSpec& shading, bool boundary);

// True when pixel (i, j)'s ray passes within `margin` (world units) of an edge or corner of any box, where
// the exact answer changes abruptly and a one-ulp difference in where the ray hits can matter.
bool rayGrazesBox(const std::vector<AnalyticBox>& boxes, const View& view, int i, int j, double margin);

// A simple transfer function spec: linear colour ramp, opacity points given.
TransferFunctionSpec rampTransferFunction(double s0, double s1, double alpha0, double alpha1, double unitDistance);

// Renders a mesh through the full threaded pipeline (k-d tree, projectors, mergers) in one frame.
Image renderPipeline(const TetMesh& mesh, const TransferFunction& tf, const View& view, const RenderOptions& options,
                     int kdLevels, FrameStats* stats = nullptr);

// A camera looking at `focal` from `eye`, perspective unless parallelScale > 0.
CameraSpec lookAt(Vec3 eye, Vec3 focal, Vec3 up, double viewAngleDeg = 30, double parallelScale = 0);

} // namespace ugvr::test
