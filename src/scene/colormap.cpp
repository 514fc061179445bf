// Colour maps by name: the built-in ones (ParaView's presets compiled into the library) and ParaView preset
// files; their rescaling onto a data range and their reversal.
#include "ugvr/colormap.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "ugvr/error.h"

namespace ugvr {

extern const char kBuiltinPresetsJson[];
extern const std::size_t kBuiltinPresetsJsonSize;

namespace {

std::string lower(const std::string& s) {
    std::string out;
    for (char c : s) out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

bool endsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The form names are compared in: lower case, letters and digits only, without ParaView's older
// " (matplotlib)" suffix; and the common other spellings of a few.
std::string normalized(const std::string& name) {
    std::string s = lower(name);
    if (endsWith(s, "(matplotlib)")) s.erase(s.size() - 12);
    std::string out;
    for (char c : s)
        if (std::isalnum(static_cast<unsigned char>(c))) out += c;
    if (out == "gray" || out == "grey" || out == "greyscale") return "grayscale";
    if (out == "coolwarm") return "cooltowarm";  // matplotlib's name for Moreland's map
    return out;
}

const std::vector<Colormap>& builtinMaps() {
    static const std::vector<Colormap> maps =
        readParaViewPresets(std::string(kBuiltinPresetsJson, kBuiltinPresetsJsonSize), "built-in colour maps");
    return maps;
}

// The map named `name` (exactly but for case first, then in normalized form), or null.
const Colormap* lookup(const std::vector<Colormap>& maps, const std::string& name) {
    for (const Colormap& m : maps)
        if (lower(m.name) == lower(name)) return &m;
    const std::string key = normalized(name);
    for (const Colormap& m : maps)
        if (!key.empty() && normalized(m.name) == key) return &m;
    return nullptr;
}

// `name`, or `name` less a "_r" suffix and then reversed.
std::optional<Colormap> lookupMaybeReversed(const std::vector<Colormap>& maps, const std::string& name) {
    if (const Colormap* m = lookup(maps, name)) return *m;
    if (endsWith(lower(name), "_r"))
        if (const Colormap* m = lookup(maps, name.substr(0, name.size() - 2))) return reversed(*m);
    return std::nullopt;
}

std::string namesList(const std::vector<Colormap>& maps) {
    std::string out;
    for (std::size_t i = 0; i < maps.size() && i < 40; ++i) out += (i ? ", \"" : "\"") + maps[i].name + "\"";
    if (maps.size() > 40) out += ", ... (" + std::to_string(maps.size()) + " in all)";
    return out;
}

Colormap fromFile(const std::string& file, const std::string& name, const std::string& baseFolder) {
    const std::filesystem::path p(file);
    const std::string path = p.is_absolute() || baseFolder.empty() ? file : (std::filesystem::path(baseFolder) / p).string();
    const auto maps = loadParaViewPresets(path);
    if (name.empty()) return maps.front();
    if (auto m = lookupMaybeReversed(maps, name)) return *m;
    throw InputError(path + ": no preset named \"" + name + "\"; the file holds " + namesList(maps));
}

template <class Point>
std::vector<Point> rescaled(std::vector<Point> pts, double lo, double hi) {
    if (pts.empty()) return pts;
    const double s0 = pts.front().s, s1 = pts.back().s;
    if (!(s1 > s0)) {  // one node (or all at one value): ParaView spreads it over the range
        Point a = pts.front(), b = pts.back();
        a.s = lo;
        b.s = hi;
        return {a, b};
    }
    for (Point& p : pts) {
        const double t = (p.s - s0) / (s1 - s0);
        p.s = t >= 1 ? hi : lo + t * (hi - lo);
    }
    return pts;
}

template <class Point>
std::vector<Point> mirrored(const std::vector<Point>& pts) {
    std::vector<Point> out(pts.rbegin(), pts.rend());
    if (pts.empty()) return out;
    const double s0 = pts.front().s, s1 = pts.back().s;
    for (Point& p : out) p.s = s0 + (s1 - p.s);
    return out;
}

} // namespace

std::vector<std::string> builtinColormapNames() {
    std::vector<std::string> names;
    for (const Colormap& m : builtinMaps()) names.push_back(m.name);
    return names;
}

Colormap findColormap(const std::string& spec, const std::string& baseFolder) {
    if (spec.empty()) throw InputError("colour map: the name is empty; built-in maps: " + namesList(builtinMaps()));
    const std::string low = lower(spec);
    if (endsWith(low, ".json")) return fromFile(spec, "", baseFolder);
    if (const auto at = low.rfind(".json:"); at != std::string::npos)
        return fromFile(spec.substr(0, at + 5), spec.substr(at + 6), baseFolder);
    if (auto m = lookupMaybeReversed(builtinMaps(), spec)) return *m;
    throw InputError("unknown colour map \"" + spec + "\": the built-in maps are " + namesList(builtinMaps()) +
                     " (any with _r reversed), or give a ParaView preset file as FILE.json or FILE.json:NAME");
}

std::vector<ColorPoint> rescaleColors(const Colormap& map, double lo, double hi) { return rescaled(map.color, lo, hi); }
std::vector<OpacityPoint> rescaleOpacity(const Colormap& map, double lo, double hi) {
    return rescaled(map.opacity, lo, hi);
}

Colormap reversed(const Colormap& map) {
    Colormap out = map;
    out.name = map.name + "_r";
    out.color = mirrored(map.color);
    out.opacity = mirrored(map.opacity);
    return out;
}

} // namespace ugvr
