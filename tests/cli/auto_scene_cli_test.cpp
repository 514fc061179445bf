// The zero-configuration path of the command line: `ugvr render mesh -o out.png` without a scene, `ugvr scene`
// printing exactly the scene it uses (rendered with --scene: the same bytes), the options over a given scene,
// the warnings on stderr, and `ugvr info`'s histograms.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "test_support.h"

namespace fs = std::filesystem;

namespace {

const fs::path kMesh = ugvr::test::bundledDataDir() / "onera-m6-small.vtu";

using Ran = ugvr::test::ProgramRun;

std::string readFile(const fs::path& p) { return ugvr::test::fileContents(p); }

Ran ugvr(const std::vector<std::string>& args, const ugvr::test::TempDir& dir) {
    return ugvr::test::runProgram(UGVR_BINARY, args, dir.path());
}

int warningCount(const std::string& err) {
    int n = 0;
    for (std::size_t p = 0; (p = err.find("ugvr: warning:", p)) != std::string::npos; ++p) ++n;
    return n;
}

// The automatic scene with `options`: rendered directly, and through `ugvr scene` and --scene; the same bytes.
void expectSceneRoundTrip(const std::vector<std::string>& options) {
    const ugvr::test::TempDir dir;
    std::vector<std::string> render{"render", kMesh.string(), "-o", (dir / "direct.png").string(), "--quiet"};
    render.insert(render.end(), options.begin(), options.end());
    const Ran direct = ugvr(render, dir);
    ASSERT_EQ(direct.status, 0) << direct.err;
    EXPECT_EQ(warningCount(direct.err), 0) << direct.err;

    std::vector<std::string> scene{"scene", kMesh.string()};
    scene.insert(scene.end(), options.begin(), options.end());
    const Ran printed = ugvr(scene, dir);
    ASSERT_EQ(printed.status, 0) << printed.err;
    std::ofstream(dir / "scene.json") << printed.out;

    const Ran again = ugvr({"render", kMesh.string(), "--scene", (dir / "scene.json").string(), "-o", (dir / "again.png").string(), "--quiet"}, dir);
    ASSERT_EQ(again.status, 0) << again.err;
    EXPECT_EQ(warningCount(again.err), 0) << again.err;
    const std::string a = readFile(dir / "direct.png"), b = readFile(dir / "again.png");
    EXPECT_FALSE(a.empty());
    EXPECT_TRUE(a == b) << "the printed scene renders another image";
}

TEST(AutoSceneCli, RenderWithoutASceneNamesTheFieldAndDrawsTheWing) {
    const ugvr::test::TempDir dir;
    const Ran r = ugvr({"render", kMesh.string(), "-o", (dir / "out.png").string(), "--stats", (dir / "stats.json").string()}, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("ugvr: field 'p' (the file's active point scalars)"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("surfaces walls:"), std::string::npos) << r.err;
    const std::string stats = readFile(dir / "stats.json");
    EXPECT_EQ(stats.find("\"surface_pixels\": 0,"), std::string::npos) << "the wing is not on screen";
}

TEST(AutoSceneCli, PrintedSceneRendersTheSameBytes) { expectSceneRoundTrip({}); }

TEST(AutoSceneCli, PrintedSceneWithEveryOptionRendersTheSameBytes) {
    expectSceneRoundTrip({"--field", "Cp", "--view", "+y", "--zoom", "1.5", "--azimuth", "20", "--elevation", "10", "--range",
                          "-0.5,0.8", "--colormap", "viridis_r", "--width", "320", "--height", "200"});
}

TEST(AutoSceneCli, PrintedSceneKeepsTheAnnotationsAndTheOrbit) {
    expectSceneRoundTrip({"--legend", "--legend-position", "left", "--title", "Cp on the wing", "--axes", "--width", "320",
                          "--height", "240"});
    const ugvr::test::TempDir dir;
    const Ran printed = ugvr({"scene", kMesh.string(), "--legend", "--orbit", "12", "--elevation", "5"}, dir);
    ASSERT_EQ(printed.status, 0) << printed.err;
    EXPECT_NE(printed.out.find("\"legend\": {"), std::string::npos) << printed.out;
    EXPECT_NE(printed.out.find("\"full_turn\": true"), std::string::npos) << printed.out;
    EXPECT_NE(printed.out.find("\"frames\": 12"), std::string::npos) << printed.out;
}

// --surface-edges: the printed scene keeps the edges (and renders the same bytes), and they show.
TEST(AutoSceneCli, SurfaceEdgesArePrintedAndDrawn) {
    expectSceneRoundTrip({"--surface-edges"});
    const ugvr::test::TempDir dir;
    const Ran printed = ugvr({"scene", kMesh.string(), "--surface-edges"}, dir);
    ASSERT_EQ(printed.status, 0) << printed.err;
    EXPECT_NE(printed.out.find("\"edges\": {"), std::string::npos) << printed.out;
    const Ran plain = ugvr({"render", kMesh.string(), "-o", (dir / "plain.png").string(), "--quiet"}, dir);
    const Ran edges = ugvr({"render", kMesh.string(), "-o", (dir / "edges.png").string(), "--quiet", "--surface-edges"}, dir);
    ASSERT_EQ(plain.status, 0) << plain.err;
    ASSERT_EQ(edges.status, 0) << edges.err;
    EXPECT_NE(readFile(dir / "plain.png"), readFile(dir / "edges.png"));
}

// `ugvr scene --pvcc` writes the camera for ParaView; `render --camera` of that file renders the same image.
TEST(AutoSceneCli, WrittenParaViewCameraRendersTheSameImage) {
    const ugvr::test::TempDir dir;
    const std::vector<std::string> look{"--view", "+y", "--zoom", "1.3", "--azimuth", "25", "--width", "240", "--height", "180"};
    std::vector<std::string> scene{"scene", kMesh.string(), "--pvcc", (dir / "view.pvcc").string()};
    scene.insert(scene.end(), look.begin(), look.end());
    const Ran printed = ugvr(scene, dir);
    ASSERT_EQ(printed.status, 0) << printed.err;
    std::ofstream(dir / "scene.json") << printed.out;
    ASSERT_TRUE(fs::exists(dir / "view.pvcc"));
    ASSERT_EQ(ugvr({"render", kMesh.string(), "--scene", (dir / "scene.json").string(), "-o", (dir / "a.png").string(), "--quiet"}, dir).status, 0);
    const Ran withCamera = ugvr({"render", kMesh.string(), "--scene", (dir / "scene.json").string(), "--camera",
                                 (dir / "view.pvcc").string(), "-o", (dir / "b.png").string(), "--quiet"}, dir);
    ASSERT_EQ(withCamera.status, 0) << withCamera.err;
    EXPECT_TRUE(readFile(dir / "a.png") == readFile(dir / "b.png"));
    // A folder that does not exist is refused before the mesh is read.
    const Ran bad = ugvr({"scene", kMesh.string(), "--pvcc", (dir / "missing" / "v.pvcc").string()}, dir);
    EXPECT_EQ(bad.status, 1);
    EXPECT_NE(bad.err.find("--pvcc"), std::string::npos) << bad.err;
}

TEST(AutoSceneCli, OptionsApplyOverAGivenScene) {
    const ugvr::test::TempDir dir;
    const fs::path given = ugvr::test::bundledDataDir() / "onera-small-default.json";
    const Ran plain = ugvr({"scene", kMesh.string(), "--scene", given.string()}, dir);
    ASSERT_EQ(plain.status, 0) << plain.err;
    const Ran moved = ugvr({"scene", kMesh.string(), "--scene", given.string(), "--zoom", "2", "--range", "-1,1", "--colormap", "jet"}, dir);
    ASSERT_EQ(moved.status, 0) << moved.err;
    EXPECT_NE(plain.out, moved.out);
    EXPECT_NE(plain.out.find("\"view_angle_deg\": 30.0"), std::string::npos) << plain.out;
    EXPECT_NE(moved.out.find("\"view_angle_deg\": 15.0"), std::string::npos) << moved.out;
    // The opacity points' span (-1.08 .. 0.97) moved onto -1 .. 1.
    EXPECT_NE(moved.out.find("-1.0,\n    1.0\n"), std::string::npos) << moved.out;
}

TEST(AutoSceneCli, PrintedSceneOfAGivenSceneWithAColormapRendersTheSameBytes) {
    const ugvr::test::TempDir dir;
    std::ofstream(dir / "given.json") << R"({"field": "Cp", "width": 160, "height": 120, "colormap": "inferno",
        "camera": {"position": [0.35, -1.45, 0.75], "focal_point": [0.6, 0.55, 0.0], "view_up": [0, 0.35, 0.94]},
        "transfer_function": {"opacity_points": [[-1.08, 1.0], [-0.15, 0.002], [0.15, 0.002], [0.97, 1.0]], "unit_distance": 0.05},
        "surfaces": "walls"})";
    const std::vector<std::string> options{"--azimuth", "15", "--range", "-0.8,0.8"};
    std::vector<std::string> render{"render", kMesh.string(), "--scene", (dir / "given.json").string(), "-o", (dir / "a.png").string(), "--quiet"};
    render.insert(render.end(), options.begin(), options.end());
    ASSERT_EQ(ugvr(render, dir).status, 0);
    std::vector<std::string> scene{"scene", kMesh.string(), "--scene", (dir / "given.json").string()};
    scene.insert(scene.end(), options.begin(), options.end());
    const Ran printed = ugvr(scene, dir);
    ASSERT_EQ(printed.status, 0) << printed.err;
    std::ofstream(dir / "printed.json") << printed.out;
    const Ran again = ugvr({"render", kMesh.string(), "--scene", (dir / "printed.json").string(), "-o", (dir / "b.png").string(), "--quiet"}, dir);
    ASSERT_EQ(again.status, 0) << again.err;
    EXPECT_TRUE(readFile(dir / "a.png") == readFile(dir / "b.png")) << "the printed scene renders another image";
}

