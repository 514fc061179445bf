// readGrid: loads a file into memory and hands it to the reader its content (or, failing that, its extension)
// calls for.
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "io/file_bytes.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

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

} // namespace

RawGrid readGrid(const std::string& path) {
    const io::FileBytes file(path, "a mesh file");
    const std::span<const std::uint8_t> bytes = file.bytes();
    if (startsWithSkippingSpace(bytes, "# vtk datafile", true)) return readVtkLegacy(bytes, path);
    if (startsWithSkippingSpace(bytes, "<", false)) return readVtu(bytes, path);
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    if (bytes.empty()) throw errorInFile(path, "the file is empty");
    if (ext == ".vtu") return readVtu(bytes, path);
    if (ext == ".vtk") return readVtkLegacy(bytes, path);
    throw errorInFile(path, "unknown file format: expected a VTK XML UnstructuredGrid (.vtu) or a legacy VTK (.vtk) file");
}

} // namespace ugvr
