// See serve_request.h.
#include "serve_request.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "ugvr/error.h"

namespace ugvr::cli {
namespace {

const char* const kName = "request";

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return s;
}

bool namesPresetFile(const std::string& spec) {
    const std::string low = lower(spec);
    return low.ends_with(".json") || low.find(".json:") != std::string::npos;
}

void refuseFile(const std::string& key, const std::string& instead) {
    throw InputError(std::string(kName) + ": key " + key + ": names a file; the server reads no file a request names (" +
                     instead + ")");
}

// Before parseScene, which would open the files.
void refuseFiles(const nlohmann::json& doc) {
    if (const auto map = doc.find("colormap"); map != doc.end()) {
        if (map->is_string() && namesPresetFile(map->get<std::string>()))
            refuseFile("colormap", "give a built-in colour map, or color_points");
        if (map->is_object() && map->contains("preset")) refuseFile("colormap.preset", "give a built-in colour map's name");
    }
    if (const auto surfaces = doc.find("surfaces"); surfaces != doc.end()) {
        const nlohmann::json* source = surfaces->is_object() && surfaces->contains("source") ? &(*surfaces)["source"]
                                       : surfaces->is_string()                                ? &*surfaces
                                                                                              : nullptr;
        if (source && source->is_string()) {
            const std::string s = source->get<std::string>();
            if (s != "walls" && s != "boundary" && s != "none" && !s.empty() && s.rfind("sideset:", 0) != 0)
                refuseFile(surfaces->is_object() ? "surfaces.source" : "surfaces", "walls, boundary or none");
        }
    }
}

// Arrays and objects nested deeper than any scene needs are refused before parsing (a deep value would be
// copied recursively); brackets inside strings do not count.
void refuseDeepNesting(const std::string& text) {
    constexpr int kMaxNesting = 64;
    int depth = 0;
    bool inString = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (inString) {
            if (c == '\\') ++i;
            else if (c == '"') inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxNesting)
                throw InputError(std::string(kName) + ": byte " + std::to_string(i + 1) + ": arrays and objects nested more than " +
                                 std::to_string(kMaxNesting) + " deep");
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
}

} // namespace

Scene parseRequestScene(const std::string& body) {
    refuseDeepNesting(body);
    const nlohmann::json doc = nlohmann::json::parse(body, nullptr, false);
    if (doc.is_object()) refuseFiles(doc);  // not JSON, or not an object: parseScene says what is wrong
    Scene scene = parseScene(body, kName);
    // What refuseFiles let through cannot name a file; checked again on the parsed scene all the same.
    if (scene.surfaces.source == SurfacesSpec::Source::File) refuseFile("surfaces", "walls, boundary or none");
    if (scene.colormap && namesPresetFile(scene.colormap->spec)) refuseFile("colormap", "give a built-in colour map");
    return scene;
}

void withoutFiles(Scene& scene) {
    if (scene.colormap && namesPresetFile(scene.colormap->spec)) scene.colormap.reset();  // its colours are resolved already
    if (scene.surfaces.source == SurfacesSpec::Source::File) {
        std::fprintf(stderr, "ugvr: warning: surfaces %s: the viewer shows the walls instead (a request names no file)\n",
                     scene.surfaces.file.c_str());
        scene.surfaces.source = SurfacesSpec::Source::Walls;
        scene.surfaces.file.clear();
    }
}

RenderRequestOptions parseRenderOptions(const std::string& format, const std::string& quality, const std::string& accept,
                                        const std::string& client) {
    RenderRequestOptions o;
    if (format == "jpeg" || format == "jpg") o.format = ImageFormat::Jpeg;
    else if (format.empty()) o.format = lower(accept) == "image/jpeg" ? ImageFormat::Jpeg : ImageFormat::Png;
    else if (format != "png") throw UsageError("format=" + format + ": expected png or jpeg");
    if (!quality.empty()) {
        const bool digits = quality.size() <= 3 && std::all_of(quality.begin(), quality.end(), [](unsigned char c) { return std::isdigit(c); });
        o.quality = digits ? std::stoi(quality) : 0;
        if (o.quality < 1 || o.quality > 100) throw UsageError("quality=" + quality + ": expected a JPEG quality in 1..100");
    }
    const bool validClient = client.size() <= 64 && std::all_of(client.begin(), client.end(), [](unsigned char c) {
        return std::isalnum(c) || c == '_' || c == '-';
    });
    if (!validClient) throw UsageError("client id: expected 1..64 characters of A-Z, a-z, 0-9, _ and -");
    o.client = client;
    return o;
}

} // namespace ugvr::cli
