// libFuzzer target: the VTK XML UnstructuredGrid reader (readVtu) and the mesh stage behind it, the scan of the
// counts a .vtu declares (declaredMeshCounts, for --max-memory: a scan of the bytes, not an XML parse, so it may
// read a file the reader refuses, or miss a piece a comment hides; it must only never crash), and a time step's
// read (readVtuStep): a file read after itself keeps its geometry and must give the same arrays as read whole.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_support.h"
#include "io/vtu_reader.h"
#include "ugvr/memory_estimate.h"

namespace {

bool sameArrays(const std::vector<ugvr::DataArray>& a, const std::vector<ugvr::DataArray>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const auto& x = a[i].values;
        const auto& y = b[i].values;
        if (a[i].name != b[i].name || x.size() != y.size() ||
            (!x.empty() && std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) != 0))
            return false;
    }
    return true;
}

// The step read after itself: no geometry decoded, the same arrays.
void exerciseStep(std::span<const std::uint8_t> bytes) {
    ugvr::io::VtuStep whole;
    try {
        whole = ugvr::io::readVtuStep(bytes, "fuzz.vtu", nullptr, {});
    } catch (const ugvr::InputError&) {
        return;
    }
    std::vector<std::string> names;
    for (const auto* arrays : {&whole.grid.pointData, &whole.grid.cellData})
        for (const ugvr::DataArray& a : *arrays) names.push_back(a.name);
    ugvr::io::VtuStep again;
    try {
        again = ugvr::io::readVtuStep(bytes, "fuzz.vtu", &whole.geometry, names);
    } catch (const ugvr::InputError&) {
        __builtin_trap();  // it read whole a moment ago
    }
    if (again.geometryOmitted != (!whole.geometry.empty() && !names.empty())) __builtin_trap();
    if (again.geometryOmitted && !again.grid.points.empty()) __builtin_trap();
    if (!sameArrays(again.grid.pointData, whole.grid.pointData) || !sameArrays(again.grid.cellData, whole.grid.cellData))
        __builtin_trap();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    (void)ugvr::declaredMeshCounts({data, size});
    exerciseStep({data, size});
    ugvr::RawGrid grid;
    try {
        grid = ugvr::readVtu({data, size}, "fuzz.vtu");
    } catch (const ugvr::InputError&) {
        return 0;
    }
    ugvr::fuzz::exerciseGrid(grid);
    return 0;
}
