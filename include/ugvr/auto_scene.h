#pragma once
// The scene ugvr chooses when none is given (docs/scene-format.md, "The automatic scene"): the field, a camera
// fitted to what the user came to see (the walls, else the mesh), an opacity ramp read off the field's
// histogram, unit_distance from the mesh's size, and the walls drawn when there are any.
#include <string>
#include <vector>

#include "ugvr/grid.h"
#include "ugvr/scene.h"
#include "ugvr/surface.h"
#include "ugvr/tet_mesh.h"

namespace ugvr {

// The array the automatic scene renders: the file's active point scalars, else its active cell scalars, else the
// first point array, else the first cell array. `reason` says which of these it was, for the user.
struct FieldChoice {
    std::string name;
    std::string reason;
};
// Throws InputError naming the file when it has no array at all.
FieldChoice chooseField(const RawGrid& grid);

// The box the camera frames: the walls' bounding box when `walls` has triangles, else the mesh's.
Bounds focusBox(const TetMesh& mesh, const SurfaceMesh* walls);

// The mesh's typical cell size: its bounding box's diagonal over the cube root of its tetrahedron count (as
// ParaView's default scalar opacity unit distance), rounded to 3 significant digits.
double autoUnitDistance(const TetMesh& mesh);

// The opacity ramp over [lo, hi] (lo < hi) for the mesh's field, judged on the values inside the sphere the
// camera fits around `focus`, each weighted by the volume it stands for:
//  - transparent over the plateau: the histogram's fullest bin (the dominant value, a flow's freestream) and the
//    fullest neighbours added one by one until the plateau holds kPlateauShare of the volume;
//  - rising on each side to the same peak opacity at lo and at hi, piecewise linearly through a quarter of the
//    peak halfway (about the square of the distance from the plateau, so that the tails stand out);
//  - the peak chosen so that the ramp's mean extinction over the sphere times the sphere's mean chord (4/3 of
//    its radius) is kTargetOpticalDepth: a ray through the focus region keeps about exp(-1) of the light behind.
struct OpacityRampRule {
    static constexpr int kBins = 64;
    static constexpr double kPlateauShare = 0.75;
    static constexpr double kHalfwayShare = 0.25;
    static constexpr double kTargetOpticalDepth = 1.0;
};
std::vector<OpacityPoint> autoOpacityRamp(const TetMesh& mesh, double lo, double hi, const Bounds& focus, double unitDistance);

// The whole automatic scene for `mesh` (its field already chosen) with `colors` over [lo, hi] (lo == hi: the
// field's range; lo > hi is refused). The image is width x height; `walls` (may be null or empty) adds the
// walls as opaque surfaces coloured by the field and frames them.
struct AutoSceneOptions {
    int width = 800, height = 600;
    double lo = 0, hi = 0;
    std::vector<ColorPoint> colors;  // already over [lo, hi]; empty: a grey ramp
};
Scene autoScene(const TetMesh& mesh, const SurfaceMesh* walls, const AutoSceneOptions& options);

} // namespace ugvr
