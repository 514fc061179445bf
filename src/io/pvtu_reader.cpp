// VTK XML parallel UnstructuredGrid index (.pvtu): the <Piece Source="..."> files it names, resolved relative
// to the index as ParaView does (an absolute path is taken as it is), read on parallel threads and joined into
// one grid. Every piece must hold the arrays the index declares (name, components, type).
#include <pugixml.hpp>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "io/file_bytes.h"
#include "io/grid_join.h"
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

io::VtuContent readPiece(const PieceRef& piece) {
    const io::FileBytes file(piece.path, "a .vtu piece");
    return io::readVtuContent(file.bytes(), piece.path);
}

// Reads every piece, one thread per piece up to the hardware's threads. The error of the lowest piece that
// failed is reported, so that messages do not depend on timing.
std::vector<io::VtuContent> readPieces(const std::vector<PieceRef>& refs, const std::string& indexPath, std::size_t first) {
    std::vector<io::VtuContent> pieces(refs.size());
    std::vector<std::exception_ptr> errors(refs.size());
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
        for (std::size_t k = next++; k < refs.size(); k = next++) {
            try {
                pieces[k] = readPiece(refs[k]);
            } catch (...) {
                errors[k] = std::current_exception();
            }
        }
    };
    const std::size_t threads = std::min<std::size_t>(refs.size(), std::max(1u, std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < threads; ++t) {
        try {
            pool.emplace_back(worker);
        } catch (const std::system_error&) {
            break;  // no more threads: the others share the work
        }
    }
    worker();
    for (auto& th : pool) th.join();
    for (std::size_t k = 0; k < refs.size(); ++k) {
        if (!errors[k]) continue;
        try {
            std::rethrow_exception(errors[k]);
        } catch (const InputError& e) {
            throw errorInFile(indexPath, "piece " + std::to_string(first + k) + " (\"" + refs[k].source + "\"): " + e.what());
        }
    }
    return pieces;
}

void checkArrays(const std::vector<io::ArraySignature>& got, const std::vector<io::ArraySignature>& declared,
                 const std::string& kind, std::size_t k, const PieceRef& ref, const std::string& indexPath) {
    if (got == declared) return;
    throw errorInFile(indexPath, "piece " + std::to_string(k) + " (\"" + ref.source + "\") has the " + kind + " arrays " +
                                     io::signatureList(got) + ", but the index declares " + io::signatureList(declared) +
                                     ": every piece must hold the arrays of the index (name, components, type)");
}

} // namespace

std::size_t pvtuPieceCount(const std::string& path) {
    const io::FileBytes file(path, "a .pvtu index");
    return parseIndex(file.bytes(), path).pieces.size();
}

RawGrid readPvtu(const std::string& path, const ReadOptions& options) { return readPvtuPieces(path, options, 0, SIZE_MAX); }

RawGrid readPvtuPieces(const std::string& path, const ReadOptions& options, std::size_t first, std::size_t end) {
    PvtuIndex index;
    {
        const io::FileBytes file(path, "a .pvtu index");
        index = parseIndex(file.bytes(), path);
    }
    end = std::min(end, index.pieces.size());
    first = std::min(first, end);
    const std::vector<PieceRef> refs(index.pieces.begin() + static_cast<std::ptrdiff_t>(first),
                                     index.pieces.begin() + static_cast<std::ptrdiff_t>(end));
    std::vector<io::VtuContent> pieces = readPieces(refs, path, first);
    std::vector<RawGrid> grids;
    grids.reserve(pieces.size());
    for (std::size_t k = 0; k < pieces.size(); ++k) {
        checkArrays(pieces[k].pointArrays, index.pointArrays, "point data", first + k, refs[k], path);
        checkArrays(pieces[k].cellArrays, index.cellArrays, "cell data", first + k, refs[k], path);
        grids.push_back(std::move(pieces[k].grid));
    }
    pieces.clear();
    RawGrid grid = grids.empty() ? RawGrid{} : io::readReportingMemory(path, [&] { return io::joinGrids(std::move(grids)); });
    grid.source = path;
    grid.activePointScalars = index.activePointScalars;
    grid.activeCellScalars = index.activeCellScalars;
    if (options.mergePoints) io::mergeEqualPoints(grid);
    return grid;
}

} // namespace ugvr
