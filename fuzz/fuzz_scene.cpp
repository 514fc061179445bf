// libFuzzer target: the scene file parser (parseScene, validateScene, resolveColormap) and what is built from
// a scene that passes: the transfer function, every orbit or camera path frame's camera and view, the legend's
// labels (its number format reaches snprintf) and the titles' UTF-8.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "output/text_renderer.h"
#include "output/ticks.h"
#include "ugvr/colormap.h"
#include "ugvr/camera_path.h"
#include "ugvr/scene.h"
#include "ugvr/transfer_function.h"
#include "ugvr/view.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    ugvr::Scene scene;
    try {
        scene = ugvr::parseScene(text, "fuzz.json");
        ugvr::resolveColormap(scene, -1, 2);  // a colormap gives the colours once the field's range is known
    } catch (const ugvr::InputError&) {
        return 0;
    }
    // What validateScene promises.
    UGVR_FUZZ_CHECK(scene.width >= 1 && scene.height >= 1);
    UGVR_FUZZ_CHECK(static_cast<long long>(scene.width) * scene.height <= ugvr::kMaxImagePixels);
    UGVR_FUZZ_CHECK(!scene.transferFunction.color.empty() && !scene.transferFunction.opacity.empty());
    UGVR_FUZZ_CHECK(scene.transferFunction.unitDistance > 0);
    UGVR_FUZZ_CHECK(scene.orbit.frames >= 1);
    const ugvr::TransferFunction tf(scene.transferFunction);
    (void)tf.maxTau(-1e30, 1e30);
    for (int k = 0; k < tf.breakpointCount(); ++k) {
        const double s = tf.breakpoint(k);
        for (double probe : {s, std::nextafter(s, -INFINITY), std::nextafter(s, INFINITY), 0.5 * s}) {
            const int piece = tf.pieceOf(probe);
            UGVR_FUZZ_CHECK(piece >= 0 && piece <= tf.breakpointCount());
            std::array<double, 3> rgb;
            double tau;
            tf.evaluate(piece, probe, rgb, tau);
        }
    }
    // A few frames of the orbit or camera path: each must give a usable view (finite basis).
    const int frames = scene.orbit.frames < 4 ? scene.orbit.frames : 4;
    for (int k = 0; k < frames; ++k) {
        const ugvr::CameraSpec cam = ugvr::frameCamera(scene, k);
        const ugvr::View view = ugvr::makeView(cam, scene.width, scene.height);
        (void)view;
    }
    for (double v : {0.0, -1.5, 1e300, -1e-300, double(NAN), double(INFINITY)}) (void)ugvr::formatLabel(scene.annotations.legend.format, v);
    for (const std::string* title : {&scene.annotations.title, &scene.annotations.legend.title})
        for (char32_t c : ugvr::decodeUtf8(*title)) UGVR_FUZZ_CHECK(c <= 0x10FFFF && !(c >= 0xD800 && c <= 0xDFFF));
    return 0;
}
