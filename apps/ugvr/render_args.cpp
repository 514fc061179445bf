#include "render_args.h"

#include "input_checks.h"
#include "output_files.h"
#include "ugvr/error.h"

namespace ugvr::cli {

void checkRenderOutputs(const RenderArgs& a) {
    if (a.output.empty()) throw UsageError("missing output file (-o)");
    checkOutputFolder(a.output, "output");
    if (!a.stats.empty()) checkOutputFolder(a.stats, "--stats");
    for (const std::string* out : {&a.output, &a.stats}) {
        if (out->empty()) continue;
        checkNotAnInput(*out, a.input, out == &a.output ? "output" : "--stats");
        checkNotAnInput(*out, a.scene, out == &a.output ? "output" : "--stats");
    }
}

void applySceneOverrides(const RenderArgs& a, Scene& scene) {
    if (!a.field.empty()) scene.field = a.field;
    if (a.width) scene.width = a.width;
    if (a.height) scene.height = a.height;
    if (a.frames) scene.orbit.frames = a.frames;
    validateScene(scene, a.scene);
    if (scene.field.empty()) throw UsageError("no field to render: give --field NAME or the scene's \"field\"");
}

void applyPipelineFlags(const RenderArgs& a, RenderOptions& opt) {
    opt.pipeline.bufferSize = a.bufferSize;
    opt.pipeline.mergerQueueSize = a.mergerQueueSize;
    opt.pipeline.poolMB = a.poolMB;
    opt.pipeline.usePool = !a.noPool;
    opt.earlyTermination = !a.noEarlyTermination;
    opt.queueOrder = a.queueOrder == "alternate" ? QueueOrder::Alternate : QueueOrder::View;
    opt.cellOrder = parseCellOrder(a.cellOrder);
    opt.pipeline.tileSize = a.tileSize;
}

} // namespace ugvr::cli
