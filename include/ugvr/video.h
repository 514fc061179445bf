#pragma once
// Video output: finished frames (Image8) encoded as H.264 in MP4 or VP9 in WebM through libavcodec and
// libavformat, pixel format yuv420p. The video is written to a hidden temporary file beside the target and
// renamed over it by finish(): a failed or interrupted run leaves no partial video under the final name.
// The encoder lives in a module of its own, libugvr_video.so, loaded the first time a video is asked for (a
// program that writes no video never loads FFmpeg's libraries); it is looked for beside the program or
// libugvr.so and in the installed <libdir>/ugvr/, or where the environment variable UGVR_VIDEO_MODULE says.
#include <memory>
#include <string>

#include "ugvr/image.h"

namespace ugvr {

enum class VideoCodec { H264, VP9 };  // .mp4, .webm

struct VideoOptions {
    int fps = 30;
    int crf = -1;  // constant quality (lower is better); -1: the codec's default (H.264 23, VP9 31)
};

// Loads the video encoder module now (the first VideoWriter does otherwise), so that a program can refuse a
// video output before its work. Throws InputError("output: ...") saying where the module was looked for.
void requireVideoEncoder(const std::string& output);

class VideoWriter {
public:
    // Opens the encoder and the temporary file for frames of width x height (odd sizes are padded to even
    // ones by repeating the last column or row: yuv420p halves the chroma). Throws InputError (also when the
    // encoder module cannot be loaded).
    VideoWriter(const std::string& path, VideoCodec codec, int width, int height, const VideoOptions& options);
    ~VideoWriter();  // without finish(): the temporary file is removed
    VideoWriter(const VideoWriter&) = delete;
    VideoWriter& operator=(const VideoWriter&) = delete;

    // Encodes the next frame (RGB or RGBA, alpha dropped; its size must be the one given above).
    void addFrame(const Image8& frame);
    // Flushes the encoder, writes the container's index, fsyncs and renames the file into place.
    void finish();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace ugvr
