// ParaView camera files (.pvcc), read with pugixml: the Property elements of the one Proxy under
// <PVCameraConfiguration>, each with its Element children (index, value). Properties ugvr has no use for
// (CenterOfRotation, RotationFactor, ...) are skipped, as ParaView skips what a proxy does not have.
#include "ugvr/paraview_camera.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

#include <pugixml.hpp>

#include "small_text_file.h"
#include "ugvr/error.h"

namespace ugvr {
namespace {

constexpr std::size_t kMaxCameraFileBytes = 4u << 20;  // a .pvcc is about 2 KB

class CameraReader {
public:
    explicit CameraReader(std::string name) : name_(std::move(name)) {}

    [[noreturn]] void fail(const std::string& what) const { throw InputError(name_ + ": " + what); }
    [[noreturn]] void fail(const std::string& property, const std::string& what) const {
        throw InputError(name_ + ": property " + property + ": " + what);
    }

    // The property's values in index order; its Element children must give each index 0..count-1 once.
    std::vector<double> values(pugi::xml_node property, const std::string& name, std::size_t count) const {
        std::vector<std::optional<double>> out(count);
        for (pugi::xml_node e : property.children("Element")) {
            const auto index = integerAttribute(e, "index", name);
            if (index < 0 || static_cast<std::size_t>(index) >= count)
                fail(name, "Element index " + std::to_string(index) + " out of range (expected " + std::to_string(count) +
                               " values)");
            if (out[index]) fail(name, "Element index " + std::to_string(index) + " given twice");
            out[index] = number(e.attribute("value"), name + "[" + std::to_string(index) + "]");
        }
        std::vector<double> v;
        for (std::size_t i = 0; i < count; ++i) {
            if (!out[i]) fail(name, "no Element with index " + std::to_string(i) + " (expected " + std::to_string(count) + " values)");
            v.push_back(*out[i]);
        }
        return v;
    }

private:
    double number(pugi::xml_attribute a, const std::string& what) const {
        if (!a) fail(what, "Element without a value attribute");
        const char* text = a.value();
        char* end = nullptr;
        errno = 0;
        const double d = std::strtod(text, &end);
        if (end == text || *end != '\0' || errno == ERANGE || !std::isfinite(d))
            fail(what, "value \"" + std::string(text) + "\" is not a finite number");
        return d;
    }
    long long integerAttribute(pugi::xml_node e, const char* attr, const std::string& what) const {
        const pugi::xml_attribute a = e.attribute(attr);
        if (!a) fail(what, std::string("Element without an ") + attr + " attribute");
        const char* text = a.value();
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(text, &end, 10);
        if (end == text || *end != '\0' || errno == ERANGE)
            fail(what, std::string(attr) + " \"" + text + "\" is not an integer");
        return v;
    }

    std::string name_;
};

Vec3 vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

// What makes no view, named by the file's properties (validateScene checks the same on the scene).
void checkGeometry(const CameraReader& r, const CameraSpec& c) {
    for (const Vec3* v : {&c.position, &c.focalPoint, &c.viewUp})
        for (int k = 0; k < 3; ++k)
            if (!(std::fabs((*v)[k]) <= 1e150)) r.fail("coordinates must lie within +-1e150");
    const Vec3 view = c.focalPoint - c.position;
    const double dist = length(view), upLen = length(c.viewUp);
    if (!(dist > 1e-12 * std::max({1.0, length(c.position), length(c.focalPoint)})))
        r.fail("CameraFocalPoint", "the eye (CameraPosition) is at the focal point");
    if (!(upLen > 0)) r.fail("CameraViewUp", "must not be the zero vector");
    if (!(length(cross((1.0 / dist) * view, (1.0 / upLen) * c.viewUp)) > 1e-9))
        r.fail("CameraViewUp", "is parallel to the view direction");
}

} // namespace

CameraSpec parseParaViewCamera(const std::string& text, const std::string& name) {
    const CameraReader r(name);
    pugi::xml_document doc;
    const pugi::xml_parse_result parsed = doc.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_utf8);
    if (!parsed)
        throw errorAtByte(name, static_cast<std::uint64_t>(parsed.offset), std::string("malformed XML: ") + parsed.description());
    const pugi::xml_node root = doc.document_element();
    if (std::strcmp(root.name(), "PVCameraConfiguration") != 0)
        r.fail("not a ParaView camera file: the root element is <" + std::string(root.name()) +
               ">, expected <PVCameraConfiguration>");
    const pugi::xml_node proxy = root.child("Proxy");
    if (!proxy) r.fail("no <Proxy> element in <PVCameraConfiguration>");

