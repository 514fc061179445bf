// ParaView cameras: .pvcc files laid out as ParaView's camera dialog saves them (tests/scene/cameras/), the same
// property names as keys of a scene's camera, and the files and keys that are wrong.
#include <gtest/gtest.h>

#include "test_support.h"
#include "ugvr/error.h"
#include "ugvr/paraview_camera.h"
#include "ugvr/view.h"

namespace ugvr {
namespace {

std::string camerasDir() { return (test::testsSourceDir() / "scene" / "cameras").string(); }

void expectVec(const Vec3& v, double x, double y, double z) {
    EXPECT_EQ(v.x, x);
    EXPECT_EQ(v.y, y);
    EXPECT_EQ(v.z, z);
}

TEST(ParaViewCamera, ReadsWhatParaViewSaves) {
    const CameraSpec p = loadParaViewCamera(camerasDir() + "/perspective.pvcc");
    expectVec(p.position, 3, -4, 2.5);
    expectVec(p.focalPoint, 0.4, 0.4, 0.4);
    expectVec(p.viewUp, 0, 0, 1);
    EXPECT_EQ(p.viewAngleDeg, 24.5);
    EXPECT_FALSE(p.parallel);
    EXPECT_DOUBLE_EQ(p.parallelScale, 0.86602540378443871);

    const CameraSpec q = loadParaViewCamera(camerasDir() + "/parallel.pvcc");
    EXPECT_TRUE(q.parallel);
    EXPECT_EQ(q.parallelScale, 0.75);
    // ParaView's parallel scale is half the view's height in world units, as ugvr's.
    const View view = makeView(q, 100, 100);
    EXPECT_DOUBLE_EQ(view.tanY, 0.75);
}

// What ugvr writes for ParaView reads back bit for bit, in ParaView's layout (the file ParaView saved, parsed,
// written and parsed again, gives the same camera), for awkward values too.
TEST(ParaViewCamera, WrittenFilesReadBackExactly) {
    for (const char* file : {"/perspective.pvcc", "/parallel.pvcc"}) {
        const CameraSpec c = loadParaViewCamera(camerasDir() + file);
        const std::string xml = paraViewCameraXml(c);
        EXPECT_NE(xml.find("<PVCameraConfiguration"), std::string::npos);
        EXPECT_NE(xml.find("<Property name=\"CenterOfRotation\""), std::string::npos);
        const CameraSpec back = parseParaViewCamera(xml, "written.pvcc");
        expectVec(back.position, c.position.x, c.position.y, c.position.z);
        expectVec(back.focalPoint, c.focalPoint.x, c.focalPoint.y, c.focalPoint.z);
        expectVec(back.viewUp, c.viewUp.x, c.viewUp.y, c.viewUp.z);
        EXPECT_EQ(back.viewAngleDeg, c.viewAngleDeg);
        EXPECT_EQ(back.parallel, c.parallel);
        EXPECT_EQ(back.parallelScale, c.parallelScale);
    }
    CameraSpec odd;
    odd.position = {0.1 + 0.2, -1e-300, 1.0 / 3.0};
    odd.focalPoint = {6.02214076e23, 2.0 / 7.0, -0.0};
    odd.viewUp = {0.2787, 0.3547, 0.8925};
    odd.viewAngleDeg = 17.123456789012345;
    odd.parallel = true;
    odd.parallelScale = 1e-7;
    const CameraSpec back = parseParaViewCamera(paraViewCameraXml(odd), "odd.pvcc");
    expectVec(back.position, odd.position.x, odd.position.y, odd.position.z);
    expectVec(back.focalPoint, odd.focalPoint.x, odd.focalPoint.y, odd.focalPoint.z);
    EXPECT_EQ(back.viewAngleDeg, odd.viewAngleDeg);
    EXPECT_TRUE(back.parallel);
    EXPECT_EQ(back.parallelScale, odd.parallelScale);
}

TEST(ParaViewCamera, DefaultsAsParaView) {
    const CameraSpec c = parseParaViewCamera(
        "<PVCameraConfiguration version=\"1.0\"><Proxy group=\"views\" type=\"RenderView\">"
        "<Property name=\"CameraPosition\" number_of_elements=\"3\"><Element index=\"2\" value=\"5\"/>"
        "<Element index=\"0\" value=\"0\"/><Element index=\"1\" value=\"0\"/></Property>"
        "<Property name=\"CameraFocalPoint\"><Element index=\"0\" value=\"0\"/><Element index=\"1\" value=\"0\"/>"
        "<Element index=\"2\" value=\"0\"/></Property></Proxy></PVCameraConfiguration>",
        "c.pvcc");
    expectVec(c.position, 0, 0, 5);
    expectVec(c.viewUp, 0, 1, 0);
    EXPECT_EQ(c.viewAngleDeg, 30);
    EXPECT_FALSE(c.parallel);
}

std::string cameraError(const std::string& properties, const std::string& root = "PVCameraConfiguration") {
    try {
        parseParaViewCamera("<" + root + " version=\"1.0\"><Proxy>" + properties + "</Proxy></" + root + ">", "view.pvcc");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

std::string vec(const char* name, const char* x, const char* y, const char* z) {
    return std::string("<Property name=\"") + name + "\"><Element index=\"0\" value=\"" + x + "\"/><Element index=\"1\" value=\"" + y +
           "\"/><Element index=\"2\" value=\"" + z + "\"/></Property>";
}
std::string one(const char* name, const char* v) {
    return std::string("<Property name=\"") + name + "\"><Element index=\"0\" value=\"" + v + "\"/></Property>";
}

TEST(ParaViewCamera, BadFilesNameTheFileAndProperty) {
    const std::string pos = vec("CameraPosition", "0", "0", "5"), focal = vec("CameraFocalPoint", "0", "0", "0");
    struct Bad {
        std::string text, expected;
    } cases[] = {
        {cameraError(focal), "view.pvcc: property CameraPosition: missing (required)"},
        {cameraError(pos), "view.pvcc: property CameraFocalPoint: missing (required)"},
        {cameraError(pos + focal, "Camera"), "view.pvcc: not a ParaView camera file: the root element is <Camera>"},
        {cameraError(vec("CameraPosition", "0", "x", "5") + focal), "property CameraPosition[1]: value \"x\" is not a finite number"},
        {cameraError(vec("CameraPosition", "0", "nan", "5") + focal), "CameraPosition[1]: value \"nan\" is not a finite number"},
        {cameraError(vec("CameraPosition", "0", "1e999", "5") + focal), "CameraPosition[1]: value \"1e999\""},
        {cameraError(vec("CameraPosition", "0", "1 ", "5") + focal), "CameraPosition[1]: value \"1 \""},
        {cameraError("<Property name=\"CameraPosition\"><Element index=\"0\" value=\"1\"/><Element index=\"1\" value=\"1\"/></Property>" + focal),
         "property CameraPosition: no Element with index 2 (expected 3 values)"},
        {cameraError("<Property name=\"CameraPosition\"><Element index=\"3\" value=\"1\"/></Property>" + focal),
         "property CameraPosition: Element index 3 out of range"},
        {cameraError("<Property name=\"CameraPosition\"><Element index=\"0\" value=\"1\"/><Element index=\"0\" value=\"1\"/></Property>" + focal),
         "property CameraPosition: Element index 0 given twice"},
        {cameraError("<Property name=\"CameraPosition\"><Element value=\"1\"/></Property>" + focal), "Element without an index attribute"},
        {cameraError("<Property name=\"CameraPosition\"><Element index=\"-1\" value=\"1\"/></Property>" + focal), "index -1 out of range"},
        {cameraError("<Property name=\"CameraPosition\"><Element index=\"0\"/></Property>" + focal), "Element without a value attribute"},
        {cameraError(pos + focal + one("CameraViewAngle", "0")), "property CameraViewAngle: must lie in (0, 180) degrees"},
        {cameraError(pos + focal + one("CameraParallelScale", "-1")), "property CameraParallelScale: must be > 0"},
        {cameraError(pos + focal + one("CameraParallelProjection", "2")), "property CameraParallelProjection: expected 0 or 1"},
        {cameraError(pos + focal + vec("CameraViewUp", "0", "0", "0")), "property CameraViewUp: must not be the zero vector"},
        {cameraError(pos + focal + vec("CameraViewUp", "0", "0", "2")), "property CameraViewUp: is parallel to the view direction"},
        {cameraError(vec("CameraPosition", "0", "0", "0") + focal), "property CameraFocalPoint: the eye (CameraPosition) is at the focal point"},
    };
    for (const auto& c : cases) EXPECT_NE(c.text.find(c.expected), std::string::npos) << "expected: " << c.expected << "\nmessage: " << c.text;

    auto errorOfText = [](const std::string& text) {
        try {
            parseParaViewCamera(text, "view.pvcc");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(errorOfText("").find("view.pvcc: byte 0: malformed XML"), std::string::npos);
    EXPECT_NE(errorOfText("<PVCameraConfiguration><Proxy><Property name=\"Camera").find("view.pvcc: byte"), std::string::npos);
    EXPECT_NE(errorOfText("<PVCameraConfiguration/>").find("no <Proxy> element"), std::string::npos);
    EXPECT_NE(errorOfText("{\"camera\": 1}").find("malformed XML"), std::string::npos);
    try {
        loadParaViewCamera("no-such-view.pvcc");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("no-such-view.pvcc: cannot open the camera file"), std::string::npos);
    }
    EXPECT_THROW(loadParaViewCamera(camerasDir()), InputError);
    EXPECT_THROW(loadParaViewCamera("/dev/zero"), InputError);
}

const std::string kTf = R"("transfer_function": {"color_points": [[0, 1, 1, 1]], "opacity_points": [[0, 1]]})";

TEST(SceneCamera, TakesParaViewsPropertyNames) {
    const Scene s = parseScene(R"({"camera": {"CameraPosition": [3, -4, 2.5], "CameraFocalPoint": [0.4, 0.4, 0.4],
        "CameraViewUp": [0, 0, 1], "CameraViewAngle": 24.5, "CameraParallelScale": 2, "CameraParallelProjection": 1}, )" + kTf + "}",
                               "s.json");
    const CameraSpec file = loadParaViewCamera(camerasDir() + "/perspective.pvcc");
    expectVec(s.camera.position, file.position.x, file.position.y, file.position.z);
    expectVec(s.camera.focalPoint, file.focalPoint.x, file.focalPoint.y, file.focalPoint.z);
    expectVec(s.camera.viewUp, file.viewUp.x, file.viewUp.y, file.viewUp.z);
    EXPECT_EQ(s.camera.viewAngleDeg, file.viewAngleDeg);
    EXPECT_TRUE(s.camera.parallel);
    EXPECT_EQ(s.camera.parallelScale, 2);
    // Mixed with ugvr's names, one name per value.
    const Scene m = parseScene(R"({"camera": {"position": [0, 0, 5], "CameraFocalPoint": [0, 0, 0], "parallel": true}, )" + kTf + "}", "m.json");
    EXPECT_TRUE(m.camera.parallel);
    EXPECT_TRUE(m.warnings.empty());
}

TEST(SceneCamera, OneValueUnderTwoNamesIsAnError) {
    auto error = [](const std::string& camera) {
        try {
            parseScene("{\"camera\": {" + camera + "}, " + kTf + "}", "s.json");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(error(R"("position": [0, 0, 5], "CameraPosition": [0, 0, 5], "focal_point": [0, 0, 0])")
                  .find("s.json: key camera.position: given twice, also as camera.CameraPosition"),
              std::string::npos);
    EXPECT_NE(error(R"("position": [0, 0, 5], "focal_point": [0, 0, 0], "view_angle_deg": 30, "CameraViewAngle": 30)")
                  .find("key camera.view_angle_deg: given twice, also as camera.CameraViewAngle"),
              std::string::npos);
    EXPECT_NE(error(R"("CameraPosition": [0, 0], "focal_point": [0, 0, 0])").find("key camera.CameraPosition: expected an array of 3"),
              std::string::npos);
    EXPECT_NE(error(R"("position": [0, 0, 5], "focal_point": [0, 0, 0], "CameraParallelProjection": 2)")
                  .find("key camera.CameraParallelProjection: expected 0, 1, true or false"),
              std::string::npos);
    EXPECT_NE(error(R"("position": [0, 0, 5], "focal_point": [0, 0, 0], "parallel": 1)").find("key camera.parallel: expected true or false"),
              std::string::npos);
    EXPECT_NE(error(R"("CameraPosition": [0, 0, 5])").find("key camera.focal_point: missing"), std::string::npos);
}

} // namespace
} // namespace ugvr
