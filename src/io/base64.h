#pragma once
// A strict base64 decoder for VTK XML binary data. VTK writes the header of a compressed array and its data as
// separately padded base64 runs, so padding may occur inside the text: a group ending in '=' finishes a run and
// the next group starts a new one. Whitespace between groups is skipped; any other character is an error.
#include <cstddef>
#include <cstdint>
#include <string>

namespace ugvr::io {

class Base64Reader {
public:
    // Decodes text[begin, end); `fileBase` is the byte offset of `begin` in the file, for messages.
    Base64Reader(const char* begin, const char* end, std::uint64_t fileBase) : p_(begin), begin_(begin), end_(end), base_(fileBase) {}

    // Decodes exactly n bytes into out. Throws InputError via `fail` when the text is malformed or ends early.
    void read(std::uint8_t* out, std::size_t n, const std::string& file, const std::string& what);
    // The most bytes the rest of the text could still decode to.
    [[nodiscard]] std::size_t maxRemaining() const { return static_cast<std::size_t>(end_ - p_) / 4 * 3 + 3 + pendingCount_; }
    // True when only whitespace is left (and nothing is pending).
    [[nodiscard]] bool atEnd();
    [[nodiscard]] std::uint64_t position() const { return base_ + static_cast<std::uint64_t>(p_ - begin_); }

private:
    bool nextGroup(const std::string& file, const std::string& what);  // false at the end of the text

    const char* p_;
    const char* begin_;
    const char* end_;
    std::uint64_t base_;
    std::uint8_t pending_[3]{};
    int pendingCount_ = 0;
    int pendingPos_ = 0;
};

} // namespace ugvr::io
