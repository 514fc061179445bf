#pragma once
// The instruction sets ugvr's hot kernels are compiled for, and which of them runs. The binary is built for the
// baseline of its architecture; the projector's and the integrator's kernels are compiled once more for each
// instruction set below and picked once, at start, from the processor's features (docs/kernels.md). Every kernel
// gives the scalar kernel's bits, so the choice changes speed only.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ugvr {

enum class Isa {
    Scalar,  // the architecture's baseline (x86-64: SSE2), no vector kernel
    Avx2,    // x86-64-v3: AVX2, FMA (unused: ugvr never contracts), BMI1/2, LZCNT, MOVBE, F16C
    Avx512,  // x86-64-v4: AVX-512 F, VL, DQ, BW, CD on top of AVX2
};

[[nodiscard]] const char* isaName(Isa isa);  // "scalar", "avx2", "avx512"
[[nodiscard]] std::optional<Isa> parseIsa(std::string_view name);
// Whether this build holds kernels for `isa` (GCC on x86-64: all; other compilers or architectures: scalar).
[[nodiscard]] bool isaCompiled(Isa isa);
// Whether `isa`'s kernels can run here: compiled, and the processor and operating system support it.
[[nodiscard]] bool isaSupported(Isa isa);
[[nodiscard]] std::vector<Isa> supportedIsas();  // ascending
[[nodiscard]] Isa bestIsa();
// The kernels in use: the environment's UGVR_ISA when set (checked at first use), else bestIsa().
[[nodiscard]] Isa activeIsa();
// Forces the kernels (the --isa option). Throws UsageError naming what the processor has when `isa` is not
// supported here.
void setActiveIsa(Isa isa);
// Every processor feature the choice looks at (and SSE2, SSE4.2, AVX), e.g. "sse2 sse4.2 popcnt avx avx2 fma bmi
// bmi2 avx512f avx512vl avx512dq avx512bw avx512cd".
[[nodiscard]] std::string cpuFeatures();

} // namespace ugvr
