// libFuzzer target: the STL reader (readStl), ASCII and binary.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    ugvr::fuzz::exerciseSurfaceReader([&] { return ugvr::readStl({data, size}, "fuzz.stl"); });
    return 0;
}
