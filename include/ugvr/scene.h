#pragma once
// The scene file (docs/scene-format.md): camera, transfer function, image size, orbit. Parsing validates every
// key and reports errors by key name.
#include <array>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "ugvr/annotation_spec.h"
#include "ugvr/vec3.h"

namespace ugvr {

struct CameraSpec {
    Vec3 position;
    Vec3 focalPoint;
    Vec3 viewUp{0, 1, 0};
    double viewAngleDeg = 30;
    bool parallel = false;
    double parallelScale = 1;
};

struct ColorPoint {
    double s;
    std::array<double, 3> rgb;
};
struct OpacityPoint {
    double s;
    double a;
};

struct TransferFunctionSpec {
    std::vector<ColorPoint> color;      // sorted by s, at least one
    std::vector<OpacityPoint> opacity;  // sorted by s, at least one, a >= 0
    double unitDistance = 1;
};

// Frames and how the camera moves over them (docs/scene-format.md, "orbit" and "camera_path"): frame k of the
// orbit turns the camera by k x azimuth about view_up (vtkCamera::Azimuth), then by k x elevation about the
// image's horizontal axis (vtkCamera::Elevation); a full turn spreads 360 degrees of azimuth over the frames.
struct OrbitSpec {
    int frames = 1;
    double azimuthDeg = 0;
    double elevationDeg = 0;
    bool fullTurn = false;  // azimuth of frame k = k x 360 / frames (azimuthDeg unused)
};

// One key of a keyframed camera path: the camera at a frame; the frames between keys are interpolated
// (include/ugvr/camera_path.h).
struct CameraKey {
    int frame = 0;
    CameraSpec camera;
};

// Opaque surfaces drawn with the volume (docs/scene-format.md, "surfaces"). Without the key: none.
struct SurfacesSpec {
    enum class Source { None, Walls, Boundary, File, SideSet };
    Source source = Source::None;
    // Source::File: the path, relative paths taken from the scene file's folder; Source::SideSet: what follows
    // "sideset:", the side sets' names or ids separated by commas (sideSetSurface, ugvr/surface.h).
    std::string file;
    bool colorByField = false;  // the transfer function's colour of the field at the hit point
    std::array<double, 3> color{0.85, 0.85, 0.85};
    double ambient = 0.3, diffuse = 0.7;  // shade = colour x min(1, ambient + diffuse |n . d|)
    // "edges": the triangles' edges drawn over the shading, `edgeWidth` pixels wide, antialiased (surfaceEdgeCover).
    bool edges = false;
    std::array<double, 3> edgeColor{0.1, 0.1, 0.1};
    double edgeWidth = 1.0;
};

// How much of a surface pixel the edges cover, from `distance`: the pixel centre's distance in pixels, in the image
// plane, from the nearest edge of the triangle it sees. 1 within half the width, falling to 0 over the next pixel.
[[nodiscard]] inline double surfaceEdgeCover(double distance, double width) {
    const double k = 0.5 * width + 0.5 - distance;
    return k < 0 ? 0 : k > 1 ? 1 : k;
}

// The "colormap" key (docs/scene-format.md): a built-in colour map or a ParaView preset, moved onto `range`
// (else the field's range) by resolveColormap (ugvr/colormap.h) once the mesh is read.
struct ColormapSpec {
    std::string spec;        // as findColormap takes it: "viridis", "FILE.json", "FILE.json:NAME"
    std::string baseFolder;  // relative preset files are taken from here (the scene file's folder)
    std::optional<std::array<double, 2>> range;
    bool opacityFromMap = false;  // resolveColormap took the map's opacity (and takes it again on a new range)
};

// The "nan_color" key (docs/scene-format.md): cells whose field value is NaN (cell data), or which have a vertex
// whose value is NaN (point data), render as homogeneous cells of this colour and opacity (ugvr/nan_color.h)
// instead of being an error.
struct NanColorSpec {
    bool fromColormap = false;          // "preset": the colour map's NanColor, filled in by resolveColormap
    std::array<double, 3> rgb{0, 0, 0};
    double opacity = 1;                 // as an opacity point's value (per unit_distance)
};

struct Scene {
    std::string field;            // may be empty when --field gives it
    int component = -1;           // < 0: single component or magnitude
    int width = 512, height = 512;
    std::array<double, 3> background{0, 0, 0};
    CameraSpec camera;
    TransferFunctionSpec transferFunction;
    OrbitSpec orbit;
    std::vector<CameraKey> cameraPath;  // strictly increasing frames; empty: the orbit moves the camera
    SurfacesSpec surfaces;
    AnnotationSpec annotations;   // legend, title, axes ("legend", "title")
    std::optional<ColormapSpec> colormap;  // when set, transferFunction.color (and maybe .opacity) come from it
    std::optional<NanColorSpec> nanColor;  // unset: a NaN in the field is an error
    std::optional<double> nanSubstitute;   // the value NaN values were replaced by (applyNanColor, ugvr/nan_color.h)
    std::vector<std::string> warnings;  // unknown keys and the like
};

// Largest image ugvr accepts (pixels per side and in total); bigger requests are errors that say so.
inline constexpr int kMaxImageSide = 16384;
inline constexpr long long kMaxImagePixels = 64LL * 1024 * 1024;
// Most frames a scene may ask for (orbit.frames, a camera path's last key + 1): every frame's camera is checked
// before the mesh is read.
inline constexpr int kMaxFrames = 1000000;

// Parses scene JSON text; `name` is used in messages. Throws InputError ("scene.json: key camera.position: ...").
// A scene with a "colormap" has its colours (and maybe its opacity) only after resolveColormap (colormap.h).
Scene parseScene(const std::string& jsonText, const std::string& name);
Scene loadScene(const std::string& path);
// The same from a stream (`--scene -`: the standard input); `name` is used in messages.
Scene loadScene(std::istream& in, const std::string& name);

// Checks the combination of values that only together can be wrong (eye at the focal point, view_up parallel
// to the view direction, image too large). parseScene calls it; call it again after command-line overrides.
void validateScene(const Scene& scene, const std::string& name);

// Parses a `surfaces` value as the scene key and --surfaces take it: "walls", "boundary", "none",
// "sideset:NAME[,NAME...]" (into `file`) or a file path (relative paths against `baseFolder`). Throws InputError.
SurfacesSpec::Source parseSurfaceSource(const std::string& value, const std::string& baseFolder, std::string& file);

// The camera of frame k of the orbit: turned by k x azimuth about view_up through the focal point (VTK Azimuth).
CameraSpec orbitCamera(const CameraSpec& camera, double azimuthDeg, int frame);

} // namespace ugvr