TEST(AutoSceneCli, WarningsFireOnAFlatSceneAndNotOnTheShippedOne) {
    const ugvr::test::TempDir dir;
    std::ofstream(dir / "flat.json") << R"({"field": "Cp", "camera": {"position": [0.5, -3, 0.5], "focal_point": [0.5, 0.5, 0]},
        "transfer_function": {"color_points": [[10, 1, 0, 0], [20, 0, 0, 1]], "opacity_points": [[10, 0], [20, 0]]}})";
    const Ran flat = ugvr({"render", kMesh.string(), "--scene", (dir / "flat.json").string(), "-o", (dir / "flat.png").string()}, dir);
    ASSERT_EQ(flat.status, 0) << flat.err;
    for (const char* w : {"opacity is zero over 100.0 %", "holds 0.0 % of field 'Cp'", "100.0 % background"})
        EXPECT_NE(flat.err.find(w), std::string::npos) << "no warning with \"" << w << "\":\n" << flat.err;
    const fs::path shipped = ugvr::test::bundledDataDir() / "onera-small-default.json";
    const Ran good = ugvr({"render", kMesh.string(), "--scene", shipped.string(), "-o", (dir / "good.png").string()}, dir);
    ASSERT_EQ(good.status, 0) << good.err;
    EXPECT_EQ(warningCount(good.err), 0) << good.err;
}

TEST(AutoSceneCli, InfoPrintsQuantilesAndAHistogramPerArray) {
    const ugvr::test::TempDir dir;
    const Ran r = ugvr({"info", kMesh.string()}, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    // Five point arrays, each with its quantiles and ten bars; the walls found.
    int quantiles = 0, bars = 0;
    std::istringstream in(r.out);
    for (std::string line; std::getline(in, line);) {
        quantiles += line.find("quantiles  min ") != std::string::npos;
        bars += line.find(" %") != std::string::npos && line.find('|') != std::string::npos;
    }
    EXPECT_EQ(quantiles, 5) << r.out;
    EXPECT_EQ(bars, 50) << r.out;
    EXPECT_NE(r.out.find("walls (boundary faces not in a plane of the bounds)"), std::string::npos);
}

TEST(AutoSceneCli, MeshWithoutArraysIsAClearError) {
    const ugvr::test::TempDir dir;
    std::ofstream(dir / "bare.vtk") << "# vtk DataFile Version 4.2\nbare\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n"
                                       "0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n";
    const Ran r = ugvr({"render", (dir / "bare.vtk").string(), "-o", (dir / "out.png").string()}, dir);
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("bare.vtk: no point or cell data array to render"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.png"));
}

} // namespace
