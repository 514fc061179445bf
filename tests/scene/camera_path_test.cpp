// Camera paths (include/ugvr/camera_path.h): orbits with elevation equal vtkCamera's Azimuth then Elevation
// (VTK run at test time), a full turn comes back to the start, keyframed paths hit their keys and follow the
// analytic curve where a Catmull-Rom spline must reproduce it; the scene keys parse and refuse bad paths.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ugvr/camera_path.h"
#include "ugvr/error.h"
#include "ugvr/scene.h"

namespace {

using namespace ugvr;
using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

void expectNear(const Vec3& a, const Vec3& b, double tol, const std::string& what) {
    EXPECT_NEAR(a.x, b.x, tol) << what;
    EXPECT_NEAR(a.y, b.y, tol) << what;
    EXPECT_NEAR(a.z, b.z, tol) << what;
}

CameraSpec camera(Vec3 position, Vec3 focal, Vec3 up) {
    CameraSpec c;
    c.position = position;
    c.focalPoint = focal;
    c.viewUp = up;
    return c;
}

// Runs tests/scene/vtk_orbit.py on `cases` and returns its JSON.
json vtkOrbits(const json& cases) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path();
    const std::string in = (dir / ("ugvr-orbit-in-" + std::to_string(::getpid()) + ".json")).string();
    const std::string out = (dir / ("ugvr-orbit-out-" + std::to_string(::getpid()) + ".json")).string();
    std::ofstream(in) << cases.dump();
    const std::string cmd = std::string(UGVR_PYTHON) + " '" + UGVR_TESTS_SOURCE_DIR + "/scene/vtk_orbit.py' < '" + in + "' > '" + out + "'";
    const int rc = std::system(cmd.c_str());
    std::ifstream result(out);
    json j = rc == 0 ? json::parse(result, nullptr, false) : json();
    std::remove(in.c_str());
    std::remove(out.c_str());
    return j;
}

TEST(Orbit, AzimuthAndElevationEqualVtkCamera) {
    struct Case {
        CameraSpec cam;
        double azimuth, elevation;
    };
    const std::vector<Case> cases{
        {camera({3, -4, 2.5}, {0.4, 0.4, 0.4}, {0, 0, 1}), 10, 5},
        {camera({0.35, -1.45, 0.75}, {0.6, 0.55, 0}, {0.0433, 0.346, 0.9372}), 7.5, -3},
        {camera({1, 2, 3}, {-1, 0.5, 2}, {0.3, 1, 0.2}), -20, 12},  // view_up not orthogonal to the view direction
        {camera({0, 0, 10}, {0, 0, 0}, {0, 1, 0}), 0, 8},
    };
    const int frames = 9;
    json in = json::array();
    for (const Case& c : cases)
        in.push_back({{"position", {c.cam.position.x, c.cam.position.y, c.cam.position.z}},
                      {"focal_point", {c.cam.focalPoint.x, c.cam.focalPoint.y, c.cam.focalPoint.z}},
                      {"view_up", {c.cam.viewUp.x, c.cam.viewUp.y, c.cam.viewUp.z}},
                      {"azimuth", c.azimuth},
                      {"elevation", c.elevation},
                      {"frames", frames}});
    const json vtk = vtkOrbits(in);
    ASSERT_TRUE(vtk.is_array() && vtk.size() == cases.size()) << "VTK (python3-vtk9) did not answer";
    for (std::size_t i = 0; i < cases.size(); ++i) {
        OrbitSpec orbit;
        orbit.frames = frames;
        orbit.azimuthDeg = cases[i].azimuth;
        orbit.elevationDeg = cases[i].elevation;
        for (int k = 0; k < frames; ++k) {
            const CameraSpec got = orbitFrameCamera(cases[i].cam, orbit, k);
            const Vec3 want{vtk[i][k][0].get<double>(), vtk[i][k][1].get<double>(), vtk[i][k][2].get<double>()};
            expectNear(got.position, want, 1e-9, "case " + std::to_string(i) + " frame " + std::to_string(k));
            expectNear(got.focalPoint, cases[i].cam.focalPoint, 0, "the focal point stays");
        }
    }
}

