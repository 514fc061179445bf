// The formats beside .vtu, written by third-party writers at test time (make_format_files.py): each must give
// the grid, and the image, of the same grid read from its .vtu.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <stdexcept>
#include <vector>
#include <functional>

#include "io/grid_join.h"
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

std::filesystem::path sourceGrid() { return bundledDataDir() / "onera-m6-small.vtu"; }

// The files, written once for all tests of this executable; nullptr without python3-vtk9.
const TempDir* formatFiles() {
    static std::unique_ptr<TempDir> dir = [] {
        if (std::system((std::string(UGVR_PYTHON) + " -c 'import vtk' >/dev/null 2>&1").c_str()) != 0) {
            return std::unique_ptr<TempDir>();
        }
        auto d = std::make_unique<TempDir>();
        const std::string cmd = std::string(UGVR_PYTHON) + " '" + (testsSourceDir() / "io" / "make_format_files.py").string() +
                                "' '" + sourceGrid().string() + "' '" + d->path().string() + "'";
        if (std::system(cmd.c_str()) != 0) throw std::runtime_error("make_format_files.py failed");
        return d;
    }();
    return dir.get();
}

#define REQUIRE_FORMAT_FILES()                                                      \
    const TempDir* files = formatFiles();                                           \
    if (!files) GTEST_SKIP() << "python3-vtk9 not available"

// The default scene's image of a grid.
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

const Image& referenceImage() {
    static const Image image = renderGrid(readGrid(sourceGrid().string()));
    return image;
}

void expectSameImage(const RawGrid& grid) {
    const Scene scene = loadScene((bundledDataDir() / "onera-small-default.json").string());
    const ImageDifference d = compareImages(renderGrid(grid), referenceImage(), scene.background);
    std::printf("%s: max %.2f/255, RMSE %.4f/255\n", grid.source.c_str(), d.maxAbs, d.rmse);
    EXPECT_LE(d.maxAbs, 2.0) << grid.source;
}

std::size_t cellsOfType(const RawGrid& g, std::uint8_t type) {
    std::size_t n = 0;
    for (const auto t : g.types) n += t == type;
    return n;
}

TEST(ParallelVtu, PiecesWrittenByVtkGiveTheGridAndImageOfTheVtu) {
    REQUIRE_FORMAT_FILES();
    const RawGrid whole = readGrid(sourceGrid().string());
    for (int n : {1, 3, 7}) {
        SCOPED_TRACE(n);
        const std::string path = (*files / ("pieces" + std::to_string(n) + ".pvtu")).string();
        const RawGrid g = readGrid(path);
        EXPECT_EQ(g.source, path);
        EXPECT_EQ(g.pieces, static_cast<std::size_t>(n));
        EXPECT_EQ(g.cellCount(), whole.cellCount());
        EXPECT_EQ(cellsOfType(g, kVtkTetra), cellsOfType(whole, kVtkTetra));
        EXPECT_EQ(g.activePointScalars, "p");
        ASSERT_EQ(g.pointData.size(), whole.pointData.size());
        if (n == 1) {
            EXPECT_EQ(g.pointCount(), whole.pointCount());
        } else {
            EXPECT_GT(g.pointCount(), whole.pointCount());  // the pieces' common points, once per piece
        }
        // Merged, the points are the grid's own (VTK keeps them in order of first use, so compare as sets).
        ReadOptions merge;
        merge.mergePoints = true;
        const RawGrid merged = readGrid(path, merge);
        EXPECT_EQ(merged.pointCount(), whole.pointCount());
        expectSameImage(g);
        expectSameImage(merged);
    }
}

