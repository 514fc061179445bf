#pragma once
// Whether a file is CGNS, by its first bytes: an ADF file's "ADF Database Version" header, or an HDF5 file (the
// signature at byte 0) that names CGNSLibraryVersion in its first 64 KB (where the root group's names are) or
// ends in .cgns. Other HDF5 files (netCDF-4, ...) are left to other readers.
#include <cstdint>
#include <span>
#include <string>

namespace ugvr::io {

[[nodiscard]] bool looksLikeCgns(std::span<const std::uint8_t> bytes, const std::string& path);

} // namespace ugvr::io
