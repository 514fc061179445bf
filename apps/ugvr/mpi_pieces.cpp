// Per-piece loading: which file, what it cannot be combined with, and reading a rank's pieces.
#include "mpi_pieces.h"

#include <algorithm>
#include <cctype>

#include "input_series.h"
#include "ugvr/distributed.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr::cli {

namespace {

bool isPvtu(std::string path) {
    std::transform(path.begin(), path.end(), path.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return path.size() > 5 && path.compare(path.size() - 5, 5, ".pvtu") == 0;
}

} // namespace

std::vector<std::string> perPieceInputs(const RenderArgs& a) {
    if (a.mpi.load != "every") return {};
    auto onePvtu = [](const TimeStep& step) { return step.parts.size() == 1 && isPvtu(step.parts[0]); };
    if (!allTimeSteps(a.in)) {
        const SelectedStep s = selectInputStep(a.in);
        const TimeStep& chosen = s.series.steps.at(s.step);
        return onePvtu(chosen) ? std::vector<std::string>{chosen.parts[0]} : std::vector<std::string>{};
    }
    const TimeSeries series = withFileTimeSteps(openTimeSeries(a.in.inputs), stepReadOptions(a.in));
    std::vector<std::string> files;
    for (const TimeStep& step : series.steps) {
        if (!onePvtu(step)) return {};  // a series mixing formats is read whole, step by step
        files.push_back(step.parts[0]);
    }
    return files;
}

void checkPerPieceLoading(const RenderArgs& a, const Scene& scene, bool composite) {
    const std::string what = "--mpi-load every on a .pvtu: every rank reads only its own pieces";
    // The composite strategy re-partitions the pieces' cells into spatial regions; segments renders them as read.
    if (!a.mpi.partition.empty() && !(composite && a.mpi.partition == "spatial"))
        throw UsageError(what + (composite ? " and re-partitions their cells spatially for the composite strategy: "
                                             "--mpi-partition " + a.mpi.partition + " does not apply"
                                           : std::string(" and renders their cells: --mpi-partition does not apply (leave it out, "
                                                         "or use --mpi-load root)")));
    if (a.in.mergePoints)
        throw UsageError(what + ", so no rank sees the points of the others: --merge-points needs --mpi-load root");
    if (scene.surfaces.source != SurfacesSpec::Source::None)
        throw UsageError(what + ", but the surfaces are taken from the whole mesh on rank 0: use --mpi-load root with surfaces");
}

TetMesh loadOwnPieces(const std::string& pvtu, int rank, int ranks, const RenderArgs& a, const Scene& scene) {
    const dist::PieceRange mine = dist::piecesOfRank(pvtuPieceCount(pvtu), ranks, rank);
    if (mine.first == mine.end) return TetMesh{};
    const RawGrid grid = readPvtuPieces(pvtu, stepReadOptions(a.in), mine.first, mine.end);
    return buildTetMesh(grid, FieldSelection{scene.field, scene.component, scene.nanColor.has_value()});
}

} // namespace ugvr::cli
