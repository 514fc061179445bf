// VTK XML UnstructuredGrid (.vtu) reader: pieces of points, cells and point/cell data. The XML document and
// the decoding of its arrays (every format, encoding and compressor) are shared with the .vtp reader
// (vtk_xml_arrays.h).
#include <pugixml.hpp>

#include <algorithm>
#include <cstring>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/io_common.h"
#include "io/vtk_xml_arrays.h"
#include "io/vtu_reader.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr {

namespace {

using namespace io;

class GeometryKey;

struct Piece {
    std::size_t pointCount = 0, cellCount = 0;
    std::vector<double> points;
    std::vector<VertexIndex> connectivity;
    std::vector<std::int64_t> offsets;
    std::vector<std::uint8_t> types;
    std::vector<DataArray> pointData, cellData;
    std::uint64_t pointDataByte = 0, cellDataByte = 0, byte = 0;
};

class VtuReader {
public:
    VtuReader(std::span<const std::uint8_t> bytes, const std::string& name)
        : xml_(bytes, name, "UnstructuredGrid", wrongVtuDatasetType), name_(name) {}
    // `only` (if given): the names of the point and cell arrays to read, and no points or cells.
    VtuContent read(const std::vector<std::string>* only = nullptr);
    // The file's GeometryRecord (vtu_reader.h); `bytes`, the file's. Its arrays' ends are those found while they
    // were decoded, where they were read.
    std::optional<GeometryRecord> geometryRecord(std::span<const std::uint8_t> bytes) const;
    // Whether the file's geometry is `previous` (another file's record), found without decoding.
    bool geometryAsIn(std::span<const std::uint8_t> bytes, const GeometryRecord& previous) const;
    // Whether the first piece has a point or cell array of one of these names.
    bool hasArrayNamed(const std::vector<std::string>& names) const;

private:
    Piece readPiece(pugi::xml_node piece, std::size_t index, const std::vector<std::string>* only);
    bool walkGeometry(GeometryKey& key) const;
    bool appendArrayBytes(pugi::xml_node parent, GeometryKey& key) const;
    void checkDeclaredTotals(pugi::xml_node ug) const;
    // The piece's <Cells> into g.types, g.offsets and g.connectivity, checked against its points.
    void readCells(pugi::xml_node piece, const std::string& where, std::uint64_t cells, RawGrid& g);

    VtkXmlFile xml_;
    const std::string& name_;
};

// The pieces' declared counts together, before any is read (each piece's own are checked as it is read, after
// the file's size: a header claiming more than the file holds is corrupt before it is too large).
void VtuReader::checkDeclaredTotals(pugi::xml_node ug) const {
    std::uint64_t points = 0, cells = 0;
    for (pugi::xml_node pn : ug.children("Piece")) {
        std::uint64_t np = 0, nc = 0;
        if (!parseUInt64(pn.attribute("NumberOfPoints").value(), np) || !parseUInt64(pn.attribute("NumberOfCells").value(), nc))
            return;  // reported with its position when the piece is read
        if (!beyondIndexLimits(np, nc).empty()) return;  // the piece's own checks report it as it is read
        points += np;
        cells += nc;
        if (const std::string beyond = beyondIndexLimits(points, cells); !beyond.empty())
            throw xml_.errorAtNode(pn, "the pieces up to this one together: " + beyond);
    }
}

} // namespace

std::string io::wrongVtuDatasetType(std::string_view type) {
    if (type == "PUnstructuredGrid") {
        return "this is a parallel .pvtu index (type=\"PUnstructuredGrid\"), not an UnstructuredGrid: its pieces are "
               "read through its path (readGrid, readPvtu)";
    }
    return "this is a VTK XML " + datasetDescription(type) +
           "; ugvr reads only UnstructuredGrid (.vtu) files (convert with VTK/ParaView, e.g. "
           "vtkAppendFilter or \"Append Datasets\", then save as .vtu)";
}

