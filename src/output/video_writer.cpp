// VideoWriter: the video encoder module (video_module.h) writing into an AtomicFile's temporary name, renamed
// into place by finish().
#include "ugvr/video.h"

#include <string>

#include "output/atomic_file.h"
#include "output/video_module.h"
#include "ugvr/error.h"

namespace ugvr {

struct VideoWriter::Impl {
    output::AtomicFile file;
    const UgvrVideoApi& api;
    UgvrVideoEncoder* encoder = nullptr;
    int width, height;
    char error[512] = {};

    Impl(const std::string& path, const UgvrVideoApi& module, int w, int h) : file(path), api(module), width(w), height(h) {}
    ~Impl() {
        if (encoder) api.close(encoder);
    }
    Impl(const Impl&) = delete;
    Impl& operator=(const Impl&) = delete;

    // The encoder closed and the temporary file removed, then InputError("path: what").
    [[noreturn]] void fail(const std::string& what) {
        if (encoder) api.close(encoder);
        encoder = nullptr;
        file.fail(what);
    }
    [[noreturn]] void fail() { fail(error); }  // with the encoder's message
};

void requireVideoEncoder(const std::string& output) { (void)output::videoModule(output); }

VideoWriter::VideoWriter(const std::string& path, VideoCodec codec, int width, int height, const VideoOptions& options) {
    if (width < 1 || height < 1) throw InputError(path + ": a video frame must be at least 1 x 1");
    if (options.fps < 1 || options.fps > 1000) throw InputError(path + ": frames per second must lie in 1..1000");
    const UgvrVideoApi& api = output::videoModule(path);
    impl_ = std::make_unique<Impl>(path, api, width, height);
    Impl& m = *impl_;
    m.encoder = api.open(m.file.tempPath().c_str(), codec == VideoCodec::H264 ? UGVR_VIDEO_H264 : UGVR_VIDEO_VP9, width,
                         height, options.fps, options.crf, m.error, sizeof m.error);
    if (!m.encoder) m.fail();
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::addFrame(const Image8& image) {
    Impl& m = *impl_;
    if (!m.encoder) throw InputError(m.file.path() + ": the video has failed or is finished");
    if (image.width != m.width || image.height != m.height || (image.channels != 3 && image.channels != 4))
        m.fail("a video frame of " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                    " pixels, expected " + std::to_string(m.width) + " x " + std::to_string(m.height));
    if (m.api.addFrame(m.encoder, image.bytes.data(), image.channels, m.error, sizeof m.error) != 0) m.fail();
}

void VideoWriter::finish() {
    Impl& m = *impl_;
    if (!m.encoder) throw InputError(m.file.path() + ": the video has failed or is finished");
    if (m.api.finish(m.encoder, m.error, sizeof m.error) != 0) m.fail();
    m.api.close(m.encoder);
    m.encoder = nullptr;
    m.file.commit();
}

} // namespace ugvr
