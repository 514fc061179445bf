#pragma once
// One Exodus II file opened through the Exodus library (Debian's libexodusii, NetCDF underneath), read only, with
// 64-bit integers and doubles whatever the file stores. The library's messages on stderr and its exit on fatal
// errors are switched off; every failing call is an InputError naming the file and what was being read. The
// library (and NetCDF) are not thread-safe: an ExodusFile holds a process-wide lock from open to close.
#include <algorithm>
#include <cstdint>
#include <mutex>
#include <span>
#include <string>
#include <vector>

namespace ugvr::io {

class ExodusFile {
public:
    explicit ExodusFile(const std::string& path);
    ExodusFile(const ExodusFile&) = delete;
    ExodusFile& operator=(const ExodusFile&) = delete;
    ~ExodusFile();

    [[nodiscard]] int id() const { return id_; }
    [[nodiscard]] const std::string& path() const { return path_; }
    // The file's size in bytes, and the most bytes of values it can hold: its size, or for a NetCDF-4 (HDF5)
    // file, which may compress its arrays, the size times deflate's largest ratio. Declared counts are checked
    // against it before anything is allocated.
    [[nodiscard]] std::uint64_t size() const { return size_; }
    [[nodiscard]] std::uint64_t valueBytesBound() const { return bound_; }

    // Throws an InputError "<file>: cannot read <what> (the Exodus library's error N)" when `status` < 0.
    void check(int status, const std::string& what) const;
    // `n` values of at least `minBytes` each must fit in valueBytesBound(); else an InputError about `what`.
    void checkCount(std::int64_t n, std::uint64_t minBytes, const std::string& what) const;
    // The library reads some arrays whole (ex_get_conn, ex_get_ids, ex_get_all_times, ...) into buffers the caller
    // sizes from other dimensions: a file whose array `variable` does not hold `n` values is refused before. An
    // array the file lacks is left to the library to report.
    void expectValues(const std::string& variable, std::uint64_t n, const std::string& what) const;
    // The length of a text attribute (`variable` "": a global one), 0 when absent: the library copies attributes
    // whole into the caller's buffer (ex_get_block's element type), which must be sized by it.
    [[nodiscard]] std::size_t attributeLength(const std::string& variable, const std::string& attribute) const;
    // Names read by ex_get_names / ex_get_variable_names (`n` of them, through `read`), cut at their end.
    template <class Read>
    std::vector<std::string> names(std::int64_t n, const std::string& what, Read read) const;

    static constexpr int kNameLength = 255;  // the longest name read (Exodus allows 255 since version 5)

private:
    void checkNotTruncated() const;
    void checkHeaderEnds(std::span<const std::uint8_t> bytes) const;  // checkNotTruncated on the file's bytes

    std::unique_lock<std::mutex> lock_;
    std::string path_;
    int id_ = -1;
    std::uint64_t size_ = 0, bound_ = 0;
    int dbNameLength_ = 0;  // the file's longest name (its len_name - 1): the library reads that many characters
};

template <class Read>
std::vector<std::string> ExodusFile::names(std::int64_t n, const std::string& what, Read read) const {
    checkCount(n, 1, what);
    const auto perName = static_cast<std::size_t>(std::max(kNameLength, dbNameLength_)) + 2;
    checkCount(n, perName / 2, what);
    std::vector<std::vector<char>> buffers(static_cast<std::size_t>(n), std::vector<char>(perName, '\0'));
    std::vector<char*> pointers;
    for (auto& b : buffers) pointers.push_back(b.data());
    check(read(pointers.data()), what);
    std::vector<std::string> out;
    for (auto& b : buffers) {
        b.back() = '\0';
        out.emplace_back(b.data());
    }
    return out;
}

} // namespace ugvr::io
