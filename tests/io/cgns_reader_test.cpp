// The CGNS reader on files the CGNS library itself writes at test time (cgns_writer.h, from grids the project
// reads as .vtu): each gives the image, or the tetrahedra and values, of the .vtu; zones, solutions, time steps;
// refusals and hostile files.
#include <gtest/gtest.h>

#include <cgns_io.h>
#include <cgnslib.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "cgns_writer.h"
#include "io/cgns_node_tree.h"
#include "mesh_fixtures.h"
#include "test_support.h"
#include "ugvr/error.h"
#include "ugvr/image.h"
#include "ugvr/mesh_io.h"
#include "ugvr/partition.h"
#include "ugvr/renderer.h"
#include "ugvr/scene.h"
#include "ugvr/view.h"

namespace ugvr::test {
namespace {

std::string oneraVtu() { return (bundledDataDir() / "onera-m6-small.vtu").string(); }
std::string mixedVtu() { return (meshFixturesDir() / "mixed-ascii.vtu").string(); }

const RawGrid& onera() {
    static const RawGrid g = readGrid(oneraVtu());
    return g;
}

Image renderGrid(const RawGrid& grid) {
    const Scene scene = loadScene((bundledDataDir() / "onera-small-default.json").string());
    const TetMesh mesh = buildTetMesh(grid, FieldSelection{scene.field, scene.component});
    const TransferFunction tf(scene.transferFunction);
    const Partition partition = buildPartition(mesh, defaultKdLevels(mesh.tetCount()));
    RenderOptions o;
    o.projectors = 2;
    Renderer renderer(partition, tf, o);
    return renderer.renderFrame(makeView(scene.camera, 160, 120), nullptr);
}

void expectOneraImage(const RawGrid& grid) {
    static const Image reference = renderGrid(onera());
    const Scene scene = loadScene((bundledDataDir() / "onera-small-default.json").string());
    const ImageDifference d = compareImages(renderGrid(grid), reference, scene.background);
    std::printf("%s: max %.2f/255, RMSE %.4f/255\n", grid.source.c_str(), d.maxAbs, d.rmse);
    EXPECT_LE(d.maxAbs, 2.0) << grid.source;
}

bool hasWarning(const RawGrid& g, const std::string& text) {
    return std::any_of(g.warnings.begin(), g.warnings.end(), [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

const DataArray* array(const std::vector<DataArray>& arrays, const std::string& name) {
    for (const auto& a : arrays)
        if (a.name == name) return &a;
    return nullptr;
}

// The arrays the writer writes (1 and 3 components) are read back under their names, 3 components joined.
void expectWrittenArrays(const std::vector<DataArray>& got, const std::vector<DataArray>& want) {
    std::size_t n = 0;
    for (const DataArray& w : want) {
        if (w.components != 1 && w.components != 3) continue;
        ++n;
        const DataArray* a = array(got, w.name);
        ASSERT_NE(a, nullptr) << w.name;
        EXPECT_EQ(a->components, w.components) << w.name;
    }
    EXPECT_EQ(got.size(), n);
}

TEST(Cgns, OneraWrittenByTheCgnsLibraryGivesTheImageOfTheVtu) {
    const TempDir dir;
    for (const bool adf : {false, true}) {
        SCOPED_TRACE(adf ? "ADF" : "HDF5");
        CgnsWriteOptions o;
        o.adf = adf;
        const std::string path = (dir / (adf ? "onera-adf.cgns" : "onera.cgns")).string();
        writeCgns(onera(), path, o);
        const RawGrid g = readGrid(path);
        EXPECT_EQ(g.source, path);
        EXPECT_EQ(g.pointCount(), onera().pointCount());
        EXPECT_EQ(g.cellCount(), onera().cellCount());
        EXPECT_EQ(g.types, onera().types);
        expectWrittenArrays(g.pointData, onera().pointData);
        expectOneraImage(g);
    }
}

// VTK's own CGNS reader (vtkCGNSReader, through python3-vtk9) reads the files the tests write as ugvr does: the
// same points, cells and point arrays (VTK joins VelocityX/Y/Z too), in one zone and in three.
TEST(Cgns, VtkReadsTheTestFilesAsUgvrDoes) {
    if (std::system((std::string(UGVR_PYTHON) + " -c 'import vtk; vtk.vtkCGNSReader' >/dev/null 2>&1").c_str()) != 0) {
        GTEST_SKIP() << "python3-vtk9 with vtkCGNSReader not available";
    }
    const TempDir dir;
    for (const int zones : {1, 3}) {
        SCOPED_TRACE(zones);
        CgnsWriteOptions o;
        o.zones = zones;
        const std::string path = (dir / "onera.cgns").string(), json = (dir / "vtk.json").string();
        writeCgns(onera(), path, o);
        const std::string cmd = std::string(UGVR_PYTHON) + " '" + (testsSourceDir() / "io" / "cgns_vtk_check.py").string() + "' '" + path +
                                "' > '" + json + "' 2>/dev/null";
        ASSERT_EQ(std::system(cmd.c_str()), 0);
        const nlohmann::json vtk = nlohmann::json::parse(readText(json));
        const RawGrid g = readGrid(path);
        EXPECT_EQ(vtk["points"].get<std::size_t>(), g.pointCount());
        EXPECT_EQ(vtk["cells"].get<std::size_t>(), g.cellCount());
        EXPECT_EQ(vtk["types"].dump(), "{\"10\":" + std::to_string(g.cellCount()) + "}");
        ASSERT_EQ(vtk["point_arrays"].size(), g.pointData.size());
        for (const DataArray& a : g.pointData) {
            SCOPED_TRACE(a.name);
            ASSERT_TRUE(vtk["point_arrays"].contains(a.name));
            EXPECT_EQ(vtk["point_arrays"][a.name]["components"].get<int>(), a.components);
            double sum = 0;
            for (std::size_t t = 0; t < a.tuples(); ++t) sum += a.values[t * static_cast<std::size_t>(a.components)];
            EXPECT_NEAR(vtk["point_arrays"][a.name]["sum"].get<double>(), sum, 1e-9 * std::max(1.0, std::abs(sum)));
        }
    }
}

// By content: an HDF5 file that names CGNSLibraryVersion, an ADF file, whatever their names.
TEST(Cgns, FilesAreRecognisedByContent) {
    const TempDir dir;
    for (const bool adf : {false, true}) {
        CgnsWriteOptions o;
        o.adf = adf;
        const std::string path = (dir / (adf ? "grid-adf.data" : "grid-hdf5.data")).string();
        writeCgns(readGrid(mixedVtu()), path, o);
        EXPECT_EQ(readGrid(path).pointCount(), 16u) << path;
    }
}

TEST(Cgns, ZonesAreJoinedWithTheirPointsApart) {
    const TempDir dir;
    CgnsWriteOptions o;
    o.zones = 3;
    const std::string path = (dir / "zones.cgns").string();
    writeCgns(onera(), path, o);
    const RawGrid g = readGrid(path);
    EXPECT_EQ(g.pieces, 3u);
    EXPECT_EQ(g.cellCount(), onera().cellCount());
    EXPECT_GT(g.pointCount(), onera().pointCount());  // the zones' common points, once per zone
    expectWrittenArrays(g.pointData, onera().pointData);
    expectOneraImage(g);
    ReadOptions merge;
    merge.mergePoints = true;
    EXPECT_EQ(readGrid(path, merge).pointCount(), onera().pointCount());
}

TEST(Cgns, HigherOrderTetrahedraAreReadByTheirCorners) {
    const TempDir dir;
    CgnsWriteOptions o;
    o.higherOrder = true;
    const std::string path = (dir / "tetra10.cgns").string();
    writeCgns(onera(), path, o);
    const RawGrid g = readGrid(path);
    EXPECT_EQ(g.cellCount(), onera().cellCount());
    EXPECT_TRUE(hasWarning(g, "higher-order elements by their corner nodes: TETRA_10: ")) << (g.warnings.empty() ? "" : g.warnings.back());
    expectOneraImage(g);
}

// Sorted vertex coordinates of a cell: the same cell whatever the numbering of its points.
std::vector<double> cellKey(const RawGrid& g, std::size_t c) {
    std::vector<double> k;
    for (auto i = g.offsets[c]; i < g.offsets[c + 1]; ++i) {
        const auto p = static_cast<std::size_t>(g.connectivity[static_cast<std::size_t>(i)]);
        k.insert(k.end(), g.points.begin() + 3 * p, g.points.begin() + 3 * p + 3);
    }
    std::sort(k.begin(), k.end());
    return k;
}

// Every linear volume cell (hexahedron, voxel, wedge, pyramid, tetra) with a triangle among them: in a MIXED
// section the tetrahedra and both kinds of values are the .vtu's exactly; with the triangles' section numbered
// first, the cell-centred values still go to their cells.
TEST(Cgns, EveryVolumeCellTypeMixedSectionsAndCellCentredData) {
    const TempDir dir;
    const RawGrid want = readGrid(mixedVtu());
    const std::string path = (dir / "mixed.cgns").string();
    CgnsWriteOptions o;
    o.mixed = true;
    writeCgns(want, path, o);
    const RawGrid g = readGrid(path);
    EXPECT_TRUE(hasWarning(g, "TRI_3: 1")) << (g.warnings.empty() ? "" : g.warnings[0]);
    ASSERT_NE(array(g.cellData, "pressure"), nullptr);
    for (const char* field : {"temperature", "pressure"}) {
        SCOPED_TRACE(field);
        const TetMesh a = buildTetMesh(g, FieldSelection{field, -1}), b = buildTetMesh(want, FieldSelection{field, -1});
        EXPECT_EQ(a.tets, b.tets);
        EXPECT_EQ(a.x, b.x);
        EXPECT_EQ(a.scalars, b.scalars);
        EXPECT_EQ(a.report.invertedFixed, b.report.invertedFixed);
        EXPECT_EQ(a.association, b.association);
    }
    const TetMesh v = buildTetMesh(g, FieldSelection{"velocity", 1}), w = buildTetMesh(want, FieldSelection{"velocity", 1});
    EXPECT_EQ(v.scalars, w.scalars);

    o.mixed = false;  // sections by type: TRI_3 first (elements 1), then the volume types
    writeCgns(want, path, o);
    const RawGrid s = readGrid(path);
    std::map<std::vector<double>, double> pressure;
    for (std::size_t c = 0; c < want.cellCount(); ++c) pressure[cellKey(want, c)] = array(want.cellData, "pressure")->values[c];
    ASSERT_EQ(s.cellCount(), 6u);
    for (std::size_t c = 0; c < s.cellCount(); ++c) EXPECT_EQ(array(s.cellData, "pressure")->values[c], pressure.at(cellKey(s, c))) << c;
}

TEST(Cgns, SolutionsTheFirstByDefaultOrTheOneChosen) {
    const TempDir dir;
    const RawGrid want = readGrid(mixedVtu());
    CgnsWriteOptions o;
    o.secondSolution = true;
    const std::string path = (dir / "two.cgns").string();
    writeCgns(want, path, o);
    const double t0 = array(want.pointData, "temperature")->values[0];
    const RawGrid first = readGrid(path);
    EXPECT_EQ(array(first.pointData, "temperature")->values[0], t0);
    EXPECT_NE(array(first.cellData, "pressure"), nullptr);  // the first CellCenter solution too
    EXPECT_TRUE(hasWarning(first, "'Doubled' (2)")) << (first.warnings.empty() ? "" : first.warnings[0]);
    for (const char* choice : {"Doubled", "2"}) {
        ReadOptions r;
        r.cgnsSolution = choice;
        const RawGrid g = readGrid(path, r);
        EXPECT_EQ(array(g.pointData, "temperature")->values[0], 2 * t0) << choice;
        EXPECT_TRUE(g.cellData.empty());
    }
    ReadOptions r;
    r.cgnsSolution = "Nope";
    const std::string e = inputErrorOf([&] { (void)readGrid(path, r); });
    EXPECT_NE(e.find(path + ": /Base/Zone1: --solution Nope: no such FlowSolution_t; the zone has 'FlowSolution' (0), "
                            "'FlowSolutionCC' (1), 'Doubled' (2)"), std::string::npos) << e;
}

TEST(Cgns, IterativeDataMakeTimeSteps) {
    const TempDir dir;
    const RawGrid want = readGrid(mixedVtu());
    CgnsWriteOptions o;
    o.times = {0.0, 0.5, 2.0};
    o.zones = 2;
    const std::string path = (dir / "steps.cgns").string();
    writeCgns(want, path, o);
    const double t0 = array(want.pointData, "temperature")->values[0];
    auto first = [&](const ReadOptions& r) { return array(readGrid(path, r).pointData, "temperature")->values[0]; };
    ReadOptions r;
    EXPECT_EQ(first(r), t0);
    EXPECT_TRUE(hasWarning(readGrid(path), "3 time steps; read step 0 (time 0)"));
    r.time = 1.9;
    EXPECT_EQ(first(r), t0 + 1.0);
    r.time.reset();
    r.timeIndex = 1;
    EXPECT_EQ(first(r), t0 + 0.5);
    r.timeIndex = 3;
    const std::string e = inputErrorOf([&] { (void)readGrid(path, r); });
    EXPECT_NE(e.find("--time-index 3: the file has 3 time steps (0 to 2)"), std::string::npos) << e;
    r.timeIndex.reset();
    r.cgnsSolution = "FlowSolution3";  // a solution by name, whatever the steps
    EXPECT_EQ(first(r), t0 + 1.0);
}

// Files the library writes that ugvr refuses, each with the node that says why.
TEST(Cgns, RefusedFilesNameTheNode) {
    const TempDir dir;
    const std::string path = (dir / "refused.cgns").string();
    auto expectError = [&](const std::function<void(int fn)>& write, const std::string& expect) {
        int fn = 0;
        ASSERT_EQ(cg_set_file_type(CG_FILE_HDF5), CG_OK);
        ASSERT_EQ(cg_open(path.c_str(), CG_MODE_WRITE, &fn), CG_OK) << cg_get_error();
        write(fn);
        ASSERT_EQ(cg_close(fn), CG_OK);
        const std::string e = inputErrorOf([&] { (void)readGrid(path); });
        EXPECT_NE(e.find(path + ": "), std::string::npos) << e;
        EXPECT_NE(e.find(expect), std::string::npos) << e;
    };
    const double x[5] = {0, 1, 0, 0, 1}, y[5] = {0, 0, 1, 0, 1}, z[5] = {0, 0, 0, 1, 1};
    auto zone = [&](int fn, int B, cgsize_t cells, const char* yName = "CoordinateY") {
        cgsize_t size[3] = {5, cells, 0};
        int Z = 0, C = 0;
        cg_zone_write(fn, B, "Block", size, CGNS_ENUMV(Unstructured), &Z);
        cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), "CoordinateX", x, &C);
        cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), yName, y, &C);
        cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), "CoordinateZ", z, &C);
        return Z;
    };
    expectError([&](int fn) {
        int B = 0, Z = 0;
        cg_base_write(fn, "Base", 3, 3, &B);
        cgsize_t size[9] = {3, 3, 3, 2, 2, 2, 0, 0, 0};
        cg_zone_write(fn, B, "Blk", size, CGNS_ENUMV(Structured), &Z);
    }, "/Base/Blk: a structured zone: ugvr reads unstructured zones only");
    expectError([&](int fn) {
        int B = 0;
        cg_base_write(fn, "Flat", 2, 2, &B);
    }, "/Flat: cell dimension 2, physical dimension 2: ugvr reads 3-D volume grids");
    expectError([&](int fn) {
        int B = 0;
        cg_base_write(fn, "Base", 3, 3, &B);
        zone(fn, B, 1, "CoordinateTheta");
    }, "/Base/Block/GridCoordinates: no CoordinateY");
    expectError([&](int fn) {
        int B = 0, S = 0;
        cg_base_write(fn, "Base", 3, 3, &B);
        const int Z = zone(fn, B, 2);
        const cgsize_t tets[8] = {1, 2, 3, 4, 2, 3, 4, 9};
        cg_section_write(fn, B, Z, "Tets", CGNS_ENUMV(TETRA_4), 1, 2, 0, tets, &S);
    }, "/Base/Block/Tets: element 2 (TETRA_4) uses node 9, but the zone has 5 nodes (numbered from 1)");
    expectError([&](int fn) {
        int B = 0, S = 0;
        cg_base_write(fn, "Base", 3, 3, &B);
        const int Z = zone(fn, B, 2);
        const cgsize_t tets[8] = {1, 2, 3, 4, 2, 3, 4, 5};
        cg_section_write(fn, B, Z, "A", CGNS_ENUMV(TETRA_4), 1, 2, 0, tets, &S);
        cg_section_write(fn, B, Z, "B", CGNS_ENUMV(TETRA_4), 2, 3, 0, tets, &S);
    }, "/Base/Block: the ElementRanges of 'A' and 'B' overlap");
    expectError([&](int fn) {
        int B = 0, S = 0, F = 0;
        cg_base_write(fn, "Base", 3, 3, &B);
        const int Z = zone(fn, B, 3);  // the zone says 3 cells, its section holds 2
        const cgsize_t tets[8] = {1, 2, 3, 4, 2, 3, 4, 5};
        cg_section_write(fn, B, Z, "Tets", CGNS_ENUMV(TETRA_4), 1, 2, 0, tets, &S);
        cg_sol_write(fn, B, Z, "CC", CGNS_ENUMV(CellCenter), &S);
        const double v[3] = {1, 2, 3};
        cg_field_write(fn, B, Z, S, CGNS_ENUMV(RealDouble), "rho", v, &F);
    }, "/Base/Block/CC: 3 values (rind 0, 0); the zone has 2 volume elements");
    expectError([&](int fn) {
        int B = 0, S = 0;
        cg_base_write(fn, "Base", 3, 3, &B);
        const int Z = zone(fn, B, 2);
        const cgsize_t mixed[10] = {CGNS_ENUMV(TETRA_4), 1, 2, 3, 4, CGNS_ENUMV(TRI_3), 2, 3, 4, 5};
        const cgsize_t offsets[3] = {0, 5, 10};  // the triangle's entries claim 5 values, it has 4
        cg_poly_section_write(fn, B, Z, "Mix", CGNS_ENUMV(MIXED), 1, 2, 0, mixed, offsets, &S);
    }, "/Base/Block/Mix: ElementStartOffset runs from 0 to 10, expected 0 to 9");  // the library stored 9 entries
}

