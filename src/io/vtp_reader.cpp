// VTK XML PolyData (.vtp) reader, for opaque surfaces: the points, the polygons (fanned) and the triangle
// strips of every piece, and optionally one point- or cell-data array as the surface's field (a polygon's or
// strip's cell value on each of its triangles). Verts and lines draw no surface and are not read. The XML document and the decoding of its arrays are shared with the .vtu reader
// (vtk_xml_arrays.h).
#include <pugixml.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/io_common.h"
#include "io/surface_triangles.h"
#include "io/vtk_xml_arrays.h"
#include "ugvr/error.h"
#include "ugvr/surface.h"

namespace ugvr {

namespace {

using namespace io;

// The field's array in one piece.
struct PieceField {
    bool present = false;
    bool cellData = false;
    std::uint64_t components = 0;
};

// A field array found in a piece: point data, or else cell data of the same name.
struct FieldArray {
    XmlArray array;
    bool cellData = false;
};

class VtpReader {
public:
    VtpReader(std::span<const std::uint8_t> bytes, const std::string& name, const FieldSelection& field)
        : xml_(bytes, name, "PolyData", wrongDatasetType), name_(name), field_(field) {}
    SurfaceMesh read();

private:
    static std::string wrongDatasetType(std::string_view type);
    std::uint64_t countAttribute(pugi::xml_node piece, const char* attribute, bool required) const;
    void readPiece(pugi::xml_node piece, std::size_t index);
    // The <Polys> or <Strips> of a piece (`cells` cells of VTK type `cellType`, the first of them the piece's
    // cell number `firstCell` in VTK's order verts, lines, polys, strips), as triangles.
    void readCells(pugi::xml_node piece, const char* element, std::uint64_t cells, std::uint8_t cellType,
                   std::size_t pointCount, std::uint64_t firstCell, const std::string& where);
    // The field's array in a piece, if it has one; every piece must have it or none.
    std::optional<FieldArray> findFieldArray(pugi::xml_node piece) const;
    void checkSameFieldAsFirstPiece(pugi::xml_node piece, std::size_t index, const std::string& where,
                                    const std::optional<FieldArray>& field);
    // The field's values (a component, or the magnitude), `count` tuples of the array.
    std::vector<double> readFieldValues(const XmlArray& array, std::uint64_t count, Locator& loc);
    void readPointField(const XmlArray& array, std::uint64_t pointCount, std::size_t firstTriangle, const std::string& where);
    void readCellField(const XmlArray& array, std::uint64_t cellCount, std::size_t firstTriangle, const std::string& where);

