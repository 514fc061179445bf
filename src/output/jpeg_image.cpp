// JPEG output through libjpeg-turbo's libjpeg API, into an AtomicFile or memory. libjpeg reports errors through a
// callback that must not return: it jumps back here (setjmp/longjmp, as libjpeg's example.c does), and the
// error becomes an InputError with the temporary file removed.
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <jpeglib.h>

#include "output/atomic_file.h"
#include "ugvr/error.h"
#include "ugvr/image.h"

namespace ugvr {
namespace {

struct JpegError {
    jpeg_error_mgr mgr;
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX];
};

void onJpegError(j_common_ptr info) {
    auto* err = reinterpret_cast<JpegError*>(info->err);
    (*info->err->format_message)(info, err->message);
    std::longjmp(err->jump, 1);
}

// Everything between setjmp and the last libjpeg call: no C++ object with a destructor lives here, so the
// longjmp skips nothing. Writes to `out`, or without it into a buffer libjpeg allocates (`*memory`, `*memorySize`;
// the caller frees it, also after a failure). Returns false with `err.message` set on failure.
bool compress(std::FILE* out, unsigned char** memory, unsigned long* memorySize, const Image8& image, int quality,
              JpegError& err) {
    jpeg_compress_struct c;
    c.err = jpeg_std_error(&err.mgr);
    err.mgr.error_exit = onJpegError;
    if (setjmp(err.jump)) {
        jpeg_destroy_compress(&c);
        return false;
    }
    jpeg_create_compress(&c);
    if (out) jpeg_stdio_dest(&c, out);
    else jpeg_mem_dest(&c, memory, memorySize);
    c.image_width = static_cast<JDIMENSION>(image.width);
    c.image_height = static_cast<JDIMENSION>(image.height);
    c.input_components = 3;
    c.in_color_space = JCS_RGB;
    jpeg_set_defaults(&c);
    jpeg_set_quality(&c, quality, TRUE);
    // High qualities keep the chroma at full resolution: the thin edges of a rendering are coloured.
    if (quality >= 90)
        for (int k = 0; k < 3; ++k) c.comp_info[k].h_samp_factor = c.comp_info[k].v_samp_factor = 1;
    jpeg_start_compress(&c, TRUE);
    const std::size_t stride = static_cast<std::size_t>(image.width) * 3;
    while (c.next_scanline < c.image_height) {
        JSAMPROW row = const_cast<JSAMPROW>(image.bytes.data() + c.next_scanline * stride);
        jpeg_write_scanlines(&c, &row, 1);
    }
    jpeg_finish_compress(&c);
    jpeg_destroy_compress(&c);
    return true;
}

} // namespace

namespace {
void checkJpegInput(const std::string& name, const Image8& image, int quality) {
    if (image.channels != 3) throw InputError(name + ": JPEG holds RGB only (no alpha): write a .png for --alpha");
    if (quality < 1 || quality > 100) throw InputError(name + ": JPEG quality must lie in 1..100");
}
} // namespace

void writeJpeg(const std::string& path, const Image8& image, int quality) {
    checkJpegInput(path, image, quality);
    output::AtomicFile file(path);
    JpegError err{};
    if (!compress(file.stream(), nullptr, nullptr, image, quality, err))
        file.fail(std::string("writing the JPEG failed: ") + err.message);
    file.commit();
}

std::vector<unsigned char> encodeJpeg(const Image8& image, int quality) {
    checkJpegInput("JPEG", image, quality);
    unsigned char* buffer = nullptr;
    unsigned long size = 0;
    JpegError err{};
    const bool ok = compress(nullptr, &buffer, &size, image, quality, err);
    std::vector<unsigned char> bytes;
    if (ok) bytes.assign(buffer, buffer + size);
    std::free(buffer);
    if (!ok) throw InputError(std::string("JPEG: encoding failed: ") + err.message);
    return bytes;
}

} // namespace ugvr
