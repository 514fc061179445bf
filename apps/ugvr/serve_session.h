#pragma once
// What `ugvr serve` keeps between requests: the grid as read, the mesh and k-d partition of the field being
// shown, one warm Renderer for the current transfer function and surfaces, and the description /api/info gives.
// A request's scene renders exactly as `ugvr render --scene` renders it (the same calls, the same bytes). Not
// thread-safe: the RenderGate lets one request in at a time.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ugvr/annotate.h"
#include "ugvr/grid.h"
#include "ugvr/image.h"
#include "ugvr/partition.h"
#include "ugvr/renderer.h"
#include "ugvr/scene.h"
#include "ugvr/surface.h"
#include "ugvr/tet_mesh.h"

namespace ugvr::cli {

enum class ImageFormat { Png, Jpeg };

struct RenderedImage {
    std::vector<unsigned char> bytes;
    double ms = 0;                // the renderer's frame time
    std::uint64_t segments = 0;   // ray segments the frame merged
    std::vector<std::string> warnings;  // about the scene over this mesh (checkTransferFunction, ...)
};

class ServeSession {
public:
    // `mesh` and `scene` as `ugvr render` made them from `grid` (meshAndScene); `kdLevels` < 0: from the cell count.
    ServeSession(RawGrid grid, TetMesh mesh, const Scene& scene, const RenderOptions& options, int kdLevels);
    ~ServeSession();

    // GET /api/info: the mesh, its fields (ranges, histograms), the walls, the colour maps and the starting scene.
    [[nodiscard]] const std::string& infoJson() const { return info_; }
    // The scene (parsed from a request, no files named) rendered; InputError / UsageError for what the CLI refuses.
    RenderedImage render(Scene scene, ImageFormat format, int jpegQuality);

private:
    void useField(const std::string& field, int component);
    void useLook(const TransferFunctionSpec& tf, const SurfacesSpec& surfaces);
    const std::vector<std::string>& transferFunctionWarnings(const TransferFunctionSpec& tf);

    RawGrid grid_;
    RenderOptions options_;
    int kdLevels_;
    std::unique_ptr<TetMesh> mesh_;
    int component_ = -1;
    std::unique_ptr<Partition> partition_;
    std::unique_ptr<SurfaceMesh> surfaces_;  // none for Source::None
    SurfacesSpec surfacesLoaded_;            // what surfaces_ was loaded for
    std::unique_ptr<Renderer> renderer_;  // built for tf_ and look_
    TransferFunctionSpec tf_;
    SurfacesSpec look_;
    // The scene checks scan the whole mesh (as long as a small frame): made again only when the transfer
    // function or the field changes, not for each camera of a drag.
    std::optional<TransferFunctionSpec> checkedTf_;
    std::vector<std::string> tfWarnings_;
    Image image_;  // reused from frame to frame
    std::string info_;
};

} // namespace ugvr::cli
