// PNG output through libpng's simplified API, written to a temporary file in the target folder and renamed
// into place: an existing file is never left half-written or replaced by a failed run.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>

#include <fcntl.h>
#include <sys/stat.h>
#include <png.h>
#include <unistd.h>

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
    namespace fs = std::filesystem;
    const fs::path target(path);
    fs::path folder = target.parent_path();
    if (folder.empty()) folder = ".";
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) throw InputError(path + ": the output folder " + folder.string() + " does not exist");
    if (fs::is_directory(target, ec)) throw InputError(path + ": is a directory, expected a file name");
    // The finished file is renamed over the target: never over a device, a pipe or a socket (as root, renaming
    // over /dev/null would replace the device node).
    if (const fs::file_status st = fs::status(target, ec); fs::exists(st) && !fs::is_regular_file(st))
        throw InputError(path + ": is not a regular file (a device, a pipe or a socket), expected a file name");

    if (image.channels != 3 && image.channels != 4) throw InputError(path + ": an image of 3 or 4 channels expected");
    const bool alpha = image.channels == 4;
    std::string hidden = target.filename().string();  // not "." + ...: GCC 12 warns falsely there (-Wrestrict)
    hidden.insert(hidden.begin(), '.');
    hidden += ".tmp-XXXXXX";
    std::string tmp = (folder / hidden).string();
    const int fd = ::mkstemp(tmp.data());
    if (fd < 0) throw InputError(path + ": cannot create a temporary file in " + folder.string() + ": " + std::strerror(errno));
    FILE* f = ::fdopen(fd, "wb");
    if (!f) {
        ::close(fd);
        ::unlink(tmp.c_str());
        throw InputError(path + ": cannot write: " + std::strerror(errno));
    }
    png_image png;
    std::memset(&png, 0, sizeof png);
    png.version = PNG_IMAGE_VERSION;
    png.width = static_cast<png_uint_32>(image.width);
    png.height = static_cast<png_uint_32>(image.height);
    png.format = alpha ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB;
    const int ok = png_image_write_to_stdio(&png, f, 0, image.bytes.data(), 0, nullptr);
    std::string message = ok ? "" : png.message;
    png_image_free(&png);
    bool good = ok && std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
    const int saved = errno;
    if (std::fclose(f) != 0) good = false;
    if (!good) {
        ::unlink(tmp.c_str());
        throw InputError(path + ": writing the PNG failed: " + (message.empty() ? std::strerror(saved) : message));
    }
    // mkstemp makes the file 0600; give it the permissions a normal file would get.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::chmod(tmp.c_str(), 0666 & ~mask);
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const int e = errno;
        ::unlink(tmp.c_str());
        throw InputError(path + ": cannot rename the finished image into place: " + std::strerror(e));
    }
}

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
