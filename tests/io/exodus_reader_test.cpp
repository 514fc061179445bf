// The Exodus II reader: small files written here through the Exodus library's own API (every block type, variables
// with a truth table, time steps, and the broken files: 2-D, indices out of range, counts that do not match,
// truncation, flipped bytes, huge declared sizes), and files written by VTK's Exodus writer at test time
// (make_exodus_files.py), which must give the image of the same grid read from its .vtu.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <exodusII.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "mesh_fixtures.h"
#include "test_support.h"
#include "ugvr/auto_scene.h"
#include "ugvr/error.h"
#include "ugvr/image.h"
#include "ugvr/mesh_io.h"
#include "ugvr/partition.h"
#include "ugvr/renderer.h"
#include "ugvr/scene.h"
#include "ugvr/time_series.h"
#include "ugvr/view.h"

namespace ugvr::test {
namespace {

// ---- Files written through the Exodus library ----

struct ExoBlock {
    std::int64_t id;
    std::string type;
    int nodesPerElement;
    std::vector<int> conn;  // 1-based, elements * nodesPerElement
    [[nodiscard]] int elements() const { return static_cast<int>(conn.size()) / nodesPerElement; }
};

// A unit cube (nodes 1-8 in VTK's hexahedron order), an apex above its top face (9) and a point below its bottom
// (10): a hexahedron (volume 1), a pyramid on the top face (1/3), a tetrahedron under the bottom (1/6) and a shell.
struct ExoSpec {
    int dims = 3;
    std::vector<double> x{0, 1, 1, 0, 0, 1, 1, 0, 0.5, 0}, y{0, 0, 1, 1, 0, 0, 1, 1, 0.5, 0}, z{0, 0, 0, 0, 1, 1, 1, 1, 2, -1};
    std::vector<ExoBlock> blocks{{10, "HEX8", 8, {1, 2, 3, 4, 5, 6, 7, 8}},
                                 {20, "PYRAMID", 5, {5, 6, 7, 8, 9}},
                                 {30, "TETRA", 4, {1, 2, 4, 10}},
                                 {40, "SHELL4", 4, {1, 2, 3, 4}}};
    std::int64_t declaredElements = -1;  // -1: the blocks' sum
    std::vector<std::string> nodal{"T", "V_X", "V_Y", "V_Z"}, element{"s"};
    std::vector<int> truth;  // blocks x element variables; empty: all defined
    std::vector<double> times{0, 2.5};
    bool netcdf4 = false;  // an HDF5-based file (the library's EX_NETCDF4)
};

// Nodal variable k at step s on node i (0-based): 100 s + 10 k + i; element variable k on element e of block b:
// 1000 s + 100 k + 10 b + e.
double nodalValue(int s, int k, int i) { return 100.0 * s + 10.0 * k + i; }
double elementValue(int s, int k, int b, int e) { return 1000.0 * s + 100.0 * k + 10.0 * b + e; }

std::vector<char*> cNames(std::vector<std::string>& names) {
    std::vector<char*> p;
    for (auto& n : names) p.push_back(n.data());
    return p;
}

void writeExodus(const std::string& path, ExoSpec spec) {
    int cpu = 8, io = 8;
    const int id = ex_create(path.c_str(), EX_CLOBBER | (spec.netcdf4 ? EX_NETCDF4 : 0), &cpu, &io);
    ASSERT_GE(id, 0) << path;
    std::int64_t elements = 0;
    for (const auto& b : spec.blocks) elements += b.elements();
    ASSERT_GE(ex_put_init(id, "test", spec.dims, static_cast<std::int64_t>(spec.x.size()),
                          spec.declaredElements >= 0 ? spec.declaredElements : elements, static_cast<std::int64_t>(spec.blocks.size()), 0, 0), 0);
    ASSERT_GE(ex_put_coord(id, spec.x.data(), spec.y.data(), spec.dims == 3 ? spec.z.data() : nullptr), 0);
    for (auto& b : spec.blocks) {
        ASSERT_GE(ex_put_block(id, EX_ELEM_BLOCK, b.id, b.type.c_str(), b.elements(), b.nodesPerElement, 0, 0, 0), 0);
        ASSERT_GE(ex_put_conn(id, EX_ELEM_BLOCK, b.id, b.conn.data(), nullptr, nullptr), 0);
    }
    const auto nn = static_cast<int>(spec.nodal.size()), ne = static_cast<int>(spec.element.size());
    if (nn > 0) {
        ASSERT_GE(ex_put_variable_param(id, EX_NODAL, nn), 0);
        ASSERT_GE(ex_put_variable_names(id, EX_NODAL, nn, cNames(spec.nodal).data()), 0);
    }
    if (ne > 0) {
        ASSERT_GE(ex_put_variable_param(id, EX_ELEM_BLOCK, ne), 0);
        ASSERT_GE(ex_put_variable_names(id, EX_ELEM_BLOCK, ne, cNames(spec.element).data()), 0);
        if (spec.truth.empty()) spec.truth.assign(spec.blocks.size() * spec.element.size(), 1);
        ASSERT_GE(ex_put_truth_table(id, EX_ELEM_BLOCK, static_cast<int>(spec.blocks.size()), ne, spec.truth.data()), 0);
    }
    for (int s = 0; s < static_cast<int>(spec.times.size()); ++s) {
        ASSERT_GE(ex_put_time(id, s + 1, &spec.times[s]), 0);
        for (int k = 0; k < nn; ++k) {
            std::vector<double> v(spec.x.size());
            for (int i = 0; i < static_cast<int>(v.size()); ++i) v[i] = nodalValue(s, k, i);
            ASSERT_GE(ex_put_var(id, s + 1, EX_NODAL, k + 1, 1, static_cast<std::int64_t>(v.size()), v.data()), 0);
        }
        for (int k = 0; k < ne; ++k) {
            for (int b = 0; b < static_cast<int>(spec.blocks.size()); ++b) {
                if (spec.truth[b * ne + k] == 0) continue;
                std::vector<double> v(spec.blocks[b].elements());
                for (int e = 0; e < static_cast<int>(v.size()); ++e) v[e] = elementValue(s, k, b, e);
                ASSERT_GE(ex_put_var(id, s + 1, EX_ELEM_BLOCK, k + 1, spec.blocks[b].id, static_cast<std::int64_t>(v.size()), v.data()), 0);
            }
        }
    }
    ASSERT_GE(ex_close(id), 0);
}

double tetVolume(const TetMesh& m) {
    double v = 0;
    for (const auto& t : m.tets) {
        const double ax = m.x[t[1]] - m.x[t[0]], ay = m.y[t[1]] - m.y[t[0]], az = m.z[t[1]] - m.z[t[0]];
        const double bx = m.x[t[2]] - m.x[t[0]], by = m.y[t[2]] - m.y[t[0]], bz = m.z[t[2]] - m.z[t[0]];
        const double cx = m.x[t[3]] - m.x[t[0]], cy = m.y[t[3]] - m.y[t[0]], cz = m.z[t[3]] - m.z[t[0]];
        v += (ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)) / 6;
    }
    return v;
}

bool contains(const std::vector<std::string>& lines, const std::string& part) {
    for (const auto& l : lines)
        if (l.find(part) != std::string::npos) return true;
    return false;
}

const DataArray* array(const std::vector<DataArray>& arrays, const std::string& name) {
    for (const auto& a : arrays)
        if (a.name == name) return &a;
    return nullptr;
}

TEST(ExodusReader, VolumeBlocksVariablesAndTheChosenStep) {
    const TempDir dir;
    const std::string path = (dir / "cube.exo").string();
    writeExodus(path, {});
    ReadOptions second;
    second.timeIndex = 1;
    const RawGrid g = readGrid(path, second);
    ASSERT_EQ(g.cellCount(), 3u);  // the shell is skipped
    EXPECT_EQ(g.types, (std::vector<std::uint8_t>{kVtkHexahedron, kVtkPyramid, kVtkTetra}));
    EXPECT_EQ(g.connectivity, (std::vector<VertexIndex>{0, 1, 2, 3, 4, 5, 6, 7, 4, 5, 6, 7, 8, 0, 1, 3, 9}));
    EXPECT_EQ(g.points[3 * 8 + 2], 2.0);
    EXPECT_TRUE(contains(g.warnings, "skipped 1 elements")) << ::testing::PrintToString(g.warnings);
    EXPECT_TRUE(contains(g.warnings, "SHELL4: 1"));
    const DataArray* t = array(g.pointData, "T");
    const DataArray* v = array(g.pointData, "V");
    ASSERT_TRUE(t && v);
    EXPECT_EQ(v->components, 3);
    for (int i = 0; i < 10; ++i) {
        EXPECT_EQ(t->values[i], nodalValue(1, 0, i));
        for (int c = 0; c < 3; ++c) EXPECT_EQ(v->values[3 * i + c], nodalValue(1, 1 + c, i));
    }
    const DataArray* s = array(g.cellData, "s");
    ASSERT_TRUE(s);
    EXPECT_EQ(s->values, (std::vector<double>{elementValue(1, 0, 0, 0), elementValue(1, 0, 1, 0), elementValue(1, 0, 2, 0)}));
    const TetMesh mesh = buildTetMesh(g, FieldSelection{"T", -1});
    EXPECT_NEAR(tetVolume(mesh), 1.0 + 1.0 / 3 + 1.0 / 6, 1e-12);

    // Neither option: the first step, with a warning saying so; a time: the nearest step.
    const RawGrid first = readGrid(path);
    EXPECT_EQ(array(first.pointData, "T")->values[3], nodalValue(0, 0, 3));
    EXPECT_TRUE(contains(first.warnings, "2 time steps; read the first"));
    ReadOptions near;
    near.time = 2.0;
    EXPECT_EQ(array(readGrid(path, near).pointData, "T")->values[3], nodalValue(1, 0, 3));
    ReadOptions beyond;
    beyond.timeIndex = 2;
    const std::string e = inputErrorOf([&] { (void)readGrid(path, beyond); });
    EXPECT_NE(e.find("--time-index 2: the file has 2 time steps (0 to 1)"), std::string::npos) << e;
}

TEST(ExodusReader, AFileOfSeveralStepsIsATimeSeriesOfThem) {
    const TempDir dir;
    const std::string path = (dir / "cube.e").string();
    ExoSpec spec;
    spec.times = {0, 0.25, 1};
    writeExodus(path, spec);
    const TimeSeries series = openTimeSeries({path});
    ASSERT_EQ(series.steps.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_EQ(series.steps[k].time, spec.times[k]);
        const RawGrid g = readTimeStep(series, k);
        EXPECT_EQ(array(g.pointData, "T")->values[5], nodalValue(static_cast<int>(k), 0, 5)) << k;
        EXPECT_TRUE(g.warnings.size() == 1) << ::testing::PrintToString(g.warnings);  // the skipped shell only
    }
    EXPECT_EQ(selectTimeStep(series, 0.3, std::nullopt), 1u);
    // One step: the file alone.
    spec.times = {4};
    writeExodus(path, spec);
    EXPECT_EQ(openTimeSeries({path}).steps.size(), 1u);
}

TEST(ExodusReader, HigherOrderBlocksAreReadByTheirCorners) {
    const TempDir dir;
    const std::string path = (dir / "hex20.exo").string();
    ExoSpec spec;
    std::vector<int> conn{1, 2, 3, 4, 5, 6, 7, 8};
    conn.resize(20, 9);  // the mid-edge nodes: any node, the corners alone are read
    spec.blocks = {{1, "HEX20", 20, conn}};
    spec.element = {};
    writeExodus(path, spec);
    const RawGrid g = readGrid(path);
    EXPECT_EQ(g.connectivity, (std::vector<VertexIndex>{0, 1, 2, 3, 4, 5, 6, 7}));
    EXPECT_TRUE(contains(g.warnings, "higher-order element blocks read by their corner nodes only")) << ::testing::PrintToString(g.warnings);
    EXPECT_NEAR(tetVolume(buildTetMesh(g, FieldSelection{"T", -1})), 1.0, 1e-12);
}

TEST(ExodusReader, AVariableMissingInABlockIsNanThereWithAWarning) {
    const TempDir dir;
    const std::string path = (dir / "truth.exo").string();
    ExoSpec spec;
    spec.element = {"s", "q"};
    spec.truth = {1, 1, 1, 0, 1, 1, 1, 1};  // q not on block 20
    writeExodus(path, spec);
    const RawGrid g = readGrid(path);
    const DataArray* q = array(g.cellData, "q");
    ASSERT_TRUE(q);
    EXPECT_EQ(q->values[0], elementValue(0, 1, 0, 0));
    EXPECT_TRUE(std::isnan(q->values[1]));
    EXPECT_EQ(q->values[2], elementValue(0, 1, 2, 0));
    EXPECT_TRUE(contains(g.warnings, "'q' is not defined on element block 20")) << ::testing::PrintToString(g.warnings);
    const std::string e = inputErrorOf([&] { (void)buildTetMesh(g, FieldSelection{"q", -1}); });
    EXPECT_NE(e.find("finite"), std::string::npos) << e;
    EXPECT_EQ(buildTetMesh(g, FieldSelection{"s", -1}).tetCount(), buildTetMesh(g, FieldSelection{"T", -1}).tetCount());
}

TEST(ExodusReader, BrokenStructureIsAnErrorNamingFileBlockAndElement) {
    const TempDir dir;
    const std::string path = (dir / "bad.exo").string();
    auto error = [&](const ExoSpec& spec) {
        writeExodus(path, spec);
        return inputErrorOf([&] { (void)buildTetMesh(readGrid(path), FieldSelection{"T", -1}); });
    };
    ExoSpec flat;
    flat.dims = 2;
    flat.blocks = {{1, "QUAD4", 4, {1, 2, 3, 4}}};
    flat.element = {};
    std::string e = error(flat);
    EXPECT_NE(e.find("bad.exo: a 2-D mesh"), std::string::npos) << e;

    ExoSpec outOfRange;
    outOfRange.blocks[1].conn = {5, 6, 7, 8, 42};
    e = error(outOfRange);
    EXPECT_NE(e.find("bad.exo: element block 20, element 1: node 42 out of range (the file has nodes 1 to 10)"), std::string::npos) << e;
    outOfRange.blocks[1].conn = {5, 6, 0, 8, 9};
    EXPECT_NE(error(outOfRange).find("node 0 out of range"), std::string::npos);

    ExoSpec counts;
    counts.declaredElements = 3;
    e = error(counts);
    EXPECT_NE(e.find("more elements than the header declares"), std::string::npos) << e;
    counts.declaredElements = 9;
    e = error(counts);
    EXPECT_NE(e.find("the element blocks hold 4 elements, the header declares 9"), std::string::npos) << e;

    ExoSpec fewNodes;
    fewNodes.blocks[2] = {30, "TETRA", 3, {1, 2, 4}};
    e = error(fewNodes);
    EXPECT_NE(e.find("element block 30 (TETRA, 3 nodes per element): a tetra needs 4 to 64 nodes"), std::string::npos) << e;
}

std::vector<std::uint8_t> fileBytes(const std::string& path) { return readBytes(path); }

void writeBytes(const std::string& path, const std::vector<std::uint8_t>& b, std::size_t n) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(n));
}

