// readGrid: loads a file into memory and hands it to the reader its content (or, failing that, its extension)
// calls for.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include "ugvr/error.h"
#include "ugvr/mesh_io.h"

namespace ugvr {

namespace {

// The bytes of a file: mapped (no copy) when it is a regular file, else read.
class FileBytes {
public:
    explicit FileBytes(const std::string& path) {
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec)) throw errorInFile(path, "is a directory, not a mesh file");
        const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) throw errorInFile(path, std::string("cannot open the file: ") + std::strerror(errno));
        struct stat st {};
        if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
            void* p = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
            if (p != MAP_FAILED) {
                map_ = p;
                size_ = static_cast<std::size_t>(st.st_size);
                ::close(fd);
                return;
            }
        }
        // A pipe or device has no size to check against: cap what is read at a quarter of the machine's
        // memory (an endless stream such as /dev/zero must end in an error, not in swapping).
        const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGE_SIZE);
        const std::size_t cap = pages > 0 && pageSize > 0 ? static_cast<std::size_t>(pages) * pageSize / 4 : (std::size_t{4} << 30);
        try {
            std::uint8_t chunk[1 << 16];
            for (;;) {
                if (buffer_.size() > cap) {
                    ::close(fd);
                    throw errorInFile(path, "the stream is longer than " + std::to_string(cap >> 20) +
                                                " MiB (a quarter of this machine's memory): not a mesh file");
                }
                const ssize_t n = ::read(fd, chunk, sizeof chunk);
                if (n < 0) {
                    if (errno == EINTR) continue;
                    const int e = errno;
                    ::close(fd);
                    throw errorInFile(path, std::string("read error: ") + std::strerror(e));
                }
                if (n == 0) break;
                buffer_.insert(buffer_.end(), chunk, chunk + n);
            }
        } catch (const std::bad_alloc&) {
            ::close(fd);
            throw errorInFile(path, "out of memory while loading the file");
        }
        ::close(fd);
        size_ = buffer_.size();
    }
    FileBytes(const FileBytes&) = delete;
    FileBytes& operator=(const FileBytes&) = delete;
    ~FileBytes() {
        if (map_) ::munmap(map_, size_);
    }
    [[nodiscard]] std::span<const std::uint8_t> bytes() const {
        return {map_ ? static_cast<const std::uint8_t*>(map_) : buffer_.data(), size_};
    }

private:
    void* map_ = nullptr;
    std::size_t size_ = 0;
    std::vector<std::uint8_t> buffer_;
};

bool startsWithSkippingSpace(std::span<const std::uint8_t> d, std::string_view prefix, bool caseInsensitive) {
    std::size_t p = 0;
    if (d.size() >= 3 && d[0] == 0xEF && d[1] == 0xBB && d[2] == 0xBF) p = 3;  // UTF-8 byte order mark
    while (p < d.size() && (d[p] == ' ' || d[p] == '\t' || d[p] == '\r' || d[p] == '\n')) ++p;
    if (d.size() - p < prefix.size()) return false;
    for (std::size_t i = 0; i < prefix.size(); ++i) {
        char c = static_cast<char>(d[p + i]);
        if (caseInsensitive && c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
        if (c != prefix[i]) return false;
    }
    return true;
}

} // namespace

RawGrid readGrid(const std::string& path) {
    const FileBytes file(path);
    const std::span<const std::uint8_t> bytes = file.bytes();
    if (startsWithSkippingSpace(bytes, "# vtk datafile", true)) return readVtkLegacy(bytes, path);
    if (startsWithSkippingSpace(bytes, "<", false)) return readVtu(bytes, path);
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    if (bytes.empty()) throw errorInFile(path, "the file is empty");
    if (ext == ".vtu") return readVtu(bytes, path);
    if (ext == ".vtk") return readVtkLegacy(bytes, path);
    throw errorInFile(path, "unknown file format: expected a VTK XML UnstructuredGrid (.vtu) or a legacy VTK (.vtk) file");
}

} // namespace ugvr
