#pragma once
// Scan conversion of tetrahedra into ray segments (paper 3.2), the projectors' kernel.
//
// Every pixel-centre ray that crosses a tetrahedron yields one segment from the face where it enters to the
// face where it leaves. Coverage is decided by edge functions in homogeneous form, E_ab(X, Y) =
// (h_a x h_b) . (X, Y, 1), with h the vertex in camera coordinates (perspective) or (x, y, 1) (parallel):
//  * an edge's function is always computed from its two vertices in ascending id order, so every
//    tetrahedron sharing the edge gets the same value at a pixel, and a face's depth and scalar are
//    computed from its vertices in ascending order, so both tetrahedra sharing it get bit-identical numbers;
//  * E == 0 (a pixel centre exactly on an edge's plane) is resolved by a fixed infinitesimal shift of the
//    pixel centre (the rasteriser's top-left rule in another form), the same for every edge, so a ray through
//    a shared face, edge or vertex is counted by exactly one of the tetrahedra around it: watertight;
//  * the homogeneous form needs no division by depth, so tetrahedra that straddle the eye's plane are handled
//    by the same code, their segments clipped at the eye.
// The geometry here knows nothing of threads: segments go to a SegmentSink (below). The kernel is compiled once per
// instruction set (tet_kernel_*.cpp: the shared setup tet_setup.inl, each set's pixel_loop_*.inl; docs/kernels.md)
// and picked at run time (TetProjector::isa).
#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "ugvr/isa.h"
#include "partition/cell_blocks.h"
#include "projection/occlusion_tiles.h"
#include "projection/ray_segment.h"
#include "ugvr/view.h"

