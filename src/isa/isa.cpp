#include "ugvr/isa.h"

#include <atomic>
#include <cstdlib>

#include "ugvr/error.h"

namespace ugvr {

namespace {

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define UGVR_X86_CPU_MODEL 1
#else
#define UGVR_X86_CPU_MODEL 0
#endif

// The compiler runtime's processor model (libgcc / compiler-rt): it reads CPUID and checks with XGETBV that the
// operating system saves the vector registers, so an AVX-512 processor under an OS that disables it reads as AVX2.
bool processorHas(Isa isa) {
    switch (isa) {
    case Isa::Scalar: return true;
#if UGVR_X86_CPU_MODEL
    case Isa::Avx2:
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
               __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("popcnt");
    case Isa::Avx512:
        __builtin_cpu_init();
        return processorHas(Isa::Avx2) && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
               __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") &&
               __builtin_cpu_supports("avx512cd");
#else
    default: return false;
#endif
    }
    return false;
}

constexpr int kUnset = -1;
std::atomic<int> chosen{kUnset};

Isa fromEnvironmentOrBest() {
    const char* forced = std::getenv("UGVR_ISA");
    if (!forced || !*forced) return bestIsa();
    const std::optional<Isa> isa = parseIsa(forced);
    if (!isa) throw UsageError(std::string("UGVR_ISA=") + forced + ": expected scalar, avx2 or avx512");
    if (!isaSupported(*isa))
        throw UsageError(std::string("UGVR_ISA=") + forced + ": this processor or build cannot run the " + forced +
                         " kernels (processor features: " + cpuFeatures() + ")");
    return *isa;
}

} // namespace

const char* isaName(Isa isa) {
    switch (isa) {
    case Isa::Scalar: return "scalar";
    case Isa::Avx2: return "avx2";
    case Isa::Avx512: return "avx512";
    }
    return "?";
}

std::optional<Isa> parseIsa(std::string_view name) {
    for (Isa isa : {Isa::Scalar, Isa::Avx2, Isa::Avx512})
        if (name == isaName(isa)) return isa;
    return std::nullopt;
}

bool isaCompiled(Isa isa) {
    switch (isa) {
    case Isa::Scalar: return true;
    case Isa::Avx2: return UGVR_KERNELS_AVX2 != 0;
    case Isa::Avx512: return UGVR_KERNELS_AVX512 != 0;
    }
    return false;
}

bool isaSupported(Isa isa) { return isaCompiled(isa) && processorHas(isa); }

std::vector<Isa> supportedIsas() {
    std::vector<Isa> out;
    for (Isa isa : {Isa::Scalar, Isa::Avx2, Isa::Avx512})
        if (isaSupported(isa)) out.push_back(isa);
    return out;
}

Isa bestIsa() { return supportedIsas().back(); }

Isa activeIsa() {
    int isa = chosen.load(std::memory_order_acquire);
    if (isa == kUnset) {
        int expected = kUnset;
        chosen.compare_exchange_strong(expected, static_cast<int>(fromEnvironmentOrBest()), std::memory_order_acq_rel);
        isa = chosen.load(std::memory_order_acquire);
    }
    return static_cast<Isa>(isa);
}

void setActiveIsa(Isa isa) {
    if (!isaSupported(isa))
        throw UsageError(std::string("--isa ") + isaName(isa) + ": " +
                         (isaCompiled(isa) ? "this processor lacks it" : "this build has no such kernels") +
                         " (processor features: " + cpuFeatures() + "; kernels that can run here: " +
                         [] {
                             std::string s;
                             for (Isa i : supportedIsas()) s += (s.empty() ? "" : ", ") + std::string(isaName(i));
                             return s;
                         }() + ")");
    chosen.store(static_cast<int>(isa), std::memory_order_release);
}

std::string cpuFeatures() {
#if UGVR_X86_CPU_MODEL
    __builtin_cpu_init();
    std::string s;
    auto add = [&](const char* name, bool has) {
        if (!has) return;
        if (!s.empty()) s += ' ';
        s += name;
    };
    add("sse2", __builtin_cpu_supports("sse2"));
    add("sse4.2", __builtin_cpu_supports("sse4.2"));
    add("popcnt", __builtin_cpu_supports("popcnt"));
    add("avx", __builtin_cpu_supports("avx"));
    add("avx2", __builtin_cpu_supports("avx2"));
    add("fma", __builtin_cpu_supports("fma"));
    add("bmi", __builtin_cpu_supports("bmi"));
    add("bmi2", __builtin_cpu_supports("bmi2"));
    add("avx512f", __builtin_cpu_supports("avx512f"));
    add("avx512vl", __builtin_cpu_supports("avx512vl"));
    add("avx512dq", __builtin_cpu_supports("avx512dq"));
    add("avx512bw", __builtin_cpu_supports("avx512bw"));
    add("avx512cd", __builtin_cpu_supports("avx512cd"));
    return s.empty() ? "none" : s;
#else
    return "not examined on this architecture";
#endif
}

} // namespace ugvr