// A full turn of N frames: frame k at k x 360 / N on the circle about view_up, frame N back at the start.
TEST(Orbit, FullTurnSpreadsTheFramesOverACircle) {
    const CameraSpec cam = camera({2, 0, 1}, {0, 0, 1}, {0, 0, 1});
    OrbitSpec orbit;
    orbit.frames = 12;
    orbit.fullTurn = true;
    orbit.azimuthDeg = 99;  // unused with a full turn
    for (int k = 0; k <= orbit.frames; ++k) {
        const double a = 2 * kPi * k / orbit.frames;
        // Right-handed about +z: (2, 0) turns towards +y.
        expectNear(orbitFrameCamera(cam, orbit, k).position, Vec3{2 * std::cos(a), 2 * std::sin(a), 1}, 1e-12,
                   "frame " + std::to_string(k));
    }
    expectNear(orbitFrameCamera(cam, orbit, orbit.frames).position, cam.position, 1e-12, "a full turn returns");
}

CameraKey key(int frame, Vec3 position, Vec3 focal, double angle = 30) {
    CameraKey k;
    k.frame = frame;
    k.camera = camera(position, focal, {0, 0, 1});
    k.camera.viewAngleDeg = angle;
    return k;
}

TEST(CameraPath, HitsTheKeysExactly) {
    const std::vector<CameraKey> keys{key(0, {5, 0, 1}, {0, 0, 0}, 30), key(7, {0, 4, 2}, {0.5, 0, 0}, 20),
                                      key(20, {-3, -1, 0.5}, {0, 1, 0}, 45), key(23, {1, -5, 3}, {0, 0, 0.2}, 25)};
    for (const CameraKey& k : keys) {
        const CameraSpec c = cameraOnPath(keys, k.frame);
        expectNear(c.position, k.camera.position, 0, "key at frame " + std::to_string(k.frame));
        expectNear(c.focalPoint, k.camera.focalPoint, 0, "focal point at a key");
        EXPECT_EQ(c.viewAngleDeg, k.camera.viewAngleDeg);
    }
    // Before the first key and after the last, the camera holds.
    expectNear(cameraOnPath(keys, 30).position, keys.back().camera.position, 0, "after the last key");
    // Between keys, the view angle is linear.
    EXPECT_NEAR(cameraOnPath(keys, 10).viewAngleDeg, 20 + 25 * 3.0 / 13, 1e-12);
}

// Keys on a straight line, equally spaced in frames: the spline is that line, travelled uniformly.
TEST(CameraPath, EquallySpacedKeysOnALineGiveUniformMotion) {
    auto p = [](double f) { return Vec3{1 + 0.5 * f, -2 + 0.25 * f, 3 - 0.1 * f}; };
    std::vector<CameraKey> keys;
    for (int f = 0; f <= 40; f += 10) keys.push_back(key(f, p(f), {0, 0, -10}));
    for (double f = 0; f <= 40; f += 0.5) expectNear(cameraOnPath(keys, f).position, p(f), 1e-12, "frame " + std::to_string(f));
}

// Catmull-Rom tangents are exact for a quadratic at equally spaced keys, so between interior keys the cubic
// Hermite segment is the quadratic itself.
TEST(CameraPath, ReproducesAQuadraticBetweenInteriorKeys) {
    auto p = [](double f) { return Vec3{0.01 * f * f, 2 - 0.3 * f, 0.02 * f * f - f}; };
    std::vector<CameraKey> keys;
    for (int f = 0; f <= 48; f += 12) keys.push_back(key(f, p(f), {100, 100, 100}));
    for (double f = 12; f <= 36; f += 1) expectNear(cameraOnPath(keys, f).position, p(f), 1e-10, "frame " + std::to_string(f));
    // Focal points follow the same spline.
    for (CameraKey& k : keys) k.camera.focalPoint = p(k.frame) + Vec3{0, 0, 50};
    expectNear(cameraOnPath(keys, 17).focalPoint, p(17) + Vec3{0, 0, 50}, 1e-10, "focal point");
}