// Zones are joined with the arrays they all have; Y and Z before X still make a vector.
TEST(Cgns, ZonesKeepTheArraysTheyShare) {
    const TempDir dir;
    const std::string path = (dir / "two-zones.cgns").string();
    int fn = 0, B = 0;
    ASSERT_EQ(cg_set_file_type(CG_FILE_HDF5), CG_OK);
    ASSERT_EQ(cg_open(path.c_str(), CG_MODE_WRITE, &fn), CG_OK);
    cg_base_write(fn, "Base", 3, 3, &B);
    const double x[4] = {0, 1, 0, 0}, y[4] = {0, 0, 1, 0}, z[4] = {0, 0, 0, 1}, v[4] = {1, 2, 3, 4};
    for (int zone = 0; zone < 2; ++zone) {
        cgsize_t size[3] = {4, 1, 0};
        int Z = 0, C = 0, S = 0, F = 0;
        cg_zone_write(fn, B, zone ? "B" : "A", size, CGNS_ENUMV(Unstructured), &Z);
        cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), "CoordinateX", x, &C);
        cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), "CoordinateY", y, &C);
        cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), "CoordinateZ", z, &C);
        const cgsize_t tet[4] = {1, 2, 3, 4};
        cg_section_write(fn, B, Z, "Tet", CGNS_ENUMV(TETRA_4), 1, 1, 0, tet, &S);
        cg_sol_write(fn, B, Z, "FS", CGNS_ENUMV(Vertex), &S);
        for (const char* name : {"MomentumZ", "MomentumY", "MomentumX", "Density"}) {
            cg_field_write(fn, B, Z, S, CGNS_ENUMV(RealDouble), name, v, &F);
        }
        if (zone == 0) cg_field_write(fn, B, Z, S, CGNS_ENUMV(RealDouble), "OnlyHere", v, &F);
    }
    ASSERT_EQ(cg_close(fn), CG_OK);
    const RawGrid g = readGrid(path);
    EXPECT_EQ(g.pointCount(), 8u);
    EXPECT_EQ(g.connectivity, (std::vector<VertexIndex>{0, 1, 2, 3, 4, 5, 6, 7}));
    ASSERT_EQ(g.pointData.size(), 2u);
    EXPECT_EQ(g.pointData[0].name, "Momentum");
    EXPECT_EQ(g.pointData[0].components, 3);
    EXPECT_EQ(g.pointData[0].values[3], 2.0);
    EXPECT_EQ(g.pointData[1].name, "Density");
    EXPECT_TRUE(hasWarning(g, "point data not in every zone, not read: 'OnlyHere'"));
}

