#pragma once
// Warnings that explain an empty or flat picture (docs/scene-format.md, "Warnings"): one line each, naming the
// fix. The checks are cheap next to a frame: a pass over the field's values, one over the mesh's boundary faces,
// one over the image.
#include <string>
#include <vector>

#include "ugvr/image.h"
#include "ugvr/scene.h"
#include "ugvr/surface.h"
#include "ugvr/tet_mesh.h"

namespace ugvr {

struct SceneCheckLimits {
    static constexpr double kZeroOpacityShare = 0.99;   // of the field's values where the opacity is zero
    static constexpr double kInRangeShare = 0.01;       // of the field's values inside the transfer function's range
    static constexpr double kBackgroundShare = 0.99;    // of the image's pixels left background
    static constexpr double kFirstCellOpaqueShare = 0.5;  // of the boundary's area opaque within its first cell
    static constexpr double kOpaque = 0.99;             // the opacity that counts as opaque
};

// The transfer function against the field's values: its opacity zero over more than kZeroOpacityShare of them,
// or its points' range holding fewer than kInRangeShare of them (a flat colour).
std::vector<std::string> checkTransferFunction(const TetMesh& mesh, const TransferFunctionSpec& tf);

// Whether the rays stop in the first cell they enter. Measured on the mesh, not the image, so that it costs no
// counter in the renderer's inner loops: over the mesh's boundary faces, weighted by their area (which is, averaged
// over view directions, the share of the screen they cover), the share whose first cell is opaque: the
// opacity 1 - exp(-tau h / unit_distance) with tau the extinction of the field's value at the face (for point data
// the mean of its corners') and h the height of a regular tetrahedron on that face. More than
// kFirstCellOpaqueShare: a warning, since the image then shows only the volume's skin.
std::vector<std::string> checkFirstCellOpacity(const TetMesh& mesh, const TransferFunctionSpec& tf);
// The same, given the mesh's boundary (extractBoundary(mesh, BoundaryFaces::All)) when it is at hand already.
std::vector<std::string> checkFirstCellOpacity(const SurfaceMesh& boundary, const TransferFunctionSpec& tf);
// The same measure, for tests and the documentation's figures.
double firstCellOpaqueShare(const TetMesh& mesh, const TransferFunctionSpec& tf);
double firstCellOpaqueShare(const SurfaceMesh& boundary, const TransferFunctionSpec& tf);

// The rendered frame: more than kBackgroundShare of its pixels background (opacity below half an 8-bit step).
std::vector<std::string> checkImage(const Image& image);
double backgroundShare(const Image& image);

} // namespace ugvr
