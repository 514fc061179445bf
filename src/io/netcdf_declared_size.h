#pragma once
// The size a NetCDF file says it has: for a classic file (CDF-1, CDF-2 64-bit offset, CDF-5) the end of the arrays
// its header declares, for a NetCDF-4 file the end-of-file address of its HDF5 superblock. The NetCDF library
// reads a truncated classic file without an error, giving zeros for the missing bytes, and on a truncated HDF5
// file prints a misleading message of its own; the Exodus reader compares these sizes with the file's first.
#include <cstdint>
#include <optional>
#include <span>

namespace ugvr::io {

// The end of the last array's data as the header places them (its `begin` offsets, its dimensions and the
// number of records), or nullopt when the bytes do not start with a well-formed classic header (not a classic
// file, or a header cut short: the library refuses those itself).
[[nodiscard]] std::optional<std::uint64_t> netcdfClassicDataEnd(std::span<const std::uint8_t> bytes);

// The end-of-file address of an HDF5 file's superblock (versions 0 to 3, at the start of the file), or nullopt
// when the bytes do not start with one.
[[nodiscard]] std::optional<std::uint64_t> hdf5DeclaredEnd(std::span<const std::uint8_t> bytes);

} // namespace ugvr::io