// Under a sanitizer the address space holds the shadow memory: the cap below cannot be set there.
constexpr bool kAddressSpaceCanBeCapped = !kBuiltWithSanitizer;

// The InputError of reading `path` in a child process whose address space may grow by 512 MiB at most, or
// what went wrong instead ("exited with 1, no message": the CGNS library exits when an allocation fails).
std::string inputErrorWithCappedMemory(const std::string& path) {
    int pipeFds[2] = {};
    if (::pipe(pipeFds) != 0) return "(no pipe)";
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::close(pipeFds[0]);
        const long pages = [] {
            long size = 0;
            std::ifstream("/proc/self/statm") >> size;
            return size;
        }();
        const rlim_t cap = static_cast<rlim_t>(pages) * static_cast<rlim_t>(::sysconf(_SC_PAGESIZE)) + (rlim_t{512} << 20);
        const rlimit limit{cap, cap};
        if (kAddressSpaceCanBeCapped && ::setrlimit(RLIMIT_AS, &limit) != 0) ::_exit(3);
        const std::string e = inputErrorOf([&] { (void)readGrid(path); });
        const bool written = ::write(pipeFds[1], e.data(), e.size()) == static_cast<ssize_t>(e.size());
        ::_exit(written ? 0 : 4);
    }
    ::close(pipeFds[1]);
    std::string message;
    char buffer[4096];
    for (ssize_t n = 0; (n = ::read(pipeFds[0], buffer, sizeof buffer)) > 0;) message.append(buffer, static_cast<std::size_t>(n));
    ::close(pipeFds[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        return "exited with " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ", message '" + message + "'";
    }
    return message;
}

