// libFuzzer target: the ParaView camera file reader (parseParaViewCamera) and the view made from a camera it
// returns.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "ugvr/paraview_camera.h"
#include "ugvr/view.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    ugvr::CameraSpec cam;
    try {
        cam = ugvr::parseParaViewCamera(text, "fuzz.pvcc");
    } catch (const ugvr::InputError&) {
        return 0;
    }
    // What the reader promises: a camera validateScene accepts, so a usable view.
    UGVR_FUZZ_CHECK(cam.viewAngleDeg > 0 && cam.viewAngleDeg < 180);
    UGVR_FUZZ_CHECK(cam.parallelScale > 0);
    const ugvr::View view = ugvr::makeView(cam, 8, 6);
    for (double v : {view.right.x, view.right.y, view.right.z, view.up.x, view.up.y, view.up.z, view.tanX, view.tanY})
        UGVR_FUZZ_CHECK(std::isfinite(v));
    return 0;
}
