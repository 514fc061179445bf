// H.264/MP4 and VP9/WebM through libavcodec, libavformat and libswscale (FFmpeg's libraries as Debian ships
// them), into an AtomicFile's temporary name, renamed into place by finish().
#include "ugvr/video.h"

#include <algorithm>
#include <cstring>
#include <string>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "output/atomic_file.h"
#include "ugvr/error.h"

namespace ugvr {

namespace {
std::string avError(int code) {
    char buf[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(code, buf, sizeof buf);
    return buf;
}
} // namespace

struct VideoWriter::Impl {
    output::AtomicFile file;
    int width, height;          // of the frames given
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
    bool headerWritten = false;

    Impl(const std::string& path, int w, int h)
        : file(path), width(w), height(h), codedWidth(w + (w & 1)), codedHeight(h + (h & 1)) {}

    ~Impl() {
        sws_freeContext(sws);
        av_packet_free(&packet);
        av_frame_free(&frame);
        avcodec_free_context(&codec);
        if (format) {
            if (format->pb) avio_closep(&format->pb);
            avformat_free_context(format);
        }
    }

    [[noreturn]] void fail(const std::string& what, int code) { file.fail(what + ": " + avError(code)); }

    void open(VideoCodec kind, const VideoOptions& opt);
    void send(AVFrame* f);
    void convert(const Image8& image);
};

void VideoWriter::Impl::open(VideoCodec kind, const VideoOptions& opt) {
    av_log_set_level(AV_LOG_ERROR);  // the encoders' banners would fill stderr; errors still show
    const bool h264 = kind == VideoCodec::H264;
    int rc = avformat_alloc_output_context2(&format, nullptr, h264 ? "mp4" : "webm", file.tempPath().c_str());
    if (rc < 0 || !format) fail("cannot set up the video container", rc);
    const AVCodec* enc = avcodec_find_encoder_by_name(h264 ? "libx264" : "libvpx-vp9");
    if (!enc) enc = avcodec_find_encoder(h264 ? AV_CODEC_ID_H264 : AV_CODEC_ID_VP9);
    if (!enc) file.fail(std::string("this libavcodec has no ") + (h264 ? "H.264" : "VP9") + " encoder");
    stream = avformat_new_stream(format, nullptr);
    codec = avcodec_alloc_context3(enc);
    frame = av_frame_alloc();
    packet = av_packet_alloc();
    if (!stream || !codec || !frame || !packet) file.fail("out of memory setting up the video encoder");
    codec->width = codedWidth;
    codec->height = codedHeight;
    codec->pix_fmt = AV_PIX_FMT_YUV420P;
    codec->time_base = AVRational{1, opt.fps};
    codec->framerate = AVRational{opt.fps, 1};
    codec->gop_size = std::max(1, opt.fps * 2);  // a key frame every two seconds, for seeking
    // BT.601 limited range: what swscale converts to by default and what players assume without a tag.
    codec->color_range = AVCOL_RANGE_MPEG;
    codec->colorspace = AVCOL_SPC_SMPTE170M;
    if (format->oformat->flags & AVFMT_GLOBALHEADER) codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    const int crf = opt.crf >= 0 ? opt.crf : (h264 ? 23 : 31);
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
    if ((rc = avio_open(&format->pb, file.tempPath().c_str(), AVIO_FLAG_WRITE)) < 0) fail("cannot open the video file", rc);
    if ((rc = avformat_write_header(format, nullptr)) < 0) fail("cannot write the video header", rc);
    headerWritten = true;
    frame->format = codec->pix_fmt;
    frame->width = codedWidth;
    frame->height = codedHeight;
    if ((rc = av_frame_get_buffer(frame, 0)) < 0) fail("out of memory for a video frame", rc);
}

// One frame (or nullptr: the end) into the encoder, and every packet it has ready into the file.
void VideoWriter::Impl::send(AVFrame* f) {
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

void VideoWriter::Impl::convert(const Image8& image) {
    const int c = image.channels;
    const unsigned char* src = image.bytes.data();
    if (codedWidth != width || codedHeight != height) {
        // Repeat the last column and row: the padding looks like the edge, not like a black line.
        padded.resize(static_cast<std::size_t>(codedWidth) * codedHeight * c);
        for (int j = 0; j < codedHeight; ++j) {
            const unsigned char* row = src + static_cast<std::size_t>(std::min(j, height - 1)) * width * c;
            unsigned char* out = padded.data() + static_cast<std::size_t>(j) * codedWidth * c;
            std::memcpy(out, row, static_cast<std::size_t>(width) * c);
            if (codedWidth != width) std::memcpy(out + static_cast<std::size_t>(width) * c, row + static_cast<std::size_t>(width - 1) * c, c);
        }
        src = padded.data();
    }
    if (!sws || swsChannels != c) {
        sws_freeContext(sws);
        sws = sws_getContext(codedWidth, codedHeight, c == 4 ? AV_PIX_FMT_RGBA : AV_PIX_FMT_RGB24, codedWidth, codedHeight,
                             AV_PIX_FMT_YUV420P, SWS_BICUBIC | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INP, nullptr, nullptr, nullptr);
        swsChannels = c;
        if (!sws) file.fail("cannot set up the RGB to YUV conversion");
    }
    int rc = av_frame_make_writable(frame);
    if (rc < 0) fail("out of memory for a video frame", rc);
    const uint8_t* planes[1] = {src};
    const int strides[1] = {codedWidth * c};
    sws_scale(sws, planes, strides, 0, codedHeight, frame->data, frame->linesize);
}

VideoWriter::VideoWriter(const std::string& path, VideoCodec codec, int width, int height, const VideoOptions& options) {
    if (width < 1 || height < 1) throw InputError(path + ": a video frame must be at least 1 x 1");
    if (options.fps < 1 || options.fps > 1000) throw InputError(path + ": frames per second must lie in 1..1000");
    impl_ = std::make_unique<Impl>(path, width, height);
    impl_->open(codec, options);
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::addFrame(const Image8& image) {
    Impl& m = *impl_;
    if (image.width != m.width || image.height != m.height || (image.channels != 3 && image.channels != 4))
        m.file.fail("a video frame of " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                    " pixels, expected " + std::to_string(m.width) + " x " + std::to_string(m.height));
    m.convert(image);
    m.frame->pts = m.nextPts++;
    m.send(m.frame);
}

void VideoWriter::finish() {
    Impl& m = *impl_;
    m.send(nullptr);
    const int rc = av_write_trailer(m.format);
    if (rc < 0) m.fail("writing the video's index failed", rc);
    if (m.format->pb) {
        avio_flush(m.format->pb);
        const int err = m.format->pb->error;
        const int closed = avio_closep(&m.format->pb);
        if (err < 0 || closed < 0) m.fail("writing the video failed", err < 0 ? err : closed);
    }
    m.file.commit();
}

} // namespace ugvr
