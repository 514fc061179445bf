#pragma once
// The scene `ugvr render` and `ugvr scene` use: the scene file with the command line over it, or, without
// --scene, the automatic scene chosen from the mesh (docs/scene-format.md, "The automatic scene"). Since the
// automatic scene needs the mesh, it is settled in two steps: what the arguments alone decide, then the rest
// once the grid is read.
#include <array>
#include <optional>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "ugvr/grid.h"
#include "ugvr/image.h"
#include "ugvr/scene.h"
#include "ugvr/surface.h"
#include "ugvr/tet_mesh.h"

namespace ugvr::cli {

// --field, --component, --view, --zoom, --azimuth, --elevation, --range, --colormap, --width, --height, --frames,
// --surfaces and --surface-color: the options that shape the scene, shared by `render` and `scene`.
void addSceneOptions(CLI::App& cmd, RenderArgs& a);

// Before the mesh is read: the scene file (its warnings printed) with --width, --height, --frames, --field and
// the surfaces' options over it; without --scene, an empty scene holding only those. The input file is checked.
Scene sceneBeforeMesh(const RenderArgs& a);

// Once the grid is read: the mesh with the scene's field (chosen and reported on stderr for the automatic
// scene), the automatic scene when there is no --scene, the camera and colour options applied, the scene
// validated, and the transfer function's warnings printed (unless `quiet`, which keeps only the warnings).
// `fieldRange`, when given, stands for the field's range wherever the scene is built over it (the automatic
// transfer function, a scene's colormap, --colormap): a time series' range over all its steps.
using FieldRange = std::array<double, 2>;
// `keptBoundary`, when given, receives the mesh's boundary matched for the scene's checks if the scene's surfaces are
// the walls or the boundary (and no NaN value was replaced since), for loadSurfaces to take them from.
TetMesh meshAndScene(const RenderArgs& a, const RawGrid& grid, Scene& scene, const std::optional<FieldRange>& fieldRange = {},
                     std::optional<SurfaceMesh>* keptBoundary = nullptr);
// meshAndScene in two parts, for a time step whose mesh is kept and only its field replaced: the field the mesh is
// built with (the automatic scene's choice reported), then the scene settled over the mesh with that field.
FieldSelection meshFieldSelection(const RenderArgs& a, const RawGrid& grid, Scene& scene);
void sceneOverMesh(const RenderArgs& a, TetMesh& mesh, Scene& scene, const std::optional<FieldRange>& fieldRange = {},
                   std::optional<SurfaceMesh>* keptBoundary = nullptr);
// sceneOverMesh on a boundary matched already (extractBoundary(mesh, BoundaryFaces::All) with the mesh's field;
// an empty one for a mesh without tetrahedra), as a time step on a kept mesh has it. Returns whether NaN values of
// the field were replaced (applyNanColor): the boundary's field is stale then.
bool sceneOverBoundary(const RenderArgs& a, TetMesh& mesh, const SurfaceMesh& boundary, Scene& scene,
                       const std::optional<FieldRange>& fieldRange = {});
// --range MIN,MAX was given (not per-step): it, not the field's range, decides the transfer function.
bool explicitRange(const RenderArgs& a);

// After the first frame: the image's warning (more than 99 % background), if any.
void warnAboutFrame(const Image& image);

} // namespace ugvr::cli