namespace ugvr {

// Per-frame constants every projector reads.
struct ProjectionSetup {
    const View* view = nullptr;
    std::vector<float> depthScale;  // per pixel: view depth -> distance along the ray
    int depthScaleWidth = -1, depthScaleHeight = -1;  // what depthScale was computed for
    double depthScaleTanX = 0, depthScaleTanY = 0;
    bool depthScaleParallel = false;
    double zNear = 0;               // perspective: vertices nearer than this count as behind for bounding boxes
    double uScale = 0, vScale = 0;  // pixel coordinate u = X * uScale + uOffset, v = Y * vScale + vOffset
    double uOffset = 0, vOffset = 0;
    // Optional clip range per pixel, in view depth along the ray (see RenderOptions::clipToBox).
    bool clip = false;
    std::vector<double> clipIn, clipOut;
};
// Per-pixel entry and exit of the rays through an axis-aligned box (sort-last region clipping).
void setClipBox(ProjectionSetup& setup, const View& view, const Bounds& box);
ProjectionSetup makeProjectionSetup(const View& view, double sceneDiagonal);
// The same, reusing `setup`'s memory (and its per-pixel table when the image size and projection are unchanged).
void updateProjectionSetup(ProjectionSetup& setup, const View& view, double sceneDiagonal);

struct ProjectorCounters {
    std::uint64_t tets = 0;            // tetrahedra looked at
    std::uint64_t tetsWithPixels = 0;  // whose bounding box held at least one pixel centre
    std::uint64_t pixelTests = 0;      // pixel centres tested against the edges
    std::uint64_t segments = 0;
    std::uint64_t anomalies = 0;       // pixels where coverage was inconsistent (rounding on degenerate cells)
    std::uint64_t tetsHidden = 0;      // skipped by early ray termination (Sink::hidden)
};


// The projector writes segments into its sink's buffer through a cursor of its own, which stays in a register
// across the pixel loop (the loop's rare flush is a call). A segment's pixel index is row * width + column less
// `pixelBase`, which a sink keeps the same across flushCursor (the AVX-512 loop lists pixels less it before it
// writes them).
struct SegmentCursor {
    RaySegment* next;
    RaySegment* end;
    std::uint32_t pixelBase;
};

// Pixels a projector may emit: rows [row0, row1] and columns [col0, col1] (clamped to the image). Which pixels a
// tetrahedron covers never depends on the window: a window only leaves some out (image-space parallelism).
struct PixelWindow {
    int row0 = 0, row1 = 1 << 30, col0 = 0, col1 = 1 << 30;
};

// What a sink with occlusion tells the projector without a call, per tetrahedron (optional: `occlusionHint()`):
// the window of pixels where anything can be opaque now (a tetrahedron whose box is not inside it cannot be
// hidden, and is not tested), and, kept by the projector, whether the segments in the sink's buffer come from a
// tetrahedron whose box meets that window (only those can reach an opaque depth, so only such a buffer needs the
// merger's test against them). A window that is not empty means that the sink's mayHide() is true.
struct OcclusionHint {
    PixelWindow occludable{1, 0, 1, 0};  // empty
    // Within the window nothing is opaque nearer than `nearestOpaque` (0: anything may be), and a segment's depth
    // is at most its view depth times `farScale` (the largest ray length per unit view depth there, with
    // kDepthBoundMargin): a tetrahedron wholly in front of the eye whose farthest vertex times farScale lies
    // before nearestOpaque can neither be hidden nor reach an opaque depth (a surface's, before the volume turns
    // any pixel opaque).
    float nearestOpaque = 0;
    double farScale = 1;
    // The surfaces' depths (null: none): where nearestOpaque > 0 (only the surfaces are opaque) they alone decide
    // whether a tetrahedron is hidden; from then on (the volume opaque somewhere) what they hide stays hidden, and
    // the sink's hidden() decides the rest.
    const OcclusionTiles* tiles = nullptr;
    bool tetMeets = false;     // the tetrahedron being projected
    bool bufferMeets = false;  // any since the sink last took its buffer
};

// The one protocol between the projector and whatever takes its segments (image bands, the projector/merger
// pipeline's routing, the MPI exchange, tests), checked at compile time:
//  * `openCursor()`: the free part of the sink's buffer;
//  * `flushCursor(next)` once it is full: the sink takes the segments before `next` and returns a fresh cursor;
//  * `closeCursor(next)` when the projector returns;
//  * early ray termination: `mayHide()` (whether anything can be hidden yet) and `hidden(row0, row1, col0, col1,
//    depth)`: true when every pixel of that window is already opaque in front of `depth`, so that a
//    tetrahedron lying behind is not scan-converted (a sink without occlusion returns false from both);
//  * optionally `occlusionHint()`, an OcclusionHint the projector keeps current.
template <class S>
concept SegmentSink = requires(S& sink, const S& constSink, RaySegment* next) {
    { sink.openCursor() } -> std::same_as<SegmentCursor>;
    { sink.flushCursor(next) } -> std::same_as<SegmentCursor>;
    { sink.closeCursor(next) } -> std::same_as<void>;
    { constSink.mayHide() } -> std::same_as<bool>;
    { constSink.hidden(0, 0, 0, 0, 0.0f) } -> std::same_as<bool>;
};

// Any SegmentSink behind one concrete type, so that the kernels are compiled once per instruction set rather than
// once per sink and instruction set. Its calls are indirect; the kernels make them per buffer or per tetrahedron,
// never per pixel.
class SinkRef {
public:
    template <SegmentSink S>
    explicit SinkRef(S& sink)
        : self_(&sink),
          open_([](void* s) { return static_cast<S*>(s)->openCursor(); }),
          flush_([](void* s, RaySegment* next) { return static_cast<S*>(s)->flushCursor(next); }),
          close_([](void* s, RaySegment* next) { static_cast<S*>(s)->closeCursor(next); }),
          mayHide_([](const void* s) { return static_cast<const S*>(s)->mayHide(); }),
          hidden_([](const void* s, int r0, int r1, int c0, int c1, float depth) {
              return static_cast<const S*>(s)->hidden(r0, r1, c0, c1, depth);
          }) {
        if constexpr (requires { { sink.occlusionHint() } -> std::same_as<OcclusionHint&>; }) hint_ = &sink.occlusionHint();
    }
    SegmentCursor openCursor() { return open_(self_); }
    SegmentCursor flushCursor(RaySegment* next) { return flush_(self_, next); }
    void closeCursor(RaySegment* next) { close_(self_, next); }
    bool mayHide() const { return mayHide_(self_); }
    bool hidden(int r0, int r1, int c0, int c1, float depth) const { return hidden_(self_, r0, r1, c0, c1, depth); }
    [[nodiscard]] OcclusionHint* occlusionHint() const { return hint_; }  // null when the sink keeps none

private:
    void* self_;
    OcclusionHint* hint_ = nullptr;
    SegmentCursor (*open_)(void*);
    SegmentCursor (*flush_)(void*, RaySegment*);
    void (*close_)(void*, RaySegment*);
    bool (*mayHide_)(const void*);
    bool (*hidden_)(const void*, int, int, int, int, float);
};
static_assert(SegmentSink<SinkRef>);

// What a StagedSink hands its segments to, one at a time: `take(row, column, segment)` (segment.pixel is row *
// width + column), and the occlusion queries of SegmentSink (NoOcclusion gives the answers of a consumer without).
template <class C>
concept SegmentConsumer = requires(C& consumer, const C& constConsumer, RaySegment segment) {
    consumer.take(0, 0, segment);
    { constConsumer.mayHide() } -> std::same_as<bool>;
    { constConsumer.hidden(0, 0, 0, 0, 0.0f) } -> std::same_as<bool>;
};
struct NoOcclusion {
    bool mayHide() const { return false; }
    bool hidden(int, int, int, int, float) const { return false; }
};

// A SegmentSink for consumers that route or collect segment by segment (the projector/merger pipeline's routing
// to the mergers' tiles, the MPI exchange, tests): the projector writes into a small staging buffer at full speed,
// and every full buffer, and the rest when the projector returns, goes to the consumer.
template <SegmentConsumer Consumer, std::size_t kStaged = 256>
class StagedSink {
public:
    StagedSink(Consumer& consumer, int width) : consumer_(&consumer), width_(static_cast<std::uint32_t>(width)) {}
    StagedSink(const StagedSink&) = delete;
    StagedSink& operator=(const StagedSink&) = delete;

