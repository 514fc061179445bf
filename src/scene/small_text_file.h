#pragma once
// The text of a small input file of the scene stage (a ParaView preset, a camera file): refused when it is a
// directory or not a regular file (a device or a pipe would be read without end), read up to a cap.
#include <cstddef>
#include <string>

namespace ugvr::detail {

struct SmallTextFile {
    const char* expected;  // for messages: "a ParaView preset file (JSON)"
    const char* noun;      // "preset file"
    std::size_t maxBytes;
    const char* tooLarge;  // after "PATH: ", when larger than maxBytes
};

// Throws InputError naming `path` on every problem.
std::string readSmallTextFile(const std::string& path, const SmallTextFile& file);

} // namespace ugvr::detail