const char* kTransfer = R"("transfer_function": {"color_points": [[0, 1, 1, 1]], "opacity_points": [[0, 1]]})";

Scene parse(const std::string& body) { return parseScene(std::string("{") + kTransfer + ", " + body + "}", "s.json"); }

TEST(CameraPathScene, KeysInheritAndSetTheFrameCount) {
    const Scene s = parse(R"("camera_path": [
        {"frame": 0, "position": [5, 0, 0], "focal_point": [0, 0, 0], "view_up": [0, 0, 1], "view_angle_deg": 40},
        {"frame": 10, "position": [0, 5, 0]},
        {"frame": 30, "focal_point": [1, 1, 1], "view_angle_deg": 20}])");
    ASSERT_EQ(s.cameraPath.size(), 3u);
    EXPECT_EQ(s.orbit.frames, 31);
    expectNear(s.cameraPath[1].camera.focalPoint, Vec3{0, 0, 0}, 0, "from key 0");
    EXPECT_EQ(s.cameraPath[1].camera.viewAngleDeg, 40);
    expectNear(s.cameraPath[2].camera.position, Vec3{0, 5, 0}, 0, "from key 1");
    expectNear(s.camera.position, Vec3{5, 0, 0}, 0, "no camera: the first key's");
    expectNear(frameCamera(s, 10).position, Vec3{0, 5, 0}, 0, "frame 10");
}

TEST(CameraPathScene, OrbitKeysParse) {
    const Scene s = parse(R"("camera": {"position": [5, 0, 0], "focal_point": [0, 0, 0], "view_up": [0, 0, 1]},
        "orbit": {"frames": 8, "elevation_deg": 5, "full_turn": true})");
    EXPECT_TRUE(s.orbit.fullTurn);
    EXPECT_EQ(s.orbit.elevationDeg, 5);
    EXPECT_EQ(s.orbit.frames, 8);
}

void expectRefused(const std::string& body, const std::string& expect) {
    try {
        (void)parse(body);
        ADD_FAILURE() << "accepted: " << body;
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
}

TEST(CameraPathScene, BadPathsAreRefusedByKey) {
    const std::string cam = R"("camera": {"position": [5, 0, 0], "focal_point": [0, 0, 0], "view_up": [0, 0, 1]}, )";
    expectRefused(R"("camera_path": [])", "key camera_path: expected a non-empty array");
    expectRefused(cam + R"("camera_path": [{"frame": 3}, {"frame": 3}])", "key camera_path[1].frame: keys must have increasing frames");
    expectRefused(cam + R"("camera_path": [{"frame": -1}])", "key camera_path[0].frame: must lie in 0..999999");
    expectRefused(cam + R"("camera_path": [{"frame": 2147483647}])", "key camera_path[0].frame: must lie in 0..999999");
    expectRefused(cam + R"("orbit": {"frames": 1000001})", "key orbit.frames: at most 1000000 frames");
    expectRefused(cam + R"("camera_path": [{"position": [1, 2, 3]}])", "key camera_path[0].frame: missing");
    expectRefused(R"("camera_path": [{"frame": 0, "position": [1, 2, 3]}])", "key camera_path[0].focal_point: missing");
    expectRefused(cam + R"("camera_path": [{"frame": 0}], "orbit": {"frames": 2})", "either camera_path or orbit");
    expectRefused(cam + R"("camera_path": [{"frame": 0}, {"frame": 4, "position": [0, 0, 0]}])",
                  "key camera_path: frame 4: the eye comes to the focal point");
    expectRefused(cam + R"("orbit": {"frames": 3, "azimuth_deg": 5, "full_turn": true})", "key orbit.full_turn: give either");
    // 90 degrees of elevation at frame 2 looks along view_up.
    expectRefused(cam + R"("orbit": {"frames": 3, "elevation_deg": 45})", "key orbit: frame 2: view_up is parallel");
}

} // namespace
