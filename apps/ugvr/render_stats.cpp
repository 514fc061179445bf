// See render_stats.h.
#include "render_stats.h"

#include "output_files.h"
#include "render_args.h"
#include "ugvr/isa.h"

namespace ugvr::cli {

void writeRenderStats(const RenderArgs& a, const Scene& scene, const RenderOptions& opt, nlohmann::json details,
                      nlohmann::json frames, double frameMsMedian) {
    nlohmann::json j = std::move(details);
    j["input"] = a.input;
    j["scene"] = a.scene;
    j["field"] = scene.field;
    j["width"] = scene.width;
    j["height"] = scene.height;
    j["renderer"] = a.reference ? "reference" : "pipeline";
    j["kernels"] = isaName(activeIsa());
    j["processor_features"] = cpuFeatures();
    j["projectors"] = opt.projectors;
    j["mergers"] = opt.pipeline.mergers;
    j["parallelism"] = opt.imageSpace ? "image" : "object";
    j["frames"] = std::move(frames);
    j["frame_ms_median"] = frameMsMedian;
    writeTextAtomically(a.stats, j.dump(2) + "\n");
}

} // namespace ugvr::cli