namespace {

// A file's GeometryRecord as its geometry is walked: each item written, or matched against a previous file's
// record. An appended array is matched as a prefix of the bytes from the array's start (VtkXmlFile::appendedFrom),
// so that a step on the same geometry finds it without decoding anything to learn where the array ends; it is
// recorded as its place in the file (its end found as the array was decoded), not copied.
class GeometryKey {
public:
    // `previous`: the record to match; nullptr: write one of `file`.
    GeometryKey(std::span<const std::uint8_t> file, const GeometryRecord* previous) : previous_(previous) { out_.file = file; }

    void text(std::string_view t) { exact(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(t.data()), t.size())); }
    // False where the array's header is corrupt (the decoding reports it).
    bool array(const VtkXmlFile& xml, const XmlArray& a) {
        const auto from = xml.appendedFrom(a);
        if (from && previous_) return prefix(*from), true;
        const auto bytes = xml.encodedData(a);
        if (!bytes) return false;
        if (from) {
            out_.appended.push_back({static_cast<std::uint64_t>(bytes->data() - out_.file.data()), bytes->size()});
        } else {
            exact(*bytes);
        }
        return true;
    }
    [[nodiscard]] bool matched() const {
        return matching_ && at_ == previous_->text.size() && nextAppended_ == previous_->appended.size();
    }
    GeometryRecord written() { return std::move(out_); }

private:
    void exact(std::span<const std::uint8_t> bytes) {
        if (!previous_) {
            const std::uint64_t n = bytes.size();
            const auto* p = reinterpret_cast<const std::uint8_t*>(&n);
            out_.text.insert(out_.text.end(), p, p + sizeof n);
            out_.text.insert(out_.text.end(), bytes.begin(), bytes.end());
            return;
        }
        const auto n = nextSize();
        matching_ = matching_ && n && *n == bytes.size() && std::memcmp(previous_->text.data() + at_, bytes.data(), bytes.size()) == 0;
        if (matching_) at_ += bytes.size();
    }
    void prefix(std::span<const std::uint8_t> from) {
        matching_ = matching_ && nextAppended_ < previous_->appended.size();
        if (!matching_) return;
        const GeometryRecord::Range r = previous_->appended[nextAppended_++];
        matching_ = r.offset <= previous_->file.size() && r.size <= previous_->file.size() - r.offset && r.size <= from.size() &&
                    std::memcmp(previous_->file.data() + r.offset, from.data(), r.size) == 0;
    }
    // The size of the previous file's next text item, checked to lie in it.
    std::optional<std::uint64_t> nextSize() {
        const std::vector<std::uint8_t>& text = previous_->text;
        if (!matching_ || text.size() - at_ < sizeof(std::uint64_t)) return std::nullopt;
        std::uint64_t n = 0;
        std::memcpy(&n, text.data() + at_, sizeof n);
        at_ += sizeof n;
        if (n > text.size() - at_) return std::nullopt;
        return n;
    }

    const GeometryRecord* previous_;
    GeometryRecord out_;
    std::size_t at_ = 0, nextAppended_ = 0;
    bool matching_ = true;
};

} // namespace

// Every <DataArray> under `parent`: its attributes but the offset (where it lies in the appended data, which
// moves with the arrays before it), then its encoded data.
bool VtuReader::appendArrayBytes(pugi::xml_node parent, GeometryKey& key) const {
    key.text(parent ? "present" : "absent");
    for (pugi::xml_node n : parent.children()) {
        key.text(n.name());
        for (pugi::xml_attribute at : n.attributes()) {
            if (std::string_view(at.name()) == "offset") continue;
            key.text(at.name());
            key.text(at.value());
        }
        if (std::string_view(n.name()) != "DataArray") continue;
        std::string skip;
        const auto desc = xml_.describeOptional(n, "an array", &skip);
        if (!desc || !key.array(xml_, *desc)) return false;
    }
    return true;
}

