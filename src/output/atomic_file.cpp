#include "output/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "ugvr/error.h"
#include "ugvr/image.h"

namespace ugvr::output {

namespace fs = std::filesystem;

namespace {
// The temporary files being written, for removeUnfinishedOutputs() in a signal handler: a fixed table of
// pointers (no allocation or lock there). A file beyond the table's size is only not removed on a signal.
constexpr int kSlots = 64;
std::atomic<const char*> gPending[kSlots];

int registerPending(const char* path) {
    for (int i = 0; i < kSlots; ++i) {
        const char* expected = nullptr;
        if (gPending[i].compare_exchange_strong(expected, path)) return i;
    }
    return -1;
}
} // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
    const fs::path target(path);
    fs::path folder = target.parent_path();
    if (folder.empty()) folder = ".";
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) throw InputError(path + ": the output folder " + folder.string() + " does not exist");
    if (fs::is_directory(target, ec)) throw InputError(path + ": is a directory, expected a file name");
    // The finished file is renamed over the target: never over a device, a pipe or a socket (as root, renaming
    // over /dev/null would replace the device node).
    if (const fs::file_status st = fs::status(target, ec); fs::exists(st) && !fs::is_regular_file(st))
        throw InputError(path + ": is not a regular file (a device, a pipe or a socket), expected a file name");
    std::string hidden = target.filename().string();  // not "." + ...: GCC 12 warns falsely there (-Wrestrict)
    hidden.insert(hidden.begin(), '.');
    hidden += ".tmp-XXXXXX";
    tmp_ = (folder / hidden).string();
    // Registered before mkstemp fills in the name and creates the file: a signal that comes once the file
    // exists finds its name (tmp_'s buffer is not reallocated from here on).
    slot_ = registerPending(tmp_.c_str());
    fd_ = ::mkstemp(tmp_.data());
    if (fd_ < 0) {
        const int e = errno;
        unregister();
        throw InputError(path + ": cannot create a temporary file in " + folder.string() + ": " + std::strerror(e));
    }
}

AtomicFile::~AtomicFile() {
    if (!done_) discard();
}

std::FILE* AtomicFile::stream() {
    if (!stream_) {
        stream_ = ::fdopen(fd_, "wb");
        if (!stream_) fail(std::string("cannot write: ") + std::strerror(errno));
    }
    return stream_;
}

void AtomicFile::discard() noexcept {
    if (stream_) std::fclose(stream_);
    else if (fd_ >= 0) ::close(fd_);
    stream_ = nullptr;
    fd_ = -1;
    if (!tmp_.empty()) ::unlink(tmp_.c_str());
    unregister();
    done_ = true;
}

void AtomicFile::unregister() noexcept {
    if (slot_ >= 0) gPending[slot_].store(nullptr);
    slot_ = -1;
}

void AtomicFile::fail(const std::string& what) {
    discard();
    throw InputError(path_ + ": " + what);
}

void AtomicFile::commit() {
    // The data reach the disk before the rename makes them visible: after a crash the final name holds the
    // old file or the whole new one.
    bool good = !stream_ || std::fflush(stream_) == 0;
    good = good && ::fsync(fd_) == 0;
    const int saved = errno;
    const int closed = stream_ ? std::fclose(stream_) : ::close(fd_);
    stream_ = nullptr;
    fd_ = -1;
    if (!good || closed != 0) fail(std::string("writing failed: ") + std::strerror(good ? errno : saved));
    // mkstemp makes the file 0600; give it the permissions a normal file would get.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::chmod(tmp_.c_str(), 0666 & ~mask);
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) fail(std::string("cannot rename the finished file into place: ") + std::strerror(errno));
    unregister();
    done_ = true;
}

} // namespace ugvr::output

namespace ugvr {

void removeUnfinishedOutputs() noexcept {
    for (auto& slot : output::gPending)
        if (const char* path = slot.load()) ::unlink(path);  // unlink is async-signal-safe
}

} // namespace ugvr
