// See render_frame.h.
#include "render_frame.h"

#include <algorithm>
#include <thread>

#include "input_checks.h"
#include "output_files.h"
#include "render_args.h"
#include "ugvr/reference.h"

namespace ugvr::cli {

RenderOptions renderOptionsFromArgs(const RenderArgs& a) {
    RenderOptions opt;
    if (a.projectors) {
        opt.projectors = a.projectors;
        opt.pipeline.mergers = a.mergers;
    } else {
        const int hw = a.threads ? a.threads : std::max(1u, std::thread::hardware_concurrency());
        chooseThreads(hw, opt.projectors, opt.pipeline.mergers);
    }
    applyPipelineFlags(a, opt);
    opt.imageSpace = chooseImageSpace(a.parallelism, a.projectors || a.pipelineOptionGiven);
    if (opt.imageSpace && a.projectors) opt.projectors = a.projectors;  // --projectors P --mergers M --parallelism image: P threads
    if (opt.imageSpace) opt.pipeline.mergers = 0;
    opt.bands.rows = a.bandRows;
    if (!a.reference) checkRendererMemory(opt);
    return opt;
}

nlohmann::json renderOneFrame(const RenderArgs& a, Renderer* renderer, const TetMesh& mesh, const TransferFunction& tf,
                              const SurfaceMesh* surfaces, const SurfacesSpec& spec, const View& view, Image& image, double& ms) {
    if (!renderer) {
        const auto t0 = Clock::now();
        ReferenceStats rs;
        image = renderReference(mesh, tf, view, a.threads ? a.threads : std::max(1u, std::thread::hardware_concurrency()), &rs,
                                surfaces, &spec);
        ms = msSince(t0);
        return {{"ms", ms}, {"segments", rs.segments}};
    }
    FrameStats st;
    renderer->renderFrame(view, image, &st);
    ms = st.ms;
    nlohmann::json threads = nlohmann::json::array();
    for (const ThreadStats& t : st.threads) threads.push_back({{"role", t.role}, {"busy_ms", t.busyMs}, {"wait_ms", t.waitMs}});
    return {{"ms", st.ms},
            {"segments", st.segments},
            {"segments_merged_on_arrival", st.segmentsMergedOnArrival},
            {"peak_live_intervals", st.peakLiveIntervals},
            {"peak_interval_bytes", st.peakLiveIntervals * 32},
            {"peak_pool_buffers", st.peakPoolBuffers},
            {"peak_pool_bytes", st.peakPoolBytes},
            {"pool_waits", st.poolWaits},
            {"segments_terminated", st.segmentsTerminated},
            {"blocks_occluded", st.blocksOccluded},
            {"tets_hidden", st.tetsHidden},
            {"surface_pixels", st.surfacePixels},
            {"surface_ms", st.surfaceMs},
            {"blocks_skipped", st.blocksSkipped},
            {"anomalies", st.anomalies},
            {"overlaps", st.overlaps},
            {"threads", threads}};
}

Image8 finishedFrame(const Image& image, const Scene& scene, const View& view, const Bounds& meshBounds, Annotator& annotator,
                     bool alpha) {
    Image8 frame = toImage8(image, scene.background, alpha);
    annotator.annotate(frame, scene, view, meshBounds);
    return frame;
}

} // namespace ugvr::cli