// What any damaged file must give: an InputError, or a grid the mesh stage accepts or refuses with one.
void readAnyway(const std::string& path) {
    try {
        const RawGrid g = readGrid(path);
        (void)describeGrid(g);
        (void)buildTetMesh(g, FieldSelection{g.pointData.empty() ? "" : g.pointData[0].name, -1});
    } catch (const InputError&) {
    }
}

TEST(ExodusReader, EveryTruncationIsAnErrorNamingTheFile) {
    const TempDir dir;
    const std::string good = (dir / "good.exo").string(), cut = (dir / "cut.exo").string();
    writeExodus(good, {});
    const std::vector<std::uint8_t> bytes = fileBytes(good);
    for (std::size_t n = 0; n < bytes.size(); n += (n < 64 ? 1 : 13)) {
        writeBytes(cut, bytes, n);
        const std::string e = inputErrorOf([&] { (void)readGrid(cut); });
        EXPECT_EQ(e.rfind(cut + ":", 0), 0u) << "cut at " << n << " of " << bytes.size() << ": " << e;
    }
    writeBytes(cut, bytes, bytes.size() - 1);
    EXPECT_NE(inputErrorOf([&] { (void)readGrid(cut); }).find("the file is truncated"), std::string::npos);
}

TEST(ExodusReader, NetCdf4FilesAreReadAndTheirTruncationsRefused) {
    const TempDir dir;
    const std::string classic = (dir / "classic.exo").string(), hdf5 = (dir / "hdf5.exo").string(), cut = (dir / "cut.exo").string();
    writeExodus(classic, {});
    ExoSpec spec;
    spec.netcdf4 = true;
    writeExodus(hdf5, spec);
    const std::vector<std::uint8_t> bytes = fileBytes(hdf5);
    ASSERT_EQ(bytes.at(1), 'H');  // HDF5's signature
    RawGrid a = readGrid(classic), b = readGrid(hdf5);
    b.source = a.source;
    expectGridEquals(b, a, true);
    EXPECT_EQ(b.warnings.size(), a.warnings.size());
    for (std::size_t n = 0; n < bytes.size(); n += (n < 64 ? 1 : 97)) {
        writeBytes(cut, bytes, n);
        const std::string e = inputErrorOf([&] { (void)readGrid(cut); });
        EXPECT_EQ(e.rfind(cut + ":", 0), 0u) << "cut at " << n << " of " << bytes.size() << ": " << e;
    }
}

