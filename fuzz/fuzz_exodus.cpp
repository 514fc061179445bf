// libFuzzer target: the Exodus II reader (readExodus, through the Exodus and NetCDF libraries) and the mesh stage
// behind it. The library reads files, not bytes: the input is written to an anonymous in-memory file (memfd) and
// read through its /proc/self/fd path. The first byte after the NetCDF magic's version picks the time step
// option, so that the step selection is fuzzed too. A file with side sets has each drawn as a surface.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const int fd = memfd_create("fuzz.exo", 0);
    if (fd < 0) return 0;
    std::size_t written = 0;
    while (written < size) {
        const ssize_t n = write(fd, data + written, size - written);
        if (n <= 0) break;
        written += static_cast<std::size_t>(n);
    }
    ugvr::ReadOptions options;
    if (size > 4 && data[4] == 0) options.timeIndex = 0;
    ugvr::RawGrid grid;
    bool read = false;
    try {
        grid = ugvr::readExodus("/proc/self/fd/" + std::to_string(fd), options);
        read = true;
    } catch (const ugvr::InputError&) {
    }
    close(fd);
    if (!read) return 0;
    ugvr::fuzz::exerciseGrid(grid);
    if (grid.sideSets.empty()) return 0;
    // The side sets as surfaces (surfaces.source "sideset:ID"): InputError, or triangles on the mesh's points.
    try {
        const ugvr::TetMesh mesh = ugvr::buildTetMesh(grid, ugvr::FieldSelection{});
        for (const ugvr::SideSet& s : grid.sideSets) {
            try {
                const ugvr::SurfaceMesh surface = ugvr::sideSetSurface(mesh, std::to_string(s.id));
                for (const auto& t : surface.triangles)
                    for (const std::int32_t v : t) UGVR_FUZZ_CHECK(v >= 0 && static_cast<std::size_t>(v) < surface.pointCount());
            } catch (const ugvr::InputError&) {
            }
        }
    } catch (const ugvr::InputError&) {
    }
    return 0;
}