    SegmentCursor openCursor() { return {staged_, staged_ + kStaged, 0}; }
    SegmentCursor flushCursor(RaySegment* next) {
        closeCursor(next);
        return openCursor();
    }
    void closeCursor(RaySegment* next) {
        for (const RaySegment* s = staged_; s != next; ++s) {
            const std::uint32_t row = s->pixel / width_;
            consumer_->take(static_cast<int>(row), static_cast<int>(s->pixel - row * width_), *s);
        }
    }
    bool mayHide() const { return consumer_->mayHide(); }
    bool hidden(int r0, int r1, int c0, int c1, float depth) const { return consumer_->hidden(r0, r1, c0, c1, depth); }

private:
    Consumer* consumer_;
    std::uint32_t width_;
    RaySegment staged_[kStaged];
};

// A vertex's pixel bounds: ceil(v - slack), floor(v + slack) for its row, likewise for its column from u, clamped to
// [-1, size]; the upper ones negated, so that a tetrahedron's box is one minimum over its four vertices' records,
// four lanes at once (boxOfVertices).
struct alignas(16) VertexPixelBounds {
    std::int32_t rowLo, negRowHi, colLo, negColHi;
};
// A point behind the near plane: bounds of the whole plane (far beyond any image, and far from overflowing), so
// that the box of a triangle or tetrahedron with such a point is the whole image.
inline constexpr std::int32_t kBelowAll = -(1 << 30);
inline constexpr VertexPixelBounds kBoundsOfAll{kBelowAll, kBelowAll, kBelowAll, kBelowAll};

// Where transformPoints writes a run of points in the camera frame, one array per quantity.
struct PointsInView {
    double *hx, *hy, *hw, *depth, *u, *v;
    std::uint8_t* front;
    VertexPixelBounds* bounds;
};

// A block's vertices in the camera frame of one view, structure-of-arrays (transformBlock).
struct ProjectedVertices {
    std::vector<double> hx, hy, hw, depth, u, v;
    std::vector<std::uint8_t> front;  // perspective: depth > zNear; parallel: every point
    // Per vertex: its pixel bounds (VertexPixelBounds); behind the near plane kBoundsOfAll.
    std::vector<VertexPixelBounds> bounds;

