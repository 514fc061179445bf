// Microbenchmarks of the renderer's hot kernels: tet scan conversion, segment integration, interval merging,
// and the buffer hand-off between threads. Run: build/bench/ugvr_bench_kernels [--benchmark_filter=...]
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <thread>

#include <benchmark/benchmark.h>

#include "merging/interval_merger.h"
#include "projection/tet_projector.h"
#include "runtime/bounded_queue.h"
#include "runtime/segment_pool.h"
#include "test_meshes.h"
#include "runtime/tile_map.h"
#include "merging/integrate.h"
#include "ugvr/isa.h"
#include "ugvr/mesh_io.h"
#include "partition/cell_blocks.h"
#include "ugvr/scene.h"

namespace ugvr {
namespace {

// Takes the projector's segments as the pipeline's sinks do, through a cursor into a buffer (the vector kernels'
// fast path), and only counts them: what is timed is the projection.
struct CountingSink {
    std::uint64_t n = 0;
    float sum = 0;
    std::vector<RaySegment> buffer = std::vector<RaySegment>(4096);
    SegmentCursor openCursor() { return {buffer.data(), buffer.data() + buffer.size(), 0}; }
    SegmentCursor flushCursor(RaySegment* next) {
        closeCursor(next);
        return openCursor();
    }
    void closeCursor(RaySegment* next) {
        n += static_cast<std::uint64_t>(next - buffer.data());
        if (next != buffer.data()) sum += next[-1].depthOut - buffer[0].depthIn;
        benchmark::DoNotOptimize(buffer.data());
        benchmark::ClobberMemory();
    }
    bool mayHide() const { return false; }
    bool hidden(int, int, int, int, float) const { return false; }
};

// A jittered box of 30^3 x 6 tetrahedra seen so that each covers about `pixels` pixels.
void BM_ScanConversion(benchmark::State& state) {
    static const TetMesh mesh = [] {
        test::BoxGridSpec spec;
        spec.nx = spec.ny = spec.nz = 30;
        spec.jitter = 0.15;
        return test::boxGridMesh(spec, [](double x, double y, double z) { return x + y + z; });
    }();
    static const Partition partition = buildPartition(mesh, 6);
    const int size = static_cast<int>(state.range(0));
    const View view = makeView(test::lookAt({2.5, -3.2, 2.0}, {0, 0, 0}, {0, 0, 1}, 40), size, size);
    const ProjectionSetup setup = makeProjectionSetup(view, 4);
    TetProjector projector;
    CountingSink sink;
    for (auto _ : state) {
        for (const CellBlock& b : partition.blocks()) projector.projectBlock(b, setup, sink);
    }
    benchmark::DoNotOptimize(sink.sum);
    state.counters["segments/s"] = benchmark::Counter(double(sink.n), benchmark::Counter::kIsRate);
    state.counters["tets/s"] = benchmark::Counter(double(mesh.tetCount()) * state.iterations(), benchmark::Counter::kIsRate);
    state.counters["segments/tet"] = double(sink.n) / (double(mesh.tetCount()) * state.iterations());
}
BENCHMARK(BM_ScanConversion)->Arg(32)->Arg(128)->Arg(400)->Arg(1024)->Unit(benchmark::kMillisecond);

TransferFunction benchTf(int kind) {
    TransferFunctionSpec s;
    if (kind == 0) {  // constant
        s.color = {{0, {0.5, 0.6, 0.7}}};
        s.opacity = {{0, 0.3}};
    } else if (kind == 1) {  // linear
        s.color = {{-1, {0.1, 0.2, 0.9}}, {1, {0.9, 0.3, 0.1}}};
        s.opacity = {{-1, 0.05}, {1, 0.8}};
    } else {  // many control points
        for (int i = 0; i <= 32; ++i) {
            const double x = -1 + i / 16.0;
            s.color.push_back({x, {0.5 + 0.4 * std::sin(3 * x), 0.5, 0.5 - 0.4 * std::cos(5 * x)}});
            s.opacity.push_back({x + 0.01, 0.5 + 0.45 * std::sin(7 * x)});
        }
    }
    s.unitDistance = 0.05;
    return TransferFunction(s);
}

void BM_Integrate(benchmark::State& state) {
    const TransferFunction tf = benchTf(static_cast<int>(state.range(0)));
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> s(-1, 1), len(0, 0.02);
    std::vector<RaySegment> segs(1 << 16);
    for (auto& g : segs) {
        g.scalarIn = s(rng);
        g.scalarOut = g.scalarIn + 0.05f * s(rng);
        g.depthIn = 0;
        g.depthOut = len(rng);
    }
    float acc = 0;
    for (auto _ : state)
        for (const auto& g : segs) acc += integrateSegment(tf, g.scalarIn, g.scalarOut, g.depthOut - g.depthIn).a;
    benchmark::DoNotOptimize(acc);
    state.counters["segments/s"] = benchmark::Counter(double(segs.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Integrate)->Arg(0)->Arg(1)->Arg(2)->ArgNames({"tf(0=const,1=linear,2=33pts)"});

// Interval merging: pixels receive contiguous chains of segments, in order or shuffled.
void BM_IntervalMerge(benchmark::State& state) {
    const bool shuffled = state.range(0) != 0;
    const int pixels = 1 << 14, chain = 32;
    std::vector<RaySegment> segs;
    for (int p = 0; p < pixels; ++p)
        for (int k = 0; k < chain; ++k)
            segs.push_back({static_cast<std::uint32_t>(p), float(k), float(k + 1), 0.1f, 0.2f});
    std::mt19937 rng(3);
    if (shuffled) std::shuffle(segs.begin(), segs.end(), rng);
    TransferFunction tf = benchTf(1);
    IntervalMerger merger;
    for (auto _ : state) {
        merger.beginFrame(pixels, &tf);
        merger.addBuffer(segs.data(), segs.size());
        benchmark::DoNotOptimize(merger.composite(17));
    }
    state.counters["segments/s"] = benchmark::Counter(double(segs.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_IntervalMerge)->Arg(0)->Arg(1)->ArgNames({"shuffled"})->Unit(benchmark::kMillisecond);

// Buffers from a pool through a merger queue to a consumer thread and back.
void BM_QueuePoolHandoff(benchmark::State& state) {
    const std::size_t bufferSize = static_cast<std::size_t>(state.range(0));
    SegmentPool pool(bufferSize, 64, true);
    MergerQueue queue(16);
    std::uint64_t handed = 0;
    for (auto _ : state) {
        queue.reset();
        const int n = 20000;
        std::thread consumer([&] {
            SegmentBuffer* b = nullptr;
            while (queue.pop(b)) pool.release(b);
        });
        for (int i = 0; i < n; ++i) {
            SegmentBuffer* b;
            while (!(b = pool.acquireFor(100))) {
            }
            b->count = 1;
            while (!queue.pushFor(b, 100)) {
            }
        }
        queue.close();
        consumer.join();
        handed += n;
    }
    state.counters["buffers/s"] = benchmark::Counter(double(handed), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_QueuePoolHandoff)->Arg(256)->Arg(4096)->Unit(benchmark::kMillisecond)->UseRealTime();

// The real thing: ONERA M6 (604,674 tetrahedra) and the shared wing close-up / full scenes at the scenes' 400x400.
constexpr int kOneraSize = 400;
struct OneraCase {
    TetMesh mesh;
    Partition partition;
    Scene scene;
    TransferFunction tf;
    View view;
    std::vector<RaySegment> segments;  // in the order one projector produces them, merger-local pixels (M = 1)
    std::vector<RaySegment> sortedSegments;  // the same with every block in visibility order (--cell-order visibility)
};

const OneraCase* onera(const std::string& sceneName) {
    static std::map<std::string, std::unique_ptr<OneraCase>> cache;
    auto& slot = cache[sceneName];
    if (slot) return slot.get();
    const std::string dir = UGVR_SHARED_DIR;
    if (!std::ifstream(dir + "/data/onera-m6/onera-m6.vtu")) return nullptr;
    auto c = std::make_unique<OneraCase>();
    // The shared benchmark scenes, or ours (bench/scenes/: the same views with a dense transfer function).
    const bool ours = sceneName.find("-dense") != std::string::npos;
    c->scene = loadScene((ours ? std::string(UGVR_BENCH_SCENES_DIR) : dir + "/scenes") + "/" + sceneName);
    c->mesh = buildTetMesh(readGrid(dir + "/data/onera-m6/onera-m6.vtu"), FieldSelection{c->scene.field, -1});
    c->partition = buildPartition(c->mesh, defaultKdLevels(c->mesh.tetCount()));
    c->tf = TransferFunction(c->scene.transferFunction);
    c->view = makeView(c->scene.camera, kOneraSize, kOneraSize);
    const ProjectionSetup setup = makeProjectionSetup(c->view, 20);
    const TileMap tiles(kOneraSize, kOneraSize, 16, 1);
    struct Recorder {
        const TileMap* tiles;
        std::vector<RaySegment>* out;
        void take(int row, int col, const RaySegment& s) {
            out->push_back({tiles->local(row, col), s.depthIn, s.depthOut, s.scalarIn, s.scalarOut});
        }
        bool mayHide() const { return false; }
        bool hidden(int, int, int, int, float) const { return false; }
    } rec{&tiles, &c->segments};
    TetProjector projector;
    StagedSink<Recorder> staged(rec, c->view.width);
    for (int b : c->partition.frontToBack(c->view)) projector.projectBlock(c->partition.blocks()[b], setup, staged);
    Recorder sortedRec{&tiles, &c->sortedSegments};
    StagedSink<Recorder> sortedStaged(sortedRec, c->view.width);
    for (int b : c->partition.frontToBack(c->view)) {
        const CellBlock& block = c->partition.blocks()[b];
        projector.projectBlock(block, setup, sortedStaged, projector.sortBlock(block, c->view));
    }
    slot = std::move(c);
    return slot.get();
}

void BM_OneraProjection(benchmark::State& state, const char* sceneName, std::optional<Isa> isa = std::nullopt) {
    const OneraCase* c = onera(sceneName);
    if (!c) {
        state.SkipWithError("../shared/data/onera-m6 not found");
        return;
    }
    if (isa && !isaSupported(*isa)) {
        state.SkipWithError("this processor cannot run that kernel");
        return;
    }
    const ProjectionSetup setup = makeProjectionSetup(c->view, 20);
    TetProjector projector;
    projector.setIsa(isa.value_or(activeIsa()));
    CountingSink sink;
    for (auto _ : state)
        for (int b : c->partition.frontToBack(c->view)) projector.projectBlock(c->partition.blocks()[b], setup, sink);
    benchmark::DoNotOptimize(sink.sum);
    state.counters["segments/s"] = benchmark::Counter(double(sink.n), benchmark::Counter::kIsRate);
    state.counters["tets/s"] = benchmark::Counter(double(c->mesh.tetCount()) * state.iterations(), benchmark::Counter::kIsRate);
    const double frames = double(state.iterations());
    state.counters["tets_with_pixels"] = double(projector.counters.tetsWithPixels) / frames;
    state.counters["pixel_tests"] = double(projector.counters.pixelTests) / frames;
    state.counters["segments"] = double(projector.counters.segments) / frames;
}
BENCHMARK_CAPTURE(BM_OneraProjection, wing, "onera-wing.json")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneraProjection, full, "onera-full.json")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneraProjection, wing_avx512, "onera-wing.json", Isa::Avx512)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneraProjection, wing_avx2, "onera-wing.json", Isa::Avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneraProjection, wing_scalar, "onera-wing.json", Isa::Scalar)->Unit(benchmark::kMillisecond);

// The per-view visibility order (VisibilitySorter) of every block, and how much of the merging it saves: the
// segments of the close-up in that order (BM_OneraMerging is the same in the blocks' tree order).
void BM_OneraVisibilitySort(benchmark::State& state, const char* sceneName) {
    const OneraCase* c = onera(sceneName);
    if (!c) {
        state.SkipWithError("../shared/data/onera-m6 not found");
        return;
    }
    VisibilitySorter sorter;
    std::vector<std::uint32_t> order;
    for (auto _ : state)
        for (const CellBlock& b : c->partition.blocks()) {
            sorter.sort(b, c->view, order);
            benchmark::DoNotOptimize(order.data());
        }
    state.counters["tets/s"] = benchmark::Counter(double(c->mesh.tetCount()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_OneraVisibilitySort, wing, "onera-wing.json")->Unit(benchmark::kMillisecond);

// The visibility order across blocks (CrossBlockOrder) as the image bands use it on a close-up, its two stages
// timed apart: every block prepared (its tree order and face constraints), and the pass that finds the runs.
void BM_OneraCrossBlockOrder(benchmark::State& state, const char* sceneName) {
    const OneraCase* c = onera(sceneName);
    if (!c) {
        state.SkipWithError("../shared/data/onera-m6 not found");
        return;
    }
    const bool pass = state.range(0) == 1;
    const std::vector<int> jobs = c->partition.frontToBack(c->view);
    const std::vector<std::uint8_t> takes(c->partition.blocks().size(), 1);
    CrossBlockOrder order;
    std::size_t runs = 0;
    for (auto _ : state) {
        if (pass) state.PauseTiming();
        order.beginFrame(c->partition, takes);
        for (int b : jobs) order.prepare(c->partition, b, c->view);
        if (!pass) continue;
        state.ResumeTiming();
        runs = 0;
        order.order(jobs, [&](const OrderRun&) { ++runs; });
    }
    state.counters["tets/s"] = benchmark::Counter(double(c->mesh.tetCount()) * state.iterations(), benchmark::Counter::kIsRate);
    if (pass) state.counters["runs"] = double(runs);
}
BENCHMARK_CAPTURE(BM_OneraCrossBlockOrder, wing, "onera-wing.json")->Arg(0)->Arg(1)->ArgNames({"pass"})->Unit(benchmark::kMillisecond);

void BM_OneraMerging(benchmark::State& state, const char* sceneName, bool visibilityOrder) {
    const OneraCase* c = onera(sceneName);
    if (!c) {
        state.SkipWithError("../shared/data/onera-m6 not found");
        return;
    }
    const std::vector<RaySegment>& segments = visibilityOrder ? c->sortedSegments : c->segments;
    IntervalMerger merger;
    for (auto _ : state) {
        merger.beginFrame(TileMap(kOneraSize, kOneraSize, 16, 1).localPixels(0), &c->tf);
        merger.addBuffer(segments.data(), segments.size());
        benchmark::DoNotOptimize(merger.composite(1234));
    }
    state.counters["segments/s"] = benchmark::Counter(double(c->segments.size()) * state.iterations(), benchmark::Counter::kIsRate);
    state.counters["merged"] = double(merger.counters.mergedOnArrival) / double(merger.counters.segments);
    state.counters["peak_live/seg"] = double(merger.counters.peakLiveIntervals) / double(merger.counters.segments);
}
BENCHMARK_CAPTURE(BM_OneraMerging, wing, "onera-wing.json", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneraMerging, full, "onera-full.json", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneraMerging, wing_visibility_order, "onera-wing.json", true)->Unit(benchmark::kMillisecond);

void BM_OneraIntegration(benchmark::State& state, const char* sceneName) {
    const OneraCase* c = onera(sceneName);
    if (!c) {
        state.SkipWithError("../shared/data/onera-m6 not found");
        return;
    }
    // Every channel is summed: summing one would let the compiler drop the colour arithmetic.
    float acc = 0;
    int piece = 0;
    for (auto _ : state)
        for (const RaySegment& g : c->segments) {
            const Rgba v = integrateSegment(c->tf, g.scalarIn, g.scalarOut, g.depthOut - g.depthIn, piece);
            acc += (v.r + v.g) + (v.b + v.a);
        }
    benchmark::DoNotOptimize(acc);
    state.counters["segments/s"] = benchmark::Counter(double(c->segments.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_OneraIntegration, wing, "onera-wing.json")->Unit(benchmark::kMillisecond);

// The merger's way: a buffer's segments integrated in one batch (integrateSegments), colours to an array, with the
// active kernel or a named one (the _scalar, _avx2 and _avx512 variants: the kernels side by side in one run).
void BM_OneraIntegrationBatched(benchmark::State& state, const char* sceneName, std::optional<Isa> isa = std::nullopt) {
    const OneraCase* c = onera(sceneName);
    if (!c) {
        state.SkipWithError("../shared/data/onera-m6 not found");
        return;
    }
    if (isa && !isaSupported(*isa)) {
        state.SkipWithError("this processor cannot run that kernel");
        return;
    }
    const Isa kernel = isa.value_or(activeIsa());
    constexpr std::size_t kBuffer = 4096;
    std::vector<Rgba> colors(kBuffer);
    int piece = 0;
    for (auto _ : state)
        for (std::size_t base = 0; base < c->segments.size(); base += kBuffer) {
            integrateSegments(c->tf, c->segments.data() + base, std::min(kBuffer, c->segments.size() - base),
                              colors.data(), piece, kernel);
            benchmark::DoNotOptimize(colors.data());
            benchmark::ClobberMemory();
        }
    state.counters["segments/s"] = benchmark::Counter(double(c->segments.size()) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_OneraIntegrationBatched, wing, "onera-wing.json")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneraIntegrationBatched, full, "onera-full.json")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneraIntegration, full, "onera-full.json")->Unit(benchmark::kMillisecond);
// A dense transfer function: most segments are thick (quadrature), some beyond (erfcx / Dawson).
BENCHMARK_CAPTURE(BM_OneraIntegrationBatched, wing_dense, "onera-wing-dense.json")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneraIntegration, wing_dense, "onera-wing-dense.json")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneraIntegrationBatched, full_dense, "onera-full-dense.json")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneraIntegrationBatched, wing_avx512, "onera-wing.json", Isa::Avx512)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneraIntegrationBatched, wing_avx2, "onera-wing.json", Isa::Avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneraIntegrationBatched, wing_scalar, "onera-wing.json", Isa::Scalar)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneraIntegrationBatched, wing_dense_avx2, "onera-wing-dense.json", Isa::Avx2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OneraIntegrationBatched, wing_dense_scalar, "onera-wing-dense.json", Isa::Scalar)->Unit(benchmark::kMillisecond);

} // namespace
} // namespace ugvr

BENCHMARK_MAIN();
