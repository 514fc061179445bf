#pragma once
// The `segments` strategy (Ma & Crockett): one rank's share of a frame. Projector threads scan-convert the
// rank's blocks and sort the segments by the rank that owns their pixel (image tiles dealt to the ranks in
// turn); buffers for other ranks go out as nonblocking synchronous sends, buffers for this rank and those
// that arrive go to the merger threads. The calling thread does all the MPI (MPI_THREAD_FUNNELED).
#include <mpi.h>

#include <memory>

#include "ugvr/distributed.h"
#include "ugvr/partition.h"
#include "ugvr/scene.h"
#include "ugvr/surface.h"

namespace ugvr::dist {

class SegmentExchange {
public:
    SegmentExchange(MPI_Comm comm, const Partition& partition, const TransferFunction& tf, const RenderOptions& options,
                    int receiveBuffers);
    ~SegmentExchange();
    SegmentExchange(const SegmentExchange&) = delete;
    SegmentExchange& operator=(const SegmentExchange&) = delete;

    // Opaque surfaces (every rank the same, whole): each rank's mergers drop and cut segments at them, and rank 0
    // composites the gathered image over their colours. nullptr: none.
    void setSurfaces(const SurfaceMesh* mesh, const SurfacesSpec& shading);
    // Collective over the communicator. On rank 0 `out` receives the whole image.
    void render(const View& view, Image& out, RankFrameStats& stats);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace ugvr::dist
