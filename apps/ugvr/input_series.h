#pragma once
// The mesh input of `ugvr render` and `ugvr info`: one file, a .pvd collection, a file series (several files or
// a quoted pattern), and the options that pick one time step (--time, --time-index) and join pieces
// (--merge-points). Maps them to the one grid to read.
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "ugvr/grid.h"
#include "ugvr/mesh_io.h"
#include "ugvr/time_series.h"

namespace ugvr::cli {

struct InputArgs {
    std::vector<std::string> inputs;
    std::string time;                      // --time T ("" when not given)
    std::optional<std::size_t> timeIndex;  // --time-index K
    bool mergePoints = false;
    std::string cgnsBase, cgnsSolution;    // --base, --solution (CGNS)
};

// INPUT... (also sets `first`, the first input, which the commands name in messages), --time, --time-index,
// --merge-points.
void addInputOptions(CLI::App* cmd, InputArgs& in, std::string& first);
// --time all: every step, one frame each (ugvr render; apps/ugvr/series_render.h). The other commands refuse it.
bool allTimeSteps(const InputArgs& in);
// What readTimeStep takes for each step of a series (--merge-points).
ReadOptions stepReadOptions(const InputArgs& in);
// Each input exists (a pattern must match a file); the time options are valid.
void checkInputs(const InputArgs& in);
// The series the inputs make, and the step the options choose. `fileSteps`: a Gmsh or CGNS file's own time
// steps make a series too (withFileTimeSteps; a Gmsh file is parsed once more to list them), for `ugvr info`.
struct SelectedStep {
    TimeSeries series;
    std::size_t step = 0;
};
SelectedStep selectInputStep(const InputArgs& in, bool fileSteps = false);
// Reads the chosen step.
RawGrid readInput(const InputArgs& in);
RawGrid readInput(const InputArgs& in, const SelectedStep& selected);

} // namespace ugvr::cli
