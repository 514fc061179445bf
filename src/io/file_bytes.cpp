#include "io/file_bytes.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <new>
#include <string>

#include "io/io_common.h"
#include "io/mapping_guard.h"
#include "ugvr/error.h"

namespace ugvr::io {

namespace {

// Closes the descriptor on every way out of the constructor.
struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
};

} // namespace

FileBytes::FileBytes(const std::string& path, const std::string& kind, Reading reading) : path_(path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw errorInFile(path, "is a directory, not " + kind);
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw errorInFile(path, std::string("cannot open the file: ") + std::strerror(errno));
    const FdCloser closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
        const auto size = static_cast<std::size_t>(st.st_size);
        constexpr std::size_t kShared = std::size_t{16} << 20;  // below it one thread populates the mapping
        const bool populateNow = reading == Reading::whole && size < kShared;
        void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | (populateNow ? MAP_POPULATE : 0), fd, 0);
        if (p != MAP_FAILED) {
            guardSlot_ = guardMapping(p, size);
            if (guardSlot_ >= 0) {
                map_ = p;
                size_ = size;
                // The kernel's walk of the page cache, for every page, on every core.
                if (reading == Reading::whole && !populateNow) populateInParallel(p, size, Populate::forReading);
                return;
            }
            ::munmap(p, static_cast<std::size_t>(st.st_size));  // no slot left: read it instead
        }
    }
    try {
        readStream(fd, path, kind);
    } catch (const std::bad_alloc&) {
        throw errorInFile(path, "out of memory while loading the file");
    }
    size_ = buffer_.size();
}

FileBytes::~FileBytes() {
    if (!map_) return;
    unguardMapping(guardSlot_);
    unmapInParallel(map_, size_);
}

bool FileBytes::truncated() const { return mappingTruncated(guardSlot_); }

void FileBytes::throwIfTruncated() const {
    if (truncated()) {
        throw errorInFile(path_, "the file was cut short while ugvr read it (another program truncated or rewrote it in "
                                 "place); read it again once it is written");
    }
}

void FileBytes::readStream(int fd, const std::string& path, const std::string& kind) {
    // A pipe or device has no size to check against: cap what is read at a quarter of the machine's
    // memory (an endless stream such as /dev/zero must end in an error, not in swapping).
    const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGE_SIZE);
    const std::size_t cap = pages > 0 && pageSize > 0 ? static_cast<std::size_t>(pages) * pageSize / 4 : (std::size_t{4} << 30);
    std::uint8_t chunk[1 << 16];
    for (;;) {
        if (buffer_.size() > cap) {
            throw errorInFile(path, "the stream is longer than " + std::to_string(cap >> 20) +
                                        " MiB (a quarter of this machine's memory): not " + kind);
        }
        const ssize_t n = ::read(fd, chunk, sizeof chunk);
        if (n < 0) {
            if (errno == EINTR) continue;
            throw errorInFile(path, std::string("read error: ") + std::strerror(errno));
        }
        if (n == 0) break;
        buffer_.insert(buffer_.end(), chunk, chunk + n);
    }
}

} // namespace ugvr::io
