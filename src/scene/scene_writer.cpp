// Scene-file JSON from a Scene (include/ugvr/scene_writer.h). nlohmann's number output round-trips doubles.
#include "ugvr/scene_writer.h"

#include <filesystem>

#include <nlohmann/json.hpp>

namespace ugvr {
namespace {

using ordered = nlohmann::ordered_json;

ordered vec(const Vec3& v) { return ordered::array({v.x, v.y, v.z}); }
ordered rgb(const std::array<double, 3>& c) { return ordered::array({c[0], c[1], c[2]}); }

ordered cameraJson(const CameraSpec& c) {
    ordered j;
    j["position"] = vec(c.position);
    j["focal_point"] = vec(c.focalPoint);
    j["view_up"] = vec(c.viewUp);
    j["view_angle_deg"] = c.viewAngleDeg;
    if (c.parallel) j["parallel"] = true;
    j["parallel_scale"] = c.parallelScale;
    return j;
}

ordered transferFunctionJson(const TransferFunctionSpec& tf) {
    ordered color = ordered::array(), opacity = ordered::array();
    for (const ColorPoint& p : tf.color) color.push_back({p.s, p.rgb[0], p.rgb[1], p.rgb[2]});
    for (const OpacityPoint& p : tf.opacity) opacity.push_back({p.s, p.a});
    ordered j;
    j["color_points"] = color;
    j["opacity_points"] = opacity;
    j["unit_distance"] = tf.unitDistance;
    return j;
}

ordered surfacesJson(const SurfacesSpec& s) {
    using Source = SurfacesSpec::Source;
    ordered j;
    // A file is written as an absolute path: the scene file may be read from another folder.
    j["source"] = s.source == Source::Walls      ? std::string("walls")
                  : s.source == Source::Boundary ? std::string("boundary")
                  : s.source == Source::File     ? std::filesystem::absolute(s.file).lexically_normal().string()
                                                 : std::string("none");
    j["color"] = s.colorByField ? ordered("field") : rgb(s.color);
    j["ambient"] = s.ambient;
    j["diffuse"] = s.diffuse;
    return j;
}

} // namespace

std::string sceneToJson(const Scene& scene) {
    ordered j;
    j["field"] = scene.field;
    if (scene.component >= 0) j["component"] = scene.component;
    j["width"] = scene.width;
    j["height"] = scene.height;
    j["background"] = rgb(scene.background);
    j["camera"] = cameraJson(scene.camera);
    j["transfer_function"] = transferFunctionJson(scene.transferFunction);
    if (scene.orbit.frames != 1 || scene.orbit.azimuthDeg != 0)
        j["orbit"] = {{"frames", scene.orbit.frames}, {"azimuth_deg", scene.orbit.azimuthDeg}};
    if (scene.surfaces.source != SurfacesSpec::Source::None) j["surfaces"] = surfacesJson(scene.surfaces);
    return j.dump(1) + "\n";
}

} // namespace ugvr
