// The command line against hostile input (docs/robustness.md): every bad mesh file, scene file and option gives
// exit status 1 and one clear message that names the file, the position and the problem; nothing is created,
// truncated or replaced; a multi-frame run that fails at frame k keeps frames 0..k-1; odd but legal input renders
// the background and warns. The cases are data (cases.json over the files of corpus/, made by make_corpus.py);
// this file runs the built `ugvr` binary on each, as a user would, and checks what it did.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "program_run.h"
#include "ugvr/image.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path kCliDir = UGVR_CLI_TEST_DIR;
const fs::path kCorpus = kCliDir / "corpus";
const fs::path kData = UGVR_TEST_DATA_DIR;
constexpr double kTimeoutSeconds = 120;  // generous: sanitizer builds are slow; a hang is still caught

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void writeFile(const fs::path& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << bytes;
}

using RunResult = ugvr::test::ProgramRun;

// Runs the ugvr binary with `args`, stdout and stderr captured, killed after kTimeoutSeconds.
RunResult runUgvr(const std::vector<std::string>& args, const fs::path& captureDir) {
    ugvr::test::RunOptions options;
    options.timeoutSeconds = kTimeoutSeconds;
    return ugvr::test::runProgram(UGVR_BINARY, args, captureDir, options);
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> v;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);)
        if (!l.empty()) v.push_back(l);
    return v;
}

// Lines of stderr that are neither warnings nor the usage hint: the messages.
std::vector<std::string> messages(const std::string& err) {
    std::vector<std::string> v;
    for (const std::string& l : lines(err)) {
        if (l.rfind("ugvr: warning:", 0) == 0 || l.rfind("Run 'ugvr --help'", 0) == 0) continue;
        v.push_back(l);
    }
    return v;
}

// What must never appear: a crash, an abort, an assertion, an uncaught exception, a sanitizer report.
void expectNoCrash(const RunResult& r, const std::string& what) {
    EXPECT_FALSE(r.timedOut) << what << ": ugvr did not finish within " << kTimeoutSeconds << " s";
    EXPECT_EQ(r.signal, 0) << what << ": ugvr was killed by signal " << r.signal << "\n" << r.err;
    for (const char* bad : {"Sanitizer", "runtime error:", "terminate called", "Assertion", "what():", "Segmentation fault",
                            "Aborted", "core dumped", "[json.exception"})
        EXPECT_EQ(r.err.find(bad), std::string::npos) << what << ": stderr holds \"" << bad << "\":\n" << r.err;
}

std::set<std::string> listing(const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
}

std::string joined(const std::set<std::string>& s) {
    std::string out;
    for (const auto& x : s) out += (out.empty() ? "" : ", ") + x;
    return out.empty() ? "(nothing)" : out;
}

// A fresh empty folder under the system temporary folder, removed afterwards.
class Folder {
public:
    Folder() {
        std::string t = (fs::temp_directory_path() / "ugvr-cli-XXXXXX").string();
        if (!::mkdtemp(t.data())) throw std::runtime_error("mkdtemp failed");
        path_ = t;
        fs::create_directory(path_ / "capture");
        dir_ = path_ / "work";
        fs::create_directory(dir_);
    }
    ~Folder() {
        std::error_code ec;
        fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
        fs::remove_all(path_, ec);
    }
    [[nodiscard]] const fs::path& dir() const { return dir_; }          // where outputs go; checked for leftovers
    [[nodiscard]] fs::path capture() const { return path_ / "capture"; }  // stdout/stderr files

private:
    fs::path path_, dir_;
};

// ---- the cases of cases.json -----------------------------------------------------------------------------

