// libFuzzer target: the VTK XML PolyData reader (readVtp), without a field and with the point arrays of the
// seeds (fuzz/corpus/vtp: "temperature" and "velocity", ONERA's "Cp" and "U") as the field: one component, a
// vector's magnitude and one of its components.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const ugvr::FieldSelection kFields[] = {{"", -1}, {"temperature", -1}, {"velocity", -1}, {"velocity", 2}, {"U", 0}, {"Cp", -1}};
    for (const auto& field : kFields) {
        ugvr::fuzz::exerciseSurfaceReader([&] { return ugvr::readVtp({data, size}, "fuzz.vtp", field); });
    }
    return 0;
}
