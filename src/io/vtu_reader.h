#pragma once
// The .vtu reader with what a .pvtu index checks its pieces against: the numeric arrays' types as the file
// declares them (RawGrid keeps every value as a double).
#include <pugixml.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "io/grid_join.h"
#include "ugvr/grid.h"

namespace ugvr::io {

struct VtuContent {
    RawGrid grid;
    std::vector<ArraySignature> pointArrays, cellArrays;  // of the first piece, in the order of grid's arrays
};
[[nodiscard]] VtuContent readVtuContent(std::span<const std::uint8_t> bytes, const std::string& name);

// The numeric <DataArray>s (or an index's <PDataArray>s) under `parent` (PointData, PPointData, ...), as the readers keep them: arrays of
// other types are left out.
[[nodiscard]] std::vector<ArraySignature> numericArraySignatures(pugi::xml_node parent);

} // namespace ugvr::io
