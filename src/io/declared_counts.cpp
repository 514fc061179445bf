// declaredMeshCounts: a .vtu's counts from its <Piece> start tags and its point and cell data declarations, without
// parsing the document or touching its arrays, so that --max-memory can refuse a mesh before it is read.
#include <algorithm>
#include <cstring>
#include <string_view>

#include "io/block_decompress.h"
#include "io/file_bytes.h"
#include "io/io_common.h"
#include "ugvr/memory_estimate.h"

namespace ugvr {

namespace {

// The value of attribute `name` in a start tag's text, or "".
std::string_view attribute(std::string_view tag, std::string_view name) {
    for (std::size_t at = tag.find(name); at != std::string_view::npos; at = tag.find(name, at + 1)) {
        const bool starts = at > 0 && io::isSpace(static_cast<unsigned char>(tag[at - 1]));
        std::size_t p = at + name.size();
        while (p < tag.size() && io::isSpace(static_cast<unsigned char>(tag[p]))) ++p;
        if (!starts || p >= tag.size() || tag[p] != '=') continue;
        ++p;
        while (p < tag.size() && io::isSpace(static_cast<unsigned char>(tag[p]))) ++p;
        if (p >= tag.size() || (tag[p] != '"' && tag[p] != '\'')) continue;
        const std::size_t q = tag.find(tag[p], p + 1);
        return q == std::string_view::npos ? std::string_view{} : tag.substr(p + 1, q - p - 1);
    }
    return {};
}

// The start tags <`name` ...> in `xml`, each as its text up to the closing bracket, and where that lies.
template <class Visit>
void forEachTag(std::string_view xml, std::string_view name, Visit visit) {
    std::string open = "<";
    open.append(name);  // not operator+ on a temporary: GCC 12's -Wrestrict mistakes it for an overlapping copy
    for (std::size_t at = xml.find(open); at != std::string_view::npos; at = xml.find(open, at + 1)) {
        const std::size_t after = at + open.size();
        if (after < xml.size() && !io::isSpace(static_cast<unsigned char>(xml[after])) && xml[after] != '>' && xml[after] != '/')
            continue;  // <PieceX
        const std::size_t end = xml.find('>', after);
        if (end == std::string_view::npos) return;
        if (!visit(xml.substr(at, end - at), end)) return;
    }
}

// Values per tuple over the DataArrays of the first <`section`> (PointData, CellData) in `xml`.
std::uint64_t valuesPerTuple(std::string_view xml, std::string_view section) {
    std::uint64_t values = 0;
    forEachTag(xml, section, [&](std::string_view tag, std::size_t end) {
        if (tag.back() == '/') return false;  // <PointData/>
        std::string closing = "</";
        closing.append(section);
        const std::size_t close = xml.find(closing, end);
        const std::string_view body = xml.substr(end, close == std::string_view::npos ? std::string_view::npos : close - end);
        forEachTag(body, "DataArray", [&](std::string_view array, std::size_t) {
            std::uint64_t k = 1;
            const std::string_view n = attribute(array, "NumberOfComponents");
            if (!n.empty() && !io::parseUInt64(n, k)) k = 1;
            values += std::min<std::uint64_t>(k, 1u << 20);
            return true;
        });
        return false;
    });
    return values;
}

} // namespace

std::optional<MeshCounts> declaredMeshCounts(const std::string& path) {
    const io::FileBytes file(path, "a mesh file", io::FileBytes::Reading::part);
    return file.parse([](std::span<const std::uint8_t> bytes) { return declaredMeshCounts(bytes); });
}

std::optional<MeshCounts> declaredMeshCounts(std::span<const std::uint8_t> bytes) {
    if (io::vtkXmlRootType(bytes) != "UnstructuredGrid") return std::nullopt;
    std::string_view xml(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    if (const std::size_t app = xml.find("<AppendedData"); app != std::string_view::npos) xml = xml.substr(0, app);
    MeshCounts c;
    c.fileBytes = bytes.size();
    bool any = false, bad = false;
    forEachTag(xml, "Piece", [&](std::string_view tag, std::size_t) {
        std::uint64_t np = 0, nc = 0;
        if (!io::parseUInt64(attribute(tag, "NumberOfPoints"), np) || !io::parseUInt64(attribute(tag, "NumberOfCells"), nc)) {
            bad = true;  // the reader says where
            return false;
        }
        c.points = std::min(c.points + np, io::kMaxPoints + 1);
        c.cells = std::min(c.cells + nc, io::kMaxCells + 1);
        any = true;
        return true;
    });
    if (!any || bad) return std::nullopt;
    // Counts beyond 32-bit indices, or more than the file could hold at any compressor's best ratio: the reader
    // refuses those, with their position, before allocating anything.
    const std::uint64_t most = c.fileBytes * io::maxCompressionRatio(io::Compressor::LZMA) + 1024;
    if (!io::beyondIndexLimits(c.points, c.cells).empty() || c.cells > most || c.points > most / 3) return std::nullopt;
    c.tetrahedra = c.cells;
    c.connectivity = 4 * c.cells;
    c.pointValues = valuesPerTuple(xml, "PointData");
    c.cellValues = valuesPerTuple(xml, "CellData");
    return c;
}

} // namespace ugvr
