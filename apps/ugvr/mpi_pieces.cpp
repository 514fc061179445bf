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

std::string perPieceInput(const RenderArgs& a) {
    if (a.mpi.load != "every" || allTimeSteps(a.in)) return {};  // a series' steps are read whole
    const SelectedStep s = selectInputStep(a.in);
    const std::vector<std::string>& parts = s.series.steps.at(s.step).parts;
    return parts.size() == 1 && isPvtu(parts[0]) ? parts[0] : std::string();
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
