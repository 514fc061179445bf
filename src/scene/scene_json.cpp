// Scene file parsing (docs/scene-format.md). Every value is checked for type and range, and an error names the
// key, so that a user can find the mistake without reading the source.
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "ugvr/colormap.h"
#include "ugvr/camera_path.h"
#include "ugvr/error.h"
#include "ugvr/scene.h"

namespace ugvr {
namespace {

using nlohmann::json;

constexpr std::size_t kMaxSceneBytes = 16u << 20;

class SceneReader {
public:
    explicit SceneReader(std::string name) : name_(std::move(name)) {}

    [[noreturn]] void fail(const std::string& key, const std::string& what) const {
        throw InputError(name_ + ": key " + key + ": " + what);
    }

    static std::string typeName(const json& v) {
        if (v.is_null()) return "null";
        if (v.is_boolean()) return "a boolean";
        if (v.is_number()) return "a number";
        if (v.is_string()) return "a string";
        if (v.is_array()) return "an array";
        return "an object";
    }

    double number(const json& v, const std::string& key) const {
        if (!v.is_number()) fail(key, "expected a number, found " + typeName(v));
        const double d = v.get<double>();
        if (!std::isfinite(d)) fail(key, "expected a finite number");
        return d;
    }

    int integer(const json& v, const std::string& key) const {
        if (!v.is_number_integer() && !(v.is_number_float() && std::floor(v.get<double>()) == v.get<double>()))
            fail(key, "expected an integer, found " + typeName(v));
        const double d = v.get<double>();
        if (d < -2147483648.0 || d > 2147483647.0) fail(key, "integer out of range");
        return static_cast<int>(d);
    }

    Vec3 vec3(const json& v, const std::string& key) const {
        if (!v.is_array() || v.size() != 3) fail(key, "expected an array of 3 numbers");
        return {number(v[0], key + "[0]"), number(v[1], key + "[1]"), number(v[2], key + "[2]")};
    }

    void checkKeys(const json& obj, const std::string& prefix, const std::set<std::string>& known,
                   std::vector<std::string>& warnings) const {
        for (auto it = obj.begin(); it != obj.end(); ++it) {
            if (!known.count(it.key()))
                warnings.push_back(name_ + ": unknown key " + prefix + it.key() + " (ignored)");
        }
    }

    const json& object(const json& parent, const char* key, const std::string& path) const {
        const json& v = parent.at(key);
        if (!v.is_object()) fail(path, "expected an object, found " + typeName(v));
        return v;
    }

