// See cgns_detect.h.
#include "io/cgns_detect.h"

#include <algorithm>
#include <filesystem>
#include <string_view>

namespace ugvr::io {

bool looksLikeCgns(std::span<const std::uint8_t> bytes, const std::string& path) {
    static constexpr std::uint8_t kHdf5[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    static constexpr std::string_view kAdf = "ADF Database Version";
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), std::min<std::size_t>(bytes.size(), 65536));
    if (text.size() >= 4 + kAdf.size() && text.substr(4, kAdf.size()) == kAdf) return true;
    if (bytes.size() < 8 || !std::equal(kHdf5, kHdf5 + 8, bytes.begin())) return false;
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    return ext == ".cgns" || text.find("CGNSLibraryVersion") != std::string_view::npos;
}

} // namespace ugvr::io