TEST(ExodusReader, FlippedBytesGiveAnErrorOrAGridNeverACrash) {
    const TempDir dir;
    const std::string good = (dir / "good.exo").string(), bad = (dir / "flipped.exo").string();
    writeExodus(good, {});
    const std::vector<std::uint8_t> bytes = fileBytes(good);
    std::mt19937 rng(28);
    for (int trial = 0; trial < 300; ++trial) {
        std::vector<std::uint8_t> b = bytes;
        const int flips = 1 + trial % 4;
        for (int f = 0; f < flips; ++f) b[rng() % b.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        writeBytes(bad, b, b.size());
        readAnyway(bad);
    }
}

// The length of dimension `name` in a classic header (4 bytes, big-endian, after the padded name).
std::size_t dimensionLengthAt(const std::vector<std::uint8_t>& b, const std::string& name) {
    const std::string head(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(b.size(), 4096)));
    const std::size_t at = head.find(name);
    return at == std::string::npos ? 0 : at + ((name.size() + 3) & ~std::size_t{3});
}

TEST(ExodusReader, HugeDeclaredSizesAreRefusedAgainstTheFileSize) {
    const TempDir dir;
    const std::string good = (dir / "good.exo").string(), bad = (dir / "huge.exo").string();
    writeExodus(good, {});
    for (const char* dim : {"num_nodes", "num_el_in_blk1", "num_nod_var"}) {
        std::vector<std::uint8_t> b = fileBytes(good);
        const std::size_t at = dimensionLengthAt(b, dim);
        ASSERT_GT(at, 0u) << dim;
        b[at] = 0x7f, b[at + 1] = 0xff, b[at + 2] = 0xff, b[at + 3] = 0xf0;
        writeBytes(bad, b, b.size());
        const std::string e = inputErrorOf([&] { (void)readGrid(bad); });
        EXPECT_EQ(e.rfind(bad + ":", 0), 0u) << dim << ": " << e;
    }
}

