#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "input_checks.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr::cli {

void addInfoCommand(CLI::App& app, InfoArgs& args) {
    CLI::App* cmd = app.add_subcommand("info", "Describe a mesh: cells by type, bounds, arrays and their ranges");
    cmd->add_option("INPUT", args.input, "mesh file (.vtu or .vtk)")->required();
}

int runInfo(const InfoArgs& args) {
    checkInputFile(args.input, "a mesh file");
    const RawGrid grid = readGrid(args.input);
    std::fputs(describeGrid(grid).c_str(), stdout);
    return 0;
}

} // namespace ugvr::cli
