// See serve_info.h.
#include "serve_info.h"

#include <cmath>
#include <filesystem>

#include "ugvr/colormap.h"
#include "ugvr/field_stats.h"
#include "ugvr/isa.h"
#include "ugvr/scene_writer.h"
#include "ugvr/surface.h"

namespace ugvr::cli {
namespace {

// The value per tuple the renderer would show by default: the component itself, or the magnitude.
std::vector<double> tupleValues(const DataArray& array) {
    if (array.components == 1) return array.values;
    std::vector<double> out(array.tuples());
    for (std::size_t t = 0; t < out.size(); ++t) {
        double sum = 0;
        for (int c = 0; c < array.components; ++c) {
            const double v = array.values[t * array.components + c];
            sum += v * v;
        }
        out[t] = std::sqrt(sum);
    }
    return out;
}

nlohmann::json describeArray(const DataArray& array, const char* association) {
    const FieldHistogram h = fieldHistogram(tupleValues(array), kViewerHistogramBins);
    return {{"name", array.name},
            {"association", association},
            {"components", array.components},
            {"range", {h.lo, h.hi}},
            {"histogram", {{"lo", h.lo}, {"hi", h.hi}, {"counts", h.weights}}}};
}

nlohmann::json boundsJson(const Bounds& b) { return {{"lo", b.lo}, {"hi", b.hi}}; }

} // namespace

nlohmann::json viewerInfo(const RawGrid& grid, const TetMesh& mesh, const Scene& scene, const RenderOptions& options) {
    nlohmann::json fields = nlohmann::json::array();
    for (const DataArray& a : grid.pointData) fields.push_back(describeArray(a, "point"));
    for (const DataArray& a : grid.cellData) fields.push_back(describeArray(a, "cell"));
    const BoundaryCounts faces = countBoundaryFaces(mesh);
    return {
        {"mesh",
         {{"name", std::filesystem::path(grid.source).filename().string()},
          {"points", grid.pointCount()},
          {"cells", grid.cellCount()},
          {"tets", mesh.tetCount()},
          {"dropped_cells", mesh.report.skippedCells + mesh.report.degenerateDropped},
          {"bounds", boundsJson(mesh.bounds)}}},
        {"fields", fields},
        {"walls", {{"faces", faces.walls}, {"boundary_faces", faces.boundary}}},
        {"colormaps", builtinColormapNames()},
        {"limits", {{"max_image_side", kMaxImageSide}, {"max_image_pixels", kMaxImagePixels}, {"max_body_bytes", kMaxRequestBodyBytes}}},
        {"renderer",
         {{"threads", options.projectors + (options.imageSpace ? 0 : options.pipeline.mergers)},
          {"parallelism", options.imageSpace ? "image" : "object"},
          {"kernels", isaName(activeIsa())}}},
        {"scene", nlohmann::json::parse(sceneToJson(scene))},
    };
}

} // namespace ugvr::cli
