#pragma once
// The bytes of an input file, for the readers that parse bytes in memory: mapped (no copy) when it is a regular
// file, else read (a pipe, a device) up to a cap. Problems (a directory, a missing file, a read error, an endless
// stream) are InputErrors naming the file.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace ugvr::io {

class FileBytes {
public:
    // `kind` names what the file should be, for messages: "a mesh file".
    FileBytes(const std::string& path, const std::string& kind);
    FileBytes(const FileBytes&) = delete;
    FileBytes& operator=(const FileBytes&) = delete;
    ~FileBytes();
    [[nodiscard]] std::span<const std::uint8_t> bytes() const {
        return {map_ ? static_cast<const std::uint8_t*>(map_) : buffer_.data(), size_};
    }

private:
    void readStream(int fd, const std::string& path, const std::string& kind);

    void* map_ = nullptr;
    std::size_t size_ = 0;
    std::vector<std::uint8_t> buffer_;
};

} // namespace ugvr::io
