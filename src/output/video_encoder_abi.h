#pragma once
// The interface between libugvr and its video encoder module (libugvr_video.so, src/output/video_encoder_module.cpp),
// which holds everything that needs FFmpeg's libraries. The module is loaded with dlopen only when a video is
// asked for (src/output/video_module.cpp), so that ugvr and libugvr.so start without libavcodec, libavformat
// and what they pull in. A C interface: no C++ object or exception crosses it; errors come back as text.
#include <cstddef>

extern "C" {

// Changed whenever a function's meaning or the table's layout changes: a module of another version is refused.
#define UGVR_VIDEO_ABI_VERSION 1
#define UGVR_VIDEO_ENTRY_POINT "ugvr_video_encoder_api"

enum UgvrVideoCodec { UGVR_VIDEO_H264 = 0, UGVR_VIDEO_VP9 = 1 };  // in MP4, in WebM

struct UgvrVideoEncoder;  // opaque: one open video file

struct UgvrVideoApi {
    int abiVersion;  // UGVR_VIDEO_ABI_VERSION
    // Opens the encoder and the container on the file `path` (created and later renamed by the caller), for
    // frames of width x height (odd sizes padded to even ones), `fps` frames per second, constant quality
    // `crf` (-1: the codec's default). Returns null with a message in `error` (NUL-terminated, errorSize bytes).
    UgvrVideoEncoder* (*open)(const char* path, int codec, int width, int height, int fps, int crf, char* error,
                              std::size_t errorSize);
    // Encodes one frame of width x height pixels of `channels` (3: RGB, 4: RGBA, alpha dropped) bytes each,
    // rows top to bottom without padding. Returns 0, or -1 with a message in `error`.
    int (*addFrame)(UgvrVideoEncoder* encoder, const unsigned char* pixels, int channels, char* error, std::size_t errorSize);
    // Flushes the encoder, writes the container's index and closes the file. Returns 0, or -1 with a message.
    int (*finish)(UgvrVideoEncoder* encoder, char* error, std::size_t errorSize);
    // Frees the encoder (after finish() or instead of it); the file is left for the caller to remove.
    void (*close)(UgvrVideoEncoder* encoder);
};

// The module's one exported symbol.
typedef const UgvrVideoApi* (*UgvrVideoEntryPoint)(void);

}  // extern "C"
