#pragma once
// The time steps a Gmsh or CGNS file holds of its own, for the time-series layer (which makes such a file a
// series of its steps when every step is rendered). An Exodus file's steps: io/exodus_reader.h.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "ugvr/mesh_io.h"

namespace ugvr::io {

struct FileTimeSteps {
    std::vector<double> times;    // in the file's step order; fewer than two: the file is one step
    std::size_t defaultStep = 0;  // the step its reader reads when no option picks one (a Gmsh file's last)
};

// A Gmsh file is parsed once without its data records; a CGNS file's BaseIterativeData is read, and counts only
// where a zone's FlowSolutionPointers choose the solution by step (and no --solution in `options` fixes it).
// Other files: no steps.
[[nodiscard]] FileTimeSteps fileTimeSteps(const std::string& path, const ReadOptions& options);

// The readers' own lists (the index of a time is its ReadOptions::timeIndex).
[[nodiscard]] std::vector<double> mshTimes(std::span<const std::uint8_t> bytes, const std::string& name);
[[nodiscard]] std::vector<double> cgnsTimes(const std::string& path, const ReadOptions& options);

} // namespace ugvr::io
