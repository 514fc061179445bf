#pragma once
// NaN values of the rendered field drawn in a colour instead of being an error (docs/scene-format.md,
// "nan_color"). The model: a tetrahedron is a NaN cell when its cell value is NaN (cell data) or any of its
// four vertex values is NaN (point data); a NaN cell is homogeneous, of the NaN colour and the NaN opacity
// (an opacity point's value, per unit_distance), whatever its neighbours hold. It is made exact for every
// renderer (the fast pipeline, the reference ray caster, the distributed one, surfaces coloured by field)
// by changing the data, not the renderers: NaN values become one finite value above the field and every
// transfer-function point, where the transfer function is given a constant piece of the NaN colour and
// opacity; the vertices of NaN cells are copies with that value, so finite neighbours keep their own.
#include <cstddef>
#include <string>

#include "ugvr/scene.h"
#include "ugvr/tet_mesh.h"

namespace ugvr {

// "R,G,B" or "R,G,B,A" (components in 0..1, A >= 0) or "preset" (the colour map's NanColor), as
// --nan-color takes it. Throws UsageError naming `what`.
NanColorSpec parseNanColor(const std::string& text, const std::string& what);

// The value NaN values are replaced by: above `dataHi` and above every point of `tf` by the span of both (a
// jump to the NaN piece halfway), so that no finite value, float-rounded, reaches the NaN piece. The same on
// every process given the same arguments.
double nanSubstitute(const TransferFunctionSpec& tf, double dataLo, double dataHi);

// The NaN cells of `mesh` made homogeneous at `substitute`: cell data replaced in place; for point data every
// vertex of a NaN cell replaced by a copy (appended in increasing index order, so that the vertex order on
// faces shared with finite cells is unchanged) holding `substitute`, and NaN points no cell uses any more set
// to it too. The scalar range stays the finite values'. Returns the number of NaN cells.
std::size_t replaceNanValues(TetMesh& mesh, double substitute);

// When scene.nanColor is set: resolves it (a "preset" left unresolved is an InputError), replaces the mesh's
// NaN values over [mesh.scalarMin, mesh.scalarMax] and records the substitute (Scene::nanSubstitute).
// Returns the number of NaN cells.
std::size_t applyNanColor(TetMesh& mesh, Scene& scene);

// The transfer function the renderers take: scene.transferFunction, with the NaN piece above
// scene.nanSubstitute when set. (scene.transferFunction itself stays without it, for the legend.)
TransferFunctionSpec renderedTransferFunction(const Scene& scene);

} // namespace ugvr