    VtkXmlFile xml_;
    const std::string& name_;
    const FieldSelection& field_;
    SurfaceMesh mesh_;
    PieceField firstPieceField_;
    std::vector<std::uint64_t> triangleCell_;  // per triangle of the current piece: the piece's cell it came from
};

std::string VtpReader::wrongDatasetType(std::string_view type) {
    return "this is a VTK XML " + datasetDescription(type) +
           "; a surface file must be PolyData (.vtp): extract its surface in VTK/ParaView (\"Extract Surface\") and "
           "save that as .vtp";
}

std::uint64_t VtpReader::countAttribute(pugi::xml_node piece, const char* attribute, bool required) const {
    const pugi::xml_attribute a = piece.attribute(attribute);
    if (!a && !required) return 0;
    std::uint64_t n = 0;
    if (!parseUInt64(a.value(), n)) {
        throw xml_.errorAtNode(piece, std::string("<Piece> needs a ") + attribute +
                                          " attribute (a non-negative integer), got \"" + a.value() + "\"");
    }
    return n;
}

void VtpReader::readPiece(pugi::xml_node node, std::size_t index) {
    const std::string where = "piece " + std::to_string(index);
    const std::uint64_t np = countAttribute(node, "NumberOfPoints", true);
    const std::uint64_t nverts = countAttribute(node, "NumberOfVerts", false);
    const std::uint64_t nlines = countAttribute(node, "NumberOfLines", false);
    const std::uint64_t nstrips = countAttribute(node, "NumberOfStrips", false);
    const std::uint64_t npolys = countAttribute(node, "NumberOfPolys", false);
    // Every point needs at least 3 bytes somewhere and every cell an offset: a header that claims more than the
    // file could hold is rejected before anything is allocated.
    const std::uint64_t budget = xml_.valueBudget();
    if (np > budget / 3 || nstrips > budget || npolys > budget || nverts > budget || nlines > budget) {
        throw xml_.errorAtNode(node, "<Piece> declares " + std::to_string(np) + " points, " + std::to_string(npolys) +
                                         " polygons and " + std::to_string(nstrips) + " strips, far more than a file of " +
                                         std::to_string(xml_.fileSize()) + " bytes can hold");
    }
    if (mesh_.pointCount() + np > kMaxSurfacePoints) {
        throw xml_.errorAtNode(node, "more than " + withCommas(kMaxSurfacePoints) + " points in all pieces: more than a surface can hold");
    }
    std::vector<double> points;
    xml_.readPoints(node, np, where, points);
    const std::size_t firstPoint = mesh_.pointCount(), firstTriangle = mesh_.triangleCount();
    for (std::size_t i = 0; i < np; ++i) {
        mesh_.x.push_back(points[3 * i]);
        mesh_.y.push_back(points[3 * i + 1]);
        mesh_.z.push_back(points[3 * i + 2]);
    }
    triangleCell_.clear();
    readCells(node, "Polys", npolys, kVtkPolygon, firstPoint, nverts + nlines, where);
    readCells(node, "Strips", nstrips, kVtkTriangleStrip, firstPoint, nverts + nlines + npolys, where);

    const std::optional<FieldArray> field = findFieldArray(node);
    checkSameFieldAsFirstPiece(node, index, where, field);
    if (!field) return;
    if (field->cellData) readCellField(field->array, nverts + nlines + npolys + nstrips, firstTriangle, where);
    else readPointField(field->array, np, firstTriangle, where);
}

std::optional<FieldArray> VtpReader::findFieldArray(pugi::xml_node piece) const {
    if (field_.name.empty()) return std::nullopt;
    for (const bool cellData : {false, true}) {
        const char* element = cellData ? "CellData" : "PointData";
        for (pugi::xml_node n : piece.child(element).children("DataArray")) {
            if (field_.name != n.attribute("Name").value()) continue;
            const std::string what = std::string(cellData ? "cell" : "point") + " data array '" + field_.name + "'";
            return FieldArray{xml_.describe(n, what), cellData};
        }
    }
    return std::nullopt;
}

void VtpReader::checkSameFieldAsFirstPiece(pugi::xml_node piece, std::size_t index, const std::string& where,
                                           const std::optional<FieldArray>& array) {
    const PieceField field{array.has_value(), array && array->cellData, array ? array->array.components : 0};
    if (index == 0) {
        firstPieceField_ = field;
        return;
    }
    if (field.present == firstPieceField_.present && field.cellData == firstPieceField_.cellData &&
        field.components == firstPieceField_.components)
        return;
    const auto describe = [&](const PieceField& f) {
        if (!f.present) return "has no point or cell data array '" + field_.name + "'";
        return std::string("has ") + (f.cellData ? "cell" : "point") + " data array '" + field_.name + "' with " +
               std::to_string(f.components) + " component" + (f.components == 1 ? "" : "s");
    };
    throw xml_.errorAtNode(piece, where + " " + describe(field) + " but piece 0 " + describe(firstPieceField_) +
                                      ": ugvr joins the pieces of a file into one surface and needs the field in each");
}

void VtpReader::readCells(pugi::xml_node piece, const char* element, std::uint64_t cells, std::uint8_t cellType,
                          std::size_t firstPoint, std::uint64_t firstCell, const std::string& where) {
    const pugi::xml_node cellsNode = piece.child(element);
    pugi::xml_node conn, offs;
    for (pugi::xml_node n : cellsNode.children("DataArray")) {
        const std::string_view nm = n.attribute("Name").value();
        if (nm == "connectivity") conn = n;
        else if (nm == "offsets") offs = n;
    }
    if (cells == 0 && !conn && !offs) return;
    if (!conn || !offs) {
        throw xml_.errorAtNode(cellsNode ? cellsNode : piece,
                               where + ": <" + element + "> needs the DataArrays connectivity and offsets (missing: " +
                                   (!conn ? "connectivity" : "offsets") + ")");
    }
    const std::string kind = cellType == kVtkPolygon ? "polygon" : "triangle strip";
    const XmlArray oa = xml_.describe(offs, "the " + kind + " offsets array");
    const XmlArray ca = xml_.describe(conn, "the " + kind + " connectivity array");
    for (const XmlArray* a : {&oa, &ca}) {
        if (a->components != 1) throw xml_.errorAtNode(a->node, a->what + " must have 1 component");
    }
    // As a RawGrid of polygons or strips, for the checks the .vtu reader makes on cells.
    RawGrid g;
    g.source = name_;
    Locator offsLoc, connLoc;
    VertexCheck vertices = VertexCheck::of(0, mesh_.pointCount() - firstPoint);
    xml_.readCellList(oa, ca, cells, g.offsets, g.connectivity, offsLoc, connLoc, vertices);
    g.types.assign(static_cast<std::size_t>(cells), cellType);
    const Locator typesLoc = [b = xml_.nodeByte(cellsNode)](std::size_t) { return Position::byte(b); };
    checkCellStructure(g, mesh_.pointCount() - firstPoint, {offsLoc, typesLoc, connLoc}, vertices);

    const auto base = static_cast<std::int64_t>(firstPoint);
    for (std::size_t c = 0; c < cells; ++c) {
        const VertexIndex* ids = g.connectivity.data() + g.offsets[c];
        const auto n = static_cast<std::size_t>(g.offsets[c + 1] - g.offsets[c]);
        const std::size_t before = mesh_.triangleCount();
        if (cellType == kVtkPolygon) addPolygonFan(mesh_, ids, n, base);
        else addTriangleStrip(mesh_, ids, n, base);
        triangleCell_.resize(triangleCell_.size() + (mesh_.triangleCount() - before), firstCell + c);
    }
}

std::vector<double> VtpReader::readFieldValues(const XmlArray& a, std::uint64_t count, Locator& loc) {
    if (field_.component >= 0 && static_cast<std::uint64_t>(field_.component) >= a.components) {
        throw xml_.errorAtNode(a.node, a.what + " has " + std::to_string(a.components) + " component" +
                                           (a.components == 1 ? "" : "s") + " (0.." + std::to_string(a.components - 1) +
                                           "): component " + std::to_string(field_.component) + " is out of range");
    }
    const auto total = checkedMul(count, a.components);
    if (!total) throw xml_.errorAtNode(a.node, a.what + ": the declared size overflows");
    std::vector<double> tuples;
    xml_.readDoubles(a, *total, tuples, &loc);
    const auto c = static_cast<std::size_t>(a.components);
    std::vector<double> values(static_cast<std::size_t>(count));
    for (std::size_t i = 0; i < values.size(); ++i) {
        const double* t = tuples.data() + i * c;
        if (field_.component >= 0) {
            values[i] = t[field_.component];
        } else if (c == 1) {
            values[i] = t[0];
        } else {
            double v = 0;
            for (std::size_t k = 0; k < c; ++k) v += t[k] * t[k];
            values[i] = std::sqrt(v);
        }
    }
    return values;
}

// One value per point, appended to mesh_.pointScalars. The values at the points this piece's triangles use must
// be finite.
void VtpReader::readPointField(const XmlArray& a, std::uint64_t pointCount, std::size_t firstTriangle, const std::string& where) {
    Locator loc;
    const std::vector<double> values = readFieldValues(a, pointCount, loc);
    const std::size_t first = mesh_.pointScalars.size();
    mesh_.pointScalars.insert(mesh_.pointScalars.end(), values.begin(), values.end());
    for (std::size_t t = firstTriangle; t < mesh_.triangleCount(); ++t) {
        for (const std::int32_t p : mesh_.triangles[t]) {
            const std::size_t local = static_cast<std::size_t>(p) - first;
            if (std::isfinite(values[local])) continue;
            throw errorAt(name_, loc(local * static_cast<std::size_t>(a.components) + static_cast<std::size_t>(std::max(field_.component, 0))),
                          a.what + ": point " + std::to_string(local) + " of " + where + " is " + formatNumber(values[local]) +
                              ": the surface's colours need finite values");
        }
    }
    mesh_.fieldName = field_.name;
}

// One value per cell (verts, lines, polys, strips in VTK's order), each polygon's or strip's value given to its
// triangles in mesh_.triangleScalars; those values must be finite.
void VtpReader::readCellField(const XmlArray& a, std::uint64_t cellCount, std::size_t firstTriangle, const std::string& where) {
    Locator loc;
    const std::vector<double> values = readFieldValues(a, cellCount, loc);
    for (std::size_t t = firstTriangle; t < mesh_.triangleCount(); ++t) {
        const std::uint64_t cell = triangleCell_[t - firstTriangle];
        const double v = values[static_cast<std::size_t>(cell)];
        if (!std::isfinite(v)) {
            throw errorAt(name_, loc(static_cast<std::size_t>(cell * a.components) + static_cast<std::size_t>(std::max(field_.component, 0))),
                          a.what + ": cell " + std::to_string(cell) + " of " + where + " is " + formatNumber(v) +
                              ": the surface's colours need finite values");
        }
        mesh_.triangleScalars.push_back(v);
    }
    mesh_.fieldName = field_.name;
}

SurfaceMesh VtpReader::read() {
    const pugi::xml_node pd = xml_.dataset();
    if (!pd.child("Piece")) throw xml_.errorAtNode(pd, "<PolyData> holds no <Piece>");
    std::size_t index = 0;
    for (pugi::xml_node piece : pd.children("Piece")) readPiece(piece, index++);
    requireTriangles(mesh_, name_, "its polygons and triangle strips are empty or have repeated vertices only");
    mesh_.origin = name_;
    return std::move(mesh_);
}

} // namespace

SurfaceMesh readVtp(std::span<const std::uint8_t> bytes, const std::string& name, const FieldSelection& field) {
    return io::readReportingMemory(name, [&] {
        VtpReader reader(bytes, name, field);
        return reader.read();
    });
}

} // namespace ugvr
