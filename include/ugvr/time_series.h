#pragma once
// Time series: a ParaView collection (.pvd), a file series (several files, or a quoted pattern such as
// "flow_*.vtu"), or one file (one step). Each step is one or more files (a .pvd's parts) read and joined into one
// grid. Opening a series reads only its index (the .pvd, the folder), never the steps' files.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "ugvr/grid.h"
#include "ugvr/mesh_io.h"

namespace ugvr {

struct TimeStep {
    double time = 0;
    std::vector<std::string> parts;  // the files of this step, joined in this order
    // A step of a file that holds several (an Exodus file): its index in the file, given to the reader as
    // ReadOptions::timeIndex.
    std::optional<std::size_t> fileStep;
};

struct TimeSeries {
    std::string origin;           // the .pvd, the pattern, or the first file, for messages
    std::vector<TimeStep> steps;  // in increasing time (a .pvd) or in the order of the number in the names
    std::size_t defaultStep = 0;  // the step when no time or index is given (a Gmsh file's steps: its last)
};

// `inputs`: one .pvd, one Exodus file of several time steps (a series of its steps), one pattern (`*` and `?`
// in the file name), several files, or one file. A file series is sorted by the last number in each file name (numerically: flow_9 before flow_10); its times are the step
// indices 0, 1, ... Throws InputError for a bad .pvd, a pattern that matches nothing, a .pvd among several
// inputs.
TimeSeries openTimeSeries(const std::vector<std::string>& inputs);

// The step for `time` (the nearest; the earlier of two as near) or `index`; neither: the series' defaultStep.
// An index beyond the last step is an InputError.
std::size_t selectTimeStep(const TimeSeries& series, std::optional<double> time, std::optional<std::size_t> index);

// A series of one file that holds several time steps of its own (a Gmsh file's data steps, a CGNS file's
// BaseIterativeData whose FlowSolutionPointers choose the solutions) made a series of those steps, as an Exodus
// file's already is; any other series is returned as it is. For rendering every step: listing a Gmsh file's
// steps parses the file once. `options`: the CGNS base and solution.
TimeSeries withFileTimeSteps(TimeSeries series, const ReadOptions& options);

// Reads step k: its parts (each by readGrid) joined as a .pvtu's pieces are (they must have the same arrays).
// When the series has several steps, `options`' time and time index have chosen the step and are not passed on
// to the parts; a series of one step passes them to its file (a Gmsh file with its own time steps).
RawGrid readTimeStep(const TimeSeries& series, std::size_t k, const ReadOptions& options = {});

// For `ugvr info`: the steps, their times and files, one line each.
std::string describeTimeSeries(const TimeSeries& series);

} // namespace ugvr
