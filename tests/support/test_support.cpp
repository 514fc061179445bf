#include "test_support.h"

#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <random>
#include <system_error>
#include <unistd.h>

namespace ugvr::test {

std::filesystem::path bundledDataDir() { return UGVR_TEST_DATA_DIR; }
std::filesystem::path sharedDataDir() { return UGVR_SHARED_DATA_DIR; }
std::filesystem::path benchScenesDir() { return UGVR_BENCH_SCENES_DIR; }
std::filesystem::path testsSourceDir() { return UGVR_TESTS_SOURCE_DIR; }

TempDir::TempDir() {
    static std::atomic<int> counter{0};
    std::random_device rd;
    const auto base = std::filesystem::temp_directory_path();
    for (;;) {
        auto candidate = base / ("ugvr-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" +
                                 std::to_string(rd() % 100000));
        std::error_code ec;
        if (std::filesystem::create_directory(candidate, ec)) {
            path_ = candidate;
            return;
        }
    }
}

TempDir::~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
}

std::string fileContents(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// Appended in place: GCC 12's -Wrestrict mistakes operator+ on a temporary for an overlapping copy.
std::string shellQuoted(const std::string& s) {
    std::string q = "'";
    q.append(s);
    q.push_back('\'');
    return q;
}

int maxDifference(const Image8& a, const Image8& b) {
    if (a.width != b.width || a.height != b.height || a.channels != b.channels) return 256;
    int m = 0;
    for (std::size_t i = 0; i < a.bytes.size(); ++i) m = std::max(m, std::abs(int(a.bytes[i]) - int(b.bytes[i])));
    return m;
}

} // namespace ugvr::test