bool VtuReader::walkGeometry(GeometryKey& key) const {
    key.text(xml_.storageKey());
    try {
        for (pugi::xml_node pn : xml_.dataset().children("Piece")) {
            key.text(pn.attribute("NumberOfPoints").value());
            key.text(pn.attribute("NumberOfCells").value());
            if (!appendArrayBytes(pn.child("Points"), key) || !appendArrayBytes(pn.child("Cells"), key)) return false;
        }
    } catch (const InputError&) {
        return false;  // a bad array: the decoding reports it
    }
    return true;
}

std::optional<GeometryRecord> VtuReader::geometryRecord(std::span<const std::uint8_t> bytes) const {
    GeometryKey key(bytes, nullptr);
    if (!walkGeometry(key)) return std::nullopt;
    return key.written();
}

bool VtuReader::geometryAsIn(std::span<const std::uint8_t> bytes, const GeometryRecord& previous) const {
    GeometryKey key(bytes, &previous);
    return walkGeometry(key) && key.matched();
}

bool VtuReader::hasArrayNamed(const std::vector<std::string>& names) const {
    const pugi::xml_node piece = xml_.dataset().child("Piece");
    for (const char* group : {"PointData", "CellData"}) {
        for (pugi::xml_node n : piece.child(group).children("DataArray")) {
            if (std::find(names.begin(), names.end(), n.attribute("Name").value()) != names.end()) return true;
        }
    }
    return false;
}

io::PieceCounts io::pieceCounts(const VtkXmlFile& xml, pugi::xml_node node) {
    std::uint64_t np = 0, nc = 0;
    if (!parseUInt64(node.attribute("NumberOfPoints").value(), np)) {
        throw xml.errorAtNode(node, "<Piece> needs a NumberOfPoints attribute (a non-negative integer), got \"" +
                                        std::string(node.attribute("NumberOfPoints").value()) + "\"");
    }
    if (!parseUInt64(node.attribute("NumberOfCells").value(), nc)) {
        throw xml.errorAtNode(node, "<Piece> needs a NumberOfCells attribute (a non-negative integer), got \"" +
                                        std::string(node.attribute("NumberOfCells").value()) + "\"");
    }
    // Every point needs at least 3 bytes of data somewhere (compressed or not) and every cell a type byte: a header
    // that claims more than the file could hold is rejected before anything is allocated.
    const std::uint64_t budget = xml.valueBudget();
    if (np > budget / 3 || nc > budget) {
        throw xml.errorAtNode(node, "<Piece> declares " + std::to_string(np) + " points and " + std::to_string(nc) +
                                        " cells, far more than a file of " + std::to_string(xml.fileSize()) +
                                        " bytes can hold");
    }
    if (const std::string beyond = beyondIndexLimits(np, nc); !beyond.empty()) throw xml.errorAtNode(node, "<Piece> " + beyond);
    return {np, nc};
}

std::optional<io::CellArrays> io::describeCells(const VtkXmlFile& xml, pugi::xml_node node, const std::string& where,
                                                std::uint64_t nc) {
    const pugi::xml_node cellsNode = node.child("Cells");
    pugi::xml_node conn, offs, types;
    for (pugi::xml_node n : cellsNode.children("DataArray")) {
        const std::string_view nm = n.attribute("Name").value();
        if (nm == "connectivity") conn = n;
        else if (nm == "offsets") offs = n;
        else if (nm == "types") types = n;
        // faces / faceoffsets (polyhedra) are not needed: polyhedron cells are skipped later.
    }
    if (nc == 0 && !conn && !offs && !types) return std::nullopt;
    if (!conn || !offs || !types) {
        throw xml.errorAtNode(cellsNode ? cellsNode : node,
                              where + ": <Cells> needs the DataArrays connectivity, offsets and types (missing: " +
                                  std::string(!conn ? "connectivity " : "") + (!offs ? "offsets " : "") +
                                  (!types ? "types" : "") + ")");
    }
    CellArrays cells{xml.describe(types, "the cell types array"), xml.describe(offs, "the cell offsets array"),
                     xml.describe(conn, "the connectivity array")};
    for (const XmlArray* a : {&cells.types, &cells.offsets, &cells.connectivity}) {
        if (a->components != 1) throw xml.errorAtNode(a->node, a->what + " must have 1 component");
    }
    return cells;
}

