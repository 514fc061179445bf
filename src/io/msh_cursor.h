#pragma once
// Reading a Gmsh .msh file: a position in its bytes that reads whitespace-separated text tokens (the ASCII
// format and every section header) and binary values (the binary format's records, in the file's byte order).
// Every problem is an InputError at the current line (ASCII files) or byte (binary files).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "ugvr/error.h"

namespace ugvr::io {

class MshCursor {
public:
    MshCursor(std::span<const std::uint8_t> bytes, const std::string& name) : d_(bytes), name_(name) {}

    void setBinary(bool binary, bool swap) { binary_ = binary, swap_ = swap; }
    [[nodiscard]] bool binary() const { return binary_; }
    [[nodiscard]] std::size_t pos() const { return pos_; }
    void seek(std::size_t p) { pos_ = p; }
    [[nodiscard]] std::size_t remaining() const { return d_.size() - pos_; }
    [[nodiscard]] bool atEnd() {
        skipSpace();
        return pos_ >= d_.size();
    }
    [[nodiscard]] const std::string& name() const { return name_; }

    // An error at `at` (default: here): "file: line N: what" for ASCII files, "file: byte N: what" for binary.
    [[nodiscard]] InputError error(const std::string& what) const { return errorAtPos(pos_, what); }
    [[nodiscard]] InputError errorAtPos(std::size_t at, const std::string& what) const;

    void skipSpace() {
        while (pos_ < d_.size() && isBlank(d_[pos_])) ++pos_;
    }
    // Before a record whose position is wanted: in a binary file the record starts here, whatever its bytes.
    void skipSpaceInText() {
        if (!binary_) skipSpace();
    }
    // The next token (up to whitespace); `what` names it for the error when the file ends first.
    std::string_view token(const std::string& what);
    // The rest of the current line (without the line end), and the position moves past it.
    std::string_view restOfLine();
    // A token that must be `expected` ("$EndNodes").
    void expect(std::string_view expected);
    // Numbers of a text token.
    std::int64_t integer(const std::string& what);
    std::uint64_t count(const std::string& what);  // a non-negative integer
    double real(const std::string& what);
    // A quoted string ("name with spaces") or a bare token.
    std::string quoted(const std::string& what);

    // Binary values in the file's byte order.
    std::int32_t int32(const std::string& what) { return fixed<std::int32_t>(what); }
    std::uint64_t size(std::size_t bytes, const std::string& what) {
        return bytes == 8 ? static_cast<std::uint64_t>(fixed<std::uint64_t>(what)) : fixed<std::uint32_t>(what);
    }
    double float64(const std::string& what) { return fixed<double>(what); }
    // Checks that `n` more bytes are there before a block of them is read.
    void need(std::uint64_t n, const std::string& what) const;
    // A block of `n` bytes read at once (checked with need): its first byte, and the position moves past it. Its
    // values are read with value<T>.
    const std::uint8_t* block(std::uint64_t n, const std::string& what) {
        need(n, what);
        const std::uint8_t* p = d_.data() + pos_;
        pos_ += static_cast<std::size_t>(n);
        return p;
    }
    // The value stored at p (in the file's byte order).
    template <typename T>
    [[nodiscard]] T value(const std::uint8_t* p) const {
        T v;
        std::memcpy(&v, p, sizeof(T));
        return swap_ ? swapped(v) : v;
    }
    // An unsigned value of `bytes` (4 or 8) bytes at p.
    [[nodiscard]] std::uint64_t sizeValue(const std::uint8_t* p, std::size_t bytes) const {
        return bytes == 8 ? value<std::uint64_t>(p) : value<std::uint32_t>(p);
    }
    // Skips to just after the next "$End<section>" line (unknown sections are skipped as Gmsh skips them).
    void skipSection(std::string_view section, std::size_t sectionStart);

private:
    static bool isBlank(std::uint8_t c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
    template <typename T>
    static T swapped(T v) {
        std::uint8_t b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));
        for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
        std::memcpy(&v, b, sizeof(T));
        return v;
    }
    template <typename T>
    T fixed(const std::string& what) {
        need(sizeof(T), what);
        const T v = value<T>(d_.data() + pos_);
        pos_ += sizeof(T);
        return v;
    }

    std::span<const std::uint8_t> d_;
    const std::string& name_;
    std::size_t pos_ = 0;
    bool binary_ = false, swap_ = false;
};

} // namespace ugvr::io
