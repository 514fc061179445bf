// See series_range.h.
#include "series_range.h"

#include <algorithm>

#include "render_args.h"
#include "ugvr/auto_scene.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"
#include "ugvr/series_reader.h"
#include "ugvr/tet_mesh.h"

namespace ugvr::cli {

void setSeriesFrameCount(const RenderArgs& a, Scene& scene, std::size_t steps) {
    const int n = static_cast<int>(steps);
    if (scene.orbit.frames != 1 && scene.orbit.frames != n)
        throw UsageError("--time all renders one frame per time step (" + std::to_string(n) + " steps), but " +
                         std::to_string(scene.orbit.frames) +
                         " frames were asked for (--frames, --orbit or the scene's orbit): give the step count or leave it out");
    scene.orbit.frames = n;
    checkOneFrameForStdout(a, scene);
}

bool needsSeriesRange(const RenderArgs& a, const Scene& scene, const TimeSeries& series) {
    if (series.steps.size() < 2 || a.look.range == "per-step" || explicitRange(a)) return false;
    if (a.scene.empty() || !a.look.colormap.empty()) return true;
    return scene.colormap && !scene.colormap->range;
}

FieldRange seriesFieldRange(const RenderArgs& a, const TimeSeries& series, std::string field, int component) {
    FieldRange range{0, 0};
    bool any = false;
    // A step on the points and cells of the one before takes only its field onto that step's mesh (no new build);
    // the kept geometry and the step being read are all that is in memory.
    RawGrid geometry;
    TetMesh mesh;
    SeriesReader reader(series, stepReadOptions(a.in));
    for (std::size_t k = 0; k < series.steps.size(); ++k) {
        SeriesReader::Step read = reader.read(k, field.empty() ? std::vector<std::string>{} : std::vector<std::string>{field});
        RawGrid& grid = read.grid;
        if (field.empty()) field = chooseField(grid).name;
        const FieldSelection selection{field, component};
        if (k > 0 && (read.geometryAsBefore || sameGeometry(grid, geometry))) {
            replaceField(mesh, meshField(mesh, read.geometryAsBefore ? geometry : grid, grid, selection));
        } else {
            mesh = buildTetMesh(grid, selection);
            grid.pointData.clear();
            grid.cellData.clear();
            geometry = std::move(grid);
        }
        if (mesh.tetCount() == 0) continue;
        range = !any ? FieldRange{mesh.scalarMin, mesh.scalarMax}
                       : FieldRange{std::min(range[0], mesh.scalarMin), std::max(range[1], mesh.scalarMax)};
        any = true;
    }
    return range;
}

} // namespace ugvr::cli