    void resize(std::size_t n);
    [[nodiscard]] PointsInView from(std::size_t first);
};

// Points (x, y, z)[0, count) into the camera frame of `setup`'s view and their pixel bounds, written to `out`.
// Every instruction set gives the same bits (the loop is the compiler's vectorisation of one expression order).
using TransformPointsKernel = void (*)(const double* x, const double* y, const double* z, std::size_t count,
                                       const ProjectionSetup& setup, const PointsInView& out);
TransformPointsKernel transformPointsKernel(Isa isa);
// activeIsa()'s.
void transformPoints(const double* x, const double* y, const double* z, std::size_t count,
                     const ProjectionSetup& setup, const PointsInView& out);
// A block's vertices, through `kernel` (activeIsa()'s unless given).
void transformBlock(const CellBlock& block, const ProjectionSetup& setup, ProjectedVertices& out,
                    TransformPointsKernel kernel = nullptr);

class TetProjector;
// One instruction set's projector kernel: projects the tetrahedra list[0, count) of a block whose vertices are
// transformed (transformBlock) into `sink`, adding to projector.counters.
using ProjectTetsKernel = void (*)(TetProjector& projector, const CellBlock& block, const ProjectedVertices& vertices,
                                   const std::uint32_t* list, std::size_t count, const ProjectionSetup& setup,
                                   SinkRef& sink);
// The kernel compiled for `isa` (which isaCompiled must allow).
ProjectTetsKernel projectTetsKernel(Isa isa);

// The vector kernels' working memory, grown as tetrahedra need it and kept across calls.
struct ProjectorScratch {
    std::vector<double> rowParts;  // per row its edges' row parts (AVX-512: one 8-lane vector; AVX2: three 4-lane)
    // The pixel sequence (a tetrahedron's pixels, row after row), one entry a pixel: its column, its row's offset
    // in rowParts and its pixel index (PixelSequence, pixel_loop_vector.inl).
    std::vector<std::int32_t> sequenceColumn;
    std::vector<std::uint32_t> sequencePart, sequencePixel;
    // The vectors' data and sizes, as the kernels read them per tetrahedron.
    struct Sequence {
        double* rowParts = nullptr;
        std::int32_t* column = nullptr;
        std::uint32_t *part = nullptr, *pixel = nullptr;
        std::size_t rowPartCapacity = 0, pixelCapacity = 0;
    } sequence;

    ProjectorScratch() = default;
    // A copy or a move points `sequence` at its own vectors (and the moved-from one at its emptied ones).
    ProjectorScratch(const ProjectorScratch& o)
        : rowParts(o.rowParts), sequenceColumn(o.sequenceColumn), sequencePart(o.sequencePart), sequencePixel(o.sequencePixel) {
        refresh();
    }
    ProjectorScratch(ProjectorScratch&& o) noexcept
        : rowParts(std::move(o.rowParts)), sequenceColumn(std::move(o.sequenceColumn)),
          sequencePart(std::move(o.sequencePart)), sequencePixel(std::move(o.sequencePixel)) {
        refresh();
        o.refresh();
    }
    ProjectorScratch& operator=(ProjectorScratch o) noexcept {
        std::swap(rowParts, o.rowParts);
        std::swap(sequenceColumn, o.sequenceColumn);
        std::swap(sequencePart, o.sequencePart);
        std::swap(sequencePixel, o.sequencePixel);
        refresh();
        return *this;
    }

    // At least `rowDoubles` row parts and `pixels` pixels (never shrinks).
    void grow(std::size_t rowDoubles, std::size_t pixels) {
        if (rowParts.size() < rowDoubles) rowParts.resize(rowDoubles);
        if (sequenceColumn.size() < pixels) {
            sequenceColumn.resize(pixels);
            sequencePart.resize(pixels);
            sequencePixel.resize(pixels);
        }
        refresh();
    }

private:
    void refresh() {
        sequence = {rowParts.data(), sequenceColumn.data(), sequencePart.data(), sequencePixel.data(), rowParts.size(),
                    sequenceColumn.size()};
    }
};

class TetProjector {
public:
    // Projects every tetrahedron of the block into the sink, in `order` (all the block's tetrahedron indices,
    // e.g. from sortBlock) where given, else in the block tree's front-to-back order.
    template <SegmentSink Sink>
    void projectBlock(const CellBlock& block, const ProjectionSetup& setup, Sink& sink,
                      const std::uint32_t* order = nullptr) {
        transformBlock(block, setup, vertices_, transform_);
        if (!order) {  // nearest tetrahedra first, so that along each ray segments arrive roughly in depth order
            // Listed first, then projected in one call: a call per leaf of 8 tetrahedra cost more than the list.
            frontToBackOrder(block, *setup.view, order_);
            order = order_.data();
        }
        projectList(block, vertices_, order, block.tetCount(), setup, sink);
    }

    // Projects the tetrahedra list[0, count) of a block whose vertices are already transformed (transformBlock):
    // for callers that share one transform among several projectors (image bands).
    template <SegmentSink Sink>
    void projectList(const CellBlock& block, const ProjectedVertices& vertices, const std::uint32_t* list,
                     std::size_t count, const ProjectionSetup& setup, Sink& sink) {
        SinkRef ref(sink);
        kernel_(*this, block, vertices, list, count, setup, ref);
    }

