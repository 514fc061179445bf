// VTK XML parallel UnstructuredGrid index (.pvtu): the <Piece Source="..."> files it names, resolved relative
// to the index as ParaView does (an absolute path is taken as it is), read on parallel threads straight into
// one grid (piece_slices.h). Every piece must hold the arrays the index declares (name, components, type).
#include <pugixml.hpp>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/file_bytes.h"
#include "io/io_common.h"
#include "io/grid_join.h"
#include "io/piece_slices.h"
#include "io/vtk_xml_arrays.h"
#include "io/vtu_reader.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr {

namespace {

struct PieceRef {
    std::string source;  // as the index writes it
    std::string path;    // resolved
};

struct PvtuIndex {
    std::vector<PieceRef> pieces;
    std::vector<io::ArraySignature> pointArrays, cellArrays;
    std::string activePointScalars, activeCellScalars;
};

std::string wrongIndexType(std::string_view type) {
    if (type == "UnstructuredGrid") return "this is a .vtu file (type=\"UnstructuredGrid\"), not a .pvtu index: name it .vtu";
    return "this is a VTK XML " + io::datasetDescription(type) + ", not a parallel UnstructuredGrid index (.pvtu)";
}

PvtuIndex parseIndex(std::span<const std::uint8_t> bytes, const std::string& path) {
    io::VtkXmlFile xml(bytes, path, "PUnstructuredGrid", wrongIndexType);
    const pugi::xml_node pug = xml.dataset();
    PvtuIndex index;
    const pugi::xml_node ppd = pug.child("PPointData");
    const pugi::xml_node pcd = pug.child("PCellData");
    index.pointArrays = io::numericArraySignatures(ppd);
    index.cellArrays = io::numericArraySignatures(pcd);
    index.activePointScalars = ppd.attribute("Scalars").value();
    index.activeCellScalars = pcd.attribute("Scalars").value();
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    for (pugi::xml_node piece : pug.children("Piece")) {
        const std::string source = piece.attribute("Source").value();
        if (source.empty()) {
            throw xml.errorAtNode(piece, "<Piece> " + std::to_string(index.pieces.size()) +
                                             " needs a Source attribute naming its .vtu file");
        }
        const std::filesystem::path p(source);
        index.pieces.push_back({source, (p.is_absolute() ? p : dir / p).string()});
    }
    if (index.pieces.empty()) throw xml.errorAtNode(pug, "<PUnstructuredGrid> names no <Piece Source=\"...\">");
    return index;
}

} // namespace

std::size_t pvtuPieceCount(const std::string& path) {
    const io::FileBytes file(path, "a .pvtu index");
    return file.parse([&](std::span<const std::uint8_t> bytes) { return parseIndex(bytes, path).pieces.size(); });
}

RawGrid readPvtu(const std::string& path, const ReadOptions& options) { return readPvtuPieces(path, options, 0, SIZE_MAX); }

RawGrid readPvtuPieces(const std::string& path, const ReadOptions& options, std::size_t first, std::size_t end) {
    PvtuIndex index;
    {
        const io::FileBytes file(path, "a .pvtu index");
        index = file.parse([&](std::span<const std::uint8_t> bytes) { return parseIndex(bytes, path); });
    }
    end = std::min(end, index.pieces.size());
    first = std::min(first, end);
    std::vector<io::PieceFile> files;
    for (std::size_t k = first; k < end; ++k) {
        files.push_back({index.pieces[k].path, "piece " + std::to_string(k) + " (\"" + index.pieces[k].source + "\")"});
    }
    RawGrid grid = files.empty() ? RawGrid{} : io::readReportingMemory(path, [&] {
        return io::readPiecesJoined(files, index.pointArrays, index.cellArrays, path);
    });
    grid.source = path;
    grid.activePointScalars = index.activePointScalars;
    grid.activeCellScalars = index.activeCellScalars;
    if (options.mergePoints) io::mergeEqualPoints(grid);
    return grid;
}

} // namespace ugvr