// An ADF file whose zone declares 2^29 children (its header's "00000005" made "20000000", as fuzz_cgns found):
// the CGNS library would allocate 4 GiB for their ids inside cg_open (and exit the process when that fails).
// It is refused, naming the node, before the library opens it: quickly, within a capped address space.
TEST(Cgns, ImpossibleChildCountIsRefusedBeforeTheLibraryAllocatesForIt) {
    const std::string path = (testsSourceDir().parent_path() / "fuzz" / "corpus" / "cgns" / "oom-zone-children-2pow29.cgns").string();
    const auto start = std::chrono::steady_clock::now();
    const std::string e = inputErrorWithCappedMemory(path);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_NE(e.find(path + ": node /Base/Zone1: 536,870,912 children declared, more than a file of 16,384 bytes holds"),
              std::string::npos) << e;
    EXPECT_LT(seconds, 5.0);
}

// The same for a node's data: the library reads ZoneType whole when it opens the file, allocating first for
// its declared size (here 2^31 - 1 characters; it exits the process when that fails). In ADF a damaged header
// (fuzz/corpus/cgns/oom-zonetype-dimension-2pow31.cgns); in HDF5 a valid file whose dataset was given those
// dimensions and never written (HDF5 allocates its storage when it is written).
TEST(Cgns, ImpossibleDataSizeIsRefusedBeforeTheLibraryAllocatesForIt) {
    const std::string adf = (testsSourceDir().parent_path() / "fuzz" / "corpus" / "cgns" / "oom-zonetype-dimension-2pow31.cgns").string();
    std::string e = inputErrorWithCappedMemory(adf);
    EXPECT_NE(e.find(adf + ": node /Base/Zone1/ZoneType: data of 2147483647 values of type C1 declared, more than a file of 16,384 bytes holds"),
              std::string::npos) << e;

    const TempDir dir;
    const std::string hdf5 = (dir / "zonetype.cgns").string();
    CgnsWriteOptions o;
    o.mixed = true;
    writeCgns(readGrid(mixedVtu()), hdf5, o);
    int fn = 0, cgio = 0;
    double root = 0, id = 0;
    ASSERT_EQ(cg_open(hdf5.c_str(), CG_MODE_MODIFY, &fn), CG_OK) << cg_get_error();
    ASSERT_EQ(cg_get_cgio(fn, &cgio), CG_OK);
    ASSERT_EQ(cg_root_id(fn, &root), CG_OK);
    ASSERT_EQ(cgio_get_node_id(cgio, root, "/Base/Zone1/ZoneType", &id), CGIO_ERR_NONE);
    const cgsize_t characters = 2147483647;
    ASSERT_EQ(cgio_set_dimensions(cgio, id, "C1", 1, &characters), CGIO_ERR_NONE);
    ASSERT_EQ(cg_close(fn), CG_OK);
    e = inputErrorWithCappedMemory(hdf5);
    EXPECT_NE(e.find(hdf5 + ": node /Base/Zone1/ZoneType: data of 2147483647 values of type C1 declared, more than a file of "),
              std::string::npos) << e;
    EXPECT_NE(e.find(" bytes holds even compressed (1032:1)"), std::string::npos) << e;
}

