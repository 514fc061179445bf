// Finding the annotations' font (font_file.h).
#include "output/font_file.h"

#include <cstdlib>
#include <filesystem>

#include "ugvr/error.h"

namespace ugvr {
namespace fs = std::filesystem;

const std::vector<std::string>& standardFontFolders() {
    static const std::vector<std::string> folders = {
        "/usr/share/fonts/truetype/dejavu",  // Debian, Ubuntu (fonts-dejavu-core)
        "/usr/local/share/fonts/truetype/dejavu",
        "/usr/share/fonts/dejavu-sans-fonts",  // Fedora
        "/usr/share/fonts/TTF",                // Arch
        "/usr/share/fonts/dejavu",             // openSUSE, Alpine
        "/usr/local/share/fonts/dejavu",       // FreeBSD
    };
    return folders;
}

std::string findFont(const std::string& named) {
    std::error_code ec;
    auto check = [&](const std::string& path, const std::string& given) {
        if (!fs::is_regular_file(path, ec)) throw InputError(given + ": no such font file");
        return path;
    };
    if (!named.empty()) return check(named, "--font " + named);
    if (const char* env = std::getenv("UGVR_FONT"); env && *env) return check(env, std::string("UGVR_FONT=") + env);
    std::string looked;
    for (const std::string& folder : standardFontFolders()) {
        const fs::path candidate = fs::path(folder) / "DejaVuSans.ttf";
        if (fs::is_regular_file(candidate, ec)) return candidate.string();
        looked += (looked.empty() ? "" : ", ") + folder;
    }
    throw InputError("no font for the legend and labels: DejaVuSans.ttf is in none of " + looked +
                     "; install it (Debian: apt-get install fonts-dejavu-core) or name a TrueType font with --font FILE "
                     "or UGVR_FONT=FILE");
}

} // namespace ugvr
