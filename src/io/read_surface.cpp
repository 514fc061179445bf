// readSurface: loads a surface file into memory and hands it to the reader its extension calls for. (Unlike
// readGrid it does not sniff the content: an ASCII STL and an OBJ are both plain text.)
#include <filesystem>
#include <string>

#include "io/file_bytes.h"
#include "ugvr/error.h"
#include "ugvr/surface.h"

namespace ugvr {

SurfaceMesh readSurface(const std::string& path, const FieldSelection& field) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    if (ext != ".vtp" && ext != ".stl" && ext != ".obj") {
        throw errorInFile(path, "unknown surface file type \"" + ext +
                                    "\": expected a VTK XML PolyData (.vtp), STL (.stl) or Wavefront OBJ (.obj) file");
    }
    const io::FileBytes file(path, "a surface file");
    if (file.bytes().empty()) throw errorInFile(path, "the file is empty");
    SurfaceMesh mesh = file.parse([&](std::span<const std::uint8_t> bytes) {
        return ext == ".vtp" ? readVtp(bytes, path, field) : ext == ".stl" ? readStl(bytes, path) : readObj(bytes, path);
    });
    mesh.origin = path;
    return mesh;
}

} // namespace ugvr