// The library reads some arrays whole into buffers sized by other dimensions: an array of another shape (found by
// fuzz_exodus: a connectivity array of 120 values for a block of 30) is refused before it is read.
TEST(ExodusReader, AnArrayOfAnotherShapeThanItsDimensionsIsRefused) {
    const std::string path = (testsSourceDir().parent_path() / "fuzz" / "corpus" / "exodus" / "crash-connect-array-shape.exo").string();
    const std::string e = inputErrorOf([&] { (void)readGrid(path); });
    EXPECT_NE(e.find("element block 14: the array 'connect4' holds 120 values, 30 expected"), std::string::npos) << e;
}

// The Exodus library writes no longer element type or title than it reads: a longer one is put straight through
// NetCDF (the library's own, as the reader looks it up); VARIABLE "" is the file's global attributes.
void setAttributeText(const std::string& path, const std::string& variable, const std::string& attribute, const std::string& text) {
    using VarId = int (*)(int, const char*, int*);
    using PutText = int (*)(int, int, const char*, std::size_t, const char*);
    using Define = int (*)(int);
    const auto varid = reinterpret_cast<VarId>(dlsym(RTLD_DEFAULT, "nc_inq_varid"));
    const auto putText = reinterpret_cast<PutText>(dlsym(RTLD_DEFAULT, "nc_put_att_text"));
    const auto redef = reinterpret_cast<Define>(dlsym(RTLD_DEFAULT, "nc_redef"));
    const auto enddef = reinterpret_cast<Define>(dlsym(RTLD_DEFAULT, "nc_enddef"));
    ASSERT_TRUE(varid && putText && redef && enddef);
    int cpu = 8, io = 0;
    float version = 0;
    const int id = ex_open(path.c_str(), EX_WRITE, &cpu, &io, &version);
    ASSERT_GE(id, 0) << path;
    int var = -1;  // NC_GLOBAL
    if (!variable.empty()) {
        ASSERT_EQ(varid(id, variable.c_str(), &var), 0) << variable;
    }
    ASSERT_EQ(redef(id), 0);
    ASSERT_EQ(putText(id, var, attribute.c_str(), text.size() + 1, text.c_str()), 0);
    ASSERT_EQ(enddef(id), 0);
    ASSERT_GE(ex_close(id), 0);
}

