// See png_encoder.h. libpng reports errors through a callback that must not return: it jumps back here
// (setjmp/longjmp, libpng's documented way), and the error becomes a message.
#include "output/png_encoder.h"

#include <cerrno>
#include <csetjmp>
#include <cstring>
#include <new>

#include <png.h>
#include <zlib.h>

#include "ugvr/error.h"

namespace ugvr::output {

namespace {

// The encoder's settings. They are libpng's own fast choice (what PNG_IMAGE_FLAG_FAST of its simplified API
// sets, so the files are the same as with it): zlib level 3 (levels 1-3 use zlib's fast deflate, without the
// lazy matching of zlib's default, 6), no row filter (libpng's adaptive choice, PNG_ALL_FILTERS, tries every
// filter on every row: smaller files, more passes over each row), and zlib's default strategy (libpng's choice
// for unfiltered rows). PNG_FILTER_NONE, not PNG_NO_FILTERS: set before the
// header is written, 0 means "let libpng choose".
constexpr int kZlibLevel = 3;
constexpr int kZlibStrategy = Z_DEFAULT_STRATEGY;
constexpr int kRowFilters = PNG_FILTER_NONE;

// Where the bytes go: a file or memory; what went wrong.
struct Output {
    std::FILE* file = nullptr;
    std::vector<unsigned char>* bytes = nullptr;
    int writeErrno = 0;
    char message[256] = "";
};

Output& outputOf(png_structp png, bool io) {
    return *static_cast<Output*>(io ? png_get_io_ptr(png) : png_get_error_ptr(png));
}

void onWrite(png_structp png, png_bytep data, png_size_t n) {
    Output& out = outputOf(png, true);
    if (out.bytes) {
        try {
            out.bytes->insert(out.bytes->end(), data, data + n);
        } catch (const std::bad_alloc&) {
            png_error(png, "out of memory");
        }
        return;
    }
    if (std::fwrite(data, 1, n, out.file) != n) {
        out.writeErrno = errno;
        png_error(png, "write error");
    }
}

void onFlush(png_structp png) {
    Output& out = outputOf(png, true);
    if (out.file && std::fflush(out.file) != 0) {
        out.writeErrno = errno;
        png_error(png, "write error");
    }
}

void onError(png_structp png, png_const_charp message) {
    Output& out = outputOf(png, false);
    std::snprintf(out.message, sizeof out.message, "%s", message);
    png_longjmp(png, 1);
}

void onWarning(png_structp, png_const_charp) {}  // none expected for 8-bit RGB(A); nothing to tell the user

// Everything between setjmp and the last libpng call: no C++ object with a destructor lives here, so the
// longjmp skips nothing. Returns false with `out.message` set on failure.
bool encodeRows(png_structp png, png_infop info, const Image8& image, Output& out) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_set_write_fn(png, &out, onWrite, onFlush);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
                 image.channels == 4 ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_sRGB(png, info, PNG_sRGB_INTENT_PERCEPTUAL);  // the frames are sRGB-encoded (also gAMA and cHRM)
    png_set_filter(png, PNG_FILTER_TYPE_BASE, kRowFilters);
    png_set_compression_level(png, kZlibLevel);
    png_set_compression_strategy(png, kZlibStrategy);
    png_write_info(png, info);
    const std::size_t stride = static_cast<std::size_t>(image.width) * image.channels;
    for (int y = 0; y < image.height; ++y) png_write_row(png, image.bytes.data() + y * stride);
    png_write_end(png, info);
    return true;
}

std::string encode(const Image8& image, Output& out) {
    if (image.channels != 3 && image.channels != 4) return "an image of 3 or 4 channels expected";
    if (image.width < 1 || image.height < 1) return "an image of at least 1 x 1 pixels expected";
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &out, onError, onWarning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    const bool ok = info && encodeRows(png, info, image, out);
    png_destroy_write_struct(png ? &png : nullptr, info ? &info : nullptr);
    if (ok) return "";
    std::string message = out.message[0] ? out.message : "out of memory";
    if (out.writeErrno) message += std::string(" (") + std::strerror(out.writeErrno) + ")";
    return message;
}

} // namespace

std::string encodePngToFile(const Image8& image, std::FILE* file) {
    Output out;
    out.file = file;
    return encode(image, out);
}

std::vector<unsigned char> encodePngToMemory(const Image8& image) {
    std::vector<unsigned char> bytes;
    Output out;
    out.bytes = &bytes;
    const std::string error = encode(image, out);
    if (!error.empty()) throw InputError("encoding the PNG failed: " + error);
    return bytes;
}

} // namespace ugvr::output