    const std::string& name() const { return name_; }

private:
    std::string name_;
};

// The camera keys, and ParaView's names for them (its render view's properties, as in a .pvcc file or a
// Python trace: CameraPosition, ...), either of which may give a value, not both.
struct CameraKeyName {
    const char* ours;
    const char* paraview;
};
constexpr CameraKeyName kCameraKeys[] = {{"position", "CameraPosition"},          {"focal_point", "CameraFocalPoint"},
                                     {"view_up", "CameraViewUp"},             {"view_angle_deg", "CameraViewAngle"},
                                     {"parallel", "CameraParallelProjection"}, {"parallel_scale", "CameraParallelScale"}};

void parseCamera(const SceneReader& r, const json& cam, CameraSpec& out, std::vector<std::string>& warnings) {
    std::set<std::string> known;
    for (const CameraKeyName& k : kCameraKeys) known.insert({k.ours, k.paraview});
    r.checkKeys(cam, "camera.", known, warnings);
    // The value of a key under whichever name the scene uses, and that name ("camera.CameraPosition").
    auto lookup = [&](const CameraKeyName& k, std::string& path) -> const json* {
        if (cam.contains(k.ours) && cam.contains(k.paraview))
            r.fail(std::string("camera.") + k.ours, std::string("given twice, also as camera.") + k.paraview + ": give one");
        const char* used = cam.contains(k.paraview) ? k.paraview : k.ours;
        path = std::string("camera.") + used;
        return cam.contains(used) ? &cam[used] : nullptr;
    };
    std::string path;
    const json* v = lookup(kCameraKeys[0], path);
    if (!v) r.fail("camera.position", "missing (required)");
    out.position = r.vec3(*v, path);
    if (!(v = lookup(kCameraKeys[1], path))) r.fail("camera.focal_point", "missing (required)");
    out.focalPoint = r.vec3(*v, path);
    if ((v = lookup(kCameraKeys[2], path))) out.viewUp = r.vec3(*v, path);
    if ((v = lookup(kCameraKeys[3], path))) {
        out.viewAngleDeg = r.number(*v, path);
        if (!(out.viewAngleDeg > 0 && out.viewAngleDeg < 180)) r.fail(path, "must lie in (0, 180) degrees");
    }
    if ((v = lookup(kCameraKeys[4], path))) {
        // ParaView's CameraParallelProjection is 0 or 1.
        const bool paraview = path == std::string("camera.") + kCameraKeys[4].paraview;
        if (paraview && v->is_number() && (v->get<double>() == 0 || v->get<double>() == 1))
            out.parallel = v->get<double>() == 1;
        else if (v->is_boolean())
            out.parallel = v->get<bool>();
        else
            r.fail(path, paraview ? "expected 0, 1, true or false" : "expected true or false");
    }
    if ((v = lookup(kCameraKeys[5], path))) {
        out.parallelScale = r.number(*v, path);
        if (!(out.parallelScale > 0)) r.fail(path, "must be > 0");
    }
}

template <class Point>
void checkSorted(const SceneReader& r, const std::vector<Point>& pts, const std::string& key) {
    for (std::size_t i = 1; i < pts.size(); ++i)
        if (pts[i].s < pts[i - 1].s)
            r.fail(key + "[" + std::to_string(i) + "]", "control points must be sorted by scalar value");
}

// With a "colormap" the colours come from the map: colour points are an error then, and opacity_points may be
// left out when the map has an opacity curve (checked in checkColormapOpacity).
void parseTransferFunction(const SceneReader& r, const json& tf, TransferFunctionSpec& out,
                           std::vector<std::string>& warnings, bool colormapGiven) {
    r.checkKeys(tf, "transfer_function.", {"color_points", "opacity_points", "points", "unit_distance"}, warnings);
    auto array = [&](const char* key) -> const json& {
        const json& v = tf[key];
        const std::string path = std::string("transfer_function.") + key;
        if (!v.is_array()) r.fail(path, "expected an array of control points, found " + SceneReader::typeName(v));
        if (v.empty()) r.fail(path, "must hold at least one control point");
        return v;
    };
    auto rgb = [&](const json& p, std::size_t first, const std::string& key) {
        std::array<double, 3> c{};
        for (int k = 0; k < 3; ++k) {
            c[k] = r.number(p[first + k], key);
            if (c[k] < 0 || c[k] > 1) r.fail(key, "colour components must lie in [0, 1]");
        }
        return c;
    };
    auto alpha = [&](const json& p, std::size_t index, const std::string& key) {
        const double a = r.number(p[index], key);
        if (a < 0) r.fail(key, "opacity must be >= 0");
        return a;
    };
    if (colormapGiven) {
        for (const char* key : {"points", "color_points"})
            if (tf.contains(key))
                r.fail(std::string("transfer_function.") + key,
                       "give either colormap or transfer_function." + std::string(key) +
                           " for the colours, not both (with colormap, give only opacity_points)");
    }
    if (tf.contains("points")) {
        if (tf.contains("color_points") || tf.contains("opacity_points"))
            r.fail("transfer_function.points", "give either points or color_points/opacity_points, not both");
        const json& pts = array("points");
        for (std::size_t i = 0; i < pts.size(); ++i) {
            const std::string key = "transfer_function.points[" + std::to_string(i) + "]";
            const json& p = pts[i];
            if (!p.is_array() || p.size() != 5) r.fail(key, "expected [s, r, g, b, a]");
            const double s = r.number(p[0], key);
            out.color.push_back({s, rgb(p, 1, key)});
            out.opacity.push_back({s, alpha(p, 4, key)});
        }
        checkSorted(r, out.color, "transfer_function.points");
    } else {
        if (!tf.contains("color_points") && !colormapGiven)
            r.fail("transfer_function.color_points", "missing (required, unless the scene gives a colormap)");
        if (!tf.contains("opacity_points") && !colormapGiven) r.fail("transfer_function.opacity_points", "missing (required)");
        const json& cps = colormapGiven ? json::array() : array("color_points");
        for (std::size_t i = 0; i < cps.size(); ++i) {
            const std::string key = "transfer_function.color_points[" + std::to_string(i) + "]";
            const json& p = cps[i];
            if (!p.is_array() || p.size() != 4) r.fail(key, "expected [s, r, g, b]");
            out.color.push_back({r.number(p[0], key), rgb(p, 1, key)});
        }
        const json& ops = tf.contains("opacity_points") ? array("opacity_points") : json::array();
        for (std::size_t i = 0; i < ops.size(); ++i) {
            const std::string key = "transfer_function.opacity_points[" + std::to_string(i) + "]";
            const json& p = ops[i];
            if (!p.is_array() || p.size() != 2) r.fail(key, "expected [s, a]");
            out.opacity.push_back({r.number(p[0], key), alpha(p, 1, key)});
        }
        checkSorted(r, out.color, "transfer_function.color_points");
        checkSorted(r, out.opacity, "transfer_function.opacity_points");
    }
    if (tf.contains("unit_distance")) {
        out.unitDistance = r.number(tf["unit_distance"], "transfer_function.unit_distance");
        if (!(out.unitDistance > 0)) r.fail("transfer_function.unit_distance", "must be > 0");
    }
}

// "surfaces.edges": true/false, or an object (enabled by its presence) with "color" and "width".
void parseSurfaceEdges(const SceneReader& r, const json& v, SurfacesSpec& out, std::vector<std::string>& warnings) {
    if (v.is_boolean()) {
        out.edges = v.get<bool>();
        return;
    }
    if (!v.is_object()) r.fail("surfaces.edges", "expected true, false or an object, found " + SceneReader::typeName(v));
    r.checkKeys(v, "surfaces.edges.", {"color", "width"}, warnings);
    out.edges = true;
    if (v.contains("color")) {
        const Vec3 rgb = r.vec3(v["color"], "surfaces.edges.color");
        out.edgeColor = {rgb.x, rgb.y, rgb.z};
        for (double k : out.edgeColor)
            if (k < 0 || k > 1) r.fail("surfaces.edges.color", "colour components must lie in [0, 1]");
    }
    if (v.contains("width")) {
        out.edgeWidth = r.number(v["width"], "surfaces.edges.width");
        if (!(out.edgeWidth > 0) || out.edgeWidth > 16) r.fail("surfaces.edges.width", "expected a width in pixels in (0, 16]");
    }
}

// "surfaces": an object, or only its source as a string ("walls").
void parseSurfaces(const SceneReader& r, const json& v, SurfacesSpec& out, std::vector<std::string>& warnings) {
    out.source = SurfacesSpec::Source::Walls;
    const std::string folder = std::filesystem::path(r.name()).parent_path().string();
    if (v.is_string()) {
        if (v.get<std::string>().empty()) r.fail("surfaces", "expected \"walls\", \"boundary\", \"none\", \"sideset:NAME\" or a file path");
        out.source = parseSurfaceSource(v.get<std::string>(), folder, out.file);
        return;
    }
    if (!v.is_object()) r.fail("surfaces", "expected an object or a source (\"walls\", \"boundary\", \"none\", \"sideset:NAME\", a file), found " +
                                               SceneReader::typeName(v));
    r.checkKeys(v, "surfaces.", {"source", "color", "ambient", "diffuse", "edges"}, warnings);
    if (v.contains("source")) {
        if (!v["source"].is_string() || v["source"].get<std::string>().empty()) r.fail("surfaces.source", "expected \"walls\", \"boundary\", \"none\", \"sideset:NAME\" or a file path");
        out.source = parseSurfaceSource(v["source"].get<std::string>(), folder, out.file);
    }
    if (v.contains("color")) {
        const json& c = v["color"];
        if (c.is_string()) {
            if (c.get<std::string>() != "field") r.fail("surfaces.color", "expected [r, g, b] or \"field\"");
            out.colorByField = true;
        } else {
            const Vec3 rgb = r.vec3(c, "surfaces.color");
            out.color = {rgb.x, rgb.y, rgb.z};
            for (double k : out.color)
                if (k < 0 || k > 1) r.fail("surfaces.color", "colour components must lie in [0, 1]");
        }
    }
    for (const char* key : {"ambient", "diffuse"}) {
        if (!v.contains(key)) continue;
        const std::string path = std::string("surfaces.") + key;
        const double k = r.number(v[key], path);
        if (k < 0) r.fail(path, "must be >= 0");
        (std::string(key) == "ambient" ? out.ambient : out.diffuse) = k;
    }
    if (v.contains("edges")) parseSurfaceEdges(r, v["edges"], out, warnings);
}

// "legend": true/false, or an object (enabled by its presence); "title": a string; "axes": true/false. Into
// scene.annotations.
void parseAnnotations(const SceneReader& r, const json& doc, AnnotationSpec& out, std::vector<std::string>& warnings) {
    if (doc.contains("title")) {
        if (!doc["title"].is_string()) r.fail("title", "expected a string, found " + SceneReader::typeName(doc["title"]));
        out.title = doc["title"].get<std::string>();
    }
    if (doc.contains("axes")) {
        if (!doc["axes"].is_boolean()) r.fail("axes", "expected true or false");
        out.axes = doc["axes"].get<bool>();
    }
    if (!doc.contains("legend")) return;
    const json& v = doc["legend"];
    if (v.is_boolean()) {
        out.legend.enabled = v.get<bool>();
        return;
    }
    if (!v.is_object()) r.fail("legend", "expected true, false or an object, found " + SceneReader::typeName(v));
    LegendSpec& legend = out.legend;
    legend.enabled = true;
    r.checkKeys(v, "legend.", {"enabled", "position", "title", "format", "ticks"}, warnings);
    if (v.contains("enabled")) {
        if (!v["enabled"].is_boolean()) r.fail("legend.enabled", "expected true or false");
        legend.enabled = v["enabled"].get<bool>();
    }
    if (v.contains("position")) {
        const json& p = v["position"];
        if (!p.is_string() || !parseLegendPosition(p.get<std::string>(), legend.position))
            r.fail("legend.position", "expected \"auto\", \"right\", \"left\", \"top\" or \"bottom\"");
    }
    if (v.contains("title")) {
        if (!v["title"].is_string()) r.fail("legend.title", "expected a string, found " + SceneReader::typeName(v["title"]));
        legend.title = v["title"].get<std::string>();
    }
    if (v.contains("format")) {
        if (!v["format"].is_string()) r.fail("legend.format", "expected a printf format such as \"%.3g\", found " + SceneReader::typeName(v["format"]));
        legend.format = v["format"].get<std::string>();
        if (const std::string bad = checkLabelFormat(legend.format); !bad.empty()) r.fail("legend.format", bad);
    }
    if (v.contains("ticks")) {
        legend.ticks = r.integer(v["ticks"], "legend.ticks");
        if (legend.ticks < 2 || legend.ticks > 20) r.fail("legend.ticks", "must lie in 2..20");
    }
}

// "colormap": a name as findColormap takes it ("viridis", "maps.json:Name"), or
// {"preset": FILE, "name": NAME, "range": [lo, hi]}. Relative files are taken from the scene's folder. The map
// is looked up now, so that a wrong name is reported with the scene.
ColormapSpec parseColormap(const SceneReader& r, const json& v, std::vector<std::string>& warnings) {
    ColormapSpec spec;
    spec.baseFolder = std::filesystem::path(r.name()).parent_path().string();
    auto text = [&](const json& value, const std::string& key) {
        if (!value.is_string() || value.get<std::string>().empty()) r.fail(key, "expected a colour map name or a preset file");
        return value.get<std::string>();
    };
    if (v.is_string()) {
        spec.spec = text(v, "colormap");
    } else if (v.is_object()) {
        r.checkKeys(v, "colormap.", {"preset", "name", "range"}, warnings);
        if (!v.contains("preset") && !v.contains("name")) r.fail("colormap", "give its name, or preset (a file) and name");
        if (v.contains("preset")) {
            spec.spec = text(v["preset"], "colormap.preset");
            if (v.contains("name")) spec.spec += ":" + text(v["name"], "colormap.name");
        } else {
            spec.spec = text(v["name"], "colormap.name");
        }
        if (v.contains("range")) {
            const json& range = v["range"];
            if (!range.is_array() || range.size() != 2) r.fail("colormap.range", "expected [min, max]");
            const double lo = r.number(range[0], "colormap.range[0]"), hi = r.number(range[1], "colormap.range[1]");
            if (!(hi > lo)) r.fail("colormap.range", "expected min < max");
            spec.range = std::array<double, 2>{lo, hi};
        }
    } else {
        r.fail("colormap", "expected a name (\"viridis\", \"maps.json:Name\") or an object, found " + SceneReader::typeName(v));
    }
    return spec;
}

// "nan_color": [r, g, b], [r, g, b, opacity] or "preset" (the colormap's NanColor).
NanColorSpec parseNanColorKey(const SceneReader& r, const json& v) {
    NanColorSpec spec;
    if (v.is_string() && v.get<std::string>() == "preset") {
        spec.fromColormap = true;
        return spec;
    }
    if (!v.is_array() || (v.size() != 3 && v.size() != 4))
        r.fail("nan_color", "expected [r, g, b], [r, g, b, opacity] or \"preset\", found " + SceneReader::typeName(v));
    for (std::size_t k = 0; k < 3; ++k) {
        spec.rgb[k] = r.number(v[k], "nan_color[" + std::to_string(k) + "]");
        if (spec.rgb[k] < 0 || spec.rgb[k] > 1) r.fail("nan_color", "colour components must lie in [0, 1]");
    }
    if (v.size() == 4) {
        spec.opacity = r.number(v[3], "nan_color[3]");
        if (spec.opacity < 0) r.fail("nan_color[3]", "the opacity must be >= 0");
    }
    return spec;
}

// The map must exist, and give the opacity when the scene gives none.
void checkColormap(const SceneReader& r, const ColormapSpec& spec, const TransferFunctionSpec& tf) {
    Colormap map;
    try {
        map = findColormap(spec.spec, spec.baseFolder);
    } catch (const InputError& e) {
        r.fail("colormap", e.what());
    }
    if (tf.opacity.empty() && map.opacity.empty())
        r.fail("transfer_function.opacity_points",
               "missing (required: the colour map \"" + map.name + "\" has no opacity curve)");
}

void parseOrbit(const SceneReader& r, const json& orbit, OrbitSpec& out, std::vector<std::string>& warnings) {
    r.checkKeys(orbit, "orbit.", {"frames", "azimuth_deg", "elevation_deg", "full_turn"}, warnings);
    if (orbit.contains("frames")) {
        out.frames = r.integer(orbit["frames"], "orbit.frames");
        if (out.frames < 1) r.fail("orbit.frames", "must be >= 1");
    }
    if (orbit.contains("azimuth_deg")) out.azimuthDeg = r.number(orbit["azimuth_deg"], "orbit.azimuth_deg");
    if (orbit.contains("elevation_deg")) out.elevationDeg = r.number(orbit["elevation_deg"], "orbit.elevation_deg");
    if (orbit.contains("full_turn")) {
        if (!orbit["full_turn"].is_boolean()) r.fail("orbit.full_turn", "expected true or false");
        out.fullTurn = orbit["full_turn"].get<bool>();
        if (out.fullTurn && orbit.contains("azimuth_deg"))
            r.fail("orbit.full_turn", "give either full_turn or azimuth_deg (a full turn sets the azimuth per frame)");
    }
}

// "camera_path": [{"frame": 0, camera keys...}, ...]. A key's missing camera keys are the previous key's (the
// first key's: the scene's "camera", which may then be left out). The frame count is the last key's frame + 1.
void parseCameraPath(const SceneReader& r, const json& doc, Scene& scene) {
    const json& path = doc["camera_path"];
    if (!path.is_array() || path.empty()) r.fail("camera_path", "expected a non-empty array of keys {\"frame\": F, camera keys...}");
    if (doc.contains("orbit")) r.fail("camera_path", "give either camera_path or orbit, not both");
    CameraSpec previous = scene.camera;
    bool havePrevious = doc.contains("camera");
    for (std::size_t i = 0; i < path.size(); ++i) {
        const std::string key = "camera_path[" + std::to_string(i) + "]";
        const json& k = path[i];
        if (!k.is_object()) r.fail(key, "expected an object {\"frame\": F, camera keys...}, found " + SceneReader::typeName(k));
        if (!k.contains("frame")) r.fail(key + ".frame", "missing (required)");
        CameraKey out;
        out.frame = r.integer(k["frame"], key + ".frame");
        if (out.frame < 0 || out.frame >= kMaxFrames) r.fail(key + ".frame", "must lie in 0.." + std::to_string(kMaxFrames - 1));
        if (!scene.cameraPath.empty() && out.frame <= scene.cameraPath.back().frame)
            r.fail(key + ".frame", "keys must have increasing frames");
        json cam = k;
        cam.erase("frame");
        if (havePrevious) {  // inherit what this key leaves out
            if (!cam.contains("position")) cam["position"] = {previous.position.x, previous.position.y, previous.position.z};
            if (!cam.contains("focal_point")) cam["focal_point"] = {previous.focalPoint.x, previous.focalPoint.y, previous.focalPoint.z};
            out.camera = previous;
        }
        try {
            parseCamera(r, cam, out.camera, scene.warnings);
        } catch (const InputError& e) {
            // parseCamera names "camera.x"; the key is this path entry's.
            std::string m = e.what();
            if (const auto at = m.find("key camera."); at != std::string::npos) m.replace(at + 4, 6, key);
            throw InputError(m);
        }
        if (!scene.cameraPath.empty() && out.camera.parallel != scene.cameraPath.back().camera.parallel)
            r.fail(key + ".parallel", "every key must use the same projection (parallel or perspective)");
        previous = out.camera;
        havePrevious = true;
        scene.cameraPath.push_back(out);
    }
    if (!doc.contains("camera")) scene.camera = scene.cameraPath.front().camera;
    scene.orbit.frames = scene.cameraPath.back().frame + 1;
}

} // namespace

SurfacesSpec::Source parseSurfaceSource(const std::string& value, const std::string& baseFolder, std::string& file) {
    file.clear();
    if (value == "walls") return SurfacesSpec::Source::Walls;
    if (value == "boundary") return SurfacesSpec::Source::Boundary;
    if (value == "none") return SurfacesSpec::Source::None;
    if (value.rfind("sideset:", 0) == 0) {
        file = value.substr(8);
        if (file.find_first_not_of(" \t,") == std::string::npos)
            throw InputError("surfaces: " + value + ": expected sideset:NAME (a side set's name or id, several separated by commas)");
        return SurfacesSpec::Source::SideSet;
    }
    if (value.empty()) throw InputError("surfaces: expected \"walls\", \"boundary\", \"none\", \"sideset:NAME\" or a file path, found an empty string");
    const std::filesystem::path p(value);
    file = p.is_absolute() || baseFolder.empty() ? p.string() : (std::filesystem::path(baseFolder) / p).string();
    return SurfacesSpec::Source::File;
}

Scene parseScene(const std::string& text, const std::string& name) {
    SceneReader r(name);
    if (text.find_first_not_of(" \t\r\n") == std::string::npos)
        throw InputError(name + ": the scene file is empty: expected a JSON object (see docs/scene-format.md)");
    json doc;
    // nlohmann's messages start with "[json.exception.parse_error.101] "; the rest is the useful part.
    auto strip = [](std::string what) {
        if (auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
        return what;
    };
    try {
        doc = json::parse(text);
    } catch (const json::parse_error& e) {
        throw InputError(name + ": byte " + std::to_string(e.byte) + ": not valid JSON: " + strip(e.what()));
    } catch (const json::exception& e) {
        // A number too large for a double ("number overflow parsing '1e999'") carries no position: find the token.
        std::string what = strip(e.what());
        std::string where;
        if (auto q0 = what.find('\''), q1 = what.rfind('\''); q0 != std::string::npos && q1 > q0) {
            if (auto at = text.find(what.substr(q0 + 1, q1 - q0 - 1)); at != std::string::npos)
                where = "byte " + std::to_string(at + 1) + ": ";
        }
        throw InputError(name + ": " + where + "not valid JSON: " + what);
    }
    if (!doc.is_object()) throw InputError(name + ": expected a JSON object at the top level");

    Scene scene;
    try {
        r.checkKeys(doc, "", {"field", "component", "width", "height", "background", "camera", "transfer_function", "orbit",
                                     "surfaces", "legend", "title", "axes", "colormap", "camera_path", "nan_color"},
                    scene.warnings);
        if (doc.contains("field")) {
            if (!doc["field"].is_string()) r.fail("field", "expected a string, found " + SceneReader::typeName(doc["field"]));
            scene.field = doc["field"].get<std::string>();
        }
        if (doc.contains("component")) {
            const json& c = doc["component"];
            if (c.is_null() || (c.is_string() && c.get<std::string>() == "magnitude")) {
                scene.component = -1;
            } else if (c.is_number()) {
                scene.component = r.integer(c, "component");
                if (scene.component < 0) r.fail("component", "must be >= 0, \"magnitude\" or null");
            } else {
                r.fail("component", "expected an integer, \"magnitude\" or null");
            }
        }
        if (doc.contains("width")) scene.width = r.integer(doc["width"], "width");
        if (doc.contains("height")) scene.height = r.integer(doc["height"], "height");
        if (doc.contains("background")) {
            const Vec3 b = r.vec3(doc["background"], "background");
            scene.background = {b.x, b.y, b.z};
            for (double c : scene.background)
                if (c < 0 || c > 1) r.fail("background", "colour components must lie in [0, 1]");
        }
        if (!doc.contains("camera") && !doc.contains("camera_path")) r.fail("camera", "missing (required)");
        if (doc.contains("camera")) parseCamera(r, r.object(doc, "camera", "camera"), scene.camera, scene.warnings);
        if (doc.contains("colormap")) scene.colormap = parseColormap(r, doc["colormap"], scene.warnings);
        if (doc.contains("transfer_function"))
            parseTransferFunction(r, r.object(doc, "transfer_function", "transfer_function"), scene.transferFunction,
                                  scene.warnings, scene.colormap.has_value());
        else if (!scene.colormap)
            r.fail("transfer_function", "missing (required, unless the scene gives a colormap)");
        if (scene.colormap) checkColormap(r, *scene.colormap, scene.transferFunction);
        if (doc.contains("nan_color")) scene.nanColor = parseNanColorKey(r, doc["nan_color"]);
        if (doc.contains("orbit")) parseOrbit(r, r.object(doc, "orbit", "orbit"), scene.orbit, scene.warnings);
        if (doc.contains("camera_path")) parseCameraPath(r, doc, scene);
        if (doc.contains("surfaces")) parseSurfaces(r, doc["surfaces"], scene.surfaces, scene.warnings);
        parseAnnotations(r, doc, scene.annotations, scene.warnings);
    } catch (const json::exception& e) {
        // Type errors that slipped past the explicit checks; still name the file.
        throw InputError(name + ": " + e.what());
    }
    validateScene(scene, name);
    return scene;
}

void validateScene(const Scene& scene, const std::string& name) {
    auto fail = [&](const std::string& key, const std::string& what) { throw InputError(name + ": key " + key + ": " + what); };
    if (scene.width < 1) fail("width", "must be >= 1");
    if (scene.height < 1) fail("height", "must be >= 1");
    if (scene.width > kMaxImageSide || scene.height > kMaxImageSide ||
        static_cast<long long>(scene.width) * scene.height > kMaxImagePixels)
        fail("width", "image " + std::to_string(scene.width) + "x" + std::to_string(scene.height) +
                          " is larger than ugvr accepts (at most " + std::to_string(kMaxImageSide) + " pixels a side and " +
                          std::to_string(kMaxImagePixels) + " pixels in all)");
    const CameraSpec& c = scene.camera;
    // Beyond this the lengths below overflow a double (and no mesh is that large).
    auto bounded = [&](const Vec3& v, const char* key) {
        for (int k = 0; k < 3; ++k)
            if (!(std::fabs(v[k]) <= 1e150)) fail(key, "coordinates must lie within +-1e150");
    };
    bounded(c.position, "camera.position");
    bounded(c.focalPoint, "camera.focal_point");
    bounded(c.viewUp, "camera.view_up");
    const Vec3 view = c.focalPoint - c.position;
    const double dist = length(view);
    const double scale = std::max({1.0, length(c.position), length(c.focalPoint)});
    if (!(dist > 1e-12 * scale)) fail("camera.focal_point", "the eye (camera.position) is at the focal point");
    const double upLen = length(c.viewUp);
    if (!(upLen > 0)) fail("camera.view_up", "must not be the zero vector");
    const double sinAngle = length(cross((1.0 / dist) * view, (1.0 / upLen) * c.viewUp));
    if (!(sinAngle > 1e-9)) fail("camera.view_up", "is parallel to the view direction");
    if (!(c.viewAngleDeg > 0 && c.viewAngleDeg < 180)) fail("camera.view_angle_deg", "must lie in (0, 180) degrees");
    if (!(c.parallelScale > 0)) fail("camera.parallel_scale", "must be > 0");
    // A colormap gives the colours (and maybe the opacity) once the field is known (resolveColormap).
    if (scene.transferFunction.color.empty() && !scene.colormap)
        fail("transfer_function.color_points", "must hold at least one control point");
    if (scene.transferFunction.opacity.empty() && !scene.colormap)
        fail("transfer_function.opacity_points", "must hold at least one control point");
    if (!(scene.transferFunction.unitDistance > 0)) fail("transfer_function.unit_distance", "must be > 0");
    if (scene.orbit.frames < 1) fail("orbit.frames", "must be >= 1");
    if (scene.orbit.frames > kMaxFrames) fail("orbit.frames", "at most " + std::to_string(kMaxFrames) + " frames");
    validateFrameCameras(scene, name);
}

Scene loadScene(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, expected a scene file (JSON)");
    errno = 0;
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw InputError(path + ": cannot open the scene file" + (errno ? std::string(": ") + std::strerror(errno) : ""));
    return loadScene(in, path);
}

Scene loadScene(std::istream& in, const std::string& path) {
    // Read at most kMaxSceneBytes (+1 to notice more): a scene is a small JSON object, and a device or a pipe
    // that never ends must not fill the memory.
    std::string text;
    char chunk[1 << 16];
    while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
        text.append(chunk, static_cast<std::size_t>(in.gcount()));
        if (text.size() > kMaxSceneBytes)
            throw InputError(path + ": the scene file is larger than " + std::to_string(kMaxSceneBytes >> 20) +
                             " MiB; a scene is a small JSON object (see docs/scene-format.md)");
    }
    if (in.bad()) throw InputError(path + ": cannot read the scene file");
    return parseScene(text, path);
}

CameraSpec orbitCamera(const CameraSpec& camera, double azimuthDeg, int frame) {
    CameraSpec out = camera;
    const double angle = azimuthDeg * frame * (3.14159265358979323846 / 180.0);
    if (angle == 0) return out;
    // Rodrigues' rotation of (position - focal point) about view_up (right-handed), as vtkCamera::Azimuth.
    const Vec3 k = normalize(camera.viewUp);
    const Vec3 v = camera.position - camera.focalPoint;
    const double c = std::cos(angle), s = std::sin(angle);
    const Vec3 rotated = c * v + s * cross(k, v) + (dot(k, v) * (1 - c)) * k;
    out.position = camera.focalPoint + rotated;
    return out;
}

} // namespace ugvr
