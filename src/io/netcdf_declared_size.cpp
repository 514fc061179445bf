// See netcdf_declared_size.h. The classic header's layout is that of the NetCDF classic format specification
// (big-endian): magic numrecs dim_list gatt_list var_list, var := name ndims dimid... vatt_list nc_type vsize begin.
// The HDF5 superblock's is that of the HDF5 file format specification (little-endian).
#include "io/netcdf_declared_size.h"

#include <algorithm>
#include <vector>

#include "io/io_common.h"

namespace ugvr::io {

namespace {

constexpr std::uint32_t kDimensionTag = 0x0A, kVariableTag = 0x0B, kAttributeTag = 0x0C;

// A cursor over the header that fails softly: once `ok` is false every read returns 0.
class HeaderCursor {
public:
    HeaderCursor(std::span<const std::uint8_t> bytes, int version) : d_(bytes), version_(version) {}
    bool ok = true;

    std::uint64_t be(std::size_t n) {
        if (!ok || d_.size() - p_ < n) return fail();
        std::uint64_t v = 0;
        for (std::size_t i = 0; i < n; ++i) v = v << 8 | d_[p_ + i];
        p_ += n;
        return v;
    }
    std::uint64_t count() { return be(version_ == 5 ? 8 : 4); }   // NON_NEG
    std::uint64_t offset() { return be(version_ == 1 ? 4 : 8); }  // OFFSET
    void skip(std::uint64_t n) {
        const auto padded = checkedAdd(n, 3);
        if (!ok || !padded || d_.size() - p_ < (*padded & ~std::uint64_t{3})) {
            fail();
            return;
        }
        p_ += static_cast<std::size_t>(*padded & ~std::uint64_t{3});
    }
    void skipName() { skip(count()); }
    // A list's tag and length: ABSENT (two zeros) gives 0.
    std::uint64_t list(std::uint32_t tag) {
        const std::uint64_t t = be(4);
        const std::uint64_t n = count();
        if (t != tag && !(t == 0 && n == 0)) return fail();
        if (n > d_.size()) return fail();  // each element takes at least one byte
        return n;
    }
    void skipAttributes() {
        const std::uint64_t n = list(kAttributeTag);
        for (std::uint64_t i = 0; ok && i < n; ++i) {
            skipName();
            const std::size_t size = typeSize(static_cast<std::uint32_t>(be(4)));
            const auto bytes = checkedMul(count(), size);
            if (size == 0 || !bytes) fail();
            else skip(*bytes);
        }
    }
    [[nodiscard]] static std::size_t typeSize(std::uint32_t type) {
        switch (type) {
        case 1: case 2: case 7: return 1;   // byte, char, ubyte
        case 3: case 8: return 2;           // short, ushort
        case 4: case 5: case 9: return 4;   // int, float, uint
        case 6: case 10: case 11: return 8;  // double, int64, uint64
        default: return 0;
        }
    }

private:
    std::uint64_t fail() {
        ok = false;
        return 0;
    }
    std::span<const std::uint8_t> d_;
    std::size_t p_ = 4;
    int version_;
};

} // namespace

std::optional<std::uint64_t> netcdfClassicDataEnd(std::span<const std::uint8_t> bytes) {
    if (bytes.size() < 4 || bytes[0] != 'C' || bytes[1] != 'D' || bytes[2] != 'F') return std::nullopt;
    const int version = bytes[3];
    if (version != 1 && version != 2 && version != 5) return std::nullopt;
    HeaderCursor c(bytes, version);
    std::uint64_t records = c.count();
    if (records == (version == 5 ? ~std::uint64_t{0} : 0xFFFFFFFFu)) records = 0;  // STREAMING: being written
    std::vector<std::uint64_t> dims(c.list(kDimensionTag));
    for (auto& len : dims) {
        c.skipName();
        len = c.count();
    }
    c.skipAttributes();
    const std::uint64_t vars = c.list(kVariableTag);
    std::uint64_t end = 0;
    // The record variables: one record holds each one's slice; a record's size is the sum of their padded slices
    // (unpadded when there is only one).
    struct Record {
        std::uint64_t begin, slice;
    };
    std::vector<Record> recordVars;
    for (std::uint64_t v = 0; c.ok && v < vars; ++v) {
        c.skipName();
        const std::uint64_t ndims = c.count();
        if (ndims > dims.size() + 1024) return std::nullopt;
        std::uint64_t elements = 1;
        bool record = false, overflow = false;
        for (std::uint64_t k = 0; c.ok && k < ndims; ++k) {
            const std::uint64_t id = c.count();
            if (id >= dims.size()) return std::nullopt;
            if (dims[id] == 0 && k == 0) {
                record = true;
                continue;
            }
            const auto e = checkedMul(elements, dims[id]);
            overflow |= !e;
            elements = e.value_or(0);
        }
        c.skipAttributes();
        const std::size_t size = HeaderCursor::typeSize(static_cast<std::uint32_t>(c.be(4)));
        (void)c.count();  // vsize: capped at 2^32 - 4 for big arrays, so computed here from the dimensions
        const std::uint64_t begin = c.offset();
        const auto data = checkedMul(elements, size);
        if (!c.ok || size == 0 || overflow || !data) return std::nullopt;
        if (record) recordVars.push_back({begin, *data});
        else if (const auto e = checkedAdd(begin, *data)) end = std::max(end, *e);
        else return std::nullopt;
    }
    if (!c.ok) return std::nullopt;
    if (records > 0 && !recordVars.empty()) {
        std::optional<std::uint64_t> recordSize = 0;
        for (const Record& r : recordVars) {
            const std::uint64_t slice = recordVars.size() == 1 ? r.slice : (r.slice + 3) & ~std::uint64_t{3};
            recordSize = recordSize ? checkedAdd(*recordSize, slice) : std::nullopt;
        }
        if (!recordSize) return std::nullopt;
        for (const Record& r : recordVars) {
            const auto last = checkedMul(records - 1, *recordSize);
            const auto e = last ? checkedAdd(r.begin, *last) : std::nullopt;
            const auto e2 = e ? checkedAdd(*e, r.slice) : std::nullopt;
            if (!e2) return std::nullopt;
            end = std::max(end, *e2);
        }
    }
    return end;
}

std::optional<std::uint64_t> hdf5DeclaredEnd(std::span<const std::uint8_t> bytes) {
    static const std::uint8_t kSignature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    if (bytes.size() < 16 || !std::equal(kSignature, kSignature + 8, bytes.begin())) return std::nullopt;
    const int version = bytes[8];
    // Where the sizes of offsets are, and the end-of-file address (the third address after the fixed fields).
    std::size_t sizeAt = 0, addresses = 0;
    if (version == 0 || version == 1) sizeAt = 13, addresses = version == 0 ? 24 : 28;
    else if (version == 2 || version == 3) sizeAt = 9, addresses = 12;
    else return std::nullopt;
    const std::size_t offsetSize = bytes[sizeAt];
    if (offsetSize != 2 && offsetSize != 4 && offsetSize != 8) return std::nullopt;
    const std::size_t at = addresses + 2 * offsetSize;  // after the base address and the free-space (v0, v1) or extension (v2, v3) address
    if (bytes.size() < at + offsetSize) return std::nullopt;
    std::uint64_t end = 0;
    for (std::size_t i = 0; i < offsetSize; ++i) end |= std::uint64_t{bytes[at + i]} << (8 * i);
    std::uint64_t base = 0;
    for (std::size_t i = 0; i < offsetSize; ++i) base |= std::uint64_t{bytes[addresses + i]} << (8 * i);
    return checkedAdd(base, end);
}

} // namespace ugvr::io
