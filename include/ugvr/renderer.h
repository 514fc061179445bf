#pragma once
// The multi-threaded cell-projection renderer (paper 3 to 3.5). A Renderer starts its projector and merger
// threads once; every renderFrame reuses them:
//   main thread: sets up the view and the projector job queue, starts the frame, waits, returns the image;
//   projectors:  take cell blocks from the job queue (an atomic index), scan-convert them into one segment
//                buffer per merger, hand full buffers to that merger's bounded job queue;
//   mergers:     each owns interleaved image tiles, integrates and merges arriving segments into per-pixel
//                intervals, and composites its pixels when the frame's segments are all in.
// With imageSpace the threads instead take bands of image rows and do both jobs for their band.
// With pipeline.mergers = 0 there are no merger threads: the image has one area per projector and the projectors
// merge full buffers themselves (a free area at once, a busy one later): --threads 1 is one thread.
// All segment buffers come from one pool allocated up front (memory-on-demand, paper 3.4).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ugvr/cell_order.h"
#include "ugvr/image.h"
#include "ugvr/partition.h"
#include "ugvr/surface.h"
#include "ugvr/transfer_function.h"
#include "ugvr/view.h"

namespace ugvr {

enum class QueueOrder {
    View,       // front-to-back k-d order for each frame's view
    Alternate,  // the paper's fixed queue, built once, consumed from alternate ends on consecutive frames
};

struct RenderOptions {
    // Worker threads: the pipeline's projectors, or the image-space band workers.
    int projectors = 1;
    // The order in which the blocks are queued each frame (both strategies take them from one queue).
    QueueOrder queueOrder = QueueOrder::View;
    CellOrder cellOrder = CellOrder::Auto;
    bool skipInvisibleBlocks = true;  // blocks whose scalar range maps to zero opacity are not projected
    // Early ray termination: segments behind an interval of opacity >= kOpaqueAlpha (transmittance < 1/1024)
    // are dropped before integration, and neither a block nor a tetrahedron is projected where every pixel it
    // may cover is already opaque in front of it (image-space bands: the band's own merger; the projector /
    // merger pipeline: what the mergers have published so far). Changes a pixel by less than 1/1024 in any
    // channel.
    bool earlyTermination = true;
    // Sort-last compositing of convex regions: when set, every segment is clipped to the part of its ray
    // inside this axis-aligned box, so that each region's image can be composited in visibility order.
    bool clipToBox = false;
    Bounds clipBox;
    // Image-space parallelism (the paper's future work, `bands`) instead of the projector/merger pipeline
    // (`pipeline`, whose knobs are then unused).
    bool imageSpace = false;

    // The projector/merger pipeline: projectors hand buffers of segments from one pool to the mergers' queues.
    struct Pipeline {
        int mergers = 1;             // merger threads; 0: the projectors merge (one image area per projector)
        int bufferSize = 4096;       // segments per buffer
        int mergerQueueSize = 1024;  // buffers per merger job queue
        double poolMB = 0;           // 0: default (see defaultPoolBytes)
        bool usePool = true;         // false: every buffer from the system allocator (the paper's ablation)
        int tileSize = 16;           // pixels; tiles are interleaved across mergers
    } pipeline;
    // Image-space bands: the image is cut into bands of `rows` rows that the `projectors` threads take in turn;
    // a thread projects every block over its band, keeps only the band's pixels and merges them itself, so no
    // segment crosses threads and no pool or queue is needed.
    struct Bands {
        int rows = 0;  // 0: three bands on one thread, four per thread on more (measured on ONERA M6, CHANGELOG.md, 0.1.0, "Pipeline and threads")
    } bands;
};

// --threads N: projector and merger thread counts for N hardware threads.
void chooseThreads(int hardwareThreads, int& projectors, int& mergers);
// Image areas, each with its own merger state and job queue: the merger threads, or one per projector.
int mergerAreas(const RenderOptions& options);
// The pool size used when RenderOptions::poolMB is 0.
std::size_t defaultPoolBytes(const RenderOptions& options);
// The bytes one ray segment takes in the segment buffers (for sizing --pool-mb).
[[nodiscard]] std::size_t raySegmentBytes();

struct ThreadStats {
    std::string role;  // "projector" or "merger"
    double busyMs = 0;
    double waitMs = 0;
};

struct FrameStats {
    double ms = 0;
    std::uint64_t tets = 0;               // tetrahedra in the blocks projected
    std::uint64_t blocksSkipped = 0;      // invisible or outside the image
    std::uint64_t segments = 0;
    std::uint64_t segmentsMergedOnArrival = 0;
    std::uint64_t peakLiveIntervals = 0;  // summed over mergers
    std::uint64_t peakPoolBuffers = 0;
    std::uint64_t peakPoolBytes = 0;
    std::uint64_t anomalies = 0;          // inconsistent pixel coverage (degenerate cells)
    std::uint64_t overlaps = 0;           // overlapping segments (overlapping cells)
    std::uint64_t poolWaits = 0;          // times a projector found the pool empty
    std::uint64_t segmentsTerminated = 0; // early ray termination: segments dropped behind opaque intervals
    std::uint64_t blocksOccluded = 0;     // early ray termination: block projections skipped (per band)
    std::uint64_t tetsHidden = 0;         // early ray termination: tetrahedron projections skipped (per band)
    std::uint64_t surfacePixels = 0;      // pixels whose ray meets an opaque surface
    double surfaceMs = 0;                 // of ms: rasterising the surfaces
    std::vector<ThreadStats> threads;
};

class Renderer {
public:
    Renderer(const Partition& partition, const TransferFunction& tf, const RenderOptions& options);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Renders one frame into `out` (resized as needed; reusing the same Image across frames avoids
    // allocating and touching fresh memory every frame).
    void renderFrame(const View& view, Image& out, FrameStats* stats = nullptr);
    Image renderFrame(const View& view, FrameStats* stats = nullptr);

    // Opaque surfaces drawn with the volume (docs/scene-format.md, "surfaces") from the next frame on; nullptr:
    // none. `mesh` must outlive the renderer or the next call. Throws InputError when `shading` colours by field
    // and the surface has none.
    // With `depthOnly` the surfaces only bound the volume (nothing behind them is seen) and the image holds the
    // volume in front of them, not their colours: for sort-last compositing, where the colours go on once the
    // regions' images are composited (compositeOverSurfaces).
    void setSurfaces(const SurfaceMesh* mesh, const SurfacesSpec& shading, bool depthOnly = false);

    // The transfer function from the next frame on; also what to call after the partition's field was replaced
    // (Partition::setField, a time step on the same mesh), between frames: the blocks' scalar ranges are read
    // again, so that the blocks skipped as invisible are those of the new field. Surfaces keep being drawn (with
    // the new function where coloured by the field); give new ones with setSurfaces.
    void setTransferFunction(const TransferFunction& tf);

    [[nodiscard]] const RenderOptions& options() const;
    [[nodiscard]] std::size_t poolBytes() const;
    [[nodiscard]] std::size_t segmentBytes() const { return sizeof(std::uint32_t) + 4 * sizeof(float); }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace ugvr
