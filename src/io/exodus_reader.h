#pragma once
// Exodus II input (src/io/exodus_reader.cpp) as the other input code sees it: which files are Exodus files, and
// the times of their steps (the time-series layer makes a file of several steps a series of its own).
#include <string>
#include <vector>

namespace ugvr::io {

// A NetCDF file (by its signature), or an HDF5 file (NetCDF-4) with an Exodus extension (.exo, .e, .ex2, .exii,
// .g, .gen): other HDF5 files (CGNS) are not Exodus files.
[[nodiscard]] bool isExodusFile(const std::string& path);

// The time of each step in the file, in its order (none for a mesh without results).
[[nodiscard]] std::vector<double> exodusTimes(const std::string& path);

} // namespace ugvr::io
