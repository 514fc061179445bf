// See input_series.h.
#include "input_series.h"

#include <cmath>

#include "input_checks.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr::cli {

namespace {

std::optional<double> timeValue(const InputArgs& in) {
    if (in.time.empty() || allTimeSteps(in)) return std::nullopt;
    std::size_t used = 0;
    double t = 0;
    try {
        t = std::stod(in.time, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != in.time.size() || !std::isfinite(t))
        throw UsageError("--time " + in.time + ": expected a number (a time of the series), or all (ugvr render: one frame per step)");
    return t;
}

ReadOptions readOptions(const InputArgs& in) {
    ReadOptions o;
    o.mergePoints = in.mergePoints;
    o.time = timeValue(in);
    o.timeIndex = in.timeIndex;
    o.cgnsBase = in.cgnsBase;
    o.cgnsSolution = in.cgnsSolution;
    return o;
}

} // namespace

bool allTimeSteps(const InputArgs& in) { return in.time == "all"; }

ReadOptions stepReadOptions(const InputArgs& in) { return readOptions(in); }

void addInputOptions(CLI::App* cmd, InputArgs& in, std::string& first) {
    cmd->add_option("INPUT", in.inputs,
                    "mesh file (.vtu, .pvtu, .vtk, .msh, .cgns, .exo), a .pvd collection, or several files or a quoted pattern "
                    "(\"flow_*.vtu\") of a time series")
        ->required()
        ->each([&first](const std::string& s) {
            if (first.empty()) first = s;
        });
    auto* time = cmd->add_option("--time", in.time, "time step of a series (.pvd, several files, an Exodus file) or of a .msh's data or a CGNS file's BaseIterativeData: the nearest to T; all (ugvr render): one "
                                "frame per step of the series");
    cmd->add_option("--time-index", in.timeIndex, "time step by index (from 0)")->excludes(time);
    cmd->add_flag("--merge-points", in.mergePoints, "merge points of equal coordinates where pieces or parts are joined (.vtu pieces, .pvtu, .pvd, CGNS zones)");
    cmd->add_option("--base", in.cgnsBase, "CGNS: the CGNSBase_t to read, by name or index (from 0); default: the first 3-D base");
    cmd->add_option("--solution", in.cgnsSolution, "CGNS: the FlowSolution_t to read, by name or index (from 0); default: the time step's, "
                                                   "else the first at Vertex and the first at CellCenter");
}

void checkInputs(const InputArgs& in) {
    (void)timeValue(in);
    for (const std::string& path : in.inputs) {
        const bool pattern = std::filesystem::path(path).filename().string().find_first_of("*?[") != std::string::npos;
        if (pattern && !std::filesystem::exists(path)) {
            if (in.inputs.size() > 1) throw UsageError(path + ": a pattern must be the only input");
            continue;  // matched when the series is opened
        }
        checkInputFile(path, "a mesh file");
    }
}

SelectedStep selectInputStep(const InputArgs& in, bool fileSteps) {
    if (allTimeSteps(in)) throw UsageError("--time all: only ugvr render renders every step of a series; pick one with --time T or --time-index K");
    SelectedStep s{openTimeSeries(in.inputs), 0};
    if (fileSteps) s.series = withFileTimeSteps(std::move(s.series), readOptions(in));
    // One file: its own time steps, if any (a .msh's data), take the options.
    if (s.series.steps.size() > 1) s.step = selectTimeStep(s.series, timeValue(in), in.timeIndex);
    return s;
}

RawGrid readInput(const InputArgs& in, const SelectedStep& selected) {
    return readTimeStep(selected.series, selected.step, readOptions(in));
}

RawGrid readInput(const InputArgs& in) { return readInput(in, selectInputStep(in)); }

} // namespace ugvr::cli
