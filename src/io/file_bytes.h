#pragma once
// The bytes of an input file, for the readers that parse bytes in memory: mapped (no copy) when it is a regular
// file, else read (a pipe, a device) up to a cap. Problems (a directory, a missing file, a read error, an endless
// stream) are InputErrors naming the file. A mapped file truncated in place by another program while it is mapped
// reads as zeros past its new end (mapping_guard.h), and parse() reports that instead of the parser's result.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <span>
#include <string>
#include <vector>

namespace ugvr::io {

class FileBytes {
public:
    // How much of the file the caller reads. A reader that goes through the whole file has its pages mapped
    // before it starts (on every core for a large file: a page-table entry for each 4 KiB of it); a caller that
    // reads only the start or a few parts (a format's sniff, a header's counts) maps them as it touches them.
    enum class Reading { whole, part };

    // `kind` names what the file should be, for messages: "a mesh file".
    FileBytes(const std::string& path, const std::string& kind, Reading reading = Reading::whole);
    FileBytes(const FileBytes&) = delete;
    FileBytes& operator=(const FileBytes&) = delete;
    ~FileBytes();
    [[nodiscard]] std::span<const std::uint8_t> bytes() const {
        return {map_ ? static_cast<const std::uint8_t*>(map_) : buffer_.data(), size_};
    }
    // Whether the file lost its end while mapped (the bytes past it read as zeros).
    [[nodiscard]] bool truncated() const;
    // Throws an InputError naming the file if it was truncated while mapped.
    void throwIfTruncated() const;
    // parse(bytes()), with the file's truncation as the error (whatever parse returned or threw on the zeros).
    template <class Parse>
    auto parse(Parse&& parse) const {
        try {
            auto result = parse(bytes());
            throwIfTruncated();
            return result;
        } catch (...) {
            throwIfTruncated();
            throw;
        }
    }

private:
    void readStream(int fd, const std::string& path, const std::string& kind);

    std::string path_;
    void* map_ = nullptr;
    int guardSlot_ = -1;
    std::size_t size_ = 0;
    std::vector<std::uint8_t> buffer_;
};

} // namespace ugvr::io
