#pragma once
// Where `ugvr render`'s finished frames go, chosen by the output's extension before any work: a PNG or JPEG
// file (name-0000.png, ... for several frames), an MP4 or WebM video, or one PNG on the standard output
// (`-o -`). A FrameWriter runs the chosen sink on a thread of its own behind a short queue, so that encoding
// and writing frame k overlap the rendering of frame k + 1.
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "ugvr/image.h"

namespace ugvr::cli {

enum class OutputKind { Png, Jpeg, Mp4, Webm, PngStdout };

struct OutputSettings {
    std::string path;  // "-": the standard output
    OutputKind kind = OutputKind::Png;
    int frames = 1;
    int quality = 90;  // JPEG
    int fps = 30, crf = -1;  // video; crf -1: the codec's default
};

// The kind of output `path` names: "-" or its extension (.png, .jpg/.jpeg, .mp4, .webm; any case). Anything else
// is a UsageError that lists what is known.
OutputKind outputKind(const std::string& path);
// What the summary line names: the file, the first of a series, or "standard output".
std::string outputDescription(const OutputSettings& out);

// Takes finished frames in order, 0, 1, ...; finish() after the last makes the output complete.
class FrameSink {
public:
    virtual ~FrameSink() = default;
    virtual void write(int frame, const Image8& image) = 0;
    virtual void finish() {}
};
// The sink for `out`, for frames of width x height (a video opens its encoder and temporary file here).
std::unique_ptr<FrameSink> makeFrameSink(const OutputSettings& out, int width, int height);

// A sink on its own thread. push() hands a frame over, waiting while `depth` frames wait already; an error of
// the writer thread (disk full, folder gone) is thrown by the next push() or by finish(), and the frames after
// it are dropped. Destroyed without finish() (an error elsewhere), it stops the thread and drops the sink, which
// removes any unfinished file.
class FrameWriter {
public:
    explicit FrameWriter(std::unique_ptr<FrameSink> sink, std::size_t depth = 2);
    ~FrameWriter();
    FrameWriter(const FrameWriter&) = delete;
    FrameWriter& operator=(const FrameWriter&) = delete;

    void push(Image8 frame);
    // Waits for the frames handed over, then completes the output (a video's index and rename). Throws the
    // writer's error.
    void finish();

private:
    void run();
    void rethrowLocked();

    std::unique_ptr<FrameSink> sink_;
    std::size_t depth_;
    std::deque<Image8> queue_;
    int nextFrame_ = 0;
    bool closed_ = false;
    std::exception_ptr error_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::thread thread_;
};

} // namespace ugvr::cli
