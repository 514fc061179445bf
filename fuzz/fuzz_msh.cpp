// libFuzzer target: the Gmsh .msh reader (readMsh) and the mesh stage behind it. The first byte picks the time
// step option, so that the step selection is fuzzed too.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    ugvr::ReadOptions options;
    if (size > 0 && data[0] == '#') options.timeIndex = 0;
    ugvr::RawGrid grid;
    try {
        grid = ugvr::readMsh({data, size}, "fuzz.msh", options);
    } catch (const ugvr::InputError&) {
        return 0;
    }
    ugvr::fuzz::exerciseGrid(grid);
    return 0;
}