// A node whose data type field holds more than its 2 characters (the libraries copy the whole 32-character
// field; found by fuzz_cgns in the walk's first version, which gave it 3 bytes): an error, not an overrun.
TEST(Cgns, LongDataTypeFieldIsRead) {
    const std::string path = (testsSourceDir().parent_path() / "fuzz" / "corpus" / "cgns" / "crash-data-type-longer-than-2.cgns").string();
    EXPECT_NE(inputErrorOf([&] { (void)readGrid(path); }).find(path + ": "), std::string::npos);
}

// A node tree deeper than any the library addresses is refused by its depth (as a cycle would be); the
// budget of nodes is the file's size over 64 bytes, at least 65,536.
TEST(Cgns, NodeTreeDepthAndBudget) {
    const TempDir dir;
    const std::string path = (dir / "deep.cgns").string();
    for (const int type : {CG_FILE_HDF5, CG_FILE_ADF}) {
        SCOPED_TRACE(type);
        int fn = 0, B = 0;
        ASSERT_EQ(cg_set_file_type(type), CG_OK);
        ASSERT_EQ(cg_open(path.c_str(), CG_MODE_WRITE, &fn), CG_OK) << cg_get_error();
        ASSERT_EQ(cg_base_write(fn, "Base", 3, 3, &B), CG_OK);
        int cgio = 0;
        double parent = 0;
        ASSERT_EQ(cg_get_cgio(fn, &cgio), CG_OK);
        ASSERT_EQ(cg_root_id(fn, &parent), CG_OK);
        for (int level = 0; level < 70; ++level) {
            double child = 0;
            char name[16];
            std::snprintf(name, sizeof name, "L%d", level);
            ASSERT_EQ(cgio_create_node(cgio, parent, name, &child), CGIO_ERR_NONE);
            parent = child;
        }
        ASSERT_EQ(cg_close(fn), CG_OK);
        const std::string e = inputErrorOf([&] { (void)readGrid(path); });
        EXPECT_NE(e.find(path + ": node /L0/L1/"), std::string::npos) << e;
        EXPECT_NE(e.find("/L63: the node tree is deeper than 64 levels"), std::string::npos) << e;
    }
    EXPECT_EQ(io::cgnsNodeBudget(1000), 65536u);
    EXPECT_EQ(io::cgnsNodeBudget(std::uint64_t{64} << 20), 1u << 20);
}

