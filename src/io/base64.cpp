#include "io/base64.h"

#include <array>
#include <cstdio>

#include "io/io_common.h"
#include "ugvr/error.h"

namespace ugvr::io {

namespace {

constexpr std::array<std::int8_t, 256> makeTable() {
    std::array<std::int8_t, 256> t{};
    for (auto& v : t) v = -1;
    const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (int i = 0; i < 64; ++i) t[static_cast<unsigned char>(alphabet[i])] = static_cast<std::int8_t>(i);
    return t;
}
constexpr auto kTable = makeTable();

std::string describeChar(unsigned char c) {
    if (c >= 0x21 && c < 0x7f) return std::string("'") + static_cast<char>(c) + "'";
    char buf[8];
    std::snprintf(buf, sizeof buf, "0x%02x", c);
    return buf;
}

} // namespace

bool Base64Reader::nextGroup(const std::string& file, const std::string& what) {
    while (p_ < end_ && isSpace(static_cast<unsigned char>(*p_))) ++p_;
    if (p_ >= end_) return false;
    unsigned char c[4];
    const char* groupStart = p_;
    int got = 0;
    while (got < 4) {
        while (p_ < end_ && isSpace(static_cast<unsigned char>(*p_))) ++p_;
        if (p_ >= end_) {
            throw errorAtByte(file, base_ + static_cast<std::uint64_t>(groupStart - begin_),
                              "invalid base64 in " + what + ": the text ends inside a 4-character group");
        }
        c[got++] = static_cast<unsigned char>(*p_++);
    }
    int v[4];
    int padding = 0;
    for (int i = 0; i < 4; ++i) {
        if (c[i] == '=' && i >= 2) {
            v[i] = 0;
            ++padding;
            continue;
        }
        if (padding > 0 || kTable[c[i]] < 0) {
            throw errorAtByte(file, base_ + static_cast<std::uint64_t>(groupStart - begin_) + static_cast<std::uint64_t>(i),
                              "invalid base64 in " + what + ": unexpected character " + describeChar(c[i]));
        }
        v[i] = kTable[c[i]];
    }
    const std::uint32_t bits = (static_cast<std::uint32_t>(v[0]) << 18) | (static_cast<std::uint32_t>(v[1]) << 12) |
                               (static_cast<std::uint32_t>(v[2]) << 6) | static_cast<std::uint32_t>(v[3]);
    pending_[0] = static_cast<std::uint8_t>(bits >> 16);
    pending_[1] = static_cast<std::uint8_t>(bits >> 8);
    pending_[2] = static_cast<std::uint8_t>(bits);
    pendingCount_ = 3 - padding;
    pendingPos_ = 0;
    return true;
}

void Base64Reader::read(std::uint8_t* out, std::size_t n, const std::string& file, const std::string& what) {
    std::size_t done = 0;
    while (done < n) {
        if (pendingCount_ == 0) {
            // Fast path: whole groups without whitespace or padding straight into the output.
            while (n - done >= 3 && end_ - p_ >= 4) {
                const int a = kTable[static_cast<unsigned char>(p_[0])], b = kTable[static_cast<unsigned char>(p_[1])];
                const int c = kTable[static_cast<unsigned char>(p_[2])], d = kTable[static_cast<unsigned char>(p_[3])];
                if ((a | b | c | d) < 0) break;
                const std::uint32_t bits = (static_cast<std::uint32_t>(a) << 18) | (static_cast<std::uint32_t>(b) << 12) |
                                           (static_cast<std::uint32_t>(c) << 6) | static_cast<std::uint32_t>(d);
                out[done] = static_cast<std::uint8_t>(bits >> 16);
                out[done + 1] = static_cast<std::uint8_t>(bits >> 8);
                out[done + 2] = static_cast<std::uint8_t>(bits);
                done += 3;
                p_ += 4;
            }
            if (done == n) break;
            if (!nextGroup(file, what)) {
                throw errorAtByte(file, position(),
                                  "truncated base64 data in " + what + ": expected " + std::to_string(n) +
                                      " bytes, the text holds only " + std::to_string(done));
            }
        }
        while (pendingCount_ > 0 && done < n) {
            out[done++] = pending_[pendingPos_++];
            --pendingCount_;
        }
    }
}

bool Base64Reader::atEnd() {
    if (pendingCount_ > 0) return false;
    while (p_ < end_ && isSpace(static_cast<unsigned char>(*p_))) ++p_;
    return p_ >= end_;
}

} // namespace ugvr::io
