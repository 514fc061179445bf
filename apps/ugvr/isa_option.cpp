// --isa and --version: which kernels run (ugvr/isa.h, docs/kernels.md).
#include <string>

#include "commands.h"
#include "ugvr/error.h"
#include "ugvr/isa.h"

namespace ugvr::cli {

void addIsaOption(CLI::App& command, std::string& isa) {
    command.add_option("--isa", isa,
                       "force the kernels' instruction set: scalar, avx2 or avx512 (default: UGVR_ISA, else the best "
                       "this processor runs)")
        ->check(CLI::IsMember({"scalar", "avx2", "avx512"}));
}

void applyIsaOption(const std::string& isa) {
    if (isa.empty()) return;
    setActiveIsa(*parseIsa(isa));
}

std::string versionText() {
    std::string supported;
    for (const Isa isa : supportedIsas()) supported += (supported.empty() ? "" : ", ") + std::string(isaName(isa));
    std::string compiled;
    for (const Isa isa : {Isa::Scalar, Isa::Avx2, Isa::Avx512})
        if (isaCompiled(isa)) compiled += (compiled.empty() ? "" : ", ") + std::string(isaName(isa));
    std::string chosen;
    try {
        chosen = isaName(activeIsa());
    } catch (const UsageError& e) {
        chosen = std::string("none (") + e.what() + ")";
    }
    return "ugvr " UGVR_VERSION " (" UGVR_GIT_REVISION ")\n"
           "processor features: " + cpuFeatures() + "\n"
           "kernels built: " + compiled + "; runnable here: " + supported + "\n"
           "kernels chosen: " + chosen;
}

} // namespace ugvr::cli
