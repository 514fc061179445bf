// See msh_cursor.h.
#include "io/msh_cursor.h"

#include <algorithm>

#include "io/io_common.h"

namespace ugvr::io {

InputError MshCursor::errorAtPos(std::size_t at, const std::string& what) const {
    at = std::min(at, d_.size());
    if (binary_) return errorAtByte(name_, at, what);
    const auto line = 1 + static_cast<std::uint64_t>(std::count(d_.begin(), d_.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    return errorAtLine(name_, line, what);
}

std::string_view MshCursor::token(const std::string& what) {
    skipSpace();
    if (pos_ >= d_.size()) throw error("the file ends where " + what + " was expected (is it truncated?)");
    const std::size_t start = pos_;
    while (pos_ < d_.size() && !isBlank(d_[pos_])) ++pos_;
    return {reinterpret_cast<const char*>(d_.data()) + start, pos_ - start};
}

std::string_view MshCursor::restOfLine() {
    const std::size_t start = pos_;
    while (pos_ < d_.size() && d_[pos_] != '\n') ++pos_;
    std::size_t end = pos_;
    if (pos_ < d_.size()) ++pos_;
    if (end > start && d_[end - 1] == '\r') --end;
    return {reinterpret_cast<const char*>(d_.data()) + start, end - start};
}

void MshCursor::expect(std::string_view expected) {
    skipSpace();
    const std::size_t at = pos_;
    const std::string_view t = token(std::string(expected));
    if (t != expected) throw errorAtPos(at, "expected " + std::string(expected) + ", found " + quotedToken(t));
}

std::int64_t MshCursor::integer(const std::string& what) {
    skipSpace();
    const std::size_t at = pos_;
    const std::string_view t = token(what);
    std::int64_t v = 0;
    if (!parseInt64(t, v)) throw errorAtPos(at, what + ": expected an integer, found " + quotedToken(t));
    return v;
}

std::uint64_t MshCursor::count(const std::string& what) {
    skipSpace();
    const std::size_t at = pos_;
    const std::string_view t = token(what);
    std::uint64_t v = 0;
    if (!parseUInt64(t, v)) throw errorAtPos(at, what + ": expected a non-negative integer, found " + quotedToken(t));
    return v;
}

double MshCursor::real(const std::string& what) {
    skipSpace();
    const std::size_t at = pos_;
    const std::string_view t = token(what);
    double v = 0;
    if (!parseDouble(t, v)) throw errorAtPos(at, what + ": expected a number, found " + quotedToken(t));
    return v;
}

std::string MshCursor::quoted(const std::string& what) {
    skipSpace();
    if (pos_ < d_.size() && d_[pos_] == '"') {
        const std::size_t start = ++pos_;
        while (pos_ < d_.size() && d_[pos_] != '"' && d_[pos_] != '\n') ++pos_;
        if (pos_ >= d_.size() || d_[pos_] != '"') throw errorAtPos(start - 1, what + ": the quoted string is not closed on its line");
        const std::string s(reinterpret_cast<const char*>(d_.data()) + start, pos_ - start);
        ++pos_;
        return s;
    }
    return std::string(token(what));
}

void MshCursor::need(std::uint64_t n, const std::string& what) const {
    if (n > remaining()) {
        throw error("the file is truncated in " + what + ": " + std::to_string(n) + " more bytes needed, " +
                    std::to_string(remaining()) + " remain");
    }
}

void MshCursor::skipSection(std::string_view section, std::size_t sectionStart) {
    const std::string end = "$End" + std::string(section);
    std::size_t p = pos_;
    while (true) {
        const void* hit = p < d_.size() ? ::memmem(d_.data() + p, d_.size() - p, end.data(), end.size()) : nullptr;
        if (!hit) throw errorAtPos(sectionStart, "section $" + std::string(section) + " has no " + end + " (is the file truncated?)");
        p = static_cast<std::size_t>(static_cast<const std::uint8_t*>(hit) - d_.data());
        const bool lineStart = p == 0 || d_[p - 1] == '\n';
        const std::size_t after = p + end.size();
        if (lineStart && (after >= d_.size() || isBlank(d_[after]))) {
            pos_ = after;
            return;
        }
        p = after;
    }
}

} // namespace ugvr::io
