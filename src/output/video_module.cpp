// See video_module.h.
#include "output/video_module.h"

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

#include <dlfcn.h>
#include <link.h>

#include "ugvr/error.h"

#ifndef UGVR_INSTALL_LIBDIR
#define UGVR_INSTALL_LIBDIR "lib"
#endif

namespace ugvr::output {

namespace fs = std::filesystem;

namespace {

constexpr const char* kModuleName = "libugvr_video.so";  // CMake's ugvr_video target (src/output/CMakeLists.txt)

fs::path programFile() {
    std::error_code ec;
    fs::path p = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path{} : p;
}

// The file that holds this function: libugvr.so, or the program itself (libugvr.a linked in). For the program
// dladdr would give argv[0], which may be a bare name: its link map's empty name tells it apart.
fs::path codeFile(const fs::path& program) {
    Dl_info info{};
    link_map* map = nullptr;
    if (::dladdr1(reinterpret_cast<void*>(&programFile), &info, reinterpret_cast<void**>(&map), RTLD_DL_LINKMAP) == 0 ||
        !map || !map->l_name || !*map->l_name)
        return program;
    std::error_code ec;
    fs::path p = fs::canonical(map->l_name, ec);
    return ec ? program : p;
}

std::vector<fs::path> candidates() {
    if (const char* given = std::getenv("UGVR_VIDEO_MODULE"); given && *given) return {fs::path(given)};
    std::vector<fs::path> out;
    const fs::path program = programFile();
    const fs::path code = codeFile(program);
    if (!code.empty()) {
        out.push_back(code.parent_path() / kModuleName);
        if (code != program) out.push_back(code.parent_path() / "ugvr" / kModuleName);
    }
    if (!program.empty()) {
        const fs::path libdir(UGVR_INSTALL_LIBDIR);
        const fs::path base = libdir.is_absolute() ? libdir : program.parent_path().parent_path() / libdir;
        out.push_back(base / "ugvr" / kModuleName);
    }
    return out;
}

// Loads the first candidate that exists; the message says what went wrong when none can be used.
const UgvrVideoApi* load(std::string& why) {
    std::string looked;
    for (const fs::path& path : candidates()) {
        std::error_code ec;
        if (!fs::exists(path, ec)) {
            looked += (looked.empty() ? "" : ", ") + path.string();
            continue;
        }
        void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);  // kept open for the process's life
        if (!handle) {
            const char* e = ::dlerror();
            const std::string reason = e ? e : "dlopen failed";
            why = "the video encoder module " + path.string() + " cannot be loaded: " + reason;
            if (reason.find("cannot open shared object file") != std::string::npos)
                why += " (it needs FFmpeg's libavcodec, libavformat and libswscale installed)";
            return nullptr;
        }
        auto entry = reinterpret_cast<UgvrVideoEntryPoint>(::dlsym(handle, UGVR_VIDEO_ENTRY_POINT));
        const UgvrVideoApi* api = entry ? entry() : nullptr;
        if (!api || api->abiVersion != UGVR_VIDEO_ABI_VERSION) {
            why = "the video encoder module " + path.string() + " is not one of this ugvr (interface version " +
                  std::to_string(api ? api->abiVersion : -1) + ", expected " + std::to_string(UGVR_VIDEO_ABI_VERSION) + ")";
            return nullptr;
        }
        return api;
    }
    why = std::string("video output needs the video encoder module ") + kModuleName + ", not found (looked for " + looked +
          "; install it with ugvr, or name it with the environment variable UGVR_VIDEO_MODULE)";
    return nullptr;
}

} // namespace

const UgvrVideoApi& videoModule(const std::string& what) {
    static std::once_flag once;
    static const UgvrVideoApi* api = nullptr;
    static std::string why;
    std::call_once(once, [] { api = load(why); });
    if (!api) throw InputError(what + ": " + why);
    return *api;
}

} // namespace ugvr::output
