// Cameras fitted to a box, and zoom, azimuth and elevation against vtkCamera's own (python3-vtk9).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "test_meshes.h"
#include "test_support.h"
#include "ugvr/camera_fit.h"
#include "ugvr/error.h"
#include "ugvr/view.h"

namespace ugvr {
namespace {

Bounds box(std::array<double, 3> lo, std::array<double, 3> hi) {
    Bounds b;
    b.lo = lo;
    b.hi = hi;
    return b;
}

// Every corner of the box lies inside the image of the camera, and the box's centre is at the image's centre.
void expectBoxInView(const CameraSpec& c, const Bounds& b, int w, int h) {
    const View v = makeView(c, w, h);
    for (int corner = 0; corner < 8; ++corner) {
        const Vec3 p{corner & 1 ? b.hi[0] : b.lo[0], corner & 2 ? b.hi[1] : b.lo[1], corner & 4 ? b.hi[2] : b.lo[2]};
        const Vec3 q = v.toCamera(p);
        ASSERT_GT(q.z, 0) << "corner " << corner << " behind the eye";
        EXPECT_LE(std::abs(q.x / q.z), v.tanX * (1 + 1e-12)) << "corner " << corner;
        EXPECT_LE(std::abs(q.y / q.z), v.tanY * (1 + 1e-12)) << "corner " << corner;
    }
    const Vec3 centre = v.toCamera(Vec3{0.5 * (b.lo[0] + b.hi[0]), 0.5 * (b.lo[1] + b.hi[1]), 0.5 * (b.lo[2] + b.hi[2])});
    EXPECT_NEAR(centre.x, 0, 1e-9);
    EXPECT_NEAR(centre.y, 0, 1e-9);
}

TEST(CameraFit, EveryViewFramesTheBoxWithViewUpClosestToZ) {
    const Bounds b = box({0, -1, 2}, {3, 1, 2.5});
    for (const char* name : {"+x", "-x", "+y", "-y", "+z", "-z", "iso"}) {
        for (const auto& [w, h] : {std::pair{400, 300}, std::pair{300, 600}}) {
            const CameraSpec c = fitCamera(b, parseAxisView(name, "--view"), w, h);
            SCOPED_TRACE(std::string(name) + " " + std::to_string(w) + "x" + std::to_string(h));
            expectBoxInView(c, b, w, h);
            const Vec3 d = normalize(c.position - c.focalPoint);
            const std::string n = name;
            if (n == "+z" || n == "-z") {
                EXPECT_EQ(c.viewUp.y, 1);
            } else {
                EXPECT_EQ(c.viewUp.z, 1);
            }
            if (n == "+x") {
                EXPECT_NEAR(d.x, 1, 1e-15);
            }
            if (n == "-y") {
                EXPECT_NEAR(d.y, -1, 1e-15);
            }
            if (n == "iso") {
                EXPECT_NEAR(std::asin(d.z) * 180 / 3.14159265358979323846, 30, 1e-9) << "30 degrees above the horizontal";
                EXPECT_NEAR(d.x, d.y, 1e-15) << "45 degrees round";
            }
        }
    }
    EXPECT_THROW(parseAxisView("+w", "--view"), UsageError);
}

// vtkCamera's answer for the camera after Zoom, Azimuth, Elevation and OrthogonalizeViewUp.
std::vector<double> vtkCamera(const CameraSpec& c, double zoom, double azimuth, double elevation) {
    std::ostringstream cmd;
    cmd.precision(17);
    cmd << UGVR_PYTHON << " '" << (test::testsSourceDir() / "scene" / "vtk_camera_reference.py").string() << "'";
    for (const Vec3& v : {c.position, c.focalPoint, c.viewUp}) cmd << " " << v.x << " " << v.y << " " << v.z;
    cmd << " " << c.viewAngleDeg << " " << zoom << " " << azimuth << " " << elevation;
    FILE* p = ::popen(cmd.str().c_str(), "r");
    std::vector<double> out;
    double x;
    while (p && std::fscanf(p, "%lf", &x) == 1) out.push_back(x);
    if (p) ::pclose(p);
    return out;
}

TEST(CameraFit, ZoomAzimuthElevationAsVtkCamera) {
    if (std::system((std::string(UGVR_PYTHON) + " -c 'import vtk' >/dev/null 2>&1").c_str()) != 0) GTEST_SKIP() << "no python3-vtk9";
    const CameraSpec start = test::lookAt({0.3, -4, 1.5}, {0.5, 0.2, -0.1}, {0.1, 0, 1}, 30);
    for (const auto& [zoom, az, el] : {std::tuple{1.0, 30.0, 0.0}, std::tuple{2.0, -75.0, 20.0}, std::tuple{0.5, 0.0, -40.0},
                                       std::tuple{1.3, 200.0, 80.0}}) {
        CameraSpec c = start;
        zoomCamera(c, zoom);
        azimuthCamera(c, az);
        elevationCamera(c, el);
        const std::vector<double> ref = vtkCamera(start, zoom, az, el);
        ASSERT_EQ(ref.size(), 10u);
        SCOPED_TRACE("zoom " + std::to_string(zoom) + " azimuth " + std::to_string(az) + " elevation " + std::to_string(el));
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(c.position[k], ref[k], 1e-9);
            EXPECT_NEAR(c.focalPoint[k], ref[3 + k], 1e-12);
        }
        // VTK keeps view_up as it was through Elevation; the image uses it orthogonalised, as ugvr stores it.
        const Vec3 d = normalize(c.focalPoint - c.position);
        const Vec3 up = normalize(c.viewUp - dot(c.viewUp, d) * d);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(up[k], ref[6 + k], 1e-9);
        EXPECT_NEAR(c.viewAngleDeg, ref[9], 1e-12);
    }
}

TEST(CameraFit, ZoomScalesTheParallelScaleAndRefusesNonPositiveFactors) {
    CameraSpec c;
    c.parallel = true;
    c.parallelScale = 3;
    zoomCamera(c, 1.5);
    EXPECT_DOUBLE_EQ(c.parallelScale, 2);
    EXPECT_THROW(zoomCamera(c, 0), UsageError);
    EXPECT_THROW(zoomCamera(c, -1), UsageError);
}

TEST(CameraFit, AzimuthMatchesTheOrbit) {
    const CameraSpec start = test::lookAt({1, -3, 2}, {0, 0, 0}, {0, 0, 1});
    CameraSpec c = start;
    azimuthCamera(c, 40);
    const CameraSpec orbit = orbitCamera(start, 20, 2);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.position[k], orbit.position[k], 1e-12);
}

} // namespace
} // namespace ugvr