namespace {

Piece VtuReader::readPiece(pugi::xml_node node, std::size_t index, const std::vector<std::string>* only) {
    Piece piece;
    piece.byte = xml_.nodeByte(node);
    const std::string where = "piece " + std::to_string(index);
    const auto [np, nc] = pieceCounts(xml_, node);
    piece.pointCount = static_cast<std::size_t>(np);
    piece.cellCount = static_cast<std::size_t>(nc);

    RawGrid g;
    g.source = name_;
    if (!only) {
        xml_.readPoints(node, np, where, g.points);
        readCells(node, where, nc, g);
    }

    piece.points = std::move(g.points);
    piece.connectivity = std::move(g.connectivity);
    piece.offsets = std::move(g.offsets);
    piece.types = std::move(g.types);

    const pugi::xml_node pd = node.child("PointData");
    const pugi::xml_node cd = node.child("CellData");
    piece.pointDataByte = pd ? xml_.nodeByte(pd) : piece.byte;
    piece.cellDataByte = cd ? xml_.nodeByte(cd) : piece.byte;
    piece.pointData = xml_.readDataArrays(pd, np, where, "point data", only);
    piece.cellData = xml_.readDataArrays(cd, nc, where, "cell data", only);
    return piece;
}

// Cells: types, then offsets, then the connectivity the offsets call for.
void VtuReader::readCells(pugi::xml_node node, const std::string& where, std::uint64_t nc, RawGrid& g) {
    const std::uint64_t pieceByte = xml_.nodeByte(node);
    Locator typesLoc = [pieceByte](std::size_t) { return Position::byte(pieceByte); };
    Locator offsLoc = typesLoc, connLoc = typesLoc;
    VertexCheck vertices = VertexCheck::of(0, g.pointCount());
    if (const auto cells = describeCells(xml_, node, where, nc)) {
        resizeLarge(g.types, static_cast<std::size_t>(nc));
        xml_.readCellTypes(cells->types, nc, g.types.data(), &typesLoc);
        xml_.readCellList(cells->offsets, cells->connectivity, nc, g.offsets, g.connectivity, offsLoc, connLoc, vertices);
    } else {
        g.offsets.assign(1, 0);
    }
    checkCellStructure(g, g.pointCount(), {offsLoc, typesLoc, connLoc}, vertices);
}

std::string arrayList(const std::vector<DataArray>& arrays) {
    if (arrays.empty()) return "none";
    std::string s;
    for (const auto& a : arrays) {
        if (!s.empty()) s += ", ";
        s += "'" + a.name + "' (" + std::to_string(a.components) + ")";
    }
    return s;
}

void appendArrays(std::vector<DataArray>& into, std::vector<DataArray>& from, bool first, const std::string& file,
                  std::uint64_t byte, std::size_t pieceIndex, const std::string& kind) {
    if (first) {
        into = std::move(from);
        return;
    }
    bool same = into.size() == from.size();
    for (std::size_t i = 0; same && i < into.size(); ++i) {
        same = into[i].name == from[i].name && into[i].components == from[i].components;
    }
    if (!same) {
        throw errorAtByte(file, byte,
                          "piece " + std::to_string(pieceIndex) + " has other " + kind + " arrays (" + arrayList(from) +
                              ") than piece 0 (" + arrayList(into) +
                              "): ugvr joins the pieces of a file into one grid and needs the same arrays in each");
    }
    for (std::size_t i = 0; i < into.size(); ++i) {
        into[i].values.insert(into[i].values.end(), from[i].values.begin(), from[i].values.end());
    }
}

VtuContent VtuReader::read(const std::vector<std::string>* only) {
    const pugi::xml_node ug = xml_.dataset();
    VtuContent content;
    RawGrid& grid = content.grid;
    grid.source = name_;
    const pugi::xml_node firstPiece = ug.child("Piece");
    if (!firstPiece) throw xml_.errorAtNode(ug, "<UnstructuredGrid> holds no <Piece>");
    if (const pugi::xml_node pd = firstPiece.child("PointData")) grid.activePointScalars = pd.attribute("Scalars").value();
    if (const pugi::xml_node cd = firstPiece.child("CellData")) grid.activeCellScalars = cd.attribute("Scalars").value();
    content.pointArrays = numericArraySignatures(firstPiece.child("PointData"));
    content.cellArrays = numericArraySignatures(firstPiece.child("CellData"));

    checkDeclaredTotals(ug);
    std::size_t index = 0;
    for (pugi::xml_node pn : ug.children("Piece")) {
        Piece piece = readPiece(pn, index, only);
        const bool first = index == 0;
        if (first) {
            grid.points = std::move(piece.points);
            grid.connectivity = std::move(piece.connectivity);
            grid.offsets = std::move(piece.offsets);
            grid.types = std::move(piece.types);
        } else {
            const auto pointBase = static_cast<std::int64_t>(grid.pointCount());
            const std::int64_t connBase = grid.offsets.empty() ? 0 : grid.offsets.back();
            if (grid.pointCount() + piece.pointCount > static_cast<std::size_t>(INT64_MAX / 2)) {
                throw errorAtByte(name_, piece.byte, "too many points in all pieces together");
            }
            grid.points.insert(grid.points.end(), piece.points.begin(), piece.points.end());
            grid.connectivity.reserve(grid.connectivity.size() + piece.connectivity.size());
            for (const VertexIndex v : piece.connectivity) grid.connectivity.push_back(static_cast<VertexIndex>(v + pointBase));
            for (std::size_t i = 1; i < piece.offsets.size(); ++i) grid.offsets.push_back(piece.offsets[i] + connBase);
            grid.types.insert(grid.types.end(), piece.types.begin(), piece.types.end());
        }
        appendArrays(grid.pointData, piece.pointData, first, name_, piece.pointDataByte, index, "point data");
        appendArrays(grid.cellData, piece.cellData, first, name_, piece.cellDataByte, index, "cell data");
        ++index;
    }
    grid.pieces = index;
    grid.warnings = xml_.takeWarnings();
    return content;
}

} // namespace

