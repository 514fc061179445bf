#pragma once
// An open CGNS file for reading, through the CGNS mid-level library: the handle (closed on every path), the
// library's error text in InputErrors that name the file and the node, and the bounds that every count the
// library returns is held to before anything is allocated.
#include <cgnslib.h>

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace ugvr::io {

// The CGNS library keeps global state (its open files, the cg_goto position, the last error): one file is
// read at a time.
std::mutex& cgnsLibraryMutex();

class CgnsFile {
public:
    explicit CgnsFile(const std::string& path);
    CgnsFile(const CgnsFile&) = delete;
    CgnsFile& operator=(const CgnsFile&) = delete;
    ~CgnsFile();

    [[nodiscard]] int fn() const { return fn_; }
    [[nodiscard]] const std::string& path() const { return path_; }
    [[nodiscard]] std::uint64_t size() const { return size_; }

    // Throws an InputError "file: node: what: the library's message" unless `status` is CG_OK.
    void check(int status, const std::string& node, const std::string& what) const;
    // `count` values of at least `bytesEach` bytes must fit in the file, allowing for compression (HDF5's
    // deflate filter inflates at most about 1032:1): a count that does not is an error before any allocation.
    void checkCount(std::uint64_t count, std::uint64_t bytesEach, const std::string& node, const std::string& what) const;

    // The number of values stored at a node (its dimensions' product: "/Base/Zone/Tets/ElementConnectivity"),
    // read from the file's own node, for the library's calls that fill a buffer without a range; nullopt when
    // there is no such node.
    [[nodiscard]] std::optional<std::uint64_t> storedValues(const std::string& node) const;

    // What the library warned about while the file was open (it would print "*** Warning: ..." on the
    // standard output, where `ugvr render -o -` writes its PNG).
    [[nodiscard]] std::vector<std::string> libraryWarnings() const;

private:
    std::string path_;
    std::uint64_t size_ = 0;
    int fn_ = -1;
};

// A name the library returns (at most 32 characters, NUL-terminated or padded with blanks), trimmed.
[[nodiscard]] std::string cgnsName(const char* text, std::size_t max = 32);

} // namespace ugvr::io
