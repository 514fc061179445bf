// PNG output (the encoder and its settings: png_encoder.cpp), written through an AtomicFile (a temporary file in
// the target folder, fsynced and renamed into place): an existing file is never left half-written or replaced by
// a failed run. PNG input through libpng's simplified API.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include <png.h>

#include "output/atomic_file.h"
#include "output/png_encoder.h"
#include "ugvr/error.h"
#include "ugvr/image.h"

namespace ugvr {

std::array<double, 3> finalColor(const Rgba& p, const std::array<double, 3>& bg) {
    const double t = 1.0 - p.a;
    return {p.r + t * bg[0], p.g + t * bg[1], p.b + t * bg[2]};
}

namespace {
unsigned char toByte(double v) {
    v = std::clamp(v, 0.0, 1.0);
    return static_cast<unsigned char>(std::lround(v * 255.0));
}
} // namespace

Image8 toImage8(const Image& image, const std::array<double, 3>& background, bool alpha) {
    const int channels = alpha ? 4 : 3;
    Image8 frame(image.width, image.height, channels);
    std::vector<unsigned char>& bytes = frame.bytes;
    for (std::size_t i = 0; i < image.pixels.size(); ++i) {
        const Rgba& p = image.pixels[i];
        unsigned char* out = bytes.data() + i * channels;
        if (alpha) {
            const double a = std::clamp(double(p.a), 0.0, 1.0);
            const double inv = a > 0 ? 1.0 / a : 0.0;
            out[0] = toByte(p.r * inv);
            out[1] = toByte(p.g * inv);
            out[2] = toByte(p.b * inv);
            out[3] = toByte(a);
        } else {
            const auto c = finalColor(p, background);
            out[0] = toByte(c[0]);
            out[1] = toByte(c[1]);
            out[2] = toByte(c[2]);
        }
    }
    return frame;
}

void writePng(const std::string& path, const Image& image, const std::array<double, 3>& background, bool alpha) {
    writePng(path, toImage8(image, background, alpha));
}

void writePng(const std::string& path, const Image8& image) {
    output::AtomicFile file(path);
    const std::string error = output::encodePngToFile(image, file.stream());
    if (!error.empty()) file.fail("writing the PNG failed: " + error);
    file.commit();
}

std::vector<unsigned char> encodePng(const Image8& image) { return output::encodePngToMemory(image); }

Image8 readPng(const std::string& path) {
    png_image png;
    std::memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&png, path.c_str()))
        throw InputError(path + ": cannot read PNG: " + png.message);
    const bool alpha = (png.format & PNG_FORMAT_FLAG_ALPHA) != 0;
    png.format = alpha ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB;
    Image8 out;
    out.width = static_cast<int>(png.width);
    out.height = static_cast<int>(png.height);
    out.channels = alpha ? 4 : 3;
    out.bytes.resize(PNG_IMAGE_SIZE(png));
    if (!png_image_finish_read(&png, nullptr, out.bytes.data(), 0, nullptr)) {
        std::string m = png.message;
        png_image_free(&png);
        throw InputError(path + ": cannot read PNG: " + m);
    }
    return out;
}

ImageDifference compareImages(const Image& a, const Image& b, const std::array<double, 3>& background) {
    ImageDifference d;
    if (a.width != b.width || a.height != b.height) throw InputError("compareImages: the images differ in size");
    double sum = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
        const auto ca = finalColor(a.pixels[i], background), cb = finalColor(b.pixels[i], background);
        for (int c = 0; c < 3; ++c) {
            const double diff = std::fabs(ca[c] - cb[c]) * 255.0;
            sum += diff * diff;
            d.maxAbs = std::max(d.maxAbs, diff);
        }
    }
    const double n = 3.0 * static_cast<double>(a.pixels.size());
    d.rmse = n > 0 ? std::sqrt(sum / n) : 0;
    d.psnr = d.rmse > 0 ? 20.0 * std::log10(255.0 / d.rmse) : std::numeric_limits<double>::infinity();
    return d;
}

} // namespace ugvr