namespace io {

std::vector<ArraySignature> numericArraySignatures(pugi::xml_node parent) {
    std::vector<ArraySignature> out;
    for (pugi::xml_node n : parent.children()) {
        const std::string_view tag = n.name();
        if (tag != "DataArray" && tag != "PDataArray") continue;
        const std::string_view type = n.attribute("type").value();
        if (!scalarTypeFromXml(type)) continue;
        std::uint64_t components = 1;
        if (const auto nc = n.attribute("NumberOfComponents")) {
            if (!parseUInt64(nc.value(), components)) components = 0;
        }
        out.push_back({n.attribute("Name").value(), static_cast<int>(components), std::string(type)});
    }
    return out;
}

VtuContent readVtuContent(std::span<const std::uint8_t> bytes, const std::string& name) {
    return readReportingMemory(name, [&] {
        VtuReader reader(bytes, name);
        return reader.read();
    });
}

VtuStep readVtuStep(std::span<const std::uint8_t> bytes, const std::string& name,
                    const GeometryRecord* previousGeometry, const std::vector<std::string>& arrays) {
    return readReportingMemory(name, [&] {
        VtuReader reader(bytes, name);
        VtuStep step;
        const bool asBefore = previousGeometry && reader.geometryAsIn(bytes, *previousGeometry);
        step.geometryOmitted = asBefore && !arrays.empty() && reader.hasArrayNamed(arrays);
        step.grid = reader.read(step.geometryOmitted ? &arrays : nullptr).grid;
        step.geometryAsPrevious = asBefore;
        if (!asBefore) step.geometry = reader.geometryRecord(bytes).value_or(GeometryRecord{});
        return step;
    });
}

} // namespace io

RawGrid readVtu(std::span<const std::uint8_t> bytes, const std::string& name) {
    return io::readVtuContent(bytes, name).grid;
}

} // namespace ugvr