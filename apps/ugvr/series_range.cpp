// See series_range.h.
#include "series_range.h"

#include <algorithm>

#include "ugvr/auto_scene.h"
#include "ugvr/mesh_io.h"
#include "ugvr/tet_mesh.h"

namespace ugvr::cli {

bool needsSeriesRange(const RenderArgs& a, const Scene& scene, const TimeSeries& series) {
    if (series.steps.size() < 2 || a.look.range == "per-step" || explicitRange(a)) return false;
    if (a.scene.empty() || !a.look.colormap.empty()) return true;
    return scene.colormap && !scene.colormap->range;
}

FieldRange seriesFieldRange(const RenderArgs& a, const TimeSeries& series, std::string field, int component) {
    FieldRange range{0, 0};
    bool any = false;
    for (std::size_t k = 0; k < series.steps.size(); ++k) {
        // The grid goes out of scope before the next step is read.
        const RawGrid grid = readTimeStep(series, k, stepReadOptions(a.in));
        if (field.empty()) field = chooseField(grid).name;
        const TetMesh mesh = buildTetMesh(grid, FieldSelection{field, component});
        if (mesh.tetCount() == 0) continue;
        range = !any ? FieldRange{mesh.scalarMin, mesh.scalarMax}
                       : FieldRange{std::min(range[0], mesh.scalarMin), std::max(range[1], mesh.scalarMax)};
        any = true;
    }
    return range;
}

} // namespace ugvr::cli
