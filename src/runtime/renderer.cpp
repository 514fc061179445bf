// The public Renderer: one of the two strategies, picked by RenderOptions::imageSpace.
#include "ugvr/renderer.h"

#include <algorithm>

#include "runtime/image_space_bands.h"
#include "runtime/object_space_pipeline.h"

namespace ugvr {

void chooseThreads(int hardwareThreads, int& projectors, int& mergers) {
    // One thread: it projects and merges (no merger threads), so that one hardware thread is used. More: as
    // many projectors as mergers as hardware threads, the fastest measured on 2 cores, ahead of P1M1 and of
    // projectors that merge for themselves (whose cores then share both working sets; docs/benchmarks.md).
    const int n = std::max(1, hardwareThreads);
    projectors = n;
    mergers = n == 1 ? 0 : n;
}

struct Renderer::Impl {
    std::unique_ptr<RenderStrategy> strategy;
};

namespace {

std::unique_ptr<RenderStrategy> makeStrategy(const Partition& partition, const TransferFunction& tf,
                                             const RenderOptions& options) {
    if (options.imageSpace) return std::make_unique<ImageSpaceBands>(partition, tf, options);
    return std::make_unique<ObjectSpacePipeline>(partition, tf, options);
}

} // namespace

Renderer::Renderer(const Partition& partition, const TransferFunction& tf, const RenderOptions& options)
    : impl_(std::make_unique<Impl>(Impl{makeStrategy(partition, tf, options)})) {}
Renderer::~Renderer() = default;
void Renderer::renderFrame(const View& view, Image& out, FrameStats* stats) { impl_->strategy->render(view, out, stats); }
Image Renderer::renderFrame(const View& view, FrameStats* stats) {
    Image out;
    impl_->strategy->render(view, out, stats);
    return out;
}
void Renderer::setSurfaces(const SurfaceMesh* mesh, const SurfacesSpec& shading, bool depthOnly) {
    impl_->strategy->setSurfaces(mesh, shading, depthOnly);
}
void Renderer::setTransferFunction(const TransferFunction& tf) { impl_->strategy->setTransferFunction(tf); }
const RenderOptions& Renderer::options() const { return impl_->strategy->options(); }
std::size_t Renderer::poolBytes() const { return impl_->strategy->poolBytes(); }

} // namespace ugvr
