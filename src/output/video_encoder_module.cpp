// libugvr_video.so: H.264/MP4 and VP9/WebM through libavcodec, libavformat and libswscale (FFmpeg's libraries
// as Debian ships them), behind the C interface of video_encoder_abi.h. libugvr loads it on demand; it knows
// nothing of libugvr (the caller creates, fsyncs and renames the file). Errors inside are exceptions, turned
// into the interface's messages at its edge.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <new>
#include <stdexcept>
#include <memory>
#include <string>
#include <vector>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "output/video_encoder_abi.h"

// Only the entry point is visible outside the module (CMake: hidden visibility).
namespace ugvr_video {
namespace {

// An error of the encoder: its message goes back through the interface.
struct Failure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

std::string avError(int code) {
    char buf[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(code, buf, sizeof buf);
    return buf;
}

struct Encoder {
    std::string path;
    int width, height;            // of the frames given
    int codedWidth, codedHeight;  // even
    AVFormatContext* format = nullptr;
    AVCodecContext* codec = nullptr;
    AVStream* stream = nullptr;
    AVFrame* frame = nullptr;
    AVPacket* packet = nullptr;
    SwsContext* sws = nullptr;
    int swsChannels = 0;
    std::vector<unsigned char> padded;  // the frame padded to even size, when it is odd
    long long nextPts = 0;

    Encoder(const char* p, int w, int h) : path(p), width(w), height(h), codedWidth(w + (w & 1)), codedHeight(h + (h & 1)) {}
    ~Encoder() {
        sws_freeContext(sws);
        av_packet_free(&packet);
        av_frame_free(&frame);
        avcodec_free_context(&codec);
        if (format) {
            if (format->pb) avio_closep(&format->pb);
            avformat_free_context(format);
        }
    }
    Encoder(const Encoder&) = delete;
    Encoder& operator=(const Encoder&) = delete;

    [[noreturn]] static void fail(const std::string& what) { throw Failure(what); }
    [[noreturn]] static void fail(const std::string& what, int code) { throw Failure(what + ": " + avError(code)); }

    void open(bool h264, int fps, int crfOption);
    void addFrame(const unsigned char* pixels, int channels);
    void finish();

private:
    void send(AVFrame* f);
    const unsigned char* padToEven(const unsigned char* pixels, int c);
    void convert(const unsigned char* pixels, int c);
};

void Encoder::open(bool h264, int fps, int crfOption) {
    av_log_set_level(AV_LOG_ERROR);  // the encoders' banners would fill stderr; errors still show
    int rc = avformat_alloc_output_context2(&format, nullptr, h264 ? "mp4" : "webm", path.c_str());
    if (rc < 0 || !format) fail("cannot set up the video container", rc);
    const AVCodec* enc = avcodec_find_encoder_by_name(h264 ? "libx264" : "libvpx-vp9");
    if (!enc) enc = avcodec_find_encoder(h264 ? AV_CODEC_ID_H264 : AV_CODEC_ID_VP9);
    if (!enc) fail(std::string("this libavcodec has no ") + (h264 ? "H.264" : "VP9") + " encoder");
    stream = avformat_new_stream(format, nullptr);
    codec = avcodec_alloc_context3(enc);
    frame = av_frame_alloc();
    packet = av_packet_alloc();
    if (!stream || !codec || !frame || !packet) fail("out of memory setting up the video encoder");
    codec->width = codedWidth;
    codec->height = codedHeight;
    codec->pix_fmt = AV_PIX_FMT_YUV420P;
    codec->time_base = AVRational{1, fps};
    codec->framerate = AVRational{fps, 1};
    codec->gop_size = std::max(1, fps * 2);  // a key frame every two seconds, for seeking
    // BT.601 limited range: what swscale converts to by default and what players assume without a tag.
    codec->color_range = AVCOL_RANGE_MPEG;
    codec->colorspace = AVCOL_SPC_SMPTE170M;
    if (format->oformat->flags & AVFMT_GLOBALHEADER) codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    const int crf = crfOption >= 0 ? crfOption : (h264 ? 23 : 31);
    av_opt_set_int(codec->priv_data, "crf", crf, 0);
    if (h264) {
        av_opt_set(codec->priv_data, "preset", "medium", 0);
    } else {
        codec->bit_rate = 0;  // with crf: constant quality
        av_opt_set(codec->priv_data, "deadline", "good", 0);
        av_opt_set_int(codec->priv_data, "cpu-used", 4, 0);  // libvpx's documented faster "good" setting
        av_opt_set_int(codec->priv_data, "row-mt", 1, 0);
    }
    if ((rc = avcodec_open2(codec, enc, nullptr)) < 0) fail("cannot open the video encoder", rc);
    if ((rc = avcodec_parameters_from_context(stream->codecpar, codec)) < 0) fail("cannot set up the video stream", rc);
    stream->time_base = codec->time_base;
    stream->avg_frame_rate = codec->framerate;
    if ((rc = avio_open(&format->pb, path.c_str(), AVIO_FLAG_WRITE)) < 0) fail("cannot open the video file", rc);
    if ((rc = avformat_write_header(format, nullptr)) < 0) fail("cannot write the video header", rc);
    frame->format = codec->pix_fmt;
    frame->width = codedWidth;
    frame->height = codedHeight;
    if ((rc = av_frame_get_buffer(frame, 0)) < 0) fail("out of memory for a video frame", rc);
}

// One frame (or nullptr: the end) into the encoder, and every packet it has ready into the file.
void Encoder::send(AVFrame* f) {
    int rc = avcodec_send_frame(codec, f);
    if (rc < 0) fail("video encoding failed", rc);
    while ((rc = avcodec_receive_packet(codec, packet)) >= 0) {
        av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
        packet->stream_index = stream->index;
        rc = av_interleaved_write_frame(format, packet);
        if (rc < 0) fail("writing the video failed", rc);
    }
    if (rc != AVERROR(EAGAIN) && rc != AVERROR_EOF) fail("video encoding failed", rc);
}

// The frame itself, or a copy padded to the even coded size.
const unsigned char* Encoder::padToEven(const unsigned char* src, int c) {
    if (codedWidth == width && codedHeight == height) return src;
    // Repeat the last column and row: the padding looks like the edge, not like a black line.
    padded.resize(static_cast<std::size_t>(codedWidth) * codedHeight * c);
    for (int j = 0; j < codedHeight; ++j) {
        const unsigned char* row = src + static_cast<std::size_t>(std::min(j, height - 1)) * width * c;
        unsigned char* out = padded.data() + static_cast<std::size_t>(j) * codedWidth * c;
        std::memcpy(out, row, static_cast<std::size_t>(width) * c);
        if (codedWidth != width) std::memcpy(out + static_cast<std::size_t>(width) * c, row + static_cast<std::size_t>(width - 1) * c, c);
    }
    return padded.data();
}

void Encoder::convert(const unsigned char* pixels, int c) {
    const unsigned char* src = padToEven(pixels, c);
    if (!sws || swsChannels != c) {
        sws_freeContext(sws);
        sws = sws_getContext(codedWidth, codedHeight, c == 4 ? AV_PIX_FMT_RGBA : AV_PIX_FMT_RGB24, codedWidth, codedHeight,
                             AV_PIX_FMT_YUV420P, SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INP, nullptr, nullptr, nullptr);
        swsChannels = c;
        if (!sws) fail("cannot set up the RGB to YUV conversion");
    }
    int rc = av_frame_make_writable(frame);
    if (rc < 0) fail("out of memory for a video frame", rc);
    const uint8_t* planes[1] = {src};
    const int strides[1] = {codedWidth * c};
    sws_scale(sws, planes, strides, 0, codedHeight, frame->data, frame->linesize);
}

void Encoder::addFrame(const unsigned char* pixels, int channels) {
    if (channels != 3 && channels != 4) fail("a video frame of 3 or 4 channels expected");
    convert(pixels, channels);
    frame->pts = nextPts++;
    send(frame);
}

void Encoder::finish() {
    send(nullptr);
    const int rc = av_write_trailer(format);
    if (rc < 0) fail("writing the video's index failed", rc);
    if (format->pb) {
        avio_flush(format->pb);
        const int err = format->pb->error;
        const int closed = avio_closep(&format->pb);
        if (err < 0 || closed < 0) fail("writing the video failed", err < 0 ? err : closed);
    }
}

// Runs `f`, turning what it throws into the interface's message; returns whether it succeeded.
template <class F>
bool guarded(char* error, std::size_t size, F&& f) noexcept {
    const char* what = "unknown error in the video encoder";
    std::string message;
    try {
        f();
        return true;
    } catch (const std::bad_alloc&) {
        what = "out of memory in the video encoder";
    } catch (const std::exception& e) {
        try {
            message = e.what();
            what = message.c_str();
        } catch (...) {
        }
    } catch (...) {
    }
    if (error && size > 0) std::snprintf(error, size, "%s", what);
    return false;
}

UgvrVideoEncoder* openEncoder(const char* path, int codec, int width, int height, int fps, int crf, char* error,
                              std::size_t size) {
    Encoder* made = nullptr;
    const bool ok = guarded(error, size, [&] {
        if (codec != UGVR_VIDEO_H264 && codec != UGVR_VIDEO_VP9) Encoder::fail("unknown video codec");
        if (width < 1 || height < 1 || fps < 1) Encoder::fail("bad video size or frame rate");
        auto e = std::make_unique<Encoder>(path, width, height);
        e->open(codec == UGVR_VIDEO_H264, fps, crf);
        made = e.release();
    });
    return ok ? reinterpret_cast<UgvrVideoEncoder*>(made) : nullptr;
}

int addFrame(UgvrVideoEncoder* e, const unsigned char* pixels, int channels, char* error, std::size_t size) {
    return guarded(error, size, [&] { reinterpret_cast<Encoder*>(e)->addFrame(pixels, channels); }) ? 0 : -1;
}

int finishEncoder(UgvrVideoEncoder* e, char* error, std::size_t size) {
    return guarded(error, size, [&] { reinterpret_cast<Encoder*>(e)->finish(); }) ? 0 : -1;
}

void closeEncoder(UgvrVideoEncoder* e) { delete reinterpret_cast<Encoder*>(e); }

const UgvrVideoApi kApi{UGVR_VIDEO_ABI_VERSION, openEncoder, addFrame, finishEncoder, closeEncoder};

} // namespace
} // namespace ugvr_video

extern "C" __attribute__((visibility("default"))) const UgvrVideoApi* ugvr_video_encoder_api(void) { return &ugvr_video::kApi; }
