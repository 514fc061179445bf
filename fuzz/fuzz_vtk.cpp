// libFuzzer target: the legacy VTK reader (readVtkLegacy), ASCII and BINARY, and the mesh stage behind it.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    ugvr::RawGrid grid;
    try {
        grid = ugvr::readVtkLegacy({data, size}, "fuzz.vtk");
    } catch (const ugvr::InputError&) {
        return 0;
    }
    ugvr::fuzz::exerciseGrid(grid);
    return 0;
}