// A small file of each kind, cut at every length and with bytes flipped: an InputError or a consistent grid,
// never a crash (the fuzz target fuzz_cgns does the same at random).
TEST(Cgns, TruncatedAndFlippedFilesGiveInputErrors) {
    const TempDir dir;
    RawGrid small = readGrid(mixedVtu());
    for (const bool adf : {false, true}) {
        CgnsWriteOptions o;
        o.adf = adf;
        o.mixed = true;
        const std::string good = (dir / "good.cgns").string(), bad = (dir / "bad.cgns").string();
        writeCgns(small, good, o);
        const std::vector<std::uint8_t> bytes = readBytes(good);
        std::size_t errors = 0, grids = 0;
        auto attempt = [&](const std::vector<std::uint8_t>& b) {
            {
                std::ofstream f(bad, std::ios::binary | std::ios::trunc);
                f.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
            }
            try {
                const RawGrid g = readGrid(bad);
                ++grids;
                for (const std::int64_t i : g.connectivity) ASSERT_LT(static_cast<std::size_t>(i), g.pointCount());
                for (const DataArray& a : g.pointData) ASSERT_EQ(a.values.size(), g.pointCount() * a.components);
                for (const DataArray& a : g.cellData) ASSERT_EQ(a.values.size(), g.cellCount() * a.components);
            } catch (const InputError& e) {
                ++errors;
                ASSERT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
            }
        };
        for (std::size_t n = 0; n < bytes.size(); n += std::max<std::size_t>(1, bytes.size() / 97)) {
            attempt(std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n)));
        }
        for (std::size_t p = 0; p < bytes.size(); p += std::max<std::size_t>(1, bytes.size() / 400)) {
            std::vector<std::uint8_t> b = bytes;
            b[p] ^= 0x5A;
            attempt(b);
        }
        EXPECT_GT(errors, 90u) << (adf ? "ADF" : "HDF5");
        std::printf("%s: %zu errors, %zu grids\n", adf ? "ADF" : "HDF5", errors, grids);
    }
}

} // namespace
} // namespace ugvr::test