TEST(CompressedVtu, Lz4AndLzmaWrittenByVtkGiveTheGridOfTheVtu) {
    REQUIRE_FORMAT_FILES();
    const RawGrid whole = readGrid(sourceGrid().string());
    for (const char* name : {"lz4-appended.vtu", "lz4-binary.vtu", "lzma-appended.vtu", "lzma-binary.vtu"}) {
        SCOPED_TRACE(name);
        const RawGrid g = readGrid((*files / name).string());
        expectGridEquals(g, whole, true);
        if (std::string(name).find("appended") != std::string::npos) expectSameImage(g);  // one per compressor
    }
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

const char* const kMshVariants[] = {"22-ascii", "22-binary", "41-ascii", "41-binary"};

#define REQUIRE_MSH_FILES()                                                                      \
    REQUIRE_FORMAT_FILES();                                                                      \
    if (!std::filesystem::exists(*files / "onera-41-binary.msh")) GTEST_SKIP() << "python3-meshio not available"

TEST(GmshMsh, OneraWrittenByMeshioGivesTheImageOfTheVtu) {
    REQUIRE_MSH_FILES();
    const RawGrid whole = readGrid(sourceGrid().string());
    for (const char* v : kMshVariants) {
        SCOPED_TRACE(v);
        const RawGrid g = readGrid((*files / ("onera-" + std::string(v) + ".msh")).string());
        EXPECT_EQ(g.pointCount(), whole.pointCount());
        EXPECT_EQ(g.types, whole.types);
        EXPECT_EQ(g.connectivity, whole.connectivity);
        expectValues(g.points, whole.points, true, "points");  // float32 coordinates, written as doubles
        expectArrays(g.pointData, whole.pointData, false, "point data");  // float32 values in shortest text
        expectSameImage(g);
    }
}

// Every volume cell type, a point and a cell field. meshio turns VTK's wedges into Gmsh's prisms (whose first
// triangle turns the other way); the reader turns them back: the connectivity is the .vtu's.
TEST(GmshMsh, EveryVolumeCellTypeAndBothDataKinds) {
    REQUIRE_MSH_FILES();
    const RawGrid want = readGrid((*files / "mixed.vtu").string());
    const TetMesh wantMesh = buildTetMesh(want, FieldSelection{"f", -1});
    for (const char* v : kMshVariants) {
        SCOPED_TRACE(v);
        const RawGrid g = readGrid((*files / ("mixed-" + std::string(v) + ".msh")).string());
        ASSERT_EQ(g.types, want.types);
        EXPECT_EQ(g.offsets, want.offsets);
        EXPECT_EQ(g.connectivity, want.connectivity);
        expectValues(g.points, want.points, true, "points");
        expectArrays(g.pointData, want.pointData, false, "point data");
        expectArrays(g.cellData, want.cellData, false, "cell data");
        const TetMesh mesh = buildTetMesh(g, FieldSelection{"f", -1});
        EXPECT_EQ(mesh.tetCount(), wantMesh.tetCount());
        EXPECT_EQ(mesh.report.invertedFixed, wantMesh.report.invertedFixed);
        EXPECT_NEAR(tetVolume(mesh), tetVolume(wantMesh), 1e-9 * tetVolume(wantMesh));
        const TetMesh byCell = buildTetMesh(g, FieldSelection{"c", -1});
        EXPECT_EQ(byCell.association, FieldAssociation::Cell);
    }
}

// Copies the three-piece files into a folder of their own, for edits.
std::filesystem::path copyPieces(const TempDir& files, const TempDir& into) {
    for (const auto& e : std::filesystem::directory_iterator(files.path())) {
        const std::string name = e.path().filename().string();
        if (name.rfind("pieces3", 0) == 0) std::filesystem::copy_file(e.path(), into / name);
    }
    return into / "pieces3.pvtu";
}

void writeText(const std::filesystem::path& p, const std::string& text) {
    std::ofstream f(p, std::ios::binary);
    f << text;
}

TEST(ParallelVtu, AMissingOrBrokenPieceIsAnErrorNamingItAndTheIndex) {
    REQUIRE_FORMAT_FILES();
    {
        const TempDir dir;
        const auto index = copyPieces(*files, dir);
        std::filesystem::remove(dir / "pieces3_1.vtu");
        const std::string e = inputErrorOf([&] { (void)readGrid(index.string()); });
        EXPECT_NE(e.find(index.string()), std::string::npos) << e;
        EXPECT_NE(e.find("piece 1"), std::string::npos) << e;
        EXPECT_NE(e.find("pieces3_1.vtu"), std::string::npos) << e;
        EXPECT_NE(e.find("cannot open"), std::string::npos) << e;
    }
    {
        const TempDir dir;
        const auto index = copyPieces(*files, dir);
        std::string piece = readText(dir / "pieces3_2.vtu");
        piece.resize(piece.size() / 2);
        writeText(dir / "pieces3_2.vtu", piece);
        const std::string e = inputErrorOf([&] { (void)readGrid(index.string()); });
        EXPECT_NE(e.find("piece 2"), std::string::npos) << e;
        EXPECT_NE(e.find("truncated"), std::string::npos) << e;
    }
}

// A .pvd step of several parts is joined as a .pvtu's pieces are: the three pieces as parts of one step.
TEST(ParallelVtu, PvdPartsGiveTheImageOfTheVtu) {
    REQUIRE_FORMAT_FILES();
    writeText(*files / "parts.pvd",
              "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n"
              "<DataSet timestep=\"1\" part=\"0\" file=\"pieces3_0.vtu\"/>\n"
              "<DataSet timestep=\"1\" part=\"1\" file=\"pieces3_1.vtu\"/>\n"
              "<DataSet timestep=\"1\" part=\"2\" file=\"pieces3_2.vtu\"/>\n"
              "</Collection>\n</VTKFile>\n");
    const RawGrid g = readGrid((*files / "parts.pvd").string());
    EXPECT_EQ(g.pieces, 3u);
    EXPECT_EQ(g.cellCount(), readGrid(sourceGrid().string()).cellCount());
    expectSameImage(g);
}

std::string replacedOnce(std::string s, const std::string& from, const std::string& to) {
    const auto p = s.find(from);
    if (p == std::string::npos) throw std::runtime_error("text not found: " + from);
    return s.replace(p, from.size(), to);
}

TEST(ParallelVtu, PiecesMustHoldTheIndexArrays) {
    REQUIRE_FORMAT_FILES();
    const TempDir dir;
    const auto index = copyPieces(*files, dir);
    const std::string text = readText(index);
    writeText(index, replacedOnce(text, "type=\"Float32\" Name=\"Umag\"", "type=\"Float64\" Name=\"Umag\""));
    const std::string e = inputErrorOf([&] { (void)readGrid(index.string()); });
    EXPECT_NE(e.find(index.string()), std::string::npos) << e;
    EXPECT_NE(e.find("piece 0 (\"pieces3_0.vtu\")"), std::string::npos) << e;
    EXPECT_NE(e.find("'Umag' (1 x Float64)"), std::string::npos) << e;
}

// Sources resolve from the index's folder, wherever the program runs; absolute ones are taken as they are.
TEST(ParallelVtu, SourcesAreRelativeToTheIndexOrAbsolute) {
    REQUIRE_FORMAT_FILES();
    const TempDir dir;
    std::filesystem::create_directory(dir / "sub");
    const auto index = copyPieces(*files, dir);
    std::string text = readText(index);
    text = replacedOnce(text, "Source=\"pieces3_0.vtu\"", "Source=\"../pieces3_0.vtu\"");
    text = replacedOnce(text, "Source=\"pieces3_1.vtu\"", "Source=\"" + (dir / "pieces3_1.vtu").string() + "\"");
    text = replacedOnce(text, "Source=\"pieces3_2.vtu\"", "Source=\"../pieces3_2.vtu\"");
    writeText(dir / "sub" / "moved.pvtu", text);
    const RawGrid g = readGrid((dir / "sub" / "moved.pvtu").string());
    EXPECT_EQ(g.cellCount(), readGrid(index.string()).cellCount());
}

// Two <Piece>s of one .vtu, a tetrahedron each, sharing a face: --merge-points leaves 5 points, the shared
// face's ids the same in both cells, and the point data of the first piece.
TEST(ParallelVtu, MergePointsJoinsTheSharedPointsOfVtuPieces) {
    auto piece = [](const char* points, const char* s) {
        return std::string("<Piece NumberOfPoints=\"4\" NumberOfCells=\"1\"><PointData><DataArray type=\"Float64\" Name=\"s\" "
                           "format=\"ascii\">") + s + "</DataArray></PointData><Points><DataArray type=\"Float64\" "
                           "NumberOfComponents=\"3\" format=\"ascii\">" + points + "</DataArray></Points><Cells>"
                           "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2 3</DataArray>"
                           "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">4</DataArray>"
                           "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">10</DataArray></Cells></Piece>";
    };
    const TempDir dir;
    writeText(dir / "two.vtu", "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\"><UnstructuredGrid>" +
                                   piece("0 0 0 1 0 0 0 1 0 0 0 1", "1 2 3 4") + piece("0 0 -1 0 1 -0 1 0 0 0 0 0", "9 8 7 6") +
                                   "</UnstructuredGrid></VTKFile>");
    EXPECT_EQ(readGrid((dir / "two.vtu").string()).pointCount(), 8u);
    ReadOptions merge;
    merge.mergePoints = true;
    const RawGrid g = readGrid((dir / "two.vtu").string(), merge);
    ASSERT_EQ(g.pointCount(), 5u);
    EXPECT_EQ(g.connectivity, (std::vector<VertexIndex>{0, 1, 2, 3, 4, 2, 1, 0}));
    EXPECT_EQ(g.pointData.at(0).values, (std::vector<double>{1, 2, 3, 4, 9}));
}

// Each piece decoded straight into its slice of the grid gives what reading the pieces one by one and joining
// them gives, to the bit.
TEST(ParallelVtu, PiecesReadIntoTheGridEqualThePiecesReadAloneAndJoined) {
    REQUIRE_FORMAT_FILES();
    // large3: big enough for the joined arrays to be populated on every thread.
    for (auto [stem, n] : {std::pair{std::string("pieces3"), 3}, std::pair{std::string("pieces7"), 7}, std::pair{std::string("large3"), 3}}) {
        SCOPED_TRACE(stem);
        std::vector<RawGrid> parts;
        for (int k = 0; k < n; ++k) parts.push_back(readGrid((*files / (stem + "_" + std::to_string(k) + ".vtu")).string()));
        const RawGrid joined = io::joinGrids(std::move(parts));
        const RawGrid g = readGrid((*files / (stem + ".pvtu")).string());
        if (stem == "large3") {
            EXPECT_GT(g.connectivity.size() * sizeof(std::int64_t), std::size_t{16} << 20);
        }
        EXPECT_EQ(g.points, joined.points);
        EXPECT_EQ(g.connectivity, joined.connectivity);
        EXPECT_EQ(g.offsets, joined.offsets);
        EXPECT_EQ(g.types, joined.types);
        EXPECT_EQ(g.pieces, joined.pieces);
        EXPECT_EQ(g.warnings, joined.warnings);
        for (auto [got, want] : {std::pair{&g.pointData, &joined.pointData}, std::pair{&g.cellData, &joined.cellData}}) {
            ASSERT_EQ(got->size(), want->size());
            for (std::size_t i = 0; i < got->size(); ++i) {
                EXPECT_EQ((*got)[i].name, (*want)[i].name);
                EXPECT_EQ((*got)[i].components, (*want)[i].components);
                EXPECT_EQ((*got)[i].values, (*want)[i].values) << (*got)[i].name;
            }
        }
    }
}

// `attribute="N"` of the first <Piece> with N + 1.
std::string countPlusOne(const std::string& text, const std::string& attribute) {
    const std::string key = attribute + "=\"";
    const auto p = text.find(key);
    if (p == std::string::npos) throw std::runtime_error("no " + attribute);
    const auto q = text.find('"', p + key.size());
    const long long n = std::stoll(text.substr(p + key.size(), q - p - key.size()));
    return text.substr(0, p + key.size()) + std::to_string(n + 1) + text.substr(q);
}

// A piece whose own counts or arrays disagree (with its data, or with the other pieces and the index): an error
// naming the index, the piece and its file, whichever thread decoded it.
TEST(ParallelVtu, HostilePiecesAreErrorsNamingThePiece) {
    REQUIRE_FORMAT_FILES();
    struct Case {
        int piece;
        std::function<std::string(const std::string&)> edit;
        std::string expect;
    };
    const Case cases[] = {
        {1, [](const std::string& t) { return countPlusOne(t, "NumberOfPoints"); }, "the points array"},
        {2, [](const std::string& t) { return countPlusOne(t, "NumberOfCells"); }, "the cell types array"},
        {2, [](const std::string& t) { return replacedOnce(t, "Name=\"Umag\"", "Name=\"Umog\""); }, "has the point data arrays"},
        {1, [](const std::string& t) { return replacedOnce(t, "type=\"Float32\" Name=\"Umag\"", "type=\"Float64\" Name=\"Umag\""); },
         "'Umag' (1 x Float64)"},
        {0, [](const std::string& t) { return replacedOnce(t, "Name=\"connectivity\"", "Name=\"connectivities\""); },
         "needs the DataArrays connectivity"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.expect);
        const TempDir dir;
        const auto index = copyPieces(*files, dir);
        const std::string name = "pieces3_" + std::to_string(c.piece) + ".vtu";
        writeText(dir / name, c.edit(readText(dir / name)));
        const std::string e = inputErrorOf([&] { (void)readGrid(index.string()); });
        EXPECT_NE(e.find(index.string()), std::string::npos) << e;
        EXPECT_NE(e.find("piece " + std::to_string(c.piece) + " (\"" + name + "\")"), std::string::npos) << e;
        EXPECT_NE(e.find(c.expect), std::string::npos) << e;
    }
}

TEST(ParallelVtu, HostileIndexes) {
    const TempDir dir;
    const std::string head = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\" version=\"0.1\">\n";
    struct Case {
        std::string text, expect;
    };
    const Case cases[] = {
        {head + "<PUnstructuredGrid></PUnstructuredGrid></VTKFile>", "names no <Piece"},
        {head + "<PUnstructuredGrid><Piece/></PUnstructuredGrid></VTKFile>", "needs a Source attribute"},
        {head + "<PUnstructuredGrid><Piece Source=\"nowhere.vtu\"/></PUnstructuredGrid></VTKFile>", "nowhere.vtu: cannot open"},
        {head + "<PUnstructuredGrid><Piece Source=\".\"/></PUnstructuredGrid></VTKFile>", "is a directory"},
        {head + "<PUnstructuredGrid><Piece Source=\"bad.pvtu\"/></PUnstructuredGrid></VTKFile>", "not an UnstructuredGrid"},
        {head + "<PUnstructuredGrid><Piece Source=\"a.vtu\"", "malformed XML"},
        {head + "<PUnstructuredGrid>", "malformed XML"},
    };
    for (const Case& c : cases) {
        writeText(dir / "bad.pvtu", c.text);
        const std::string e = inputErrorOf([&] { (void)readGrid((dir / "bad.pvtu").string()); });
        EXPECT_NE(e.find("bad.pvtu"), std::string::npos) << e;
        EXPECT_NE(e.find(c.expect), std::string::npos) << c.text << "\n" << e;
    }
}

} // namespace
} // namespace ugvr::test
