#pragma once
// Running a program from a test: fork and exec (no shell), stdout and stderr captured, killed after a timeout, its
// own peak resident set from wait4. One runner for every test that drives the ugvr binary or another tool.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace ugvr::test {

struct RunOptions {
    std::filesystem::path stdinFile;  // empty: /dev/null
    std::vector<std::pair<std::string, std::string>> env;  // set in the child on top of the test's environment
    long long fileSizeLimit = -1;  // RLIMIT_FSIZE in bytes, -1: none (SIGXFSZ ignored, so writes fail with EFBIG)
    double timeoutSeconds = 300;   // generous for sanitizer builds; a hang is still caught
};

struct ProgramRun {
    int status = -1;  // exit status, -1 when it did not exit (killed by a signal, timed out, could not start)
    int signal = 0;   // the signal that ended it, if one did
    bool timedOut = false;
    double seconds = 0;
    std::uint64_t maxRssBytes = 0;  // the child's own peak resident set (not the test's, not other children's)
    std::string out, err;
};

// Runs `program` (a path, or a name looked up in PATH) with `args`; its output is captured in files under
// `captureDir`, which are removed afterwards.
ProgramRun runProgram(const std::string& program, const std::vector<std::string>& args,
                      const std::filesystem::path& captureDir, const RunOptions& options = {});

} // namespace ugvr::test
