// libFuzzer target: the Wavefront OBJ reader (readObj).
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    ugvr::fuzz::exerciseSurfaceReader([&] { return ugvr::readObj({data, size}, "fuzz.obj"); });
    return 0;
}
