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

#include "ugvr/error.h"

namespace ugvr::io {

namespace {

// Closes the descriptor on every way out of the constructor.
struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
};

} // namespace

FileBytes::FileBytes(const std::string& path, const std::string& kind) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw errorInFile(path, "is a directory, not " + kind);
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw errorInFile(path, std::string("cannot open the file: ") + std::strerror(errno));
    const FdCloser closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
        void* p = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
        if (p != MAP_FAILED) {
            map_ = p;
            size_ = static_cast<std::size_t>(st.st_size);
            return;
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
    if (map_) ::munmap(map_, size_);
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
