#include "small_text_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "ugvr/error.h"

namespace ugvr::detail {

std::string readSmallTextFile(const std::string& path, const SmallTextFile& file) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, expected " + file.expected);
    if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
        throw InputError(path + ": is not a regular file (a device or a socket), expected " + file.expected);
    errno = 0;
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw InputError(path + ": cannot open the " + file.noun + (errno ? std::string(": ") + std::strerror(errno) : ""));
    std::string text;
    char chunk[1 << 16];
    while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
        text.append(chunk, static_cast<std::size_t>(in.gcount()));
        if (text.size() > file.maxBytes) throw InputError(path + ": " + file.tooLarge);
    }
    if (in.bad()) throw InputError(path + ": cannot read the " + file.noun);
    return text;
}

} // namespace ugvr::detail