struct Case {
    std::string name;
    std::vector<std::string> args;  // with {out} and {dir} still to replace
    int status = 1;
    std::vector<std::string> expect, warn;
    bool background = false;
    std::vector<std::string> inputs;  // corpus files the case uses (for the coverage check)
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::string substitute(std::string s, const std::map<std::string, std::string>& values) {
    for (const auto& [k, v] : values) {
        const std::string key = "{" + k + "}";
        for (std::size_t p; (p = s.find(key)) != std::string::npos;) s.replace(p, key.size(), v);
    }
    return s;
}

std::string testName(std::string s) {
    for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return s;
}

std::vector<Case> loadCases() {
    const json doc = json::parse(readFile(kCliDir / "cases.json"));
    std::vector<Case> cases;
    for (const json& g : doc.at("groups")) {
        const std::string group = g.at("group");
        const json defaults = g.value("defaults", json::object());
        for (const json& cj : g.at("cases")) {
            json c = defaults;
            for (auto it = cj.begin(); it != cj.end(); ++it) c[it.key()] = it.value();
            Case k;
            std::map<std::string, std::string> values{{"corpus", kCorpus.string()}, {"data", kData.string()}};
            for (auto it = c.begin(); it != c.end(); ++it)
                if (it.value().is_string()) values[it.key()] = it.value().get<std::string>();
            for (const char* f : {"input", "scene"})
                if (c.contains(f)) k.inputs.push_back(c[f].get<std::string>());
            const json& args = c.contains("args") ? c["args"] : g.at("args");
            for (const json& a : args) k.args.push_back(substitute(a.get<std::string>(), values));
            for (const json& a : c.value("extra", json::array())) k.args.push_back(substitute(a.get<std::string>(), values));
            k.status = c.value("status", 1);
            k.expect = c.value("expect", std::vector<std::string>{});
            k.warn = c.value("warn", std::vector<std::string>{});
            k.background = c.value("background", false);
            // Named by the case's own file: the input, or the scene in the scene group.
            const char* own = group == "scene" ? "scene" : "input";
            std::string name = c.contains("name") ? c["name"].get<std::string>()
                                                  : fs::path(c.value(own, std::string("case"))).filename().string();
            k.name = testName(group + "_" + name);
            cases.push_back(std::move(k));
        }
    }
    return cases;
}

std::vector<std::string> withPaths(const std::vector<std::string>& args, const fs::path& dir) {
    std::vector<std::string> out;
    for (const std::string& a : args) out.push_back(substitute(a, {{"out", (dir / "out.png").string()}, {"dir", dir.string()}}));
    return out;
}

std::string describe(const Case& c) {
    std::string s = "ugvr";
    for (const std::string& a : c.args) s += " " + a;
    return s;
}

// A failing run: status 1, one message that holds every expected string, nothing written or left behind.
void expectCleanFailure(const Case& c, const RunResult& r, const std::string& what) {
    expectNoCrash(r, what);
    EXPECT_EQ(r.status, 1) << what << "\nstderr:\n" << r.err << "stdout:\n" << r.out;
    const auto msgs = messages(r.err);
    ASSERT_EQ(msgs.size(), 1u) << what << ": expected exactly one message on stderr, got:\n" << r.err;
    EXPECT_EQ(msgs[0].rfind("ugvr: ", 0), 0u) << msgs[0];
    for (const std::string& e : c.expect) EXPECT_NE(msgs[0].find(e), std::string::npos) << what << ": the message\n  " << msgs[0] << "\nlacks \"" << e << "\"";
    EXPECT_TRUE(r.out.empty()) << what << ": stdout: " << r.out;
}

class CliCase : public ::testing::TestWithParam<Case> {};

TEST_P(CliCase, AnswersAsExpected) {
    const Case& c = GetParam();
    const std::string what = describe(c);
    if (c.status == 1) {
        {
            // No output beforehand: none afterwards, and nothing else (no temporary file) either.
            Folder f;
            const RunResult r = runUgvr(withPaths(c.args, f.dir()), f.capture());
            expectCleanFailure(c, r, what);
            EXPECT_TRUE(listing(f.dir()).empty()) << what << ": left " << joined(listing(f.dir()));
        }
        {
            // An output from before: byte for byte the same afterwards.
            Folder f;
            const std::string before = "an image from an earlier run\n" + std::string(1000, '\x89');
            writeFile(f.dir() / "out.png", before);
            writeFile(f.dir() / "stats.json", "{\"earlier\": true}\n");
            const RunResult r = runUgvr(withPaths(c.args, f.dir()), f.capture());
            expectCleanFailure(c, r, what);
            EXPECT_EQ(readFile(f.dir() / "out.png"), before) << what << ": the existing output was changed";
            EXPECT_EQ(readFile(f.dir() / "stats.json"), "{\"earlier\": true}\n") << what;
            EXPECT_EQ(listing(f.dir()), (std::set<std::string>{"out.png", "stats.json"})) << what;
        }
        return;
    }
    Folder f;
    const RunResult r = runUgvr(withPaths(c.args, f.dir()), f.capture());
    expectNoCrash(r, what);
    ASSERT_EQ(r.status, c.status) << what << "\nstderr:\n" << r.err;
    EXPECT_TRUE(messages(r.err).empty()) << what << ": stderr has more than warnings:\n" << r.err;
    std::string warnings;
    for (const std::string& l : lines(r.err))
        if (l.rfind("ugvr: warning:", 0) == 0) warnings += l + "\n";
    for (const std::string& w : c.warn) EXPECT_NE(warnings.find(w), std::string::npos) << what << ": no warning with \"" << w << "\":\n" << r.err;
    EXPECT_EQ(listing(f.dir()), std::set<std::string>{"out.png"}) << what;
    const ugvr::Image8 png = ugvr::readPng((f.dir() / "out.png").string());
    EXPECT_GT(png.width, 0);
    if (c.background) {
        // tiny.json's background [0.2, 0.4, 0.6] in 8 bits.
        const unsigned char bg[3] = {51, 102, 153};
        std::size_t off = 0;
        for (std::size_t i = 0; i < png.bytes.size(); i += png.channels)
            for (int k = 0; k < 3; ++k) off += png.bytes[i + k] != bg[k];
        EXPECT_EQ(off, 0u) << what << ": " << off << " channel values differ from the background";
    }
}

INSTANTIATE_TEST_SUITE_P(Corpus, CliCase, ::testing::ValuesIn(loadCases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

// Every file of the corpus is used by some case (so that the corpus and cases.json cannot drift apart).
TEST(CliCorpus, EveryFileHasACase) {
    std::set<std::string> used;
    for (const Case& c : loadCases())
        for (const std::string& in : c.inputs) used.insert(in);
    std::vector<std::string> unused;
    for (const auto& e : fs::recursive_directory_iterator(kCorpus)) {
        if (!e.is_regular_file()) continue;
        const std::string rel = fs::relative(e.path(), kCorpus).string();
        if (!used.count(rel)) unused.push_back(rel);
    }
    EXPECT_TRUE(unused.empty()) << "corpus files without a case in cases.json: " << ::testing::PrintToString(unused);
}

// ---- nothing lost ----------------------------------------------------------------------------------------

const std::vector<std::string> kTiny{(kCorpus / "good/tiny.vtu").string(), "--scene", (kCorpus / "good/tiny.json").string()};

std::vector<std::string> renderArgs(const std::vector<std::string>& inputs, const fs::path& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> a{"render"};
    a.insert(a.end(), inputs.begin(), inputs.end());
    a.push_back("-o");
    a.push_back(out.string());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

// A multi-frame run that fails at frame k (its file name is taken by a folder) keeps frames 0..k-1, whole.
TEST(CliNothingLost, MultiFrameFailureKeepsEarlierFrames) {
    Folder f;
    fs::create_directory(f.dir() / "out-0003.png");
    const RunResult r = runUgvr(renderArgs(kTiny, f.dir() / "out.png", {"--frames", "6"}), f.capture());
    expectNoCrash(r, "frames");
    EXPECT_EQ(r.status, 1) << r.err;
    const auto msgs = messages(r.err);
    ASSERT_EQ(msgs.size(), 1u) << r.err;
    EXPECT_NE(msgs[0].find("out-0003.png"), std::string::npos) << msgs[0];
    EXPECT_NE(msgs[0].find("is a directory"), std::string::npos) << msgs[0];
    EXPECT_EQ(listing(f.dir()), (std::set<std::string>{"out-0000.png", "out-0001.png", "out-0002.png", "out-0003.png"}));
    for (int k = 0; k < 3; ++k) {
        const ugvr::Image8 png = ugvr::readPng((f.dir() / ("out-000" + std::to_string(k) + ".png")).string());
        EXPECT_EQ(png.width, 24);
        EXPECT_EQ(png.height, 16);
    }
}

// A successful run replaces an existing output whole (through a temporary file: none is left behind).
TEST(CliNothingLost, SuccessReplacesTheOutputWhole) {
    Folder f;
    writeFile(f.dir() / "out.png", "old");
    const RunResult r = runUgvr(renderArgs(kTiny, f.dir() / "out.png", {"--stats", (f.dir() / "stats.json").string()}), f.capture());
    expectNoCrash(r, "render");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(listing(f.dir()), (std::set<std::string>{"out.png", "stats.json"}));
    EXPECT_EQ(ugvr::readPng((f.dir() / "out.png").string()).width, 24);
    EXPECT_TRUE(json::accept(readFile(f.dir() / "stats.json")));
}

// An output that is a device or a pipe is refused (the finished file would be renamed over the node itself).
TEST(CliNothingLost, OutputThatIsAPipeIsRefused) {
    Folder f;
    const fs::path fifo = f.dir() / "out.png";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    for (const std::vector<std::string>& extra : {std::vector<std::string>{}, {"--stats", fifo.string()}}) {
        const fs::path out = extra.empty() ? fifo : f.dir() / "image.png";
        const RunResult r = runUgvr(renderArgs(kTiny, out, extra), f.capture());
        expectNoCrash(r, "fifo");
        EXPECT_EQ(r.status, 1) << r.err;
        const auto msgs = messages(r.err);
        ASSERT_EQ(msgs.size(), 1u) << r.err;
        EXPECT_NE(msgs[0].find("out.png: is not a regular file"), std::string::npos) << msgs[0];
        EXPECT_TRUE(fs::is_fifo(fifo));
        EXPECT_EQ(listing(f.dir()), std::set<std::string>{"out.png"});
    }
}

// Help and version are not errors.
TEST(CliUsage, HelpAndVersionExitZero) {
    Folder f;
    for (const std::vector<std::string>& a : {std::vector<std::string>{"--help"}, {"--version"}, {"render", "--help"}, {"info", "--help"}}) {
        const RunResult r = runUgvr(a, f.capture());
        expectNoCrash(r, a[0]);
        EXPECT_EQ(r.status, 0) << a[0] << ": " << r.err;
        EXPECT_FALSE(r.out.empty());
    }
}

// ---- the whole real file, truncated and with bytes flipped ------------------------------------------------

const fs::path kOnera = kData / "onera-m6-small.vtu";
const fs::path kOneraScene = kData / "onera-small-default.json";

// ---- the kernels: --version, --isa, UGVR_ISA ----------------------------------------------------------------

// The kernels `ugvr --version` says this processor can run.
std::vector<std::string> runnableKernels(const RunResult& version) {
    const std::string key = "runnable here: ";
    const std::size_t at = version.out.find(key);
    if (at == std::string::npos) return {};
    std::vector<std::string> names;
    std::istringstream in(version.out.substr(at + key.size(), version.out.find('\n', at) - at - key.size()));
    for (std::string name; std::getline(in >> std::ws, name, ',');) names.push_back(name);
    return names;
}

TEST(CliKernels, VersionNamesTheFeaturesAndTheKernels) {
    Folder f;
    const RunResult r = runUgvr({"--version"}, f.capture());
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* line : {"ugvr " UGVR_VERSION_FOR_TESTS, "processor features: ", "kernels built: ", "kernels chosen: "})
        EXPECT_NE(r.out.find(line), std::string::npos) << line << " missing from:\n" << r.out;
    const std::vector<std::string> runnable = runnableKernels(r);
    ASSERT_FALSE(runnable.empty()) << r.out;
    EXPECT_EQ(runnable.front(), "scalar");
    const char* forced = std::getenv("UGVR_ISA");  // the suite may run with forced kernels (the ASan run)
    const std::string chosen = forced && *forced ? forced : runnable.back();
    EXPECT_NE(r.out.find("kernels chosen: " + chosen), std::string::npos) << "the best one unless forced:\n" << r.out;
}

// Every kernel the processor runs renders the very same PNG; one it cannot run is refused by --isa and UGVR_ISA
// with exit status 1 and a message that says why, before any output is written.
TEST(CliKernels, EveryRunnableKernelRendersTheSameImageAndOthersAreRefused) {
    Folder f;
    const std::vector<std::string> runnable = runnableKernels(runUgvr({"--version"}, f.capture()));
    ASSERT_FALSE(runnable.empty());
    std::string reference;
    for (const std::string isa : {"scalar", "avx2", "avx512"}) {
        const fs::path out = f.dir() / (isa + ".png");
        const RunResult r = runUgvr(renderArgs({kOnera.string(), "--scene", kOneraScene.string()}, out,
                                               {"--width", "80", "--height", "60", "--isa", isa}),
                                    f.capture());
        expectNoCrash(r, isa);
        if (std::find(runnable.begin(), runnable.end(), isa) == runnable.end()) {
            EXPECT_EQ(r.status, 1) << isa;
            EXPECT_NE(r.err.find("this processor lacks it"), std::string::npos) << r.err;
            EXPECT_FALSE(fs::exists(out));
            continue;
        }
        ASSERT_EQ(r.status, 0) << isa << ": " << r.err;
        EXPECT_NE(r.out.find(isa + " kernels"), std::string::npos) << r.out;
        const std::string png = readFile(out);
        if (reference.empty())
            reference = png;
        else
            EXPECT_TRUE(png == reference) << isa << " renders another image than scalar";
        fs::remove(out);
    }
    ::setenv("UGVR_ISA", "bogus", 1);
    const RunResult r = runUgvr(renderArgs({kOnera.string(), "--scene", kOneraScene.string()}, f.dir() / "x.png"), f.capture());
    ::unsetenv("UGVR_ISA");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("UGVR_ISA=bogus"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(f.dir()));
}


// Every truncation of a real file is an error that names the file and a byte position.
TEST(CliRealFile, TruncationsAreErrors) {
    if (!fs::exists(kOnera)) GTEST_SKIP() << kOnera << " is missing";
    const std::string whole = readFile(kOnera);
    const std::size_t appended = whole.find("<AppendedData");
    std::vector<std::size_t> cuts{0, 1, 10, 200, appended - 1, appended + 20, appended + 30, appended + 100};
    std::mt19937_64 rng(5);
    for (int i = 0; i < 12; ++i) cuts.push_back(std::uniform_int_distribution<std::size_t>(1, whole.size() - 1)(rng));
    cuts.push_back(whole.size() - 30);
    cuts.push_back(whole.size() - 2);  // the last byte is a newline after </VTKFile>
    Folder f;
    const fs::path bad = f.capture() / "onera-cut.vtu";
    for (std::size_t cut : cuts) {
        writeFile(bad, whole.substr(0, cut));
        const std::string before = "earlier\n";
        writeFile(f.dir() / "out.png", before);
        const RunResult r = runUgvr(renderArgs({bad.string(), "--scene", kOneraScene.string()}, f.dir() / "out.png", {"--width", "16", "--height", "12"}), f.capture());
        const std::string what = "truncated at byte " + std::to_string(cut);
        expectNoCrash(r, what);
        EXPECT_EQ(r.status, 1) << what << ": " << r.err;
        const auto msgs = messages(r.err);
        ASSERT_EQ(msgs.size(), 1u) << what << ": " << r.err;
        EXPECT_NE(msgs[0].find("onera-cut.vtu: "), std::string::npos) << what << ": " << msgs[0];
        if (cut > 0) {
            EXPECT_NE(msgs[0].find(": byte "), std::string::npos) << what << ": " << msgs[0];
        }
        EXPECT_EQ(readFile(f.dir() / "out.png"), before) << what;
        EXPECT_EQ(listing(f.dir()), std::set<std::string>{"out.png"}) << what;
    }
}

// A flipped byte anywhere either still reads (a value changed) and renders, or is an error naming the file and a
// position; never a crash, a hang, a half-written or lost output.
TEST(CliRealFile, FlippedBytesNeverCrash) {
    if (!fs::exists(kOnera)) GTEST_SKIP() << kOnera << " is missing";
    const std::string whole = readFile(kOnera);
    const std::size_t appended = whole.find("<AppendedData");
    std::mt19937_64 rng(7);
    std::vector<std::size_t> positions;
    for (int i = 0; i < 16; ++i) positions.push_back(std::uniform_int_distribution<std::size_t>(0, appended + 200)(rng));  // XML, headers
    for (int i = 0; i < 16; ++i) positions.push_back(std::uniform_int_distribution<std::size_t>(0, whole.size() - 1)(rng));
    Folder f;
    const fs::path bad = f.capture() / "onera-flip.vtu";
    int errors = 0;
    for (std::size_t pos : positions) {
        std::string bytes = whole;
        bytes[pos] = static_cast<char>(bytes[pos] ^ (1 << (pos % 8)) ^ 0x40);
        writeFile(bad, bytes);
        const std::string before = "earlier\n";
        writeFile(f.dir() / "out.png", before);
        const RunResult r = runUgvr(renderArgs({bad.string(), "--scene", kOneraScene.string()}, f.dir() / "out.png", {"--width", "16", "--height", "12"}), f.capture());
        const std::string what = "byte " + std::to_string(pos) + " flipped";
        expectNoCrash(r, what);
        ASSERT_TRUE(r.status == 0 || r.status == 1) << what << ": status " << r.status << ": " << r.err;
        EXPECT_EQ(listing(f.dir()), std::set<std::string>{"out.png"}) << what;
        if (r.status == 1) {
            ++errors;
            const auto msgs = messages(r.err);
            ASSERT_EQ(msgs.size(), 1u) << what << ": " << r.err;
            EXPECT_NE(msgs[0].find("onera-flip.vtu: "), std::string::npos) << what << ": " << msgs[0];
            EXPECT_EQ(readFile(f.dir() / "out.png"), before) << what;
        } else {
            EXPECT_EQ(ugvr::readPng((f.dir() / "out.png").string()).width, 16) << what;
        }
    }
    std::printf("%d of %zu flips were errors\n", errors, positions.size());
}

} // namespace