    // The block's visibility order for this view (VisibilitySorter), valid until the next call.
    const std::uint32_t* sortBlock(const CellBlock& block, const View& view) {
        sorter_.sort(block, view, order_);
        return order_.data();
    }

    // The instruction set whose kernel projects: activeIsa() unless set (the kernel tests run each).
    void setIsa(Isa isa) {
        isa_ = isa;
        kernel_ = projectTetsKernel(isa);
        transform_ = transformPointsKernel(isa);
    }
    [[nodiscard]] Isa isa() const { return isa_; }

    ProjectorCounters counters;
    PixelWindow window;
    ProjectorScratch scratch;

private:
    Isa isa_ = activeIsa();
    ProjectTetsKernel kernel_ = projectTetsKernel(isa_);
    TransformPointsKernel transform_ = transformPointsKernel(isa_);
    ProjectedVertices vertices_;  // projectBlock's transform of the current block
    VisibilitySorter sorter_;
    std::vector<std::uint32_t> order_;
};

// ---- shared by every kernel ----------------------------------------------------------------------------

// Pixels: a bounding box must never cut off a pixel centre that the edge tests accept.
inline constexpr double kPixelBoxSlack = 1e-7;
// Early ray termination's lower bounds of segment depth (per tetrahedron here, per block in block_culling) are
// pulled nearer by this relative margin: a segment's depth comes through a float per-pixel scale and a float
// rounding of its own, both far smaller.
inline constexpr double kDepthBoundMargin = 1e-5;

namespace detail {

// Rows never -0: each row's part of an edge function, wy Y + wz, has + 0 added (which turns -0 into +0 and leaves
// every other value as it is), so that E = rowPart + wx X is never -0 (a sum is -0 only when both terms are): the
// AVX2 kernel then tests E's sign on its bits, as an integer. Every kernel adds it, so that E has the same bits in
// all.
// Edge ids over the sorted vertices 0 < 1 < 2 < 3: 01, 02, 03, 12, 13, 23.
inline constexpr int kEdgeA[6] = {0, 0, 0, 1, 1, 2};
inline constexpr int kEdgeB[6] = {1, 2, 3, 2, 3, 3};
// Face f is the one opposite vertex f; its vertices a < b < c and edges ab, bc, ac (the vector pixel
// loops spell these tables out as lane constants).
inline constexpr int kFaceVertex[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
inline constexpr int kFaceEdge[4][3] = {{3, 5, 4}, {1, 5, 2}, {0, 4, 2}, {0, 3, 1}};
// Sign of the ascending winding's normal relative to the outward normal, for a positively oriented tet.
inline constexpr int kFaceOutward[4] = {+1, -1, +1, -1};

// For every pattern of the six edges' sides (bit e set: the pixel centre is on the positive side of edge e) and
// both orientations of the sorted vertex order: which face the ray enters and which it leaves by.
// code = 0x80 | entry | exit << 2, 0 for a miss, kAnomaly when the pattern is inconsistent.
struct FaceTable {
    static constexpr unsigned char kAnomaly = 0x40;
    unsigned char code[2][64];
    FaceTable() {
        unsigned char byFace[2][256] = {};
        for (int negative = 0; negative < 2; ++negative)
            for (int mask = 0; mask < 64; ++mask) {
                int entry = -1, exit = -1, hits = 0;
                for (int f = 0; f < 4; ++f) {
                    const bool ab = (mask >> kFaceEdge[f][0]) & 1, bc = (mask >> kFaceEdge[f][1]) & 1,
                               ac = (mask >> kFaceEdge[f][2]) & 1;
                    if (ab != bc || bc == ac) continue;
                    ++hits;
                    // The camera frame (right, up, forward) is left-handed, which flips every orientation.
                    const int facing = -(ab ? 1 : -1) * kFaceOutward[f] * (negative ? -1 : 1);
                    (facing > 0 ? exit : entry) = f;
                }
                unsigned char c = 0;
                if (hits == 2 && entry >= 0 && exit >= 0)
                    c = static_cast<unsigned char>(0x80 | entry | (exit << 2));
                else if (hits != 0)
                    c = kAnomaly;
                code[negative][mask] = c;
                // The same code indexed per face: bit f of `hit` for a face the ray crosses, bit 4 + f its edge
                // ab's side, which tells entry from exit. A function of the six sides, so every mask that
                // reaches an index gives it the same code.
                unsigned hit = 0, abSide = 0;
                for (int f = 0; f < 4; ++f) {
                    const bool ab = (mask >> kFaceEdge[f][0]) & 1, bc = (mask >> kFaceEdge[f][1]) & 1,
                               ac = (mask >> kFaceEdge[f][2]) & 1;
                    hit |= static_cast<unsigned>(ab == bc && bc != ac) << f;
                    abSide |= static_cast<unsigned>(ab) << f;
                }
                byFace[negative][hit | ((abSide & hit) << 4)] = c;
            }
        // The face-lane kernel's: indexed by its three 4-lane side masks themselves (ab | bc << 4 | ac << 8), so
        // that a pixel's lookup needs no per-face logic.
        for (int negative = 0; negative < 2; ++negative)
            for (unsigned sides = 0; sides < 4096; ++sides) {
                const unsigned ab = sides & 15u, bc = (sides >> 4) & 15u, ac = sides >> 8;
                const unsigned hit = ~(ab ^ bc) & (ac ^ bc) & 15u;
                bySides[negative][sides] = byFace[negative][hit | ((ab & hit) << 4)];
            }
    }
    unsigned char bySides[2][4096] = {};
};
inline const FaceTable kFaceTable;

struct Edge {
    double wx, wy, wz;  // E = (wy * Y + wz) + wx * X
    bool tiePositive;   // the side an exactly-zero E belongs to (fixed shift of the pixel centre)
};

inline Edge makeEdge(double ax, double ay, double aw, double bx, double by, double bw) {
    Edge e;
    e.wx = ay * bw - aw * by;
    e.wy = aw * bx - ax * bw;
    e.wz = ax * by - ay * bx;
    // Shift the pixel centre by (eps, eps * delta), delta << 1: E changes by eps (wx + delta wy).
    e.tiePositive = e.wx > 0 || (e.wx == 0 && (e.wy > 0 || (e.wy == 0 && e.wz > 0)));
    return e;
}
// For each face code's entry | exit << 2: the lanes that bring the entry and exit faces' depth and scalar
// into one vector (tIn, tOut, sIn, sOut), picked from every face's depth and scalar vectors. For AVX-512
// (`twoVectors`): indices into the two vectors (vpermt2pd; 4 + f is the scalar's lane f); for AVX2 (`oneVector`):
// pairs of 32-bit lanes (a double each) for vpermd on either vector, which a blend then takes two lanes each
// from. Both in every build: translation units with different kernels share the one table.
struct EndLanes {
    alignas(32) std::int64_t twoVectors[16][4];
    alignas(32) std::int32_t oneVector[16][8];
    EndLanes() {
        for (int code = 0; code < 16; ++code) {
            const int entry = code & 3, exit = code >> 2;
            const std::int64_t two[4] = {entry, exit, 4 + entry, 4 + exit};
            const std::int32_t one[8] = {2 * entry, 2 * entry + 1, 2 * exit, 2 * exit + 1,
                                         2 * entry, 2 * entry + 1, 2 * exit, 2 * exit + 1};
            for (int k = 0; k < 4; ++k) twoVectors[code][k] = two[k];
            for (int k = 0; k < 8; ++k) oneVector[code][k] = one[k];
        }
    }
};
inline const EndLanes kEndLanes;
// Two pixels at once (AVX-512): lanes 0-3 are the first pixel's faces, 4-7 the second's. Per face code, the
// indices into (depth, scalar) of 8 lanes each that bring the first pixel's (tIn, tOut, sIn, sOut) to lanes 0-3
// (`first`) or the second's to lanes 4-7 (`second`). Indexed by the whole code byte (FaceTable's: 0 a miss,
// kAnomaly, 0x80 | entry | exit << 2), so that the pair loop scales the byte it looked up and masks nothing.
struct PairEndLanes {
    static constexpr int kCodes = 0x90;
    alignas(32) std::int64_t first[kCodes][4];
    alignas(32) std::int64_t second[kCodes][4];
    PairEndLanes() {
        for (int code = 0; code < kCodes; ++code) {
            const int entry = code & 3, exit = (code >> 2) & 3;
            const std::int64_t l[4] = {entry, exit, 8 + entry, 8 + exit};
            for (int k = 0; k < 4; ++k) {
                first[code][k] = l[k];
                second[code][k] = l[k] + 4;
            }
        }
    }
};
static_assert(FaceTable::kAnomaly < PairEndLanes::kCodes && (0x80 | 3 | 3 << 2) < PairEndLanes::kCodes);
inline const PairEndLanes kPairEndLanes;

} // namespace detail

} // namespace ugvr
