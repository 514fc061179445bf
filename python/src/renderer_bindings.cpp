// The renderer: one mesh's partition and threads kept across frames; frames as numpy arrays, rendered with the
// GIL released.
#include <algorithm>
#include <cstring>
#include <mutex>
#include <thread>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "ugvr/annotate.h"
#include "ugvr/camera_path.h"
#include "ugvr/error.h"
#include "ugvr/image.h"
#include "ugvr/partition.h"
#include "ugvr/renderer.h"
#include "ugvr/scene_surfaces.h"
#include "ugvr/transfer_function.h"
#include "ugvr/view.h"

namespace ugvr::python {
namespace {

bool sameTransferFunction(const TransferFunctionSpec& a, const TransferFunctionSpec& b) {
    const auto sameColor = [](const ColorPoint& p, const ColorPoint& q) { return p.s == q.s && p.rgb == q.rgb; };
    const auto sameOpacity = [](const OpacityPoint& p, const OpacityPoint& q) { return p.s == q.s && p.a == q.a; };
    return a.unitDistance == b.unitDistance && std::equal(a.color.begin(), a.color.end(), b.color.begin(), b.color.end(), sameColor) &&
           std::equal(a.opacity.begin(), a.opacity.end(), b.opacity.begin(), b.opacity.end(), sameOpacity);
}

// What the surface mesh is made from (colouring by field may sample the volume onto it), and how it is shaded.
bool sameSurfaceSource(const SurfacesSpec& a, const SurfacesSpec& b) {
    return a.source == b.source && a.file == b.file && a.colorByField == b.colorByField;
}
bool sameShading(const SurfacesSpec& a, const SurfacesSpec& b) {
    return a.colorByField == b.colorByField && a.color == b.color && a.ambient == b.ambient && a.diffuse == b.diffuse;
}

// `ugvr render`'s thread choice without options (apps/ugvr/render_frame.cpp): `threads` hardware threads (0: all)
// on image bands, or the projector/merger pipeline for parallelism "object".
RenderOptions renderOptions(int threads, const std::string& parallelism, bool earlyTermination, const std::string& cellOrder) {
    if (threads < 0 || threads > 1024) throw UsageError("threads " + std::to_string(threads) + ": expected 1..1024 (or None: all)");
    if (parallelism != "image" && parallelism != "object")
        throw UsageError("parallelism \"" + parallelism + "\": expected \"image\" or \"object\"");
    RenderOptions opt;
    const int hw = threads ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    chooseThreads(hw, opt.projectors, opt.pipeline.mergers);
    opt.imageSpace = parallelism == "image";
    if (opt.imageSpace) opt.pipeline.mergers = 0;
    opt.earlyTermination = earlyTermination;
    if (cellOrder == "auto") opt.cellOrder = CellOrder::Auto;
    else if (cellOrder == "visibility") opt.cellOrder = CellOrder::Visibility;
    else if (cellOrder == "kd") opt.cellOrder = CellOrder::KdTree;
    else throw UsageError("cell_order \"" + cellOrder + "\": expected \"auto\", \"visibility\" or \"kd\"");
    return opt;
}

class PyRenderer {
public:
    PyRenderer(PreparedHandle prepared, int threads, int kdLevels, const std::string& parallelism, bool earlyTermination,
               const std::string& cellOrder)
        : prepared_(std::move(prepared)), options_(renderOptions(threads, parallelism, earlyTermination, cellOrder)) {
        if (kdLevels > kMaxKdLevels) throw UsageError("kd_levels " + std::to_string(kdLevels) + ": at most " + std::to_string(kMaxKdLevels));
        const TetMesh& mesh = prepared_->mesh;
        py::gil_scoped_release release;
        partition_ = buildPartition(mesh, kdLevels >= 0 ? kdLevels : defaultKdLevels(mesh.tetCount()));
    }

