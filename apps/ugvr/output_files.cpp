#include "output_files.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "input_checks.h"
#include "ugvr/error.h"

namespace ugvr::cli {

namespace fs = std::filesystem;

std::string framePath(const std::string& output, int frame, int frames) {
    if (frames <= 1) return output;
    const fs::path p(output);
    char suffix[32];
    std::snprintf(suffix, sizeof suffix, "-%04d", frame);
    return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

void checkOutputFolder(const std::string& output, const std::string& what) {
    const fs::path p(output);
    fs::path folder = p.parent_path();
    if (folder.empty()) folder = ".";
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) throw UsageError(what + " " + output + ": the folder " + folder.string() + " does not exist");
    if (fs::is_directory(p, ec)) throw UsageError(what + " " + output + ": is a directory, expected a file name");
    checkReplaceable(output, what);
}

void writeTextAtomically(const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
        out.flush();
        if (!out) {
            std::error_code ec;
            fs::remove(tmp, ec);
            throw InputError(path + ": cannot write");
        }
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw InputError(path + ": cannot write: " + ec.message());
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

} // namespace ugvr::cli
