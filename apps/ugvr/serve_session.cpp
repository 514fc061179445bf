// See serve_session.h.
#include "serve_session.h"

#include "render_args.h"
#include "render_frame.h"
#include "serve_info.h"
#include "ugvr/camera_path.h"
#include "ugvr/colormap.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"
#include "ugvr/scene_checks.h"
#include "ugvr/transfer_function.h"
#include "ugvr/view.h"

namespace ugvr::cli {
namespace {

bool sameTransferFunction(const TransferFunctionSpec& a, const TransferFunctionSpec& b) {
    auto sameColor = [](const ColorPoint& p, const ColorPoint& q) { return p.s == q.s && p.rgb == q.rgb; };
    auto sameOpacity = [](const OpacityPoint& p, const OpacityPoint& q) { return p.s == q.s && p.a == q.a; };
    return a.unitDistance == b.unitDistance && std::equal(a.color.begin(), a.color.end(), b.color.begin(), b.color.end(), sameColor) &&
           std::equal(a.opacity.begin(), a.opacity.end(), b.opacity.begin(), b.opacity.end(), sameOpacity);
}

bool sameSurfaces(const SurfacesSpec& a, const SurfacesSpec& b) {
    return a.source == b.source && a.file == b.file && a.colorByField == b.colorByField && a.color == b.color &&
           a.ambient == b.ambient && a.diffuse == b.diffuse;
}

} // namespace

ServeSession::ServeSession(RawGrid grid, TetMesh mesh, const Scene& scene, const RenderOptions& options, int kdLevels)
    : grid_(std::move(grid)), options_(options), kdLevels_(kdLevels), mesh_(std::make_unique<TetMesh>(std::move(mesh))),
      component_(scene.component) {
    partition_ = std::make_unique<Partition>(
        buildPartition(*mesh_, kdLevels_ >= 0 ? kdLevels_ : defaultKdLevels(mesh_->tetCount())));
    info_ = viewerInfo(grid_, *mesh_, scene, options_).dump();
    useLook(scene.transferFunction, scene.surfaces);  // warm: the first request of the starting scene renders at once
}

ServeSession::~ServeSession() = default;

// Another field (or component): the mesh and the partition built again, as `ugvr render --field` would.
void ServeSession::useField(const std::string& field, int component) {
    if (mesh_->fieldName == field && component_ == component) return;
    // Built before the old ones go: a field the grid lacks (InputError) leaves the session as it was.
    auto mesh = std::make_unique<TetMesh>(buildTetMesh(grid_, FieldSelection{field, component}));
    auto partition = std::make_unique<Partition>(buildPartition(*mesh, kdLevels_ >= 0 ? kdLevels_ : defaultKdLevels(mesh->tetCount())));
    renderer_.reset();
    surfaces_.reset();
    checkedTf_.reset();
    partition_ = std::move(partition);
    mesh_ = std::move(mesh);
    component_ = component;
}

// The renderer is bound to a transfer function: a new one is made when the function or the surfaces change
// (dragging the camera changes neither).
void ServeSession::useLook(const TransferFunctionSpec& tf, const SurfacesSpec& surfaces) {
    if (renderer_ && sameTransferFunction(tf, tf_) && sameSurfaces(surfaces, look_)) return;
    renderer_.reset();
    if (!surfaces_ || surfaces.source != surfacesLoaded_.source || surfaces.file != surfacesLoaded_.file ||
        surfaces.colorByField != surfacesLoaded_.colorByField) {  // file: also the side sets a "sideset:" source names
        surfaces_.reset();
        surfaces_ = loadSurfaces(surfaces, *mesh_, true);
        surfacesLoaded_ = surfaces;
    }
    renderer_ = std::make_unique<Renderer>(*partition_, TransferFunction(tf), options_);
    renderer_->setSurfaces(surfaces_.get(), surfaces);
    tf_ = tf;
    look_ = surfaces;
}

const std::vector<std::string>& ServeSession::transferFunctionWarnings(const TransferFunctionSpec& tf) {
    if (checkedTf_ && sameTransferFunction(tf, *checkedTf_)) return tfWarnings_;
    tfWarnings_ = checkTransferFunction(*mesh_, tf);
    for (std::string& w : checkFirstCellOpacity(*mesh_, tf)) tfWarnings_.push_back(std::move(w));
    checkedTf_ = tf;
    return tfWarnings_;
}

RenderedImage ServeSession::render(Scene scene, ImageFormat format, int jpegQuality) {
    if (scene.field.empty()) throw UsageError("no field to render: give the scene's \"field\"");
    if (scene.orbit.frames != 1)
        throw UsageError("the scene asks for " + std::to_string(scene.orbit.frames) +
                         " frames (orbit or camera_path): the server renders one; ugvr render writes the others");
    useField(scene.field, scene.component);
    resolveColormap(scene, mesh_->scalarMin, mesh_->scalarMax);  // the scene's colormap over the field's range
    validateScene(scene, "request");
    RenderedImage out;
    out.warnings = transferFunctionWarnings(scene.transferFunction);
    useLook(scene.transferFunction, scene.surfaces);

    const View view = makeView(frameCamera(scene, 0), scene.width, scene.height);
    FrameStats stats;
    renderer_->renderFrame(view, image_, &stats);
    Annotator annotator(scene.annotations);
    const Image8 frame = finishedFrame(image_, scene, view, mesh_->bounds, annotator, false);
    out.bytes = format == ImageFormat::Png ? encodePng(frame) : encodeJpeg(frame, jpegQuality);
    out.ms = stats.ms;
    out.segments = stats.segments;
    if (image_.pixels.size() > (std::size_t{4} << 20)) image_ = Image();  // a large frame's memory is not kept
    return out;
}

} // namespace ugvr::cli
