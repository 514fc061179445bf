#pragma once
// Distributed rendering over MPI (docs/distributed.md). Two strategies share one data distribution:
//   segments  - Ma & Crockett's message-passing cell projection: every rank projects its cells and sends the
//               ray segments to the rank that owns their pixels (interleaved tiles), asynchronously; owners
//               merge and composite exactly as the threaded mergers do;
//   composite - sort-last: every rank renders one convex k-d region with the threaded pipeline (segments
//               clipped to the region's box), then the region images are composited in visibility order by
//               radix-k (binary swap when the rank count is a power of two) and gathered at rank 0.
// Inside a rank the threaded projector/merger pipeline runs with its own thread count (hybrid).
//
// This header does not include <mpi.h>: only src/distributed/ talks to MPI. Only the thread that called
// Session's constructor makes MPI calls (MPI_THREAD_FUNNELED); the worker threads never do.
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ugvr/image.h"
#include "ugvr/renderer.h"
#include "ugvr/scene.h"
#include "ugvr/surface.h"
#include "ugvr/tet_mesh.h"
#include "ugvr/transfer_function.h"
#include "ugvr/view.h"

namespace ugvr::dist {

// True when this process was started by an MPI launcher (mpirun/mpiexec of Open MPI or MPICH, srun with PMI):
// only then is MPI initialised, so that a plain `ugvr render` never touches MPI.
bool launchedByMpi();

// MPI for the process's lifetime: MPI_Init_thread(MPI_THREAD_FUNNELED) when launchedByMpi(), MPI_Finalize
// when destroyed. Does nothing otherwise. Throws std::runtime_error when MPI cannot be initialised.
class Session {
public:
    Session(int& argc, char**& argv);
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;
    [[nodiscard]] bool active() const { return active_; }

private:
    bool active_ = false;
};

// The ranks taking part: a duplicate of MPI_COMM_WORLD, so that ugvr's tags never meet another library's.
class Communicator {
public:
    static Communicator world();
    [[nodiscard]] int rank() const;
    [[nodiscard]] int size() const;

