#pragma once
// Small helpers shared by the tests: where the data lives, temporary folders.
#include <filesystem>

#include "program_run.h"
#include <string>
#include <vector>

#include "ugvr/error.h"
#include "ugvr/image.h"

namespace ugvr::test {

// Whether this test binary is built with AddressSanitizer, ThreadSanitizer or MemorySanitizer (GCC's macros,
// clang's __has_feature): their shadow memory changes what the process's memory figures and limits mean.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kBuiltWithSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
inline constexpr bool kBuiltWithSanitizer = true;
#else
inline constexpr bool kBuiltWithSanitizer = false;
#endif
#else
inline constexpr bool kBuiltWithSanitizer = false;
#endif

// What `read` throws as an InputError, or "(no error)".
template <class Read>
std::string inputErrorOf(Read&& read) {
    try {
        read();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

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

// A whole file's bytes ("" when it cannot be read).
std::string fileContents(const std::filesystem::path& p);
// The largest difference of two 8-bit images, channel by channel (256 when their sizes or channels differ).
int maxDifference(const Image8& a, const Image8& b);
// S in single quotes for the shell (the paths and arguments the tests pass hold no quote).
std::string shellQuoted(const std::string& s);

} // namespace ugvr::test
