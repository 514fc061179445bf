#pragma once
// A file that appears under its final name whole or not at all: written to a hidden temporary file in the
// target's folder, flushed to the disk (fsync) and renamed over the target at commit(). Destroyed without
// commit(), the temporary file is removed and the target is left as it was. Shared by the image and video
// encoders. removeUnfinishedOutputs() (ugvr/image.h) removes the temporary files of those not yet committed.
#include <cstdio>
#include <string>

namespace ugvr::output {

class AtomicFile {
public:
    // Checks that the folder exists and that the target is not a directory or a special file, then creates
    // the temporary file. Throws InputError naming `path`.
    explicit AtomicFile(const std::string& path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    // The temporary file as a stdio stream (opened on first use), for encoders that write to a FILE*.
    std::FILE* stream();
    // Its name, for libraries that open the file by name themselves (libavformat).
    [[nodiscard]] const std::string& tempPath() const { return tmp_; }
    [[nodiscard]] const std::string& path() const { return path_; }

    // Flushes, fsyncs, closes and renames the temporary file over the target. Throws InputError (and removes
    // the temporary file) on failure.
    void commit();
    // Removes the temporary file now and throws InputError("path: what").
    [[noreturn]] void fail(const std::string& what);

private:
    void discard() noexcept;
    void unregister() noexcept;

    std::string path_, tmp_;
    int fd_ = -1;
    std::FILE* stream_ = nullptr;
    int slot_ = -1;  // in the table removeUnfinishedOutputs() reads
    bool done_ = false;
};

} // namespace ugvr::output