// The library copies a block's element type and a name into buffers of its own on the stack (33 characters):
// a longer one in the file (found by fuzz_exodus) is refused before the library reads it.
TEST(ExodusReader, AnElementTypeLongerThanTheLibraryReadsIsRefused) {
    const TempDir dir;
    const std::string path = (dir / "long-type.exo").string();
    writeExodus(path, {});
    setAttributeText(path, "connect3", "elem_type", "TETRA" + std::string(200, 'X'));
    const std::string e = inputErrorOf([&] { (void)readGrid(path); });
    EXPECT_NE(e.find("long-type.exo: element block 30: its element type (the attribute 'elem_type' of 'connect3') has 206 characters"),
              std::string::npos) << e;

    // A title longer than the library's 80 characters is no reason to refuse the mesh.
    const std::string titled = (dir / "long-title.exo").string();
    writeExodus(titled, {});
    setAttributeText(titled, "", "title", std::string(5000, 'T'));
    EXPECT_EQ(readGrid(titled).types.size(), 3u);  // the shell block is not a volume
}

TEST(ExodusReader, NotAnExodusFile) {
    const TempDir dir;
    const std::string path = (dir / "text.exo").string();
    std::ofstream(path) << "hello\n";
    EXPECT_NE(inputErrorOf([&] { (void)readGrid(path); }).find("not a readable Exodus II file"), std::string::npos);
    std::ofstream(path, std::ios::trunc).close();
    EXPECT_NE(inputErrorOf([&] { (void)readGrid(path); }).find("the file is empty"), std::string::npos);
}

