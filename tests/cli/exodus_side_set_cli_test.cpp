// Exodus II side sets as surfaces through the built binary, on a cube written at test time through the Exodus
// library (tests/io/exodus_cube.h): `ugvr info` lists the side sets; `--surfaces sideset:NAME` gives the PNG of
// `--surfaces FILE.obj` holding the mesh's boundary faces on those faces (on the mesh's own points, in its order),
// and `--reference` agrees; a missing side set, or one asked of a .vtu, ends with status 1 and no output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "exodus_cube.h"
#include "test_support.h"
#include "ugvr/image.h"
#include "ugvr/mesh_io.h"
#include "ugvr/surface.h"

namespace fs = std::filesystem;

namespace {

using Ran = ugvr::test::ProgramRun;

Ran ugvr(const std::vector<std::string>& args, const ugvr::test::TempDir& dir) {
    return ugvr::test::runProgram(UGVR_BINARY, args, dir.path());
}

std::vector<std::string> render(const std::string& in, const std::string& out, std::vector<std::string> more) {
    std::vector<std::string> a{"render", in, "-o", out, "--width", "96", "--height", "80", "--threads", "2", "--quiet", "--field", "T",
                               "--view", "-z", "--azimuth", "25", "--elevation", "20"};
    a.insert(a.end(), more.begin(), more.end());
    return a;
}

using ugvr::test::maxDifference;

// The cube of hexahedra with side set "top" (id 7) on z = 2.
std::string writeCube(const ugvr::test::TempDir& dir) {
    ugvr::test::ExoModel m = ugvr::test::exoCube(false);
    m.sideSets.push_back(ugvr::test::sidesWhere(m, 7, "top", [](double, double, double z) { return z == 2; }));
    const std::string path = (dir / "cube.exo").string();
    ugvr::test::writeExoModel(path, m);
    return path;
}

// The mesh's boundary faces on z = 2 as an .obj on all the mesh's points, in the mesh's order (so the tie rule
// sees the same ascending ids); the coordinates are small integers, exact in text.
void writeTopFaces(const std::string& exo, const std::string& obj) {
    const ugvr::TetMesh mesh = ugvr::buildTetMesh(ugvr::readGrid(exo), ugvr::FieldSelection{"T", -1});
    const ugvr::SurfaceMesh b = ugvr::extractBoundary(mesh, ugvr::BoundaryFaces::All);
    std::ofstream f(obj);
    for (std::size_t i = 0; i < b.pointCount(); ++i) f << "v " << b.x[i] << " " << b.y[i] << " " << b.z[i] << "\n";
    for (const auto& t : b.triangles)
        if (b.z[t[0]] == 2 && b.z[t[1]] == 2 && b.z[t[2]] == 2) f << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

TEST(ExodusSideSetCli, InfoListsTheSideSets) {
    const ugvr::test::TempDir dir;
    const Ran r = ugvr({"info", writeCube(dir)}, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("side sets"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("4 faces  'top' (id 7)"), std::string::npos) << r.out;
}

TEST(ExodusSideSetCli, ASideSetGivesTheImageOfItsFacesAsAFileAndOfTheReference) {
    const ugvr::test::TempDir dir;
    const std::string exo = writeCube(dir), obj = (dir / "top.obj").string();
    writeTopFaces(exo, obj);
    for (const char* byName : {"sideset:top", "sideset:7"}) {
        SCOPED_TRACE(byName);
        const std::string a = (dir / "sides.png").string(), b = (dir / "file.png").string(), c = (dir / "ref.png").string();
        Ran r = ugvr(render(exo, a, {"--surfaces", byName}), dir);
        ASSERT_EQ(r.status, 0) << r.err;
        r = ugvr(render(exo, b, {"--surfaces", obj}), dir);
        ASSERT_EQ(r.status, 0) << r.err;
        r = ugvr(render(exo, c, {"--surfaces", byName, "--reference"}), dir);
        ASSERT_EQ(r.status, 0) << r.err;
        const ugvr::Image8 sides = ugvr::readPng(a);
        EXPECT_LE(maxDifference(sides, ugvr::readPng(b)), 1);
        EXPECT_LE(maxDifference(sides, ugvr::readPng(c)), 1);
        r = ugvr(render(exo, b, {"--surfaces", "none"}), dir);
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_GT(maxDifference(sides, ugvr::readPng(b)), 10);  // the surface is seen
    }
}

TEST(ExodusSideSetCli, AMissingSideSetOrOneOfAVtuIsAnErrorAndNothingIsWritten) {
    const ugvr::test::TempDir dir;
    const std::string exo = writeCube(dir), png = (dir / "out.png").string();
    Ran r = ugvr(render(exo, png, {"--surfaces", "sideset:wall"}), dir);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("no side set named or numbered 'wall'; the mesh has 'top' (id 7, 4 faces)"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(png));
    const std::string vtu = (ugvr::test::bundledDataDir() / "onera-m6-small.vtu").string();
    r = ugvr({"render", vtu, "-o", png, "--width", "32", "--height", "32", "--quiet", "--surfaces", "sideset:wall"}, dir);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("the mesh has no side sets"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(png));
}

} // namespace