    // Frame `frame` of `scene` (already settled by sceneForMesh): premultiplied float RGBA, or the 8-bit image
    // `ugvr render` writes (annotations drawn) when `eightBit`. The array is made while the GIL is held and filled
    // under this renderer's lock.
    py::array render(const Scene& scene, int frame, bool eightBit, bool alpha, Annotator* annotator) {
        const py::ssize_t h = scene.height, w = scene.width;
        py::array out = eightBit ? py::array(py::array_t<std::uint8_t>({h, w, py::ssize_t{alpha ? 4 : 3}}))
                                 : py::array(py::array_t<float>({h, w, py::ssize_t{4}}));
        void* data = out.mutable_data();
        py::gil_scoped_release release;
        const std::lock_guard lock(mutex_);
        prepareFor(scene);
        const View view = makeView(frameCamera(scene, frame), scene.width, scene.height);
        renderer_->renderFrame(view, image_, &stats_);
        if (eightBit) {
            Image8 frame8 = toImage8(image_, scene.background, alpha);
            if (annotator) annotator->annotate(frame8, scene, view, prepared_->mesh.bounds);
            std::memcpy(data, frame8.bytes.data(), frame8.bytes.size());
        } else {
            static_assert(sizeof(Rgba) == 4 * sizeof(float));
            std::memcpy(data, static_cast<const void*>(image_.pixels.data()), image_.pixels.size() * sizeof(Rgba));
        }
        return out;
    }

    [[nodiscard]] double lastFrameMs() const { return stats_.ms; }
    [[nodiscard]] int threads() const { return options_.projectors + options_.pipeline.mergers; }
    [[nodiscard]] std::size_t blocks() const { return partition_.stats().blocks; }
    [[nodiscard]] int kdLevels() const { return partition_.levels(); }

private:
    // The transfer function and surfaces of `scene`: the renderer (its threads) is made again only when the
    // transfer function changes, the surfaces only when their source does, their shading set when it changes.
    void prepareFor(const Scene& scene) {
        const bool newRenderer = !renderer_ || !sameTransferFunction(tfSpec_, scene.transferFunction);
        if (newRenderer) {
            renderer_.reset();
            tfSpec_ = scene.transferFunction;
            tf_ = TransferFunction(tfSpec_);
            renderer_ = std::make_unique<Renderer>(partition_, tf_, options_);
        }
        const bool newSource = !surfacesMade_ || !sameSurfaceSource(surfaceSpec_, scene.surfaces);
        if (newSource) {
            surfaces_.reset();
            if (scene.surfaces.source != SurfacesSpec::Source::None)
                surfaces_ = std::make_unique<SurfaceMesh>(sceneSurfaces(scene.surfaces, prepared_->mesh));
            surfacesMade_ = true;
        }
        if (newRenderer || newSource || !sameShading(surfaceSpec_, scene.surfaces)) {
            surfaceSpec_ = scene.surfaces;
            renderer_->setSurfaces(surfaces_.get(), surfaceSpec_);
        }
    }

    PreparedHandle prepared_;
    RenderOptions options_;
    Partition partition_;
    std::mutex mutex_;  // one frame at a time on this renderer (another renderer renders meanwhile)
    TransferFunctionSpec tfSpec_;
    TransferFunction tf_;
    std::unique_ptr<Renderer> renderer_;
    SurfacesSpec surfaceSpec_;
    std::unique_ptr<SurfaceMesh> surfaces_;
    bool surfacesMade_ = false;
    Image image_;
    FrameStats stats_;
};

py::tuple settleScene(const Scene& scene, const PreparedMesh& prepared, const std::string& name) {
    std::vector<std::string> warnings;
    Scene settled = sceneForMesh(scene, prepared.mesh, name, warnings);
    return py::make_tuple(settled, warnings);
}

} // namespace

void bindRenderer(py::module_& m) {
    py::class_<Annotator>(m, "Annotator", "The legend, title and axes of a sequence of frames (placed on the first).");
    m.def("annotator", [](const Scene& s) { return std::make_unique<Annotator>(s.annotations); });
    m.def("settle_scene", &settleScene);
    py::class_<PyRenderer>(m, "Renderer")
        .def(py::init<PreparedHandle, int, int, const std::string&, bool, const std::string&>(), py::arg("mesh"),
             py::arg("threads"), py::arg("kd_levels"), py::arg("parallelism"), py::arg("early_termination"), py::arg("cell_order"))
        .def("render", &PyRenderer::render, py::arg("scene"), py::arg("frame"), py::arg("eight_bit"), py::arg("alpha"),
             py::arg("annotator").none(true))
        .def_property_readonly("last_frame_ms", &PyRenderer::lastFrameMs)
        .def_property_readonly("threads", &PyRenderer::threads)
        .def_property_readonly("blocks", &PyRenderer::blocks)
        .def_property_readonly("kd_levels", &PyRenderer::kdLevels);
}

} // namespace ugvr::python
