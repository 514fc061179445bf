// Exodus II side sets as opaque surfaces (docs/mesh-input.md, "Exodus II"; docs/scene-format.md, surfaces.source
// "sideset:NAME"): files written here through the Exodus library's API (exodus_cube.h). The side numbering against
// the library's own ex_get_side_set_node_list; the surface of a side set on a cube's faces equal to the mesh's
// boundary faces on those faces (the same tetrahedron faces on the same points: watertight with the volume), its
// image equal to theirs and to the reference renderer's; the errors, and hostile side sets.
#include <gtest/gtest.h>

#include <exodusII.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "exodus_cube.h"
#include "mesh_fixtures.h"
#include "test_support.h"
#include "ugvr/error.h"
#include "ugvr/mesh_io.h"
#include "ugvr/partition.h"
#include "ugvr/reference.h"
#include "ugvr/renderer.h"
#include "ugvr/scene.h"
#include "ugvr/scene_surfaces.h"
#include "ugvr/surface.h"
#include "ugvr/transfer_function.h"
#include "ugvr/view.h"

namespace ugvr::test {
namespace {

bool onTop(double, double, double z) { return z == 2; }
bool onXMin(double x, double, double) { return x == 0; }

// The cube with side sets "top" (id 7: z = 2) and "xmin" (id 3: x = 0).
ExoModel cubeWithSets(bool tetra) {
    ExoModel m = exoCube(tetra);
    m.sideSets.push_back(sidesWhere(m, 7, "top", onTop));
    m.sideSets.push_back(sidesWhere(m, 3, "xmin", onXMin));
    return m;
}

TetMesh cubeMesh(const TempDir& dir, bool tetra, const std::string& field = "T") {
    const std::string path = (dir / (tetra ? "tets.exo" : "hexes.exo")).string();
    writeExoModel(path, cubeWithSets(tetra));
    return buildTetMesh(readGrid(path), FieldSelection{field, -1});
}

TEST(ExodusSideSets, AreReadWithTheirNamesIdsAndFaces) {
    const TempDir dir;
    for (const bool tetra : {false, true}) {
        SCOPED_TRACE(tetra ? "TETRA" : "HEX8");
        const std::string path = (dir / "cube.exo").string();
        writeExoModel(path, cubeWithSets(tetra));
        const RawGrid g = readGrid(path);
        ASSERT_EQ(g.sideSets.size(), 2u);
        EXPECT_EQ(g.sideSets[0].name, "top");
        EXPECT_EQ(g.sideSets[0].id, 7);
        EXPECT_EQ(g.sideSets[1].name, "xmin");
        EXPECT_EQ(g.sideSets[1].id, 3);
        for (const SideSet& s : g.sideSets) {
            EXPECT_EQ(s.faces.size(), tetra ? 8u : 4u);  // four unit squares, each one quad or two triangles
            for (const SideSet::Face& f : s.faces) {
                const int n = f.corners[3] < 0 ? 3 : 4;
                EXPECT_EQ(n, tetra ? 3 : 4);
                for (int k = 0; k < n; ++k) {
                    const double* p = &g.points[3 * static_cast<std::size_t>(f.corners[static_cast<std::size_t>(k)])];
                    EXPECT_TRUE(s.name == "top" ? onTop(p[0], p[1], p[2]) : onXMin(p[0], p[1], p[2]));
                }
            }
        }
        const std::string info = describeGrid(g);
        EXPECT_NE(info.find("faces  'top' (id 7)"), std::string::npos) << info;
        EXPECT_NE(info.find("faces  'xmin' (id 3)"), std::string::npos) << info;
    }
}

// Every side of a tetrahedron, hexahedron, wedge and pyramid: the corners ugvr takes are the nodes the Exodus
// library itself lists for the side (ex_get_side_set_node_list), in its order; a shell's side is left out.
TEST(ExodusSideSets, TheSideNumberingIsTheLibrarys) {
    ExoModel m;
    for (int i = 0; i < 12; ++i) m.x.push_back(i), m.y.push_back(i * i), m.z.push_back(i % 3);
    m.blocks = {{1, "TETRA", 4, {1, 2, 3, 4}},
                {2, "HEX8", 8, {5, 6, 7, 8, 9, 10, 11, 12}},
                {3, "WEDGE", 6, {2, 4, 6, 8, 10, 12}},
                {4, "PYRAMID", 5, {3, 5, 7, 9, 11}},
                {5, "SHELL4", 4, {1, 2, 3, 4}}};
    ExoSideSet all{11, "every side", {}, {}};
    const int sides[] = {4, 6, 5, 5};
    for (int e = 0; e < 4; ++e)
        for (int s = 1; s <= sides[e]; ++s) all.elements.push_back(e + 1), all.sides.push_back(s);
    all.elements.push_back(5), all.sides.push_back(1);
    m.sideSets = {all};
    const TempDir dir;
    const std::string path = (dir / "sides.exo").string();
    writeExoModel(path, m);

    int cpu = 8, io = 0;
    float version = 0;
    const int id = ex_open(path.c_str(), EX_READ, &cpu, &io, &version);
    ASSERT_GE(id, 0);
    std::vector<int> counts(all.elements.size()), nodes(256);
    ASSERT_GE(ex_get_side_set_node_list(id, 11, counts.data(), nodes.data()), 0);
    ex_close(id);

    const RawGrid g = readGrid(path);
    ASSERT_EQ(g.sideSets.size(), 1u);
    const SideSet& s = g.sideSets[0];
    EXPECT_EQ(s.skippedFaces, 1u);
    ASSERT_EQ(s.faces.size(), all.elements.size() - 1);
    std::size_t at = 0;
    for (std::size_t k = 0; k < s.faces.size(); ++k) {
        SCOPED_TRACE("side " + std::to_string(all.sides[k]) + " of element " + std::to_string(all.elements[k]));
        const int n = s.faces[k].corners[3] < 0 ? 3 : 4;
        ASSERT_EQ(n, counts[k]);
        for (int c = 0; c < n; ++c) EXPECT_EQ(s.faces[k].corners[static_cast<std::size_t>(c)], nodes[at + static_cast<std::size_t>(c)] - 1);
        at += static_cast<std::size_t>(counts[k]);
    }
    bool warned = false;
    for (const auto& w : g.warnings) warned = warned || w.find("side set faces of skipped element blocks left out") != std::string::npos;
    EXPECT_TRUE(warned);
}

// A triangle as its corners' coordinates, sorted: the same triangle whatever the surface's point numbering.
using Corners = std::array<std::array<double, 3>, 3>;
std::multiset<Corners> corners(const SurfaceMesh& s) {
    std::multiset<Corners> out;
    for (const auto& t : s.triangles) {
        Corners c;
        for (int k = 0; k < 3; ++k) {
            const auto v = static_cast<std::size_t>(t[static_cast<std::size_t>(k)]);
            c[static_cast<std::size_t>(k)] = {s.x[v], s.y[v], s.z[v]};
        }
        std::sort(c.begin(), c.end());
        out.insert(c);
    }
    return out;
}

// The mesh's boundary faces whose corners all satisfy one of `on`: what the side sets should give.
SurfaceMesh boundaryWhere(const TetMesh& mesh, const std::vector<bool (*)(double, double, double)>& on) {
    SurfaceMesh b = extractBoundary(mesh, BoundaryFaces::All);
    SurfaceMesh out = b;
    out.triangles.clear();
    out.triangleScalars.clear();
    for (std::size_t t = 0; t < b.triangleCount(); ++t) {
        bool keep = false;
        for (const auto f : on) {
            bool all = true;
            for (const std::int32_t v : b.triangles[t]) all = all && f(b.x[v], b.y[v], b.z[v]);
            keep = keep || all;
        }
        if (!keep) continue;
        out.triangles.push_back(b.triangles[t]);
        if (!b.triangleScalars.empty()) out.triangleScalars.push_back(b.triangleScalars[t]);
    }
    return out;
}

TEST(ExodusSideSets, TheSurfaceIsTheBoundaryFacesOnThoseFaces) {
    const TempDir dir;
    for (const bool tetra : {false, true}) {
        for (const char* field : {"T", "c"}) {
            SCOPED_TRACE(std::string(tetra ? "TETRA " : "HEX8 ") + field);
            const TetMesh mesh = cubeMesh(dir, tetra, field);
            const SurfaceMesh got = sideSetSurface(mesh, "top, 3");  // a name and an id
            const SurfaceMesh want = boundaryWhere(mesh, {onTop, onXMin});
            EXPECT_EQ(got.triangleCount(), 16u);  // 2 x 4 unit squares, two triangles each
            EXPECT_EQ(corners(got), corners(want));
            EXPECT_EQ(got.origin, "sideset:top, 3");
            EXPECT_EQ(got.fieldName, field);
            EXPECT_EQ(got.pointScalars.size(), std::string(field) == "T" ? got.pointCount() : 0u);
            EXPECT_EQ(got.triangleScalars.size(), std::string(field) == "c" ? got.triangleCount() : 0u);
            // Naming a set twice, or one face twice, draws it once.
            EXPECT_EQ(sideSetSurface(mesh, "top,top,7").triangleCount(), 8u);
        }
    }
}

Image renderWith(const TetMesh& mesh, const SurfaceMesh& surface, bool byField, bool reference) {
    TransferFunctionSpec spec;
    spec.color = {{0, {0.1, 0.2, 0.9}}, {6, {0.9, 0.8, 0.1}}, {12, {0.9, 0.1, 0.1}}};
    spec.opacity = {{0, 0.05}, {12, 0.6}};
    const TransferFunction tf(spec);
    CameraSpec camera;
    camera.position = {4.5, 5.5, -2.5};  // top and xmin are at the back: the volume in front composites over them
    camera.focalPoint = {1, 1, 1};
    camera.viewUp = {0, 0, 1};
    const View view = makeView(camera, 96, 80);
    SurfacesSpec shading;
    shading.colorByField = byField;
    const SurfaceMesh* drawn = surface.triangleCount() > 0 ? &surface : nullptr;
    if (reference) return renderReference(mesh, tf, view, 2, nullptr, drawn, &shading);
    const Partition partition = buildPartition(mesh, 2);
    RenderOptions o;
    o.projectors = 2;
    Renderer renderer(partition, tf, o);
    if (drawn) renderer.setSurfaces(drawn, shading);
    return renderer.renderFrame(view);
}

// The image with the side sets equals the image with the boundary faces on those faces, in the fast renderer and
// the reference; the two renderers agree.
TEST(ExodusSideSets, RenderAsTheBoundaryOnThoseFacesAndAsTheReference) {
    const TempDir dir;
    const std::array<double, 3> background{0, 0, 0};
    for (const bool tetra : {false, true}) {
        for (const bool byField : {false, true}) {
            SCOPED_TRACE(std::string(tetra ? "TETRA" : "HEX8") + (byField ? " by field" : " grey"));
            const TetMesh mesh = cubeMesh(dir, tetra);
            SurfacesSpec spec;
            spec.source = SurfacesSpec::Source::SideSet;
            spec.file = "top,xmin";
            const SurfaceMesh sides = sceneSurfaces(spec, mesh);
            const SurfaceMesh faces = boundaryWhere(mesh, {onTop, onXMin});
            const Image got = renderWith(mesh, sides, byField, false);
            const ImageDifference d = compareImages(got, renderWith(mesh, faces, byField, false), background);
            EXPECT_LE(d.maxAbs, 1.0);
            const ImageDifference r = compareImages(got, renderWith(mesh, sides, byField, true), background);
            std::printf("%s %s: against the boundary faces max %.2f/255; against the reference max %.2f/255, PSNR %.1f dB\n",
                        tetra ? "TETRA" : "HEX8", byField ? "by field" : "grey", d.maxAbs, r.maxAbs, r.psnr);
            EXPECT_LE(r.maxAbs, 1.0);
            // Something is drawn: without the surfaces the image differs.
            SurfaceMesh none;
            EXPECT_GT(compareImages(got, renderWith(mesh, none, byField, false), background).maxAbs, 10.0);
        }
    }
}

TEST(ExodusSideSets, AMissingNameListsTheSideSetsAndAGridWithoutThemSaysSo) {
    const TempDir dir;
    const TetMesh mesh = cubeMesh(dir, false);
    std::string e = inputErrorOf([&] { (void)sideSetSurface(mesh, "wall"); });
    EXPECT_NE(e.find("surfaces sideset:wall: no side set named or numbered 'wall'; the mesh has 'top' (id 7, 4 faces), 'xmin' (id 3, 4 faces)"),
              std::string::npos)
        << e;
    e = inputErrorOf([&] { (void)sideSetSurface(mesh, "top,,xmin"); });
    EXPECT_NE(e.find("expected side set names or ids separated by commas"), std::string::npos) << e;
    RawGrid vtuLike = readGrid((dir / "hexes.exo").string());
    vtuLike.sideSets.clear();
    e = inputErrorOf([&] { (void)sideSetSurface(buildTetMesh(vtuLike, FieldSelection{"T", -1}), "top"); });
    EXPECT_NE(e.find("the mesh has no side sets (side sets are read from Exodus II files"), std::string::npos) << e;
    std::string file;
    e = inputErrorOf([&] { (void)parseSurfaceSource("sideset:", "", file); });
    EXPECT_NE(e.find("expected sideset:NAME"), std::string::npos) << e;
    EXPECT_EQ(parseSurfaceSource("sideset:top,3", "scenes", file), SurfacesSpec::Source::SideSet);
    EXPECT_EQ(file, "top,3");
}

std::vector<std::uint8_t> bytesOf(const std::string& path) { return readBytes(path); }
void writeBytes(const std::string& path, const std::vector<std::uint8_t>& b) {
    std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

TEST(ExodusSideSets, HostileSideSetsAreErrorsNamingFileSetAndEntry) {
    const TempDir dir;
    const std::string path = (dir / "bad.exo").string();
    auto error = [&](const ExoModel& m) {
        writeExoModel(path, m);
        return inputErrorOf([&] { (void)readGrid(path); });
    };
    ExoModel m = cubeWithSets(false);
    m.sideSets[1].elements[2] = 9;
    std::string e = error(m);
    EXPECT_NE(e.find("bad.exo: side set 3 ('xmin'), entry 3: element 9 out of range (the file has elements 1 to 8)"), std::string::npos) << e;
    m.sideSets[1].elements[2] = 0;
    EXPECT_NE(error(m).find("element 0 out of range"), std::string::npos);
    m = cubeWithSets(true);
    m.sideSets[0].sides[0] = 5;
    e = error(m);
    EXPECT_NE(e.find("side set 7 ('top'), entry 1: side 5 out of range"), std::string::npos) << e;
    EXPECT_NE(e.find("is a TETRA with sides 1 to 4"), std::string::npos) << e;

    // A side count beyond what the file can hold (its dimension patched in the classic header).
    writeExoModel(path, cubeWithSets(false));
    std::vector<std::uint8_t> b = bytesOf(path);
    const std::string head(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(b.size(), 4096)));
    const std::size_t at = head.find("num_side_ss1");
    ASSERT_NE(at, std::string::npos);
    const std::size_t len = at + 12;  // the name's 12 characters, padded to 4
    b[len] = 0x7f, b[len + 1] = 0xff, b[len + 2] = 0xff, b[len + 3] = 0xf0;
    writeBytes(path, b);
    e = inputErrorOf([&] { (void)readGrid(path); });
    EXPECT_EQ(e.rfind(path + ":", 0), 0u) << e;
}

} // namespace
} // namespace ugvr::test
