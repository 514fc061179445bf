#pragma once
// GET /api/info of `ugvr serve`: what the viewer page needs to draw its controls, as JSON.
#include <cstddef>

#include <nlohmann/json.hpp>

#include "ugvr/grid.h"
#include "ugvr/renderer.h"
#include "ugvr/scene.h"
#include "ugvr/tet_mesh.h"

namespace ugvr::cli {

// The most a request body may hold (a scene is a small JSON object; larger bodies answer 413).
inline constexpr std::size_t kMaxRequestBodyBytes = 1u << 20;
// Bins of each field's histogram (the opacity editor draws it).
inline constexpr int kViewerHistogramBins = 64;

// The mesh (counts, bounds), every point and cell array (components, range and histogram of its values, the
// magnitude of a multi-component array), the walls, the built-in colour maps, the limits on requests, the
// renderer's threads, and `scene`, the scene the page starts from.
nlohmann::json viewerInfo(const RawGrid& grid, const TetMesh& mesh, const Scene& scene, const RenderOptions& options);

} // namespace ugvr::cli