    CameraSpec cam;
    bool havePosition = false, haveFocal = false;
    for (pugi::xml_node p : proxy.children("Property")) {
        const std::string prop = p.attribute("name").value();
        if (prop == "CameraPosition") {
            cam.position = vec3(r.values(p, prop, 3));
            havePosition = true;
        } else if (prop == "CameraFocalPoint") {
            cam.focalPoint = vec3(r.values(p, prop, 3));
            haveFocal = true;
        } else if (prop == "CameraViewUp") {
            cam.viewUp = vec3(r.values(p, prop, 3));
        } else if (prop == "CameraViewAngle") {
            cam.viewAngleDeg = r.values(p, prop, 1)[0];
            if (!(cam.viewAngleDeg > 0 && cam.viewAngleDeg < 180)) r.fail(prop, "must lie in (0, 180) degrees");
        } else if (prop == "CameraParallelScale") {
            cam.parallelScale = r.values(p, prop, 1)[0];
            if (!(cam.parallelScale > 0)) r.fail(prop, "must be > 0");
        } else if (prop == "CameraParallelProjection") {
            const double v = r.values(p, prop, 1)[0];
            if (v != 0 && v != 1) r.fail(prop, "expected 0 or 1");
            cam.parallel = v == 1;
        }
    }
    if (!havePosition) r.fail("CameraPosition", "missing (required)");
    if (!haveFocal) r.fail("CameraFocalPoint", "missing (required)");
    checkGeometry(r, cam);
    return cam;
}

CameraSpec loadParaViewCamera(const std::string& path) {
    static const std::string tooLarge = "larger than " + std::to_string(kMaxCameraFileBytes >> 20) +
                                        " MiB; a ParaView camera file (.pvcc) is a few kilobytes";
    const detail::SmallTextFile file{"a ParaView camera file (.pvcc)", "camera file", kMaxCameraFileBytes, tooLarge.c_str()};
    return parseParaViewCamera(detail::readSmallTextFile(path, file), path);
}

namespace {

std::string fullPrecision(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", v);
    return text;
}

std::string propertyXml(const std::string& name, const std::vector<double>& values) {
    std::string xml = "    <Property name=\"" + name + "\" id=\"1." + name + "\" number_of_elements=\"" +
                      std::to_string(values.size()) + "\">\n";
    for (std::size_t i = 0; i < values.size(); ++i)
        xml += "      <Element index=\"" + std::to_string(i) + "\" value=\"" + fullPrecision(values[i]) + "\"/>\n";
    return xml + "    </Property>\n";
}

} // namespace

std::string paraViewCameraXml(const CameraSpec& c) {
    std::string xml = "<?xml version=\"1.0\"?>\n"
                      "<PVCameraConfiguration description=\"ParaView camera configuration\" version=\"1.0\">\n"
                      "  <Proxy group=\"views\" type=\"RenderView\" id=\"1\" servers=\"21\">\n";
    const auto vec = [](const Vec3& v) { return std::vector<double>{v.x, v.y, v.z}; };
    xml += propertyXml("CameraPosition", vec(c.position));
    xml += propertyXml("CameraFocalPoint", vec(c.focalPoint));
    xml += propertyXml("CameraViewUp", vec(c.viewUp));
    xml += propertyXml("CenterOfRotation", vec(c.focalPoint));
    xml += propertyXml("CameraViewAngle", {c.viewAngleDeg});
    xml += propertyXml("CameraParallelScale", {c.parallelScale});
    xml += propertyXml("CameraParallelProjection", {c.parallel ? 1.0 : 0.0});
    return xml + "  </Proxy>\n</PVCameraConfiguration>\n";
}

} // namespace ugvr
