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
                  : s.source == Source::SideSet  ? "sideset:" + s.file
                                                 : std::string("none");
    j["color"] = s.colorByField ? ordered("field") : rgb(s.color);
    j["ambient"] = s.ambient;
    j["diffuse"] = s.diffuse;
    if (s.edges) {
        j["edges"]["color"] = rgb(s.edgeColor);
        j["edges"]["width"] = s.edgeWidth;
    }
    return j;
}

ordered orbitJson(const OrbitSpec& o) {
    ordered j;
    j["frames"] = o.frames;
    if (o.fullTurn) j["full_turn"] = true;
    else j["azimuth_deg"] = o.azimuthDeg;
    if (o.elevationDeg != 0) j["elevation_deg"] = o.elevationDeg;
    return j;
}

ordered cameraPathJson(const std::vector<CameraKey>& keys) {
    ordered path = ordered::array();
    for (const CameraKey& k : keys) {
        ordered key;
        key["frame"] = k.frame;
        for (auto& [name, value] : cameraJson(k.camera).items()) key[name] = value;
        path.push_back(key);
    }
    return path;
}

const char* legendPositionName(LegendSpec::Position p) {
    switch (p) {
    case LegendSpec::Position::Right: return "right";
    case LegendSpec::Position::Left: return "left";
    case LegendSpec::Position::Top: return "top";
    case LegendSpec::Position::Bottom: return "bottom";
    case LegendSpec::Position::Auto: break;
    }
    return "auto";
}

ordered legendJson(const LegendSpec& l) {
    ordered j;
    j["position"] = legendPositionName(l.position);
    if (!l.title.empty()) j["title"] = l.title;
    j["format"] = l.format;
    j["ticks"] = l.ticks;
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
    if (!scene.cameraPath.empty())
        j["camera_path"] = cameraPathJson(scene.cameraPath);
    else if (scene.orbit.frames != 1 || scene.orbit.azimuthDeg != 0 || scene.orbit.elevationDeg != 0 || scene.orbit.fullTurn)
        j["orbit"] = orbitJson(scene.orbit);
    if (scene.surfaces.source != SurfacesSpec::Source::None) j["surfaces"] = surfacesJson(scene.surfaces);
    if (scene.annotations.legend.enabled) j["legend"] = legendJson(scene.annotations.legend);
    if (!scene.annotations.title.empty()) j["title"] = scene.annotations.title;
    if (scene.annotations.axes) j["axes"] = true;
    if (scene.nanColor && !scene.nanColor->fromColormap) {
        const NanColorSpec& n = *scene.nanColor;
        ordered c = rgb(n.rgb);
        if (n.opacity != 1) c.push_back(n.opacity);
        j["nan_color"] = c;
    }
    return j.dump(1) + "\n";
}

} // namespace ugvr
