// libFuzzer target: the ParaView preset reader (readParaViewPresets) and what is built from a map it returns:
// the map rescaled and reversed, and the transfer function the renderer makes of it.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "ugvr/colormap.h"
#include "ugvr/transfer_function.h"

namespace {

template <class Point>
void checkSorted(const std::vector<Point>& pts) {
    for (std::size_t i = 1; i < pts.size(); ++i) UGVR_FUZZ_CHECK(pts[i - 1].s <= pts[i].s);
    for (const Point& p : pts) UGVR_FUZZ_CHECK(std::isfinite(p.s));
}

// What colormap.h promises of a map: sorted colour nodes, components and opacities in [0, 1].
void checkMap(const ugvr::Colormap& m) {
    UGVR_FUZZ_CHECK(!m.color.empty());
    checkSorted(m.color);
    checkSorted(m.opacity);
    for (const auto& p : m.color)
        for (double c : p.rgb) UGVR_FUZZ_CHECK(c >= 0 && c <= 1);
    for (const auto& p : m.opacity) UGVR_FUZZ_CHECK(p.a >= 0 && p.a <= 1);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::vector<ugvr::Colormap> maps;
    try {
        maps = ugvr::readParaViewPresets(text, "fuzz.json");
    } catch (const ugvr::InputError&) {
        return 0;
    }
    UGVR_FUZZ_CHECK(!maps.empty());
    for (const auto& map : maps) {
        checkMap(map);
        checkMap(ugvr::reversed(map));
        ugvr::TransferFunctionSpec spec;
        spec.color = ugvr::rescaleColors(map, -1, 2);
        spec.opacity = map.opacity.empty() ? std::vector<ugvr::OpacityPoint>{{0, 1}} : ugvr::rescaleOpacity(map, -1, 2);
        checkSorted(spec.color);
        checkSorted(spec.opacity);
        UGVR_FUZZ_CHECK(spec.color.front().s == -1 && spec.color.back().s == 2);
        const ugvr::TransferFunction tf(spec);
        for (double s : {-2.0, -1.0, 0.0, 0.5, 2.0, 3.0}) {
            std::array<double, 3> rgb;
            double tau;
            tf.evaluate(tf.pieceOf(s), s, rgb, tau);
            for (double c : rgb) UGVR_FUZZ_CHECK(std::isfinite(c));
        }
    }
    return 0;
}
