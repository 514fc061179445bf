// libFuzzer target: the CGNS reader (readCgns) and the mesh stage behind it. The CGNS library reads files, not
// bytes: each input is written to a temporary file first (one per process). An input of odd length asks for time
// step 1 and solution 1, so that the choice of steps and solutions is fuzzed too.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "fuzz_support.h"

namespace {

// The temporary file, removed when the process exits.
struct TempFile {
    std::string path = (std::filesystem::temp_directory_path() / ("ugvr-fuzz-cgns-" + std::to_string(::getpid()) + ".cgns")).string();
    ~TempFile() { std::remove(path.c_str()); }
};

const std::string& tempPath() {
    static const TempFile file;
    return file.path;
}

bool writeFile(const std::string& path, const std::uint8_t* data, std::size_t size) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return false;
    const bool ok = std::fwrite(data, 1, size, f) == size;
    return std::fclose(f) == 0 && ok;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = tempPath();
    if (!writeFile(path, data, size)) __builtin_trap();
    ugvr::ReadOptions options;
    if (size % 2 == 1) {
        options.timeIndex = 1;
        options.cgnsSolution = "1";
    }
    ugvr::RawGrid grid;
    try {
        grid = ugvr::readCgns(path, options);
    } catch (const ugvr::InputError&) {
        return 0;
    }
    ugvr::fuzz::exerciseGrid(grid);
    return 0;
}
