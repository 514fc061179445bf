// ParaView's colour-map preset files (what "Export preset" in ParaView's colour map editor writes, and
// ParaView's own Remoting/Views/ColorMaps.json): a JSON list of objects with Name, ColorSpace, RGBPoints
// (x, r, g, b, ...), Points (x, alpha, midpoint, sharpness, ...), NanColor and HSVWrap. Every value is checked
// and an error names the file, the preset and the key.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "color_spaces.h"
#include "small_text_file.h"
#include "colormap_sampling.h"
#include "ugvr/colormap.h"
#include "ugvr/error.h"

namespace ugvr {
namespace {

using nlohmann::json;

constexpr std::size_t kMaxPresetFileBytes = 64u << 20;
constexpr std::size_t kMaxNodes = 1u << 16;  // per RGBPoints or Points; ParaView's largest have 256

class PresetReader {
public:
    PresetReader(const std::string& file, std::string preset) : where_(file + ": preset " + std::move(preset)) {}

    [[noreturn]] void fail(const std::string& key, const std::string& what) const {
        throw InputError(where_ + ": key " + key + ": " + what);
    }

    // A flat array of numbers in groups of `group`, as the nodes of RGBPoints and Points.
    std::vector<double> flatNumbers(const json& v, const std::string& key, std::size_t group) const {
        if (!v.is_array()) fail(key, "expected a flat array of numbers");
        if (v.empty()) fail(key, "must hold at least one node (" + std::to_string(group) + " numbers)");
        if (v.size() % group != 0)
            fail(key, "holds " + std::to_string(v.size()) + " numbers, not a multiple of " + std::to_string(group));
        if (v.size() / group > kMaxNodes) fail(key, "more than " + std::to_string(kMaxNodes) + " nodes");
        std::vector<double> out(v.size());
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (!v[i].is_number()) fail(key + "[" + std::to_string(i) + "]", "expected a number");
            out[i] = v[i].get<double>();
            if (!std::isfinite(out[i])) fail(key + "[" + std::to_string(i) + "]", "expected a finite number");
        }
        return out;
    }

