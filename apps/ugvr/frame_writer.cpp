#include "frame_writer.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "output_files.h"
#include "ugvr/error.h"
#include "ugvr/video.h"

namespace ugvr::cli {

OutputKind outputKind(const std::string& path) {
    if (path == "-") return OutputKind::PngStdout;
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == ".png") return OutputKind::Png;
    if (ext == ".jpg" || ext == ".jpeg") return OutputKind::Jpeg;
    if (ext == ".mp4") return OutputKind::Mp4;
    if (ext == ".webm") return OutputKind::Webm;
    throw UsageError("output " + path + ": " + (ext.empty() ? "no extension" : "unknown extension " + ext) +
                     ": expected .png, .jpg (or .jpeg), .mp4, .webm, or - for a PNG on the standard output");
}

std::string outputDescription(const OutputSettings& out) {
    switch (out.kind) {
    case OutputKind::PngStdout: return "standard output";
    case OutputKind::Mp4:
    case OutputKind::Webm: return out.path;
    default: return framePath(out.path, 0, out.frames);
    }
}

namespace {

// One image file per frame, each written whole (temporary file, fsync, rename) by the library's encoder.
class ImageSeries final : public FrameSink {
public:
    explicit ImageSeries(const OutputSettings& out) : out_(out) {}
    void write(int frame, const Image8& image) override {
        const std::string path = framePath(out_.path, frame, out_.frames);
        if (out_.kind == OutputKind::Jpeg) writeJpeg(path, image, out_.quality);
        else writePng(path, image);
    }

private:
    OutputSettings out_;
};

class Video final : public FrameSink {
public:
    Video(const OutputSettings& out, int width, int height)
        : writer_(out.path, out.kind == OutputKind::Mp4 ? VideoCodec::H264 : VideoCodec::VP9, width, height,
                  VideoOptions{out.fps, out.crf}) {
        if (width % 2 || height % 2)
            std::fprintf(stderr, "ugvr: warning: %s: yuv420p video needs even sizes: %dx%d padded to %dx%d (last column/row repeated)\n",
                         out.path.c_str(), width, height, width + width % 2, height + height % 2);
    }
    void write(int, const Image8& image) override { writer_.addFrame(image); }
    void finish() override { writer_.finish(); }

private:
    VideoWriter writer_;
};

class PngToStdout final : public FrameSink {
public:
    void write(int, const Image8& image) override {
        const std::vector<unsigned char> bytes = encodePng(image);
        if (std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size() || std::fflush(stdout) != 0)
            throw InputError(std::string("standard output: writing the PNG failed: ") + std::strerror(errno));
    }
};

} // namespace

namespace {
// Ctrl-C, kill, a closed terminal: the unfinished outputs' temporary files are removed, then the signal ends
// the process as it would have.
extern "C" void removeOutputsAndDie(int sig) {
    removeUnfinishedOutputs();
    std::signal(sig, SIG_DFL);
    std::raise(sig);
}

void removeOutputsOnSignals() {
    static const bool installed = [] {
        for (int sig : {SIGINT, SIGTERM, SIGHUP})
            if (std::signal(sig, SIG_IGN) != SIG_IGN) std::signal(sig, removeOutputsAndDie);  // keep an inherited "ignore"
        return true;
    }();
    (void)installed;
}
} // namespace

std::unique_ptr<FrameSink> makeFrameSink(const OutputSettings& out, int width, int height) {
    removeOutputsOnSignals();  // before the first temporary file is made
    switch (out.kind) {
    case OutputKind::PngStdout: return std::make_unique<PngToStdout>();
    case OutputKind::Mp4:
    case OutputKind::Webm: return std::make_unique<Video>(out, width, height);
    default: return std::make_unique<ImageSeries>(out);
    }
}

FrameWriter::FrameWriter(std::unique_ptr<FrameSink> sink, std::size_t depth)
    : sink_(std::move(sink)), depth_(std::max<std::size_t>(1, depth)) {
    removeOutputsOnSignals();
    thread_ = std::thread([this] { run(); });
}

FrameWriter::~FrameWriter() {
    {
        std::lock_guard lock(mutex_);
        closed_ = true;
        queue_.clear();  // not finished: an error elsewhere; the frames still waiting are not wanted
    }
    changed_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void FrameWriter::rethrowLocked() {
    if (error_) std::rethrow_exception(error_);
}

void FrameWriter::push(Image8 frame) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return queue_.size() < depth_ || error_; });
    rethrowLocked();
    queue_.push_back(std::move(frame));
    changed_.notify_all();
}

void FrameWriter::finish() {
    {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return queue_.empty() || error_; });
        closed_ = true;
    }
    changed_.notify_all();
    thread_.join();
    rethrowLocked();
    sink_->finish();
}

void FrameWriter::run() {
    for (;;) {
        Image8 frame;
        int k = 0;
        {
            std::unique_lock lock(mutex_);
            changed_.wait(lock, [&] { return !queue_.empty() || closed_; });
            if (queue_.empty()) return;
            frame = std::move(queue_.front());
            k = nextFrame_++;
        }
        try {
            sink_->write(k, frame);
        } catch (...) {
            std::lock_guard lock(mutex_);
            error_ = std::current_exception();
            queue_.clear();
            changed_.notify_all();
            return;
        }
        {
            // Popped only once written: finish() waits until the last frame is on disk.
            std::lock_guard lock(mutex_);
            if (!queue_.empty()) queue_.pop_front();  // empty when the destructor dropped the queue meanwhile
        }
        changed_.notify_all();
    }
}

} // namespace ugvr::cli
