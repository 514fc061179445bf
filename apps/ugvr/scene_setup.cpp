// The scene of `ugvr render` and `ugvr scene` (scene_setup.h).
#include "scene_setup.h"
#include "annotation_options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "input_checks.h"
#include "nan_color_option.h"
#include "render_args.h"
#include "ugvr/auto_scene.h"
#include "ugvr/camera_fit.h"
#include "ugvr/colormap.h"
#include "ugvr/nan_color.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"
#include "ugvr/paraview_camera.h"
#include "ugvr/scene_checks.h"
#include "ugvr/surface.h"

namespace ugvr::cli {
namespace {

void printWarnings(const std::vector<std::string>& warnings) {
    for (const std::string& w : warnings) std::fprintf(stderr, "ugvr: warning: %s\n", w.c_str());
}

// --component N|magnitude; -2 when not given.
int parseComponent(const std::string& text) {
    if (text.empty()) return -2;
    if (text == "magnitude") return -1;
    char extra = 0;
    int c = -1;
    if (std::sscanf(text.c_str(), "%d%c", &c, &extra) != 1 || c < 0)
        throw UsageError("--component " + text + ": expected a component index (0, 1, ...) or magnitude");
    return c;
}

// --range MIN,MAX; false when not given (or per-step: each time step's own range, which a single step has anyway).
bool parseRange(const std::string& text, double& lo, double& hi) {
    if (text.empty() || text == "per-step") return false;
    char extra = 0;
    if (std::sscanf(text.c_str(), "%lf,%lf%c", &lo, &hi, &extra) != 2 || !std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
        throw UsageError("--range " + text + ": expected MIN,MAX with MIN < MAX, both finite, or per-step");
    return true;
}

// A transfer function's points moved linearly from their own span onto [lo, hi] (--range over a scene).
template <class Point>
void rescalePoints(std::vector<Point>& points, double from0, double from1, double lo, double hi) {
    for (Point& p : points) p.s = from1 > from0 ? lo + (p.s - from0) * (hi - lo) / (from1 - from0) : lo;
}

// --range and --colormap over a scene's transfer function.
void applyColorOptions(const RenderArgs& a, double lo, double hi, TransferFunctionSpec& tf) {
    const bool ranged = parseRange(a.look.range, lo, hi);
    if (ranged) {
        const double from0 = std::min(tf.color.front().s, tf.opacity.front().s);
        const double from1 = std::max(tf.color.back().s, tf.opacity.back().s);
        rescalePoints(tf.color, from0, from1, lo, hi);
        rescalePoints(tf.opacity, from0, from1, lo, hi);
    }
    if (!a.look.colormap.empty()) tf.color = colormapColors(a.look.colormap, lo, hi);
}

// --view, --zoom, --azimuth, --elevation over the camera (in that order, as one would in ParaView).
void applyCameraOptions(const RenderArgs& a, const TetMesh& mesh, const SurfaceMesh& boundary, const SurfaceMesh* walls,
                        Scene& scene) {
    if (!a.look.view.empty()) {
        const AxisView view = parseAxisView(a.look.view, "--view");
        std::unique_ptr<SurfaceMesh> own;
        if (!walls) {
            own = std::make_unique<SurfaceMesh>(wallsOf(boundary, mesh.bounds));
            walls = own.get();
        }
        const bool parallel = scene.camera.parallel;
        scene.camera = fitCamera(focusBox(mesh, walls), view, scene.width, scene.height, scene.camera.viewAngleDeg);
        scene.camera.parallel = parallel;
    }
    zoomCamera(scene.camera, a.look.zoom);
    azimuthCamera(scene.camera, a.look.azimuth);
    elevationCamera(scene.camera, a.look.elevation);
}

Scene automaticScene(const RenderArgs& a, const TetMesh& mesh, const SurfaceMesh& boundary, const Scene& given,
                     const FieldRange& range) {
    const SurfaceMesh walls = wallsOf(boundary, mesh.bounds);
    AutoSceneOptions o;
    if (a.width) o.width = a.width;
    if (a.height) o.height = a.height;
    o.lo = range[0];
    o.hi = range[1];
    parseRange(a.look.range, o.lo, o.hi);
    o.colors = colormapColors(a.look.colormap, o.lo, o.hi);
    Scene scene = autoScene(mesh, &walls, o);
    scene.component = given.component;
    scene.orbit = given.orbit;
    scene.annotations = given.annotations;
    // --surfaces and --surface-color over the automatic choice.
    applySurfaceOverrides(a.surfaces, a.surfaceColor, a.surfaceEdges, scene.surfaces);
    if (!a.camera.empty()) scene.camera = loadParaViewCamera(a.camera);
    applyCameraOptions(a, mesh, boundary, &walls, scene);
    return scene;
}

} // namespace

void addSceneOptions(CLI::App& cmd, RenderArgs& a) {
    cmd.add_option("--component", a.look.component, "component of a multi-component field: an index (0, 1, ...) or magnitude (default)");
    cmd.add_option("--view", a.look.view,
                   "camera fitted to the walls (or the mesh) from an axis: +x, -x, +y, -y, +z, -z, or iso (the "
                   "three-quarter view of the automatic scene)")
        ->check(CLI::IsMember({"+x", "-x", "+y", "-y", "+z", "-z", "iso"}));
    cmd.add_option("--zoom", a.look.zoom, "magnify the camera by this factor (vtkCamera::Zoom: the view angle divided by it)");
    cmd.add_option("--azimuth", a.look.azimuth, "turn the camera about view_up through the focal point by DEG (vtkCamera::Azimuth)");
    cmd.add_option("--elevation", a.look.elevation,
                   "raise the camera by DEG about the image's horizontal axis through the focal point (vtkCamera::Elevation)");
    cmd.add_option("--range", a.look.range,
                   "MIN,MAX: the transfer function over this range (default: the field's range, over all steps with "
                   "--time all; over a scene: its points moved onto it); per-step: with --time all, each step's own range");
    cmd.add_option("--colormap", a.look.colormap, "the colours of a built-in colormap over the range");
    cmd.add_option("--nan-color", a.look.nanColor,
                   "R,G,B[,A] (0..1; A an opacity as in opacity_points, default 1) or preset (the colour map's NanColor): "
                   "cells with a NaN value (cell data) or a NaN vertex (point data) render as homogeneous cells of this "
                   "colour instead of being an error");
}

Scene sceneBeforeMesh(const RenderArgs& a) {
    Scene scene;
    if (!a.scene.empty()) {
        scene = loadSceneArgument(a.scene);
        printWarnings(scene.warnings);
        applySceneOverrides(a, scene);
        applySurfaceOverrides(a.surfaces, a.surfaceColor, a.surfaceEdges, scene.surfaces);
    } else {
        scene.field = a.field;
        applyAnnotationOptions(a.annotation, scene);
        if (a.width) scene.width = a.width;
        if (a.height) scene.height = a.height;
        applyCameraPathOverrides(a, scene);
        if (a.frames) scene.orbit.frames = a.frames;
        checkOneFrameForStdout(a, scene);
    }
    if (const int c = parseComponent(a.look.component); c != -2) scene.component = c;
    // Their errors before the mesh is read.
    if (!(a.look.zoom > 0) || !std::isfinite(a.look.zoom)) throw UsageError("--zoom: expected a factor > 0");
    double lo = 0, hi = 0;
    parseRange(a.look.range, lo, hi);
    if (!a.look.colormap.empty()) (void)colormapColors(a.look.colormap, 0, 1);
    return scene;
}

FieldSelection meshFieldSelection(const RenderArgs& a, const RawGrid& grid, Scene& scene) {
    if (!a.scene.empty()) {
        applyNanColorOption(a, scene, false);
        return FieldSelection{scene.field, scene.component, scene.nanColor.has_value()};
    }
    std::string field = a.field;
    if (field.empty()) {
        const FieldChoice choice = chooseField(grid);
        field = choice.name;
        if (!a.quiet)
            std::fprintf(stderr, "ugvr: field '%s' (%s); --field NAME renders another\n", field.c_str(), choice.reason.c_str());
    }
    return FieldSelection{field, scene.component, !a.look.nanColor.empty()};
}

bool sceneOverBoundary(const RenderArgs& a, TetMesh& mesh, const SurfaceMesh& boundary, Scene& scene,
                       const std::optional<FieldRange>& fieldRange) {
    const FieldRange range = fieldRange.value_or(FieldRange{mesh.scalarMin, mesh.scalarMax});
    if (!a.scene.empty()) {
        resolveColormap(scene, range[0], range[1]);  // the scene's colormap over the field's range
        applyColorOptions(a, range[0], range[1], scene.transferFunction);
        applyCameraOptions(a, mesh, boundary, nullptr, scene);
        validateScene(scene, a.scene);
    } else {
        scene = automaticScene(a, mesh, boundary, scene, range);
        validateScene(scene, "the automatic scene");
    }
    printWarnings(checkTransferFunction(mesh, scene.transferFunction));
    printWarnings(checkFirstCellOpacity(boundary, scene.transferFunction));
    if (a.scene.empty()) applyNanColorOption(a, scene, true);
    return applyNanColor(mesh, scene) > 0;
}

void sceneOverMesh(const RenderArgs& a, TetMesh& mesh, Scene& scene, const std::optional<FieldRange>& fieldRange,
                   std::optional<SurfaceMesh>* keptBoundary) {
    // Matched once: the automatic camera's walls, --view's and the first-cell check all come from it.
    SurfaceMesh boundary = mesh.tets.empty() ? SurfaceMesh{} : extractBoundary(mesh, BoundaryFaces::All);
    const bool fieldChanged = sceneOverBoundary(a, mesh, boundary, scene, fieldRange);  // the boundary's field is stale then
    using Source = SurfacesSpec::Source;
    const bool surfacesFromMesh = scene.surfaces.source == Source::Walls || scene.surfaces.source == Source::Boundary;
    if (keptBoundary && surfacesFromMesh && !fieldChanged) *keptBoundary = std::move(boundary);
}

TetMesh meshAndScene(const RenderArgs& a, const RawGrid& grid, Scene& scene, const std::optional<FieldRange>& fieldRange,
                     std::optional<SurfaceMesh>* keptBoundary) {
    TetMesh mesh = buildTetMesh(grid, meshFieldSelection(a, grid, scene));
    sceneOverMesh(a, mesh, scene, fieldRange, keptBoundary);
    return mesh;
}

bool explicitRange(const RenderArgs& a) {
    double lo = 0, hi = 0;
    return parseRange(a.look.range, lo, hi);
}

void warnAboutFrame(const Image& image) { printWarnings(checkImage(image)); }

} // namespace ugvr::cli
