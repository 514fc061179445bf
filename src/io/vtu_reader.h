#pragma once
// The .vtu reader with what a .pvtu index checks its pieces against: the numeric arrays' types as the file
// declares them (RawGrid keeps every value as a double).
#include <pugixml.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/grid_join.h"
#include "io/vtk_xml_arrays.h"
#include "ugvr/grid.h"

namespace ugvr::io {

struct VtuContent {
    RawGrid grid;
    std::vector<ArraySignature> pointArrays, cellArrays;  // of the first piece, in the order of grid's arrays
};
[[nodiscard]] VtuContent readVtuContent(std::span<const std::uint8_t> bytes, const std::string& name);

// What a time step's geometry is compared with: the bytes its points and cells are decoded from. `text` holds,
// each with its size, the storage attributes, each piece's counts, the <Points> and <Cells> arrays' attributes but
// their offsets, and the data of the arrays that are not appended; `appended`, each appended array's encoded data
// as its place in `file`, the step's bytes, which whoever holds the record keeps (they are not copied).
struct GeometryRecord {
    struct Range {
        std::uint64_t offset = 0, size = 0;
    };
    std::span<const std::uint8_t> file;
    std::vector<std::uint8_t> text;
    std::vector<Range> appended;
    [[nodiscard]] bool empty() const { return text.empty(); }
};

// A time step's .vtu, read knowing the step before's: `geometry` is its record (empty where a header is corrupt),
// of `bytes`. When the file's geometry is `previousGeometry`'s (found without decoding anything:
// `geometryAsPrevious`, and `geometry` is left empty) and a point or cell array is named in `arrays`, the points and
// cells are not decoded (`geometryOmitted`: the grid has none) and only the arrays named are; else the file is
// read whole.
struct VtuStep {
    RawGrid grid;
    bool geometryOmitted = false;
    bool geometryAsPrevious = false;
    GeometryRecord geometry;
};
[[nodiscard]] VtuStep readVtuStep(std::span<const std::uint8_t> bytes, const std::string& name,
                                  const GeometryRecord* previousGeometry, const std::vector<std::string>& arrays);

// The .vtu reader's checks of one <Piece>, for a reader that decodes its arrays elsewhere (a .pvtu's pieces,
// straight into the joined grid).
[[nodiscard]] std::string wrongVtuDatasetType(std::string_view type);
struct PieceCounts {
    std::uint64_t points = 0, cells = 0;
};
// NumberOfPoints and NumberOfCells, checked against the file's size and ugvr's limits.
[[nodiscard]] PieceCounts pieceCounts(const VtkXmlFile& xml, pugi::xml_node piece);
struct CellArrays {
    XmlArray types, offsets, connectivity;
};
// The <Cells> arrays of a piece of `cells` cells, checked; nullopt when it has no cells and no <Cells> arrays.
[[nodiscard]] std::optional<CellArrays> describeCells(const VtkXmlFile& xml, pugi::xml_node piece, const std::string& where,
                                                      std::uint64_t cells);

// The numeric <DataArray>s (or an index's <PDataArray>s) under `parent` (PointData, PPointData, ...), as the readers keep them: arrays of
// other types are left out.
[[nodiscard]] std::vector<ArraySignature> numericArraySignatures(pugi::xml_node parent);

} // namespace ugvr::io