    struct Impl;
    [[nodiscard]] Impl& impl() const { return *impl_; }

private:
    std::shared_ptr<Impl> impl_;
};

// Thrown on every rank when a step run with collectively() failed on at least one of them. On rank 0 the
// message is the first failing rank's own ("rank 2: mesh.vtu: no such file"); elsewhere it says which rank.
class RankFailure : public std::runtime_error {
public:
    RankFailure(const std::string& message, int firstRank, int failedRanks)
        : std::runtime_error(message), firstRank_(firstRank), failedRanks_(failedRanks) {}
    [[nodiscard]] int firstRank() const { return firstRank_; }
    [[nodiscard]] int failedRanks() const { return failedRanks_; }

private:
    int firstRank_, failedRanks_;
};

// Runs `step` on every rank, then agrees (two MPI_Allreduce) on whether it failed anywhere; if so every rank
// throws RankFailure. This is what keeps a bad file or an allocation failure on one rank from leaving the
// others waiting forever for its messages. Must be called by all ranks.
void collectively(const Communicator& comm, const std::function<void()>& step);

// Prints "ugvr: error: rank R: message" and ends the whole job (MPI_Abort). For failures in the middle of a
// frame's communication, where the other ranks cannot be told in any orderly way.
[[noreturn]] void abortJob(const Communicator& comm, const std::string& message);

enum class Strategy { Segments, Composite };
enum class Partitioning {
    RoundRobin,  // small k-d blocks dealt to the ranks in turn (Ma & Crockett's static load balance)
    Spatial,     // one convex k-d region per rank
};
enum class Loading {
    Root,   // rank 0 reads the file and sends every rank its share
    Every,  // every rank reads the file itself and keeps its share (a shared file system, no bulk messages)
};

// The spatial split: a k-d tree whose leaves are the ranks' regions.
struct RegionNode {
    int axis = -1;  // -1: leaf
    double split = 0;
    int child[2] = {-1, -1};
    int rank = -1;  // leaf: the region's rank
};
struct RegionTree {
    std::vector<RegionNode> nodes;  // nodes[0] is the root
    std::vector<Bounds> boxes;      // per rank; the outer faces lie a little outside the mesh's bounds
    // Ranks in front-to-back order of their regions for this view (exact per pixel: the regions are convex
    // cells of one binary space partition).
    [[nodiscard]] std::vector<int> frontToBack(const View& view) const;
};


struct ShareOptions {
    Strategy strategy = Strategy::Segments;
    Partitioning partitioning = Partitioning::RoundRobin;
    Loading loading = Loading::Root;
    int blockCells = 64;
};

// What one rank renders.
struct LocalShare {
    TetMesh mesh;                 // this rank's cells
    bool spatial = false;
    RegionTree regions;           // when spatial
    std::size_t globalTets = 0;   // in the whole mesh
    std::size_t globalPoints = 0;
    MeshReport globalReport;      // of the whole mesh: on the rank(s) that read the file
    Bounds globalBounds;          // of the whole mesh: on the rank(s) that read it, on every rank with shareOwnParts
    std::vector<std::size_t> tetsPerRank;
};

// Collective: reads (through `load`, on rank 0 or on every rank) and distributes the mesh. Any failure, on
// any rank, becomes a RankFailure on all of them.
LocalShare distributeMesh(const Communicator& comm, const ShareOptions& options, const std::function<TetMesh()>& load);

// Per-piece loading: the pieces [first, end) of a file in `pieces` pieces that rank `rank` of `ranks` reads.
// Contiguous and as even as can be (rank r: pieces r P / R up to (r + 1) P / R); with more ranks than pieces
// some ranks read none (and render no cells).
struct PieceRange {
    std::size_t first = 0, end = 0;
};
PieceRange piecesOfRank(std::size_t pieces, int ranks, int rank);

// Collective: every rank loads its own part of the mesh (`loadOwn`: its pieces' cells, with their vertices in
// the whole file's order) and keeps it as its share, unchanged; no mesh data travels. The whole mesh's numbers
// are agreed on: the field's finite range (the share's scalarMin/Max), bounds, counts, the report (every rank's
// warnings on rank 0), the cells per rank. The shares are not spatial regions: for the segments strategy.
LocalShare shareOwnParts(const Communicator& comm, const std::function<TetMesh()>& loadOwn);
// Collective: as shareOwnParts, then the cells re-partitioned into spatial regions for the composite strategy: the
// split planes from a sample of the centroids (every rank gets the whole sample, MPI_Allgatherv, and builds the
// same region tree), then every cell goes, with the points it uses, to each rank whose region its bounding box
// meets (MPI_Alltoallv). A rank's vertices keep the whole file's order (global point numbers travel).
LocalShare shareOwnPartsInRegions(const Communicator& comm, const std::function<TetMesh()>& loadOwn);

struct DistributedOptions {
    Strategy strategy = Strategy::Segments;
    RenderOptions render;     // per rank: projectors, mergers, buffer size, pool, tile size
    int kdLevels = -1;        // of each rank's own k-d tree; -1: from its cell count
    int receiveBuffers = 0;   // segments: receive buffers posted for each other rank; 0: default
};

struct RankFrameStats {
    double frameMs = 0;
    double projectMs = 0;     // segments: until this rank's projectors were done; composite: the local render
    double mergeMs = 0;       // segments: busiest merger thread's merging time
    double commMs = 0;        // time in MPI calls on the communicating thread (waiting for partners included)
    double waitMs = 0;        // segments: from the end of projection until every segment had arrived
    double compositeMs = 0;   // final compositing: per-pixel composite and gather, or radix-k and gather
    std::uint64_t tets = 0;   // tetrahedra projected
    std::uint64_t segments = 0;          // produced by this rank's projectors
    std::uint64_t segmentsSent = 0;      // to other ranks
    std::uint64_t segmentsReceived = 0;  // from other ranks
    std::uint64_t bytesSent = 0;         // everything this rank sent this frame
    std::uint64_t messagesSent = 0;
    // This rank's mergers: segments merged, of which joined an interval at once (arrival in depth order:
    // several ranks' interleaved streams join less often), and the peak of live intervals.
    std::uint64_t segmentsMerged = 0;
    std::uint64_t mergedOnArrival = 0;
    std::uint64_t peakLiveIntervals = 0;
};

struct DistributedFrameStats {
    double ms = 0;                        // on rank 0: the whole frame, image gathered
    std::vector<RankFrameStats> ranks;    // on rank 0: one per rank
    double projectImbalance = 0;          // max / mean of projectMs
    double segmentImbalance = 0;          // max / mean of segments produced
    std::uint64_t bytesSent = 0;          // summed over ranks
};

// Collective: `load` runs on rank 0 only and its surface (the walls of the whole mesh, or a file) goes to every
// rank, its points reduced to those the triangles use (renumbered in their order, so that ascending ids stay
// ascending). A failure on rank 0 becomes a RankFailure on all.
SurfaceMesh shareSurface(const Communicator& comm, const std::function<SurfaceMesh()>& load);

// Collective: `compute` runs on rank 0 only and the numbers it returns reach every rank (a few: a step count, a
// field range). A failure on rank 0 becomes a RankFailure on all.
std::vector<double> shareNumbers(const Communicator& comm, const std::function<std::vector<double>()>& compute);

class DistributedRenderer {
public:
    // Collective (failures agreed on, see collectively). Builds the rank's k-d blocks and threads.
    DistributedRenderer(const Communicator& comm, const LocalShare& share, const TransferFunction& tf,
                        const DistributedOptions& options);
    ~DistributedRenderer();
    DistributedRenderer(const DistributedRenderer&) = delete;
    DistributedRenderer& operator=(const DistributedRenderer&) = delete;

    // Opaque surfaces (docs/scene-format.md, "surfaces"), the same whole surface on every rank (shareSurface);
    // nullptr: none. `mesh` must outlive the renderer or the next call.
    void setSurfaces(const SurfaceMesh* mesh, const SurfacesSpec& shading);

    // Collective. The whole image ends up in `out` on rank 0 (elsewhere `out` holds scratch). A failure in
    // the middle of a frame ends the job (abortJob): the ranks are then deep in each other's messages.
    void renderFrame(const View& view, Image& out, DistributedFrameStats* stats = nullptr);

    [[nodiscard]] std::size_t localBlocks() const;
    [[nodiscard]] int localKdLevels() const;
    [[nodiscard]] int projectors() const;
    [[nodiscard]] int mergers() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};


} // namespace ugvr::dist