// ---- Files written by VTK's Exodus writer ----

std::filesystem::path sourceGrid() { return bundledDataDir() / "onera-m6-small.vtu"; }

const TempDir* vtkFiles() {
    static std::unique_ptr<TempDir> dir = [] {
        if (std::system((std::string(UGVR_PYTHON) + " -c 'import vtk' >/dev/null 2>&1").c_str()) != 0) return std::unique_ptr<TempDir>();
        auto d = std::make_unique<TempDir>();
        const std::string cmd = std::string(UGVR_PYTHON) + " '" + (testsSourceDir() / "io" / "make_exodus_files.py").string() + "' '" +
                                sourceGrid().string() + "' '" + d->path().string() + "' 2>/dev/null";
        if (std::system(cmd.c_str()) != 0) throw std::runtime_error("make_exodus_files.py failed");
        return d;
    }();
    return dir.get();
}

#define REQUIRE_VTK_FILES()             \
    const TempDir* files = vtkFiles();  \
    if (!files) GTEST_SKIP() << "python3-vtk9 not available"

Image render(const RawGrid& grid, const Scene& scene) {
    const TetMesh mesh = buildTetMesh(grid, FieldSelection{scene.field, scene.component});
    const TransferFunction tf(scene.transferFunction);
    const Partition partition = buildPartition(mesh, defaultKdLevels(mesh.tetCount()));
    RenderOptions o;
    o.projectors = 2;
    Renderer renderer(partition, tf, o);
    return renderer.renderFrame(makeView(scene.camera, 160, 120), nullptr);
}

void expectSameImage(const RawGrid& grid, const RawGrid& reference, const Scene& scene) {
    const ImageDifference d = compareImages(render(grid, scene), render(reference, scene), scene.background);
    std::printf("%s: max %.2f/255, RMSE %.4f/255\n", grid.source.c_str(), d.maxAbs, d.rmse);
    EXPECT_LE(d.maxAbs, 2.0) << grid.source;
}

Scene oneraScene() { return loadScene((bundledDataDir() / "onera-small-default.json").string()); }

