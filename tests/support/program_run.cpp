#include "program_run.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

namespace ugvr::test {
namespace {

std::string takeFile(const std::filesystem::path& p) {
    std::string bytes;
    {
        std::ifstream in(p, std::ios::binary);
        std::ostringstream s;
        s << in.rdbuf();
        bytes = s.str();
    }
    std::error_code ec;
    std::filesystem::remove(p, ec);
    return bytes;
}

// In the child between fork and exec: only async-signal-safe calls, then exec or _exit.
[[noreturn]] void becomeProgram(std::vector<char*>& argv, const std::string& in, const std::string& out,
                                const std::string& err, const RunOptions& options) {
    const int i = ::open(in.c_str(), O_RDONLY);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (i < 0 || o < 0 || e < 0 || ::dup2(i, 0) < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0) ::_exit(127);
    for (const auto& [name, value] : options.env) ::setenv(name.c_str(), value.c_str(), 1);
    if (options.fileSizeLimit >= 0) {
        ::signal(SIGXFSZ, SIG_IGN);
        const rlimit r{static_cast<rlim_t>(options.fileSizeLimit), static_cast<rlim_t>(options.fileSizeLimit)};
        if (::setrlimit(RLIMIT_FSIZE, &r) != 0) ::_exit(126);
    }
    ::execvp(argv[0], argv.data());
    ::_exit(127);
}

} // namespace

ProgramRun runProgram(const std::string& program, const std::vector<std::string>& args,
                      const std::filesystem::path& captureDir, const RunOptions& options) {
    static std::atomic<int> counter{0};
    const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(counter++);
    const std::string out = (captureDir / (".stdout-" + tag)).string();
    const std::string err = (captureDir / (".stderr-" + tag)).string();
    const std::string in = options.stdinFile.empty() ? std::string("/dev/null") : options.stdinFile.string();
    std::vector<std::string> all{program};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);

    ProgramRun r;
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = ::fork();
    if (pid == 0) becomeProgram(argv, in, out, err, options);
    if (pid < 0) return r;
    int ws = 0;
    rusage usage{};
    while (::wait4(pid, &ws, WNOHANG, &usage) != pid) {
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > options.timeoutSeconds) {
            ::kill(pid, SIGKILL);
            ::wait4(pid, &ws, 0, &usage);
            r.timedOut = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (WIFEXITED(ws) && !r.timedOut) r.status = WEXITSTATUS(ws);
    if (WIFSIGNALED(ws)) r.signal = WTERMSIG(ws);
    r.maxRssBytes = static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;  // Linux: kilobytes
    r.out = takeFile(out);
    r.err = takeFile(err);
    return r;
}

} // namespace ugvr::test
