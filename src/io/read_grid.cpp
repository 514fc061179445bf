// readGrid: loads a file into memory and hands it to the reader its content (or, failing that, its extension)
// calls for.
#include <algorithm>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "io/cgns_detect.h"
#include "io/exodus_reader.h"
#include "io/file_bytes.h"
#include "io/file_time_steps.h"
#include "io/grid_join.h"
#include "io/io_common.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"
#include "ugvr/time_series.h"

namespace ugvr {

namespace {

bool startsWithSkippingSpace(std::span<const std::uint8_t> d, std::string_view prefix, bool caseInsensitive) {
    std::size_t p = 0;
    if (d.size() >= 3 && d[0] == 0xEF && d[1] == 0xBB && d[2] == 0xBF) p = 3;  // UTF-8 byte order mark
    while (p < d.size() && (d[p] == ' ' || d[p] == '\t' || d[p] == '\r' || d[p] == '\n')) ++p;
    if (d.size() - p < prefix.size()) return false;
    for (std::size_t i = 0; i < prefix.size(); ++i) {
        char c = static_cast<char>(d[p + i]);
        if (caseInsensitive && c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
        if (c != prefix[i]) return false;
    }
    return true;
}

// A .vtu of several <Piece>s has the points of their common faces once per piece, as a .pvtu has.
RawGrid withMergedPieces(RawGrid grid, const ReadOptions& options) {
    if (options.mergePoints && grid.pieces > 1) io::mergeEqualPoints(grid);
    return grid;
}

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    return ext;
}

// The grid of a mesh file's bytes; none for a .pvtu index (read piece by piece).
std::optional<RawGrid> readGridBytes(std::span<const std::uint8_t> bytes, const std::string& path, const ReadOptions& options) {
    if (startsWithSkippingSpace(bytes, "# vtk datafile", true)) return readVtkLegacy(bytes, path);
    if (startsWithSkippingSpace(bytes, "$meshformat", true)) return readMsh(bytes, path, options);
    if (io::looksLikeCgns(bytes, path)) return readCgns(path, options);
    if (startsWithSkippingSpace(bytes, "<", false)) {
        const std::string_view type = io::vtkXmlRootType(bytes);
        if (type == "Collection") {
            const TimeSeries series = openTimeSeries({path});
            return readTimeStep(series, selectTimeStep(series, options.time, options.timeIndex), options);
        }
        if (type == "PUnstructuredGrid") return std::nullopt;
        return withMergedPieces(readVtu(bytes, path), options);
    }
    const std::string ext = lowerExtension(path);
    if (bytes.empty()) throw errorInFile(path, "the file is empty");
    if (ext == ".vtu") return withMergedPieces(readVtu(bytes, path), options);
    if (ext == ".vtk") return readVtkLegacy(bytes, path);
    if (ext == ".msh") return readMsh(bytes, path, options);
    if (ext == ".cgns") return readCgns(path, options);
    throw errorInFile(path, "unknown file format: expected a VTK XML UnstructuredGrid (.vtu), a parallel index "
                            "(.pvtu), a legacy VTK (.vtk), a Gmsh (.msh), a CGNS (.cgns) or an Exodus II (.exo) file");
}

} // namespace

RawGrid readGrid(const std::string& path, const ReadOptions& options) {
    if (io::isExodusFile(path)) return readExodus(path, options);  // the library reads the file itself
    {
        const io::FileBytes file(path, "a mesh file");
        std::optional<RawGrid> grid = file.parse([&](std::span<const std::uint8_t> bytes) { return readGridBytes(bytes, path, options); });
        if (grid) return std::move(*grid);
    }
    return readPvtu(path, options);  // the index's bytes are released first: the pieces may be large
}

// Here beside readGrid: the same content tests say which reader's steps to list.
io::FileTimeSteps io::fileTimeSteps(const std::string& path, const ReadOptions& options) {
    if (io::isExodusFile(path)) return {};
    const io::FileBytes file(path, "a mesh file", io::FileBytes::Reading::part);
    return file.parse([&](std::span<const std::uint8_t> bytes) -> io::FileTimeSteps {
        if (startsWithSkippingSpace(bytes, "$meshformat", true)) {
            std::vector<double> times = io::mshTimes(bytes, path);
            const std::size_t last = times.empty() ? 0 : times.size() - 1;
            return {std::move(times), last};
        }
        if (io::looksLikeCgns(bytes, path)) return {io::cgnsTimes(path, options), 0};
        return {};
    });
}

} // namespace ugvr