TEST(ExodusVtk, OneraWrittenByVtkGivesTheGridAndImageOfTheVtu) {
    REQUIRE_VTK_FILES();
    const RawGrid want = readGrid(sourceGrid().string());
    const RawGrid g = readGrid((*files / "onera.exo").string());
    EXPECT_EQ(g.types, want.types);
    EXPECT_EQ(g.connectivity, want.connectivity);
    // VTK's Exodus writer stores float32 coordinates and values (the .vtu's are float64).
    expectValues(g.points, want.points, false, "points");
    const DataArray* cp = array(g.pointData, "Cp");
    const DataArray* u = array(g.pointData, "U");
    ASSERT_TRUE(cp && u);
    EXPECT_EQ(u->components, 3);  // UX, UY, UZ joined
    expectValues(cp->values, array(want.pointData, "Cp")->values, false, "Cp");
    expectValues(u->values, array(want.pointData, "U")->values, false, "U");
    expectSameImage(g, want, oneraScene());
}

TEST(ExodusVtk, EveryStepOfASeriesGivesTheImageOfItsVtu) {
    REQUIRE_VTK_FILES();
    const TimeSeries series = openTimeSeries({(*files / "series.exo").string()});
    ASSERT_EQ(series.steps.size(), 3u);
    const Scene scene = oneraScene();
    for (std::size_t k = 0; k < 3; ++k) {
        SCOPED_TRACE(k);
        EXPECT_DOUBLE_EQ(series.steps[k].time, 0.5 * static_cast<double>(k));
        const RawGrid want = readGrid((*files / ("step_" + std::to_string(k) + ".vtu")).string());
        const RawGrid g = readTimeStep(series, k);
        expectValues(array(g.pointData, "Cp")->values, array(want.pointData, "Cp")->values, false, "Cp");  // float32 in the file
        expectSameImage(g, want, scene);
    }
}

TEST(ExodusVtk, EveryVolumeCellTypeAndBothDataKinds) {
    REQUIRE_VTK_FILES();
    const RawGrid want = readGrid((*files / "mixed.vtu").string());
    const RawGrid g = readGrid((*files / "mixed.exo").string());
    ASSERT_EQ(g.cellCount(), want.cellCount());
    const TetMesh wantMesh = buildTetMesh(want, FieldSelection{"f", -1});
    const TetMesh mesh = buildTetMesh(g, FieldSelection{"f", -1});
    EXPECT_EQ(mesh.tetCount(), wantMesh.tetCount());
    EXPECT_EQ(mesh.report.invertedFixed, wantMesh.report.invertedFixed);
    EXPECT_NEAR(tetVolume(mesh), tetVolume(wantMesh), 1e-9 * tetVolume(wantMesh));
    EXPECT_EQ(buildTetMesh(g, FieldSelection{"c", -1}).association, FieldAssociation::Cell);
    AutoSceneOptions o;
    o.width = 160, o.height = 120;
    Scene scene = autoScene(wantMesh, nullptr, o);
    scene.field = "f";
    expectSameImage(g, want, scene);
}

TEST(ExodusVtk, QuadraticCellsByTheirCornersFillTheirVolume) {
    REQUIRE_VTK_FILES();
    for (const char* name : {"tetra10", "hex20", "wedge15", "pyramid13"}) {
        SCOPED_TRACE(name);
        const RawGrid g = readGrid((*files / ("quadratic-" + std::string(name) + ".exo")).string());
        EXPECT_TRUE(contains(g.warnings, "higher-order element blocks")) << ::testing::PrintToString(g.warnings);
        EXPECT_NEAR(tetVolume(buildTetMesh(g, FieldSelection{"", -1})), 8.0, 1e-9);  // 2 x 2 x 2 unit blocks
    }
}

TEST(ExodusVtk, SurfaceBlocksAreSkippedAndCounted) {
    REQUIRE_VTK_FILES();
    const RawGrid g = readGrid((*files / "surface-and-volume.exo").string());
    EXPECT_EQ(g.cellCount(), 48u);
    EXPECT_TRUE(contains(g.warnings, "skipped 8 elements that are not tetrahedra, hexahedra, wedges or pyramids (TRIANGLE: 8)"))
        << ::testing::PrintToString(g.warnings);
}

} // namespace
} // namespace ugvr::test
