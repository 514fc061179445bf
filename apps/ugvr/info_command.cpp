#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "input_checks.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr::cli {

void addInfoCommand(CLI::App& app, InfoArgs& args) {
    CLI::App* cmd = app.add_subcommand("info", "Describe a mesh: cells by type, bounds, arrays and their ranges");
    addInputOptions(cmd, args.in, args.input);
}

int runInfo(const InfoArgs& args) {
    checkInputs(args.in);
    const SelectedStep selected = selectInputStep(args.in, true);
    if (selected.series.steps.size() > 1) {
        std::fputs(describeTimeSeries(selected.series).c_str(), stdout);
        std::printf("step         %zu (t = %g)\n", selected.step, selected.series.steps[selected.step].time);
    }
    const RawGrid grid = readInput(args.in, selected);
    std::fputs(describeGrid(grid).c_str(), stdout);
    return 0;
}

} // namespace ugvr::cli
