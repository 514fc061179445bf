// Scenes (ugvr::Scene) with their camera and orbit, the automatic scene, camera helpers and colour maps.
#include <cmath>

#include <pybind11/stl.h>

#include "bindings.h"
#include "ugvr/auto_scene.h"
#include "ugvr/camera_fit.h"
#include "ugvr/camera_path.h"
#include "ugvr/colormap.h"
#include "ugvr/error.h"
#include "ugvr/scene_checks.h"
#include "ugvr/scene_writer.h"
#include "ugvr/surface.h"

namespace ugvr::python {
namespace {

using Triple = std::array<double, 3>;
Triple toTriple(const Vec3& v) { return {v.x, v.y, v.z}; }
Vec3 toVec3(const Triple& t) { return {t[0], t[1], t[2]}; }

py::dict transferFunctionDict(const TransferFunctionSpec& tf) {
    py::list color, opacity;
    for (const ColorPoint& p : tf.color) color.append(py::make_tuple(p.s, p.rgb[0], p.rgb[1], p.rgb[2]));
    for (const OpacityPoint& p : tf.opacity) opacity.append(py::make_tuple(p.s, p.a));
    py::dict d;
    d["color"] = color;
    d["opacity"] = opacity;
    d["unit_distance"] = tf.unitDistance;
    return d;
}

// As the scene file's transfer_function takes it, checked there by validateScene's rules (sortedness, a >= 0) when
// the scene is rendered; here only the shapes.
TransferFunctionSpec transferFunctionFrom(const std::vector<std::array<double, 4>>& color,
                                          const std::vector<std::array<double, 2>>& opacity, double unitDistance) {
    TransferFunctionSpec tf;
    for (const auto& c : color) tf.color.push_back({c[0], {c[1], c[2], c[3]}});
    for (const auto& o : opacity) tf.opacity.push_back({o[0], o[1]});
    tf.unitDistance = unitDistance;
    return tf;
}

std::string surfaceSourceName(const SurfacesSpec& s) {
    switch (s.source) {
    case SurfacesSpec::Source::None: return "none";
    case SurfacesSpec::Source::Walls: return "walls";
    case SurfacesSpec::Source::Boundary: return "boundary";
    case SurfacesSpec::Source::File: return s.file;
    case SurfacesSpec::Source::SideSet: return "sideset:" + s.file;
    }
    return "none";
}

// The automatic scene for `prepared` with the options of `ugvr scene` (apps/ugvr/scene_setup.cpp, automaticScene).
Scene automaticScene(const PreparedMesh& prepared, int width, int height, std::optional<std::array<double, 2>> range,
                     const std::string& colormap, const std::string& view, double zoom, double azimuth, double elevation) {
    const TetMesh& mesh = prepared.mesh;
    if (!(zoom > 0) || !std::isfinite(zoom)) throw UsageError("zoom: expected a factor > 0");
    if (range && !((*range)[0] < (*range)[1] && std::isfinite((*range)[0]) && std::isfinite((*range)[1])))
        throw UsageError("range: expected (min, max) with min < max, both finite");
    py::gil_scoped_release release;
    const SurfaceMesh walls = extractBoundary(mesh, BoundaryFaces::Walls);
    AutoSceneOptions o;
    if (width) o.width = width;
    if (height) o.height = height;
    o.lo = range ? (*range)[0] : mesh.scalarMin;
    o.hi = range ? (*range)[1] : mesh.scalarMax;
    o.colors = colormapColors(colormap, o.lo, o.hi);
    Scene scene = autoScene(mesh, &walls, o);
    scene.component = prepared.component;
    if (!view.empty()) {
        const bool parallel = scene.camera.parallel;
        scene.camera = fitCamera(focusBox(mesh, &walls), parseAxisView(view, "view"), scene.width, scene.height,
                                 scene.camera.viewAngleDeg);
        scene.camera.parallel = parallel;
    }
    zoomCamera(scene.camera, zoom);
    azimuthCamera(scene.camera, azimuth);
    elevationCamera(scene.camera, elevation);
    validateScene(scene, "the automatic scene");
    return scene;
}

void fitScene(Scene& scene, const PreparedMesh& prepared, const std::string& view) {
    const SurfaceMesh walls = extractBoundary(prepared.mesh, BoundaryFaces::Walls);
    const bool parallel = scene.camera.parallel;
    scene.camera = fitCamera(focusBox(prepared.mesh, &walls), parseAxisView(view, "view"), scene.width, scene.height,
                             scene.camera.viewAngleDeg);
    scene.camera.parallel = parallel;
}

void checkSide(int pixels, const char* what) {
    if (pixels < 1 || pixels > kMaxImageSide)
        throw UsageError(std::string(what) + " " + std::to_string(pixels) + ": expected 1.." + std::to_string(kMaxImageSide));
}

py::dict colormapDict(const std::string& name) {
    const Colormap map = findColormap(name);
    TransferFunctionSpec tf;
    tf.color = map.color;
    tf.opacity = map.opacity;
    py::dict d = transferFunctionDict(tf);
    d.attr("pop")("unit_distance");
    d["name"] = map.name;
    d["nan_color"] = map.nanColor ? py::cast(*map.nanColor) : py::none();
    return d;
}

void bindCamera(py::module_& m) {
    py::class_<CameraSpec>(m, "Camera", "A camera as the scene file's \"camera\" holds it (vtkCamera's terms).")
        .def(py::init<>())
        .def_property("position", [](const CameraSpec& c) { return toTriple(c.position); },
                      [](CameraSpec& c, const Triple& t) { c.position = toVec3(t); })
        .def_property("focal_point", [](const CameraSpec& c) { return toTriple(c.focalPoint); },
                      [](CameraSpec& c, const Triple& t) { c.focalPoint = toVec3(t); })
        .def_property("view_up", [](const CameraSpec& c) { return toTriple(c.viewUp); },
                      [](CameraSpec& c, const Triple& t) { c.viewUp = toVec3(t); })
        .def_readwrite("view_angle", &CameraSpec::viewAngleDeg, "vertical view angle in degrees (perspective)")
        .def_readwrite("parallel", &CameraSpec::parallel)
        .def_readwrite("parallel_scale", &CameraSpec::parallelScale)
        .def("zoom", [](CameraSpec& c, double f) { zoomCamera(c, f); }, "vtkCamera::Zoom: > 1 magnifies")
        .def("azimuth", [](CameraSpec& c, double d) { azimuthCamera(c, d); }, "vtkCamera::Azimuth, degrees")
        .def("elevation", [](CameraSpec& c, double d) { elevationCamera(c, d); }, "vtkCamera::Elevation, degrees")
        .def("__repr__", [](const CameraSpec& c) {
            return "Camera(position=" + py::repr(py::cast(toTriple(c.position))).cast<std::string>() +
                   ", focal_point=" + py::repr(py::cast(toTriple(c.focalPoint))).cast<std::string>() +
                   ", view_up=" + py::repr(py::cast(toTriple(c.viewUp))).cast<std::string>() + ")";
        });
    py::class_<OrbitSpec>(m, "Orbit", "Frames and how the camera moves over them (the scene's \"orbit\").")
        .def(py::init<>())
        .def_readwrite("frames", &OrbitSpec::frames)
        .def_readwrite("azimuth", &OrbitSpec::azimuthDeg, "degrees per frame")
        .def_readwrite("elevation", &OrbitSpec::elevationDeg, "degrees per frame")
        .def_readwrite("full_turn", &OrbitSpec::fullTurn, "frame k turned by k x 360 / frames (azimuth unused)");
}

} // namespace

Scene sceneForMesh(const Scene& given, const TetMesh& mesh, const std::string& name, std::vector<std::string>& warnings) {
    Scene scene = given;
    if (scene.transferFunction.color.empty() && !scene.colormap)
        throw InputError(name + ": key transfer_function: the scene has no colours: set transfer_function or colormap, or "
                                "start from Scene.auto(mesh)");
    resolveColormap(scene, mesh.scalarMin, mesh.scalarMax);
    if (scene.transferFunction.opacity.empty())
        throw InputError(name + ": key transfer_function: the scene has no opacity points");
    // As `ugvr render --scene` applies --zoom, --azimuth and --elevation (1, 0, 0 when not given) over every scene.
    zoomCamera(scene.camera, 1);
    azimuthCamera(scene.camera, 0);
    elevationCamera(scene.camera, 0);
    validateScene(scene, name);
    validateFrameCameras(scene, name);
    warnings = checkTransferFunction(mesh, scene.transferFunction);
    for (std::string& w : checkFirstCellOpacity(mesh, scene.transferFunction)) warnings.push_back(std::move(w));
    return scene;
}

void bindScene(py::module_& m) {
    bindCamera(m);
    py::class_<Scene>(m, "Scene", py::dynamic_attr())
        .def(py::init<>())
        .def("_set_json", [](Scene& s, const std::string& text, const std::string& name) { s = parseScene(text, name); })
        .def("_load", [](Scene& s, const std::string& path) { s = loadScene(path); })
        .def("_copy_from", [](Scene& s, const Scene& other) { s = other; })
        .def("to_json", [](const Scene& s) { return sceneToJson(s); }, "The scene as scene-file JSON (what `ugvr scene` prints).")
        .def_readwrite("field", &Scene::field)
        .def_readwrite("component", &Scene::component, "component of a vector field; -1: magnitude (or the only one)")
        .def_property("width", [](const Scene& s) { return s.width; }, [](Scene& s, int w) { checkSide(w, "width"); s.width = w; })
        .def_property("height", [](const Scene& s) { return s.height; }, [](Scene& s, int h) { checkSide(h, "height"); s.height = h; })
        .def_readwrite("background", &Scene::background)
        .def_property("camera", [](Scene& s) -> CameraSpec& { return s.camera; },
                      [](Scene& s, const CameraSpec& c) { s.camera = c; }, py::return_value_policy::reference_internal)
        .def_property("orbit", [](Scene& s) -> OrbitSpec& { return s.orbit; },
                      [](Scene& s, const OrbitSpec& o) { s.orbit = o; }, py::return_value_policy::reference_internal)
        .def_property_readonly("has_camera_path", [](const Scene& s) { return !s.cameraPath.empty(); })
        .def_property_readonly("frames", [](const Scene& s) { return s.orbit.frames; })
        .def_property_readonly("warnings", [](const Scene& s) { return s.warnings; })
        .def_property_readonly("_transfer_function", [](const Scene& s) { return transferFunctionDict(s.transferFunction); })
        .def("_set_transfer_function",
             [](Scene& s, const std::vector<std::array<double, 4>>& color, const std::vector<std::array<double, 2>>& opacity,
                double unitDistance) {
                 s.transferFunction = transferFunctionFrom(color, opacity, unitDistance);
                 s.colormap.reset();
             })
        .def_property_readonly("_colormap", [](const Scene& s) -> py::object {
            if (!s.colormap) return py::none();
            return py::make_tuple(s.colormap->spec, s.colormap->range ? py::cast(*s.colormap->range) : py::none());
        })
        .def("_set_colormap",
             [](Scene& s, const std::string& name, std::optional<std::array<double, 2>> range) {
                 (void)findColormap(name);  // an unknown name now, not at the first render
                 s.colormap = ColormapSpec{name, ".", range, false};
             })
        .def_property("surfaces", [](const Scene& s) { return surfaceSourceName(s.surfaces); },
                      [](Scene& s, const std::string& v) { s.surfaces.source = parseSurfaceSource(v, "", s.surfaces.file); })
        .def_property("surface_color",
                      [](const Scene& s) -> py::object {
                          return s.surfaces.colorByField ? py::object(py::str("field")) : py::cast(s.surfaces.color);
                      },
                      [](Scene& s, const py::object& v) {
                          if (py::isinstance<py::str>(v) && v.cast<std::string>() == "field") {
                              s.surfaces.colorByField = true;
                              return;
                          }
                          const Triple rgb = v.cast<Triple>();
                          for (double c : rgb)
                              if (!(c >= 0 && c <= 1)) throw UsageError("surface_color: expected (r, g, b) in [0, 1] or \"field\"");
                          s.surfaces.color = rgb;
                          s.surfaces.colorByField = false;
                      })
        .def_property("legend", [](const Scene& s) { return s.annotations.legend.enabled; },
                      [](Scene& s, bool on) { s.annotations.legend.enabled = on; })
        .def_property("title", [](const Scene& s) { return s.annotations.title; },
                      [](Scene& s, const std::string& t) { s.annotations.title = t; })
        .def_property("axes", [](const Scene& s) { return s.annotations.axes; }, [](Scene& s, bool on) { s.annotations.axes = on; })
        .def("_frame_camera", [](const Scene& s, int k) { return frameCamera(s, k); })
        .def("_fit", &fitScene);
    m.def("auto_scene", &automaticScene, py::arg("mesh"), py::arg("width") = 0, py::arg("height") = 0,
          py::arg("range") = py::none(), py::arg("colormap") = "", py::arg("view") = "", py::arg("zoom") = 1.0,
          py::arg("azimuth") = 0.0, py::arg("elevation") = 0.0);
    m.def("colormap", &colormapDict);
    m.def("colormap_names", &builtinColormapNames);
}

} // namespace ugvr::python
