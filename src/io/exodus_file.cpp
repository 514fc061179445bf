// See exodus_file.h.
#include "io/exodus_file.h"

#include <dlfcn.h>
#include <exodusII.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "io/file_bytes.h"
#include "io/io_common.h"
#include "io/netcdf_declared_size.h"
#include "ugvr/error.h"

namespace ugvr::io {

namespace {

std::mutex& libraryMutex() {
    static std::mutex m;
    return m;
}

// HDF5's signature: NetCDF-4 files are HDF5 files.
bool isHdf5(const std::string& path) {
    unsigned char head[8] = {};
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return false;
    const std::size_t n = std::fread(head, 1, sizeof head, f);
    std::fclose(f);
    static const unsigned char kHdf5[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    return n == 8 && std::equal(head, head + 8, kHdf5);
}

constexpr std::uint64_t kDeflateMaxRatio = 1032;

// NetCDF's inquiry functions, looked up in the NetCDF library the Exodus library itself loaded (Debian's MPI
// build: linking another NetCDF beside it would give the process two): the Exodus id is the NetCDF id.
struct NetCdf {
    int (*varid)(int, const char*, int*) = nullptr;
    int (*ndims)(int, int, int*) = nullptr;
    int (*dimids)(int, int, int*) = nullptr;
    int (*dimlen)(int, int, std::size_t*) = nullptr;
    int (*attlen)(int, int, const char*, std::size_t*) = nullptr;
    [[nodiscard]] bool ok() const { return varid && ndims && dimids && dimlen && attlen; }
};

const NetCdf& netcdf() {
    static const NetCdf n = [] {
        NetCdf f;
        f.varid = reinterpret_cast<int (*)(int, const char*, int*)>(dlsym(RTLD_DEFAULT, "nc_inq_varid"));
        f.ndims = reinterpret_cast<int (*)(int, int, int*)>(dlsym(RTLD_DEFAULT, "nc_inq_varndims"));
        f.dimids = reinterpret_cast<int (*)(int, int, int*)>(dlsym(RTLD_DEFAULT, "nc_inq_vardimid"));
        f.dimlen = reinterpret_cast<int (*)(int, int, std::size_t*)>(dlsym(RTLD_DEFAULT, "nc_inq_dimlen"));
        f.attlen = reinterpret_cast<int (*)(int, int, const char*, std::size_t*)>(dlsym(RTLD_DEFAULT, "nc_inq_attlen"));
        return f;
    }();
    return n;
}

} // namespace

ExodusFile::ExodusFile(const std::string& path) : lock_(libraryMutex()), path_(path) {
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(path, ec);
    if (ec) throw errorInFile(path, "cannot read the file: " + ec.message());
    size_ = bytes;
    if (size_ == 0) throw errorInFile(path, "the file is empty");
    checkNotTruncated();
    bound_ = isHdf5(path) ? size_ * kDeflateMaxRatio : size_;
    ex_opts(0);  // no messages on stderr, no exit(): the errors are returned and reported here
    int computeWordSize = sizeof(double), ioWordSize = 0;
    float version = 0;
    id_ = ex_open(path.c_str(), EX_READ, &computeWordSize, &ioWordSize, &version);
    if (id_ < 0) {
        throw errorInFile(path, "not a readable Exodus II file (the Exodus/NetCDF library cannot open it: a NetCDF or "
                                "HDF5 file that is truncated, damaged, or not of the Exodus layout)");
    }
    ex_set_int64_status(id_, EX_ALL_INT64_API);
    ex_set_max_name_length(id_, kNameLength);
    const std::int64_t nameLength = ex_inquire_int(id_, EX_INQ_DB_MAX_ALLOWED_NAME_LENGTH);
    if (nameLength < 0 || nameLength > 65536) {
        ex_close(id_);
        throw errorInFile(path, "the file's name length (len_name) " + std::to_string(nameLength) + " is not valid");
    }
    dbNameLength_ = static_cast<int>(nameLength);
    if (!netcdf().ok()) {
        ex_close(id_);
        throw errorInFile(path, "cannot check the file's arrays: the NetCDF library's nc_inq_* functions were not found");
    }
}

ExodusFile::~ExodusFile() {
    if (id_ >= 0) ex_close(id_);
}

// The NetCDF library reads the missing end of a truncated classic file as zeros: compare the size its header
// implies first, and a NetCDF-4 file's size with its HDF5 superblock's (the library prints a misleading message
// of its own on a truncated one).
void ExodusFile::checkNotTruncated() const {
    const FileBytes file(path_, "an Exodus II file", FileBytes::Reading::part);
    file.parse([&](std::span<const std::uint8_t> bytes) {
        checkHeaderEnds(bytes);
        return 0;
    });
}

void ExodusFile::checkHeaderEnds(std::span<const std::uint8_t> bytes) const {
    const std::optional<std::uint64_t> end = netcdfClassicDataEnd(bytes);
    // A damaged header is refused here too: the library can spend minutes on one (declared lengths it pads out).
    if (!end && bytes.size() >= 4 && bytes[0] == 'C' && bytes[1] == 'D' && bytes[2] == 'F') {
        throw errorInFile(path_, "the NetCDF header is damaged (a list, a name or a count runs past the end of the file, or a "
                                 "type or dimension id is invalid)");
    }
    const std::optional<std::uint64_t> hdf5End = hdf5DeclaredEnd(bytes);
    if (!hdf5End && bytes.size() >= 4 && bytes[0] == 0x89 && bytes[1] == 'H' && bytes[2] == 'D' && bytes[3] == 'F') {
        throw errorInFile(path_, "the HDF5 superblock (NetCDF-4) is damaged or cut short");
    }
    if (hdf5End && *hdf5End > size_) {
        throw errorInFile(path_, "the file is truncated (or its header damaged): its HDF5 superblock (NetCDF-4) gives its end at byte " +
                                     std::to_string(*hdf5End) + ", but the file has " + std::to_string(size_) + " bytes");
    }
    if (end && *end > size_) {
        throw errorInFile(path_, "the file is truncated (or its header damaged): its NetCDF header places data up to byte " + std::to_string(*end) +
                                     ", but the file has " + std::to_string(size_) + " bytes");
    }
}

void ExodusFile::expectValues(const std::string& variable, std::uint64_t n, const std::string& what) const {
    const NetCdf& nc = netcdf();
    int var = -1, ndims = 0;
    if (nc.varid(id_, variable.c_str(), &var) != 0) return;
    if (nc.ndims(id_, var, &ndims) != 0 || ndims < 0 || ndims > 8) throw errorInFile(path_, what + ": the array '" + variable + "' is damaged");
    int dims[8] = {};
    std::uint64_t values = 1;
    bool fits = nc.dimids(id_, var, dims) == 0;
    for (int k = 0; fits && k < ndims; ++k) {
        std::size_t len = 0;
        fits = nc.dimlen(id_, dims[k], &len) == 0;
        const auto v = checkedMul(values, len);
        fits = fits && v.has_value();
        values = v.value_or(0);
    }
    if (!fits || values != n) {
        throw errorInFile(path_, what + ": the array '" + variable + "' holds " + (fits ? std::to_string(values) : std::string("too many")) +
                                     " values, " + std::to_string(n) + " expected");
    }
}

std::size_t ExodusFile::attributeLength(const std::string& variable, const std::string& attribute) const {
    const NetCdf& nc = netcdf();
    int var = -1;  // NC_GLOBAL
    if (!variable.empty() && nc.varid(id_, variable.c_str(), &var) != 0) return 0;
    std::size_t len = 0;
    if (nc.attlen(id_, var, attribute.c_str(), &len) != 0) return 0;
    if (len > bound_) throw errorInFile(path_, "the attribute '" + attribute + "' declares " + std::to_string(len) + " characters, more than the file holds");
    return len;
}

void ExodusFile::check(int status, const std::string& what) const {
    if (status < 0) throw errorInFile(path_, "cannot read " + what + " (the Exodus library's error " + std::to_string(status) + ": the file is damaged or truncated)");
}

void ExodusFile::checkCount(std::int64_t n, std::uint64_t minBytes, const std::string& what) const {
    if (n < 0) throw errorInFile(path_, what + ": a negative count (" + std::to_string(n) + ")");
    if (static_cast<std::uint64_t>(n) > bound_ / minBytes) {
        throw errorInFile(path_, what + ": " + std::to_string(n) + " declared, more than the file (" + std::to_string(size_) +
                                     " bytes) can hold");
    }
}

} // namespace ugvr::io
