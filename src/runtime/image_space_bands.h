#pragma once
// Image-space parallelism (the paper's future work): the image is cut into bands of rows that the worker
// threads take in turn, costliest first; a thread projects every block over its band, keeps only the band's
// pixels and merges them itself, so no segment crosses threads and no pool or queue is needed. Before any band
// is projected the workers share out the frame's per-block work: each visible block's order of its
// tetrahedra, or, in a close-up, the visibility order across blocks (CrossBlockOrder) with each block's
// vertices transformed once for every band.
#include <atomic>
#include <barrier>
#include <memory>
#include <vector>

#include "runtime/render_strategy.h"

namespace ugvr {

class ImageSpaceBands final : public RenderStrategy {
public:
    ImageSpaceBands(const Partition& partition, const TransferFunction& tf, const RenderOptions& options);
    ~ImageSpaceBands() override;
    [[nodiscard]] std::size_t poolBytes() const override { return 0; }  // no pool: each thread has one small buffer

private:
    struct Worker {
        TetProjector projector;
        VisibilitySorter sorter;  // this thread's share of the frame's block orders
        std::vector<OrderChunk> chunks;
        ProjectedVertices vertices;  // the block being projected in parts
        std::vector<RaySegment> buffer;
        OcclusionTiles tiles;  // the surfaces' depths over the band being projected
        WorkerStats stats;
        double surfaceMs = 0;  // this frame's time on the surfaces
    };
    // Where a block in tree order spans several bands: its chunks (partition.h) as runs of that order, with the
    // rows each may cover, so that a band projects only the chunks that reach it. Empty: the whole order.
    struct ChunkRows {
        std::uint32_t begin, end;
        int row0, row1;
    };
    struct RowSpan {
        std::int32_t row0, row1;
    };
    struct BandSink;

    void prepareFrame(const View& view) override;
    void prepareBlocks(const View& view);
    int chooseBandRows(const View& view) const;
    void orderBands(int count);
    void prepareOrderAcrossBlocks();
    void addStats(FrameStats& stats) const override;
    [[nodiscard]] double surfaceWorkMs() const override;

    // The workers' frames.
    void workerFrame(int index);
    void transformSurfaces(Worker& me);
    void collectSurfaces(Worker& me);
    void prepareBlockOrders(Worker& me);
    void boundTetRows(int block);
    void orderAcrossBlocks();
    [[nodiscard]] RowSpan rowsOf(const OrderRun& run) const;
    void projectBand(Worker& me, int band);
    void projectBlockInBand(Worker& me, BandSink& sink, int block, const OrderRun* run);
    void projectBlockInOwnOrder(Worker& me, BandSink& sink, int block);

    std::vector<std::unique_ptr<Worker>> workers_;

    // Per band of rows its own merger state.
    std::vector<std::unique_ptr<IntervalMerger>> bandMergers_;
    int bandRows_ = 0, bandCount_ = 0;
    std::atomic<int> nextBand_{0};
    // Bands are handed out costliest first, by their time in the previous frame (views change little from frame
    // to frame), so that the threads finish together (longest-processing-time-first scheduling).
    std::vector<int> bandOrder_;
    std::vector<double> bandMs_;

    // Per block this frame's visibility and the rows its bounds may cover.
    std::vector<std::uint8_t> blockVisible_;
    std::vector<PixelWindow> blockFootprint_;
    std::vector<float> blockNearDepth_;  // early ray termination: nearestRayDepth of each block's bounds
    std::vector<float> blockFarDepth_;   // farthestRayDepth: a block ending before the surfaces cannot meet them
    std::uint64_t visibleTets_ = 0, blocksSkipped_ = 0;
    // Per visible block this frame's order of its tetrahedra (visibility order where useVisibilityOrder picks it,
    // else the block tree's), found once by whichever thread takes the block before any band is projected.
    std::vector<std::vector<std::uint32_t>> blockOrders_;
    std::vector<std::vector<ChunkRows>> blockChunkRows_;
    std::atomic<std::size_t> nextSort_{0};
    std::unique_ptr<std::barrier<>> sortsDone_;
    // The surfaces (SurfaceRaster's phases): their points transformed and their triangles binned in chunks by
    // whichever thread takes each before sortsDone (every point chunk finished before any binning), then each
    // band's rows rasterised by the thread that projects the band, before its tetrahedra. Counted here: the point
    // chunks taken and finished, the triangle chunks taken.
    std::atomic<std::size_t> nextSurfacePoints_{0}, surfacePointsDone_{0}, nextSurfaceTriangles_{0};

    // The visibility order across blocks (CrossBlockOrder): each visible block prepared (and its vertices
    // transformed, shared by every band) by whichever thread takes it before sortsDone; then the first worker
    // finds the runs, publishing each as it goes, and every band walks them, starting on those already out.
    bool acrossBlocks_ = false;
    CrossBlockOrder crossOrder_;
    // Room for CrossBlockOrder::maxRuns, made before the frame so that nothing moves while read; left
    // uninitialised (a frame writes a few percent of it: the rest never becomes resident).
    std::unique_ptr<OrderRun[]> runs_;
    std::size_t runCapacity_ = 0;
    std::vector<ProjectedVertices> blockVertices_;
    // The rows each taking block's tetrahedra may cover, and each run's (so that a band skips the runs that
    // cannot reach it without looking at their tetrahedra): all rows for a tetrahedron not wholly in front.
    std::vector<std::vector<RowSpan>> tetRows_;
    std::unique_ptr<RowSpan[]> runRows_;
    // Runs [0, publishedRuns) are final: the bands start on them while the first worker still orders the rest.
    std::atomic<std::size_t> publishedRuns_{0};
    std::atomic<bool> orderDone_{false};
};

} // namespace ugvr
