// 8-bit images to PNG and JPEG through the library's encoders (atomic writes, as `ugvr render` writes them).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "ugvr/image.h"

namespace ugvr::python {
namespace {

using Bytes = py::array_t<std::uint8_t, py::array::c_style>;

// (H, W, 3) or (H, W, 4) uint8, checked by the Python side.
Image8 image8(const Bytes& a) {
    Image8 img(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)), static_cast<int>(a.shape(2)));
    std::copy(a.data(), a.data() + a.size(), img.bytes.begin());
    return img;
}

} // namespace

void bindImage(py::module_& m) {
    m.def("write_png", [](const Bytes& a, const std::string& path) {
        const Image8 img = image8(a);
        py::gil_scoped_release release;
        writePng(path, img);
    });
    m.def("write_jpeg", [](const Bytes& a, const std::string& path, int quality) {
        const Image8 img = image8(a);
        py::gil_scoped_release release;
        writeJpeg(path, img, quality);
    });
    m.def("encode_png", [](const Bytes& a) {
        const std::vector<unsigned char> bytes = encodePng(image8(a));
        return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    });
    m.def("to_image8", [](const py::array_t<float, py::array::c_style>& rgba, const std::array<double, 3>& background, bool alpha) {
        Image img(static_cast<int>(rgba.shape(1)), static_cast<int>(rgba.shape(0)));
        std::memcpy(static_cast<void*>(img.pixels.data()), rgba.data(), img.pixels.size() * sizeof(Rgba));
        const Image8 out = toImage8(img, background, alpha);
        py::array_t<std::uint8_t> arr({out.height, out.width, out.channels});
        std::memcpy(arr.mutable_data(), out.bytes.data(), out.bytes.size());
        return arr;
    });
}

} // namespace ugvr::python
