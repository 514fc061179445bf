// See cgns_file.h.
#include "io/cgns_file.h"

#include <cgns_io.h>

#include <filesystem>
#include <system_error>

#include "io/cgns_node_tree.h"
#include "io/io_common.h"
#include "ugvr/error.h"

namespace ugvr::io {

namespace {

constexpr std::uint64_t kMaxInflation = 1032;  // zlib's best ratio: the bound of HDF5's deflate filter

// The library's warnings, caught by cg_error_handler (its errors are read with cg_get_error). Guarded by
// cgnsLibraryMutex.
std::vector<std::string>& caughtWarnings() {
    static std::vector<std::string> w;
    return w;
}

void catchMessage(int isError, char* message) {
    if (isError == 0 && message && caughtWarnings().size() < 20) caughtWarnings().emplace_back(message);
}

std::string libraryError() {
    const char* e = cg_get_error();
    return e && *e ? std::string(e) : std::string("(no message)");
}

} // namespace

std::mutex& cgnsLibraryMutex() {
    static std::mutex m;
    return m;
}

CgnsFile::CgnsFile(const std::string& path) : path_(path) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) throw errorInFile(path, "cannot open the file: it does not exist");
    if (std::filesystem::is_directory(status)) throw errorInFile(path, "is a directory, not a CGNS file");
    size_ = std::filesystem::file_size(path, ec);
    if (ec) throw errorInFile(path, "cannot read the file's size: " + ec.message());
    if (size_ == 0) throw errorInFile(path, "the file is empty");
    checkCgnsNodeTree(path, size_);
    caughtWarnings().clear();
    cg_error_handler(catchMessage);
    if (cg_open(path.c_str(), CG_MODE_READ, &fn_) != CG_OK) {
        fn_ = -1;
        throw errorInFile(path, "not a readable CGNS file (HDF5 or ADF): " + libraryError());
    }
}

CgnsFile::~CgnsFile() {
    if (fn_ >= 0) cg_close(fn_);
}

void CgnsFile::check(int status, const std::string& node, const std::string& what) const {
    if (status != CG_OK) throw errorInFile(path_, node + ": " + what + ": " + libraryError());
}

void CgnsFile::checkCount(std::uint64_t count, std::uint64_t bytesEach, const std::string& node, const std::string& what) const {
    const auto bytes = checkedMul(count, bytesEach);
    if (!bytes || *bytes / kMaxInflation > size_) {
        throw errorInFile(path_, node + ": " + what + ": " + withCommas(count) + " declared, more than a file of " +
                                     withCommas(size_) + " bytes can hold");
    }
}

std::optional<std::uint64_t> CgnsFile::storedValues(const std::string& node) const {
    int cgio = 0;
    double root = 0, id = 0;
    check(cg_get_cgio(fn_, &cgio), node, "opening the file's nodes");
    check(cg_root_id(fn_, &root), node, "opening the file's root node");
    if (cgio_get_node_id(cgio, root, node.c_str(), &id) != CGIO_ERR_NONE) return std::nullopt;
    int dims = 0;
    cgsize_t dim[CGIO_MAX_DIMENSIONS] = {};
    if (cgio_get_dimensions(cgio, id, &dims, dim) != CGIO_ERR_NONE || dims < 0 || dims > CGIO_MAX_DIMENSIONS) {
        throw errorInFile(path_, node + ": its dimensions cannot be read");
    }
    std::uint64_t n = dims > 0 ? 1 : 0;
    for (int d = 0; d < dims; ++d) {
        const auto m = dim[d] < 0 ? std::nullopt : checkedMul(n, static_cast<std::uint64_t>(dim[d]));
        if (!m) throw errorInFile(path_, node + ": dimension " + std::to_string(dim[d]));
        n = *m;
    }
    return n;
}

std::vector<std::string> CgnsFile::libraryWarnings() const { return caughtWarnings(); }

std::string cgnsName(const char* text, std::size_t max) {
    std::size_t n = 0;
    while (n < max && text[n] != '\0') ++n;
    while (n > 0 && text[n - 1] == ' ') --n;
    return std::string(text, n);
}

} // namespace ugvr::io
