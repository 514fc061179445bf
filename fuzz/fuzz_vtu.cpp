// libFuzzer target: the VTK XML UnstructuredGrid reader (readVtu) and the mesh stage behind it, and the scan of
// the counts a .vtu declares (declaredMeshCounts, for --max-memory: a scan of the bytes, not an XML parse, so it may
// read a file the reader refuses, or miss a piece a comment hides; it must only never crash).
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "ugvr/memory_estimate.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    (void)ugvr::declaredMeshCounts({data, size});
    ugvr::RawGrid grid;
    try {
        grid = ugvr::readVtu({data, size}, "fuzz.vtu");
    } catch (const ugvr::InputError&) {
        return 0;
    }
    ugvr::fuzz::exerciseGrid(grid);
    return 0;
}
