#pragma once
// The size a NetCDF classic file (CDF-1, CDF-2 64-bit offset, CDF-5) must have for the arrays its header
// declares. The NetCDF library reads a truncated classic file without an error, giving zeros for the missing
// bytes; the Exodus reader compares this size with the file's to refuse such files.
#include <cstdint>
#include <optional>
#include <span>

namespace ugvr::io {

// The end of the last array's data as the header places them (its `begin` offsets, its dimensions and the
// number of records), or nullopt when the bytes do not start with a well-formed classic header (not a classic
// file, or a header cut short: the library refuses those itself).
[[nodiscard]] std::optional<std::uint64_t> netcdfClassicDataEnd(std::span<const std::uint8_t> bytes);

} // namespace ugvr::io