    void unitInterval(double v, const std::string& key, std::size_t index, const char* what) const {
        if (!(v >= 0 && v <= 1)) fail(key + "[" + std::to_string(index) + "]", std::string(what) + " must lie in [0, 1]");
    }

private:
    std::string where_;
};

// Nodes sorted by x; of nodes at the same x the last in the file is kept, as VTK's AddPoint replaces a node.
template <class Node, class X>
std::vector<Node> sortedUnique(std::vector<Node> nodes, X x) {
    std::stable_sort(nodes.begin(), nodes.end(), [&](const Node& a, const Node& b) { return x(a) < x(b); });
    std::vector<Node> out;
    for (const Node& n : nodes) {
        if (!out.empty() && x(out.back()) == x(n))
            out.back() = n;
        else
            out.push_back(n);
    }
    return out;
}

std::vector<ColorPoint> colorNodes(const PresetReader& r, const json& v) {
    const auto flat = r.flatNumbers(v, "RGBPoints", 4);
    std::vector<ColorPoint> nodes;
    for (std::size_t i = 0; i < flat.size(); i += 4) {
        for (std::size_t c = 1; c < 4; ++c) r.unitInterval(flat[i + c], "RGBPoints", i + c, "colour components");
        nodes.push_back({flat[i], {flat[i + 1], flat[i + 2], flat[i + 3]}});
    }
    return sortedUnique(std::move(nodes), [](const ColorPoint& p) { return p.s; });
}

std::vector<OpacityNode> opacityNodes(const PresetReader& r, const json& v) {
    const auto flat = r.flatNumbers(v, "Points", 4);
    std::vector<OpacityNode> nodes;
    for (std::size_t i = 0; i < flat.size(); i += 4) {
        r.unitInterval(flat[i + 1], "Points", i + 1, "opacity");
        r.unitInterval(flat[i + 2], "Points", i + 2, "midpoint");
        r.unitInterval(flat[i + 3], "Points", i + 3, "sharpness");
        nodes.push_back({flat[i], flat[i + 1], flat[i + 2], flat[i + 3]});
    }
    return sortedUnique(std::move(nodes), [](const OpacityNode& p) { return p.x; });
}

colorspace::Space colorSpace(const PresetReader& r, const json& preset) {
    // ParaView's colour maps start in Lab; a preset without ColorSpace leaves it there.
    if (!preset.contains("ColorSpace")) return colorspace::Space::Lab;
    const json& v = preset["ColorSpace"];
    if (!v.is_string()) r.fail("ColorSpace", "expected a string");
    const auto space = colorspace::parseSpace(v.get<std::string>());
    if (!space)
        r.fail("ColorSpace", "\"" + v.get<std::string>() +
                                 "\" is not supported: expected RGB, HSV, Lab, Diverging or Step (ParaView's "
                                 "Lab/CIEDE2000 is not supported)");
    return *space;
}

bool hsvWrap(const PresetReader& r, const json& preset) {
    if (!preset.contains("HSVWrap")) return false;  // ParaView's default when it applies a preset
    const json& v = preset["HSVWrap"];
    if (v.is_boolean()) return v.get<bool>();
    if (v.is_number()) return v.get<double>() != 0;
    r.fail("HSVWrap", "expected a boolean or 0/1");
}

std::optional<std::array<double, 3>> nanColor(const PresetReader& r, const json& preset) {
    if (!preset.contains("NanColor")) return std::nullopt;
    const json& v = preset["NanColor"];
    if (!v.is_array() || v.size() != 3) r.fail("NanColor", "expected [r, g, b]");
    std::array<double, 3> c{};
    for (std::size_t k = 0; k < 3; ++k) {
        if (!v[k].is_number()) r.fail("NanColor[" + std::to_string(k) + "]", "expected a number");
        c[k] = v[k].get<double>();
        r.unitInterval(c[k], "NanColor", k, "colour components");
    }
    return c;
}

// (Built with append: GCC 12 warns falsely, -Wrestrict, on "literal" + std::string.)
std::string quoted(const std::string& s) { return std::string(1, '"').append(s).append(1, '"'); }

Colormap readPreset(const json& preset, const std::string& file, std::size_t index) {
    std::string label = std::string(1, '#').append(std::to_string(index));
    if (preset.contains("Name") && preset["Name"].is_string()) label = quoted(preset["Name"].get<std::string>());
    const PresetReader r(file, label);
    Colormap map;
    if (preset.contains("Name")) {
        if (!preset["Name"].is_string()) r.fail("Name", "expected a string");
        map.name = preset["Name"].get<std::string>();
    }
    const auto space = colorSpace(r, preset);
    const auto colors = colorNodes(r, preset["RGBPoints"]);
    try {
        map.color = sampleColorNodes(colors, space, hsvWrap(r, preset));
    } catch (const InputError& e) {
        r.fail("RGBPoints", e.what());
    }
    if (preset.contains("Points")) {
        const auto opacity = opacityNodes(r, preset["Points"]);
        try {
            map.opacity = sampleOpacityNodes(opacity);
        } catch (const InputError& e) {
            r.fail("Points", e.what());
        }
    }
    map.nanColor = nanColor(r, preset);
    return map;
}

// Presets nest three deep (list, preset, array); nlohmann's parser keeps its own stack, but copying and comparing
// values recurse, so a hostile file of deep brackets could overflow the thread's stack after parsing.
constexpr int kMaxJsonNesting = 64;

// The deepest nesting of arrays and objects, outside strings and comments; stops counting past the limit.
int jsonNesting(const std::string& text) {
    int depth = 0, deepest = 0;
    for (std::size_t i = 0; i < text.size() && deepest <= kMaxJsonNesting; ++i) {
        const char c = text[i];
        if (c == '"') {
            for (++i; i < text.size() && text[i] != '"'; ++i)
                if (text[i] == '\\') ++i;
        } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
            i = std::min(text.find('\n', i), text.size());
        } else if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
            const std::size_t end = text.find("*/", i + 2);
            i = end == std::string::npos ? text.size() : end + 1;
        } else if (c == '[' || c == '{') {
            deepest = std::max(deepest, ++depth);
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return deepest;
}

json parseJson(const std::string& text, const std::string& name) {
    if (jsonNesting(text) > kMaxJsonNesting)
        throw InputError(name + ": arrays and objects nested more than " + std::to_string(kMaxJsonNesting) +
                         " deep: not a ParaView preset file (presets nest three deep)");
    try {
        return json::parse(text, nullptr, true, /*ignore_comments=*/true);
    } catch (const json::parse_error& e) {
        std::string what = e.what();
        if (auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
        throw InputError(name + ": byte " + std::to_string(e.byte) + ": not valid JSON: " + what);
    } catch (const json::exception& e) {
        throw InputError(name + ": not valid JSON: " + e.what());
    }
}

} // namespace

std::vector<Colormap> readParaViewPresets(const std::string& text, const std::string& name) {
    const json doc = parseJson(text, name);
    if (!doc.is_array() && !doc.is_object())
        throw InputError(name + ": expected a ParaView preset file: a JSON list of presets (objects with RGBPoints)");
    const json list = doc.is_array() ? doc : json::array({doc});
    std::vector<Colormap> maps;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const json& preset = list[i];
        if (!preset.is_object()) throw InputError(name + ": preset #" + std::to_string(i) + ": expected an object");
        if (!preset.contains("RGBPoints") && preset.contains("IndexedColors")) continue;  // categorical
        if (!preset.contains("RGBPoints"))
            throw InputError(name + ": preset #" + std::to_string(i) + ": key RGBPoints: missing (required)");
        maps.push_back(readPreset(preset, name, i));
    }
    if (maps.empty()) throw InputError(name + ": holds no colour map with RGBPoints (categorical presets are not supported)");
    return maps;
}

std::vector<Colormap> loadParaViewPresets(const std::string& path) {
    static const std::string tooLarge = "the preset file is larger than " + std::to_string(kMaxPresetFileBytes >> 20) + " MiB";
    const detail::SmallTextFile file{"a ParaView preset file (JSON)", "preset file", kMaxPresetFileBytes, tooLarge.c_str()};
    return readParaViewPresets(detail::readSmallTextFile(path, file), path);
}

} // namespace ugvr
