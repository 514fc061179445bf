#pragma once
// Small helpers shared by the tests: where the data lives, temporary folders.
#include <filesystem>
#include <string>

namespace ugvr::test {

// The bundled default dataset folder (data/ in the repository).
std::filesystem::path bundledDataDir();
// ../shared/data beside the checkout; tests that need it skip when it is absent.
std::filesystem::path sharedDataDir();
std::filesystem::path benchScenesDir();
// tests/ in the source tree.
std::filesystem::path testsSourceDir();
// A fresh, empty temporary folder, removed when the object dies.
class TempDir {
public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    [[nodiscard]] const std::filesystem::path& path() const { return path_; }
    [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

} // namespace ugvr::test
